#pragma once
// Pass 5: the participating medium (shaders/volume/volume.comp, the sampler a #define), path
// traced over a region in batches of samples, clipped at the G-buffer's surfaces; and this rank's
// share of the light-space optical-depth map (shaders/volume/light_map.comp) through which
// surfaces see the volume's shadow and, in brick mode with volume.brick_scattering = "single",
// the sun is seen across the other bricks (forwarding traces it exactly: forward_pass.hpp).
#include <functional>
#include <span>
#include <vector>

#include "core/region.hpp"
#include "decomp/block_interleave.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/program.hpp"
#include "node/gpu/gpu_volume.hpp"

namespace cl {

struct VolumeInputs {
  GLuint viewDepth, shadowMap;
};

// Called after each batch with the samples done so far and the total.
using VolumeProgress = std::function<void(int done, int total)>;

class VolumePass {
 public:
  VolumePass(const VolumeSettings& settings, const VolumeData& data, const glm::vec3& sunDirection);

  // This rank's share of the light map, into lightShare(); in tile mode it is the whole map.
  void computeLightShare();
  [[nodiscard]] std::vector<float> readLightShare() const;
  // Brick mode: the sum of every brick's share (an all-reduce of readLightShare()).
  void setLightTotal(std::span<const float> total);
  [[nodiscard]] bool hasLightTotal() const { return total_.id() != 0; }
  // The map surfaces are lit through: the total (brick mode) or the share (tile mode).
  [[nodiscard]] GLuint lightTotal() const { return total_.id() ? total_.id() : share_.id(); }

  // Every sample of every pixel of `glRegion`, in batches; accumulated() then holds, per pixel of
  // the region (its origin at (0, 0)), Σ L.rgb and Σ T over settings().samples samples.
  void render(const VolumeInputs& in, const Region& glRegion, const VolumeProgress& progress);
  // The same over `rank`'s blocks of `plan` (8-pixel blocks): accumulated() then holds its compact
  // image (plan.compactWidth() × plan.compactHeight(rank), texture rows = image rows from the top).
  void renderBlocks(const VolumeInputs& in, const decomp::BlockInterleave& plan, int rank,
                    const VolumeProgress& progress);
  [[nodiscard]] GLuint accumulated() const { return accum_.id(); }
  [[nodiscard]] VolumeCounters counters() const;
  [[nodiscard]] const GpuVolume& volume() const { return volume_; }
  void setSeed(int seed) { volume_.setSeed(seed); }
  [[nodiscard]] int samples() const { return volume_.settings().samples; }

 private:
  // Every sample in batches into an accumulation image of width × height, `dispatch` tracing one
  // batch.
  void trace(const VolumeInputs& in, int width, int height, const VolumeProgress& progress,
             const std::function<void()>& dispatch);
  void resizeAccumulation(int width, int height);
  // The pixels the last pass left pending (and zeroes the count); throws if an invocation reached
  // the driver's loop limit.
  int takePending();

  GpuVolume volume_;
  gl::Program trace_, lightMap_;
  gl::Texture accum_, share_, total_;
  int accumWidth_ = 0, accumHeight_ = 0;
  // Pending pixels' progress, two lists of them (taken, left), their count and the limit's.
  gl::Buffer pendingState_, pending_[2], pendingCounts_;
  int loopBudget_;
  std::uint64_t resumed_ = 0;  // pixels continued by resume passes, this trace
  int mapSize_, mapSlices_;
};

}  // namespace cl
