#include "node/scene/volume_data.hpp"

#include <glm/common.hpp>

#include "core/bounds.hpp"

namespace cl {

namespace {
Bounds tracedBox(const VolumeExtent& extent, const Bounds* brick) {
  return brick ? intersect(*brick, extent.bounds) : extent.bounds;
}
}  // namespace

glm::ivec3 blockVoxels(const VolumeExtent& extent, const Bounds* brick) {
  const Bounds traced = tracedBox(extent, brick);
  if (traced.empty()) return glm::ivec3(1);
  // The voxels the box spans, one more for the far corner, and the ghost layer each side.
  return glm::ivec3(glm::ceil((traced.hi - traced.lo) / extent.voxelSize)) + 1 + 2;
}

VolumeData volumeData(const VolumeSettings& settings, const VolumeExtent& extent,
                      const Bounds* brick, int brickIndex, int downsample) {
  VolumeData v;
  v.whole = extent.bounds;
  v.brickMode = brick != nullptr;
  v.brick = brickIndex;
  v.traced = tracedBox(extent, brick);
  if (v.traced.empty()) {
    v.traced = Bounds{v.whole.lo, v.whole.lo};
    v.block.size = glm::ivec3(1);
    v.block.values = {0.0f};
    v.block.voxelSize = extent.voxelSize;
    return v;
  }
  if (downsample == 1) {
    v.block = loadVolumeBlock(settings, v.traced);
  } else {
    // The coarse samples' filter reaches 3 coarse voxels past the box: read that far.
    v.block =
        cl::downsample(loadVolumeBlock(settings, v.traced, 3 * downsample), downsample, v.traced);
  }
  return v;
}

std::optional<VolumeData> wholeVolume(const VolumeSettings& settings, Scene& scene) {
  if (!settings.enabled()) return std::nullopt;
  const VolumeExtent extent = volumeExtent(settings);
  scene.bounds.extend(extent.bounds);
  return volumeData(settings, extent, nullptr);
}

}  // namespace cl
