#pragma once
// What a rank traces of the volume: its block (the brick's part, or all of it, plus a ghost layer
// for trilinear look-ups), the box it traces that block in, and the whole volume's box.
#include <optional>

#include "node/scene/scene.hpp"
#include "node/scene/volume.hpp"

namespace cl {

struct VolumeData {
  DenseVolume block;
  Bounds traced;  // volume ∩ brick (all of the volume in tile mode); empty-volume: a point
  Bounds whole;
  bool brickMode = false;
  int brick = 0;  // brick mode: which brick (its random streams are its own)
};

// `brick` null: tile mode, the whole volume. A brick that the volume misses gets a box of no
// volume (a point) and one voxel of nothing, so that it still takes part in the collectives.
// `downsample` > 1: the block is read with a wider ghost layer and resampled at that many times
// the voxel size (node/scene/volume.hpp, downsample()). Throws InputError for a bad file
// (loadVolumeBlock).
[[nodiscard]] VolumeData volumeData(const VolumeSettings& settings, const VolumeExtent& extent,
                                    const Bounds* brick, int brickIndex = 0, int downsample = 1);

// The voxels per axis of the block volumeData() reads at full resolution, known before any voxel
// is read (for the resource checks).
[[nodiscard]] glm::ivec3 blockVoxels(const VolumeExtent& extent, const Bounds* brick);

// Tile mode on one process: the config's whole volume (none without one), its box joined to
// `scene`'s bounds, as the CLI does on every rank.
[[nodiscard]] std::optional<VolumeData> wholeVolume(const VolumeSettings& settings, Scene& scene);

}  // namespace cl
