#pragma once
// Parameters of the post-processing on HDR colour before the PNG (thesis 1.1): bloom by a wide
// Gaussian whose taps are placed by importance sampling, and Reinhard's tone mapping on the
// log-average luminance. The config's [bloom] and [tonemap] tables fill these (defaults and
// ranges below, documented in configs/README.md); PostBlock mirrors
// shaders/common/post_params.glsl (std140, binding 3).
#include <glm/vec4.hpp>

#include <vector>

#include "node/settings/post_settings.hpp"

namespace cl {

// One tap of a separable filter: offset in texels from the pixel's centre, weight.
struct FilterTap {
  float offset, weight;
};

// The taps of the importance-sampled disk gather: M points of the unit disk, equal weights,
// r = √((i + ½)/M), φ = i·(the golden angle) — area-uniform, as the disk kernel is.
[[nodiscard]] std::vector<FilterTap> diskTaps(int count);  // offsets packed as (x, y)
[[nodiscard]] int dofTapCount(const DofSettings& s);
// Texels in the disk of radius r (the full gather's fetches at that radius).
[[nodiscard]] int diskTexels(float radius);

struct FilterKernel {
  std::vector<FilterTap> taps;
  int fetches = 0;       // texel fetches a pass makes per pixel (a bilinear fetch counts 1)
  bool bilinear = true;  // fetched with bilinear filtering (else at texel centres)
};
// The taps of a normalised Gaussian of σ pixels for a method (`taps`: importance M, 0 = auto).
[[nodiscard]] FilterKernel gaussianKernel(float sigma, FilterMethod method, int taps = 0);

// Φ⁻¹, the standard normal quantile, to 1e-12 (bisection on erfc).
[[nodiscard]] double normalQuantile(double p);

struct alignas(16) PostBlock {
  glm::vec4 bloom{0.0f};    // x: threshold, y: intensity, z: enabled (0/1)
  glm::vec4 tonemap{0.0f};  // x: exposure, y: key, z: white, w: log-average luminance
  glm::vec4 dof{0.0f};      // x: focus distance, y: pixels of CoC per unit |1 − z_f/z|, z: max
};
static_assert(sizeof(PostBlock) == 48, "std140 layout of PostParams");
inline constexpr unsigned kPostParamsBinding = 3;

}  // namespace cl
