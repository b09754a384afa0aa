#pragma once
// A rank's block of the participating medium on the GPU: the dense density as a trilinear R32F 3D
// texture, the majorant grid (thesis 3.2) as a 3D texture of cells (majorant, lower bound and,
// with runs, the reach of each cell's run), the control grid of residual ratio tracking (control,
// residual bound, reach) where that estimator is on, the parameter block
// (shaders/common/volume_params.glsl) and the work counters.
#include <cstdint>

#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/gpu/volume_block.hpp"
#include "node/scene/majorant_grid.hpp"
#include "node/scene/volume_data.hpp"

namespace cl {

struct VolumeCounters {
  std::uint64_t lookups = 0, tentative = 0, ddaSteps = 0, paths = 0, realCollisions = 0;
  // Pixels continued by a resume pass (a batch past the loop budget: volume_pass.hpp).
  std::uint64_t resumed = 0;

  VolumeCounters& operator+=(const VolumeCounters& o) {
    lookups += o.lookups, tentative += o.tentative, ddaSteps += o.ddaSteps, paths += o.paths;
    realCollisions += o.realCollisions, resumed += o.resumed;
    return *this;
  }
};

class GpuVolume {
 public:
  // Needs a current GL context. `sunDirection` (unit, towards the sun) orients the light map.
  GpuVolume(const VolumeSettings& settings, const VolumeData& data, const glm::vec3& sunDirection);

  // Binds the parameters, the textures and the counters (bindings 4, 6, 7, 10, 5).
  void bind() const;
  // Sets the samples of the next dispatch (counts.z, counts.w of the block).
  void setBatch(int first, int count);
  // The seed of the random streams (counts.y): independent estimates of the same frame.
  void setSeed(int seed);
  void clearCounters() const;
  [[nodiscard]] VolumeCounters readCounters() const;

  [[nodiscard]] const VolumeBlock& block() const { return block_; }
  [[nodiscard]] int cellVoxels() const { return cellVoxels_; }
  // Whether the DDA walks runs of cells (MajorantChoice).
  [[nodiscard]] bool runs() const { return runs_; }
  // The programs' defines for this volume: VOLUME_SAMPLER, MAJORANT_RUNS, CAMERA_TRANSMITTANCE
  // and SHADOW_TRANSMITTANCE (1 ratio, 2 residual, 3 unbiased raymarch) and CONTROL_RUNS.
  [[nodiscard]] gl::Defines defines() const;
  [[nodiscard]] const glm::mat4& mapToWorld() const { return mapToWorld_; }
  // The light map's extent along the light (world units).
  [[nodiscard]] float lightDepth() const { return lightDepth_; }
  [[nodiscard]] float voxelSize() const { return voxelSize_; }
  [[nodiscard]] const VolumeSettings& settings() const { return settings_; }

 private:
  [[nodiscard]] bool controlGrid() const;  // an estimator on the control grid is on
  void uploadCounts() const;               // the block's counts (seed, batch) to the GPU

  VolumeSettings settings_;
  VolumeBlock block_;
  glm::mat4 mapToWorld_{1.0f};
  float lightDepth_ = 1.0f;
  float voxelSize_ = 1.0f;
  int cellVoxels_ = 1;
  bool runs_ = false;
  bool controlRuns_ = false;  // the control grid's walk (CONTROL_RUNS)
  bool brickMode_ = false;    // a brick of brick mode (BRICK_MODE)
  gl::Buffer params_, counters_;
  gl::Texture density_, majorant_, control_;
};

}  // namespace cl
