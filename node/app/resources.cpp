#include "node/app/resources.hpp"

#include <algorithm>
#include <cstdio>

#include "core/errors.hpp"
#include "core/host_memory.hpp"
#include "mpi/error_policy.hpp"
#include "node/render/renderer.hpp"

namespace cl {

MemoryNeed frameMemory(const Config& config, const Region& region, bool bricks, bool root,
                       std::size_t triangles, bool writeBehind) {
  const auto frameBytes = static_cast<std::int64_t>(frameChannels().size() * 4);
  const auto gbufferBytes = static_cast<std::int64_t>(gbufferLayout().pixelBytes());
  const std::int64_t P = std::int64_t{config.image.width} * config.image.height;
  const std::int64_t R = std::int64_t{region.width} * region.height;
  const std::int64_t S = config.sun.shadowMapSize;
  const bool fog = config.fog.enabled, volume = config.volume.enabled();
  MemoryNeed need;
  // Whole-image targets on every rank: G-buffer (R32F depth, 2 × RGBA16F, 32-bit depth buffer),
  // ambient (2 × R32F), in-scattering (RGBA32F).
  need.device = P * (4 + 8 + 8 + 4) + P * 8 + P * 16;
  // Region targets: lighting colour and AOVs (RGBA32F each), gathered shafts, volume radiance
  // (the whole frame in brick mode; in tile mode the rank's blocks, about a tile's worth).
  need.device += R * 32 + (fog ? R * 16 : 0) + (volume ? (bricks ? P : R) * 16 : 0);
  // The read-back buffer: every plane of a tile at once (25 floats a pixel), or in brick mode the
  // whole frame's G-buffer (9 floats a pixel).
  need.device += bricks ? P * 36 : R * 100;
  need.device += S * S * 4;
  if (root) need.device += P * 16 * 4;  // post-processing: 4 RGBA32F images of the whole frame
  need.device += static_cast<std::int64_t>(triangles) * (3 * 36 + 12);  // vertices, indices
  // Host: the region in the frame's channels; brick mode also the composited G-buffer (own and
  // received), the whole depth and the volume fragment; the root the whole frame, its display
  // image (RGBA float) and the PNG's bytes.
  need.host = R * frameBytes;
  // Tile mode's medium: the rank's blocks, what it sends, and its tile's pixels received.
  if (volume && !bricks) need.host += 3 * R * 16;
  if (bricks) need.host += P * (2 * gbufferBytes + 4 + (volume ? 16 : 0));
  if (root) need.host += P * (frameBytes + 16 + 4);
  // Writing behind, the root also holds the previous frame and its display image.
  if (root && writeBehind) need.host += P * (frameBytes + 16);
  return need;
}

std::int64_t volumeDeviceBytes(glm::ivec3 voxels, const VolumeSettings& settings) {
  const std::int64_t n = std::int64_t{voxels.x} * voxels.y * voxels.z;
  const std::int64_t map =
      std::int64_t{settings.lightMapSize} * settings.lightMapSize * settings.lightMapSlices;
  // Density (R32F), majorants (R32F, at most one a voxel), light share and total (R32F).
  return n * 4 + n * 4 + 2 * map * 4;
}

void checkSizeLimits(const Config& config, const gl::Limits& limits, const std::string& renderer) {
  const int maxWidth =
      std::min({limits.maxTexture2D, limits.maxFramebufferWidth, limits.maxViewportWidth});
  const int maxHeight =
      std::min({limits.maxTexture2D, limits.maxFramebufferHeight, limits.maxViewportHeight});
  auto fail = [&](const char* key, int value, int limit) {
    throw InputError(std::string(key) + ": " + std::to_string(value) + " exceeds what " + renderer +
                     " can render (" + std::to_string(limit) +
                     ": the least of GL_MAX_TEXTURE_SIZE, GL_MAX_FRAMEBUFFER_* and "
                     "GL_MAX_VIEWPORT_DIMS)");
  };
  if (config.image.width > maxWidth) fail("image.width", config.image.width, maxWidth);
  if (config.image.height > maxHeight) fail("image.height", config.image.height, maxHeight);
  if (config.sun.shadowMapSize > std::min(maxWidth, maxHeight))
    fail("sun.shadow_map_size", config.sun.shadowMapSize, std::min(maxWidth, maxHeight));
}

int volumeDownsampleFactor(glm::ivec3 voxels, const VolumeSettings& settings, int maxTexture3D,
                           std::int64_t budget) {
  const int largest = std::max({voxels.x, voxels.y, voxels.z});
  for (int f = 1; f <= largest; f = f < 8 ? f + 1 : f * 5 / 4) {
    // A coarse block spans the box's voxels / f, plus its far corner and ghost layer.
    const glm::ivec3 coarse = f == 1 ? voxels : (voxels + f - 1) / f + 3;
    const bool fits = std::max({coarse.x, coarse.y, coarse.z}) <= maxTexture3D;
    if (fits && (budget < 0 || volumeDeviceBytes(coarse, settings) <= budget)) return f;
  }
  throw InputError("volume: no downsampling of its " + std::to_string(voxels.x) + "×" +
                   std::to_string(voxels.y) + "×" + std::to_string(voxels.z) +
                   "-voxel block fits the " + formatBytes(std::max<std::int64_t>(budget, 0)) +
                   " of GPU memory left after the frame's buffers (volume.light_map, "
                   "volume.light_map_slices, image size)");
}

int checkResources(const mpi::Communicator& world, const gl::ContextInfo& info,
                   const gl::Limits& limits, const Config& config, const MemoryNeed& frame,
                   glm::ivec3 volumeVoxels) {
  mpi::collectively(world, [&] { checkSizeLimits(config, limits, info.renderer); });

  // The pools: the node's host memory (all ranks of the node), and the GPU (the ranks on the same
  // device; for a software renderer the GPU is the host).
  const mpi::Communicator node = world.splitShared();
  const mpi::Communicator gpu =
      limits.software ? node : node.split(std::max(info.deviceIndex, 0), node.rank());
  // The dense block (4 bytes a voxel) and, while it is read, the OpenVDB grid it comes from (a
  // dense region costs about as much again).
  const std::int64_t volumeHost =
      std::int64_t{volumeVoxels.x} * volumeVoxels.y * volumeVoxels.z * 8;
  const std::int64_t hostMine = frame.host + volumeHost + (limits.software ? frame.device : 0);
  const std::int64_t hostNeed = node.allreduce(hostMine, mpi::ReduceOp::kSum);
  const std::int64_t deviceNeed =
      limits.software ? 0 : gpu.allreduce(frame.device, mpi::ReduceOp::kSum);
  const std::int64_t hostFree = availableHostMemory();
  const std::string image = "image.width × image.height = " + std::to_string(config.image.width) +
                            "×" + std::to_string(config.image.height);
  mpi::collectively(world, [&] {
    const std::string ranks = std::to_string(node.size()) + " rank" + (node.size() == 1 ? "" : "s");
    if (hostFree >= 0 && hostNeed > hostFree)
      throw InputError(
          image + (volumeHost > 0 ? " with the volume's block" : "") + ": the " + ranks +
          " on this node need at least " + formatBytes(hostNeed) + " of host memory" +
          (limits.software ? " (" + info.renderer + " keeps its textures there)" : "") +
          ", more than the " + formatBytes(hostFree) +
          " available. Use a smaller image or volume (volume.voxel_size), or "
          "fewer ranks per node");
    if (!limits.software && limits.memory >= 0 && deviceNeed > limits.memory)
      throw InputError(image + ": the " + std::to_string(gpu.size()) + " rank(s) on GPU " +
                       std::to_string(info.deviceIndex) + " (" + info.renderer +
                       ") need at least " + formatBytes(deviceNeed) +
                       " of its memory, more than the " + formatBytes(limits.memory) + " free (" +
                       limits.memorySource + "). Use a smaller image or fewer ranks per GPU");
  });
  if (volumeVoxels == glm::ivec3(0)) return 1;

  // The volume's share of what is left of its pool.
  std::int64_t budget = -1;
  if (limits.software && hostFree >= 0)
    budget = (hostFree - hostNeed) / node.size();
  else if (!limits.software && limits.memory >= 0)
    budget = (limits.memory - deviceNeed) / gpu.size();
  const int factor = mpi::collectively(world, [&] {
    return volumeDownsampleFactor(volumeVoxels, config.volume, limits.maxTexture3D,
                                  budget < 0 ? -1 : std::max<std::int64_t>(budget, 0));
  });
  return world.allreduce(factor, mpi::ReduceOp::kMax);
}

std::string formatBytes(std::int64_t bytes) {
  char text[32];
  const double b = static_cast<double>(bytes);
  if (b >= 1024.0 * 1024 * 1024)
    std::snprintf(text, sizeof text, "%.1f GiB", b / (1024.0 * 1024 * 1024));
  else
    std::snprintf(text, sizeof text, "%.1f MiB", b / (1024.0 * 1024));
  return text;
}

}  // namespace cl
