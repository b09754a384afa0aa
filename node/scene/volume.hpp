#pragma once
// Participating media (thesis 3.1, 3.2): a float density grid from an OpenVDB file or
// built procedurally through the OpenVDB API — one path for both — and the dense copy of a
// world-space box of it (a rank's brick, plus a ghost layer of voxels for trilinear look-ups) that
// a rank uploads as a 3D texture. Voxel centres sit at integer index coordinates.
#include <glm/vec3.hpp>

#include <string>
#include <vector>

#include "node/scene/mesh.hpp"
#include "node/settings/volume_settings.hpp"

namespace cl {

struct DenseVolume {
  glm::ivec3 first{0};  // index of the voxel stored at (0, 0, 0)
  glm::ivec3 size{0};   // voxels stored along x, y, z
  float voxelSize = 1.0f;
  glm::vec3 origin{0.0f};     // world position of index (0, 0, 0)
  std::vector<float> values;  // x fastest

  [[nodiscard]] float at(int i, int j, int k) const {  // stored coordinates
    return values[(static_cast<std::size_t>(k) * size.y + j) * size.x + i];
  }
  // World position → continuous index coordinates of the stored block.
  [[nodiscard]] glm::vec3 toStored(const glm::vec3& world) const {
    return (world - origin) / voxelSize - glm::vec3(first);
  }
  // Trilinear density at a world position, and at continuous stored coordinates (0 outside the
  // stored block).
  [[nodiscard]] float trilinear(const glm::vec3& world) const {
    return trilinearStored(toStored(world));
  }
  [[nodiscard]] float trilinearStored(const glm::vec3& u) const;
};

// `fine` resampled at `factor` times its voxel size over `clip` plus `ghost` coarse voxels each
// side. Coarse sample G lies where fine sample factor·G does; its value is the mean over a box of
// `factor` fine voxels centred there (per axis: weights 1, and ½ at the two ends when the factor
// is even), so a linear ramp is kept and the total density is kept up to the edges. Fine samples
// outside the block count as 0: load the fine block with a ghost of at least 3·factor voxels.
[[nodiscard]] DenseVolume downsample(const DenseVolume& fine, int factor, const Bounds& clip,
                                     int ghost = 1);

// Procedural media, built as OpenVDB grids of voxel size `voxelSize` over `bounds`.
enum class ProceduralVolume { kHomogeneousBox, kLinearRamp, kThinShell, kCloud };

// Writes the procedural grid to `path` as an OpenVDB file with one float grid named `gridName`
// (tests and tools; the renderer reads files and builds procedurals through the same grid type).
void writeProceduralVdb(ProceduralVolume kind, const Bounds& bounds, float voxelSize, float density,
                        const std::string& path, const std::string& gridName);

// Writes a dense block as an OpenVDB file with one float grid `gridName` (zeros left inactive),
// voxel (i, j, k) of the block at index first + (i, j, k) (bench/freepath's media).
void writeDenseVdb(const DenseVolume& volume, const std::string& path, const std::string& gridName);

// Reads the dense block covering `clip` (world space) plus `ghost` voxels each side from the
// float grid `gridName` of an OpenVDB file, without reading the grid's other voxels into a
// dense array. InputError for a missing or unreadable file, a missing grid, a grid that is not
// float, or non-finite or negative densities in the block.
[[nodiscard]] DenseVolume readVdbBlock(const std::string& path, const std::string& gridName,
                                       const Bounds& clip, int ghost = 1);

// What is known of a configured volume before any voxel is read: the world box its trilinear
// density can be non-zero in (from the file's metadata, or the procedural's box) and its voxel
// size. InputError for a missing file or grid, a grid that is not float or is empty.
struct VolumeExtent {
  Bounds bounds;
  float voxelSize = 1.0f;
};
[[nodiscard]] VolumeExtent volumeExtent(const VolumeSettings& settings);

// A rank's block of the configured volume: `clip` plus `ghost` voxels, read from the file
// (readVdbBlock) or computed for that box only through the same OpenVDB grid type.
[[nodiscard]] DenseVolume loadVolumeBlock(const VolumeSettings& settings, const Bounds& clip,
                                          int ghost = 1);

}  // namespace cl
