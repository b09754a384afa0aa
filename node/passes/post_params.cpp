#include "node/passes/post_params.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace cl {

std::vector<FilterTap> diskTaps(int count) {
  constexpr double kGoldenAngle = 2.39996322972865332;
  std::vector<FilterTap> taps;
  for (int i = 0; i < count; ++i) {
    const double r = std::sqrt((i + 0.5) / count), phi = i * kGoldenAngle;
    taps.push_back({static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi))});
  }
  return taps;
}

int diskTexels(float radius) {
  const int r = static_cast<int>(std::floor(radius));
  int n = 0;
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) n += x * x + y * y <= radius * radius;
  return n;
}

int dofTapCount(const DofSettings& s) {
  return s.taps > 0 ? s.taps : std::max(8, diskTexels(s.maxRadius) / 8);
}

double normalQuantile(double p) {
  // Φ(x) = erfc(−x/√2)/2 is increasing: bisect on [−40, 40].
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

FilterKernel gaussianKernel(float sigma, FilterMethod method, int taps) {
  const int radius = static_cast<int>(std::ceil(3.0f * sigma));
  std::vector<double> w(static_cast<std::size_t>(radius) + 1);
  double sum = 0.0;
  for (int k = 0; k <= radius; ++k) {
    w[k] = std::exp(-0.5 * k * k / (static_cast<double>(sigma) * sigma));
    sum += k == 0 ? w[k] : 2.0 * w[k];
  }
  for (double& v : w) v /= sum;
  FilterKernel kernel;
  switch (method) {
    case FilterMethod::kFull:
      kernel.bilinear = false;
      for (int k = -radius; k <= radius; ++k)
        kernel.taps.push_back({static_cast<float>(k), static_cast<float>(w[std::abs(k)])});
      break;
    case FilterMethod::kLinear:
      // The centre alone, then texels (k, k + 1) merged: one fetch at their weighted position.
      kernel.taps.push_back({0.0f, static_cast<float>(w[0])});
      for (int k = 1; k <= radius; k += 2) {
        const double a = w[k], b = k + 1 <= radius ? w[k + 1] : 0.0;
        const float offset = static_cast<float>((k * a + (k + 1) * b) / (a + b));
        kernel.taps.push_back({offset, static_cast<float>(a + b)});
        kernel.taps.push_back({-offset, static_cast<float>(a + b)});
      }
      break;
    case FilterMethod::kImportance: {
      // Thesis 1.1: L'(X) = ∫₀¹ L(X − τ⁻¹(t)) dt ≈ (1/M) Σ L(X − σΦ⁻¹((i + ½)/M)).
      const int m = taps > 0 ? taps : std::max(3, (2 * radius + 1) / 4);
      for (int i = 0; i < m; ++i)
        kernel.taps.push_back({static_cast<float>(sigma * normalQuantile((i + 0.5) / m)),
                               1.0f / static_cast<float>(m)});
      break;
    }
  }
  kernel.fetches = static_cast<int>(kernel.taps.size());
  return kernel;
}

}  // namespace cl
