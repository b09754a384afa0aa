#pragma once
// The config's [fog] table: the homogeneous medium of the light-shaft pass (thesis 1.2), with
// defaults and ranges, documented in configs/README.md.
#include <glm/vec3.hpp>

#include "core/range.hpp"

namespace cl {

struct FogSettings {
  bool enabled = false;
  glm::vec3 scattering{0.02f};  // σ_s per metre, per channel
  static constexpr Range kScatteringRange{0, 100};
  glm::vec3 absorption{0.0f};  // σ_a per metre, per channel
  static constexpr Range kAbsorptionRange{0, 100};
  float g = 0.6f;  // Henyey–Greenstein asymmetry
  static constexpr Range kGRange{-0.99, 0.99};
  float maxDistance = 60.0f;  // where a ray that hits nothing stops, metres
  static constexpr Range kMaxDistanceRange{0, 1e5, true};
  int steps = 16;  // march steps per pixel
  static constexpr Range kStepsRange{1, 4096};
  int interleave = 2;  // n×n pattern of step offsets; 1 = off
  static constexpr Range kInterleaveRange{1, 8};
  bool gather = true;  // geometry-aware n×n gather of the pattern

  // Pixels the gather reads around a pixel (its window is (2r + 1)², r = ⌊n/2⌋).
  [[nodiscard]] int gatherRadius() const { return enabled && gather ? interleave / 2 : 0; }
};

}  // namespace cl
