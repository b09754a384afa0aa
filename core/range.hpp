#pragma once
// A setting's valid values, written once beside its default (node/settings/, compositor's
// settings): [lo, hi], or (lo, hi] where openLow. The config reader checks a value against it and
// names it in its message.

namespace cl {

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool openLow = false;
};

// "Any finite value" for coordinates and other unbounded settings (a sanity bound).
inline constexpr double kUnbounded = 1.0e6;

}  // namespace cl
