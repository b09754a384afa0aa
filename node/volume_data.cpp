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

}  // namespace cl
