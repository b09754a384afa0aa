#pragma once
// The config's [ao] table: the screen-space ambient pass's settings (thesis 2.1, 2.2, 2.3 and the
// GTAO peer), with defaults and ranges, documented in configs/README.md.
#include <algorithm>

#include "core/enum_table.hpp"
#include "core/range.hpp"

namespace cl {

enum class AoMethod {
  kOff,         // no ambient occlusion: the sky term is unshadowed
  kUniform,     // containment tests, directions and distances uniform, weighted (the baseline)
  kImportance,  // thesis 2.1: directions by the cosine, distances by μ', every test weight 1
  kVao,         // volumetric obscurance (Loos & Sloan): line samples, sphere centred on x
  kVaoSlope,    // thesis 2.2: line samples through the tangent sphere (centre x + R·n)
  kGtao,        // Jimenez et al. 2016: horizon search per slice, cosine-weighted arc integral
};

enum class AoTransfer {
  kObscurance,       // ambient × O
  kInterreflection,  // thesis 2.3: ambient × O / (1 − a(1 − O)), a the surface albedo
  kMultibounce,      // GTAO's polynomial fit of multiple bounces, in the albedo
};

inline constexpr EnumTable<AoMethod, 6> kAoMethods{"AO method",
                                                   {{{AoMethod::kOff, "off"},
                                                     {AoMethod::kUniform, "uniform"},
                                                     {AoMethod::kImportance, "importance"},
                                                     {AoMethod::kVao, "vao"},
                                                     {AoMethod::kVaoSlope, "vao-slope"},
                                                     {AoMethod::kGtao, "gtao"}}}};
inline constexpr EnumTable<AoTransfer, 3> kAoTransfers{
    "AO transfer",
    {{{AoTransfer::kObscurance, "obscurance"},
      {AoTransfer::kInterreflection, "interreflection"},
      {AoTransfer::kMultibounce, "multibounce"}}}};

struct AoSettings {
  AoMethod method = AoMethod::kImportance;  // the method values are AO_METHOD in the shader
  AoTransfer transfer = AoTransfer::kInterreflection;
  float radius = 1.0f;  // R, world units
  static constexpr Range kRadiusRange{0, 1e4, true};
  int samples = 16;  // N: containment tests / line samples / horizon fetches
  static constexpr Range kSamplesRange{1, 256};
  // Containment tests (uniform, importance) marched along each direction: ⌈N/K⌉ directions of
  // K = min(steps, N/4) distances each (at least four directions), a direction blocked from its
  // first occluded test on (the first hit along the ray, as the ray-traced obscurance counts it)
  // or where two successive tests lie on either side of one surface; 1: every test its own
  // direction, a point beyond a solid thinner than R free. Default 4: with the 2×2 interleave and
  // 3×3 blur, at most 0.7× the first round's error on 29 of the fidelity suite's 30 scene × R
  // rows (docs/ao.md), in less time.
  int steps = 4;
  static constexpr Range kStepsRange{1, 16};
  float falloffExponent = 0.5f;  // μ(d) = min(1, (d/R)^p)
  static constexpr Range kFalloffExponentRange{0, 16, true};
  int interleave = 2;  // n×n pattern of per-pixel rotations; 1 = off
  static constexpr Range kInterleaveRange{1, 8};
  int blurRadius = 1;  // depth- and normal-aware (2r+1)² blur; 0 = off
  static constexpr Range kBlurRadiusRange{0, 8};
  // Reach limit, a fraction of the image height: samples beyond it read nothing (the line samples
  // and GTAO shorten R where it would project larger), so every read stays within a bounded halo
  // (tiles and bricks read across their borders). 0.3: at 0.2 the fidelity suite's largest R
  // projected past it on three views (docs/ao.md); the larger halo cost about 1 % of a 2-rank
  // frame.
  float maxScreenFraction = 0.3f;
  static constexpr Range kMaxScreenFractionRange{0, 1, true};
  float bias = 0.01f;  // containment-test tolerance, a fraction of R
  static constexpr Range kBiasRange{0, 0.5};
  // A second depth layer: the nearest surface seen from behind (its shading normal facing away
  // from the eye) — where the first layer's object ends. The containment tests then take what lies
  // between the two layers as solid, however deep, and a surface with nothing seen from behind
  // it as R thick along its normal (docs/ao.md). On by default: with the other defaults, lower
  // error on 9 of the fidelity suite's 10 scenes at their own R, for about 16 % more time in the
  // G-buffer and ambient passes.
  bool secondLayer = true;

  // Whether the pass reads the second layer: on, and a method with containment tests (uniform,
  // importance, vao-slope); vao and gtao do not, and off draws nothing.
  [[nodiscard]] bool readsSecondLayer() const {
    return secondLayer && (method == AoMethod::kUniform || method == AoMethod::kImportance ||
                           method == AoMethod::kVaoSlope);
  }

  // Whether the method marches its containment tests (uniform, importance), and the steps a
  // direction it takes (`steps` above, at most N/4; 1 for the other methods).
  [[nodiscard]] bool marches() const {
    return method == AoMethod::kUniform || method == AoMethod::kImportance;
  }
  [[nodiscard]] int marchSteps() const {
    return marches() ? std::clamp(steps, 1, std::max(1, samples / 4)) : 1;
  }

  [[nodiscard]] int reachPixels(int imageHeight) const {
    return static_cast<int>(maxScreenFraction * static_cast<float>(imageHeight) + 0.5f);
  }
  // Pixels of G-buffer a region needs around it: the sample reach, one texel of rounding and the
  // blur.
  [[nodiscard]] int halo(int imageHeight) const {
    return method == AoMethod::kOff ? 0 : reachPixels(imageHeight) + 1 + blurRadius;
  }
};

}  // namespace cl
