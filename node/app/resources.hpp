#pragma once
// Resource limits, checked before anything large is allocated: image and shadow-map sizes against
// the GL's limits, the frame's buffers against the memory the GL reports (a software renderer's
// are the host's), and the volume's block against GL_MAX_3D_TEXTURE_SIZE and the memory that is
// left — a block too large for the GPU is downsampled by an integer factor (with a warning).
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "core/region.hpp"
#include "mpi/communicator.hpp"
#include "node/gl/limits.hpp"
#include "node/settings/settings.hpp"
#include "node/settings/volume_settings.hpp"

namespace cl {

struct MemoryNeed {
  std::int64_t device = 0;  // the renderer's textures and buffers (the volume's apart)
  std::int64_t host = 0;    // the frame's buffers on the host
};

// The largest buffers one rank allocates for a frame: its render targets, its read-back buffer,
// its region of the frame (and on the root the whole frame and the display image), its geometry.
// `region` is the rank's tile (tile mode) or band (brick mode); `writeBehind`: the root also holds
// the previous frame while its files are written (node/background_writer.hpp).
[[nodiscard]] MemoryNeed frameMemory(const Config& config, const Region& region, bool bricks,
                                     bool root, std::size_t triangles, bool writeBehind = false);

// GPU bytes of a volume block of `voxels` (per axis): density, majorant grid, light maps.
[[nodiscard]] std::int64_t volumeDeviceBytes(glm::ivec3 voxels, const VolumeSettings& settings);

// InputError naming the key if the image or the shadow map exceeds the GL's limits.
void checkSizeLimits(const Config& config, const gl::Limits& limits, const std::string& renderer);

// The smallest integer factor f ≥ 1 for which a block of voxels/f per axis fits within
// `maxTexture3D` and, if `budget` ≥ 0, its GPU bytes within `budget`.
[[nodiscard]] int volumeDownsampleFactor(glm::ivec3 voxels, const VolumeSettings& settings,
                                         int maxTexture3D, std::int64_t budget);

// Collective over `world`: checks the image and shadow-map sizes against this rank's GL limits,
// then each memory pool — the host of every node, and each GPU (a software renderer's textures
// are host memory) — against the sum of what the ranks sharing it need for the frame (`frame`)
// and for reading the volume's block at full resolution (`volumeVoxels`, 0 without a volume).
// Returns the volume's downsampling factor, the same on every rank: the smallest that fits every
// rank's block in GL_MAX_3D_TEXTURE_SIZE and in its share of the GPU memory left (1 without a
// volume). InputError on every rank (mpi::collectively) where something does not fit.
[[nodiscard]] int checkResources(const mpi::Communicator& world, const gl::ContextInfo& info,
                                 const gl::Limits& limits, const Config& config,
                                 const MemoryNeed& frame, glm::ivec3 volumeVoxels);

// "12.3 GiB" for messages.
[[nodiscard]] std::string formatBytes(std::int64_t bytes);

}  // namespace cl
