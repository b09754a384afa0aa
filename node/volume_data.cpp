#include "node/volume_data.hpp"

#include "node/bricks.hpp"

namespace cl {

VolumeData volumeData(const VolumeSettings& settings, const VolumeExtent& extent,
                      const Bounds* brick, int brickIndex) {
  VolumeData v;
  v.whole = extent.bounds;
  v.brickMode = brick != nullptr;
  v.brick = brickIndex;
  v.traced = brick ? intersect(*brick, extent.bounds) : extent.bounds;
  if (v.traced.empty()) {
    v.traced = Bounds{v.whole.lo, v.whole.lo};
    v.block.size = glm::ivec3(1);
    v.block.values = {0.0f};
    v.block.voxelSize = extent.voxelSize;
    return v;
  }
  v.block = loadVolumeBlock(settings, v.traced);
  return v;
}

std::optional<VolumeData> wholeVolume(const VolumeSettings& settings, Scene& scene) {
  if (!settings.enabled()) return std::nullopt;
  const VolumeExtent extent = volumeExtent(settings);
  scene.bounds.extend(extent.bounds);
  return volumeData(settings, extent, nullptr);
}

}  // namespace cl
