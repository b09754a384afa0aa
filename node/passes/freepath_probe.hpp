#pragma once
// The GPU's free-path sampler and ratio tracking on given rays (shaders/volume/probe.comp, the
// same common/freepath.glsl the path tracer runs): for the statistical tests and bench/freepath.
#include <vector>

#include <glm/vec3.hpp>

#include "node/gl/program.hpp"
#include "node/gpu/gpu_volume.hpp"

namespace cl {

struct ProbeRay {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  // unit
  float t0 = 0.0f, t1 = 0.0f;             // the segment traced
};

// What each sample traces.
enum class ProbeTrace { kDistance = 1, kTransmittance = 2, kBoth = 3 };

struct ProbeResult {
  std::vector<float> distance;       // per sample: first real collision, −1 where none
  std::vector<float> transmittance;  // per sample: the ratio-tracking estimate
  VolumeCounters counters;
  double milliseconds = 0.0;  // GPU time of the dispatch (glFinish)
};

class FreePathProbe {
 public:
  // Needs a current GL context.
  FreePathProbe(const VolumeSettings& settings, const VolumeData& data);
  // `samples` samples; sample i traces rays[i mod rays.size()] with its own random stream (what
  // `trace` leaves out reads 0).
  [[nodiscard]] ProbeResult run(const std::vector<ProbeRay>& rays, int samples, int seed = 1,
                                ProbeTrace trace = ProbeTrace::kBoth);

 private:
  GpuVolume volume_;
  gl::Program program_;
};

}  // namespace cl
