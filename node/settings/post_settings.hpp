#pragma once
// The config's [bloom], [dof] and [tonemap] tables: post-processing on HDR colour before the PNG
// (thesis 1.1), with defaults and ranges, documented in configs/README.md.
#include "core/enum_table.hpp"
#include "core/range.hpp"

namespace cl {

// How a separable Gaussian is sampled.
enum class FilterMethod {
  kFull,        // every texel within 3σ, exact weights: the reference
  kLinear,      // two texels per bilinear fetch with their exact weights ("linear sampling")
  kImportance,  // thesis 1.1: M equal-weight taps at σ·Φ⁻¹((i + ½)/M), one bilinear fetch each
};
inline constexpr EnumTable<FilterMethod, 3> kFilterMethods{
    "filter method",
    {{{FilterMethod::kImportance, "importance"},
      {FilterMethod::kLinear, "linear"},
      {FilterMethod::kFull, "full"}}}};

struct BloomSettings {
  bool enabled = false;
  float threshold = 1.0f;  // luminance above which a pixel glows
  static constexpr Range kThresholdRange{0, 1e4};
  float intensity = 0.3f;  // the blurred bright part added back
  static constexpr Range kIntensityRange{0, 100};
  float sigma = 16.0f;  // Gaussian σ in pixels of the full-resolution image
  static constexpr Range kSigmaRange{0, 256, true};
  FilterMethod method = FilterMethod::kImportance;
  int taps = 0;  // importance taps M per direction; 0: a quarter of the full kernel's texels
  static constexpr Range kTapsRange{0, 4096};
};

// Depth of field: a thin lens focused at `focusDistance`. A point at view depth z is blurred
// into a disk of radius c(z) = A·H·|1 − z_f/z| / (4·tan(fov_y/2)·z_f) pixels (A the aperture
// diameter, H the image height; the focal length cancels for a lens focused at z_f), at most
// `maxRadius`; the gather averages the disk around each pixel, counting a neighbour only where
// its own disk reaches the pixel.
struct DofSettings {
  bool enabled = false;
  float focusDistance = 8.0f;  // z_f, view depth in metres
  static constexpr Range kFocusDistanceRange{0, 1e5, true};
  float aperture = 0.05f;  // A, lens diameter in metres
  static constexpr Range kApertureRange{0, 10};
  float maxRadius = 16.0f;  // pixels
  static constexpr Range kMaxRadiusRange{0, 128, true};
  FilterMethod method = FilterMethod::kImportance;  // importance or full (linear: as full)
  // Importance taps M; 0: an eighth of the full disk's texels at maxRadius (a tap fetches colour
  static constexpr Range kTapsRange{0, 65536};
  // and depth).
  int taps = 0;
};

struct TonemapSettings {
  float exposure = 1.0f;  // scale before everything
  static constexpr Range kExposureRange{0, 1e4, true};
  float key = 0.18f;  // Reinhard's key a: the log-average maps to a
  static constexpr Range kKeyRange{0, 100, true};
  float white = 4.0f;  // the scaled luminance that maps to 1
  static constexpr Range kWhiteRange{0, 1e6, true};
};

}  // namespace cl
