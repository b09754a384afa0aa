#pragma once
// The mean of independent samples and its standard error, for the statistical tests.
#include <algorithm>
#include <cmath>
#include <vector>

namespace cl::testing {

struct Estimate {
  double mean = 0.0, standardError = 0.0;
};

inline Estimate meanOf(const std::vector<double>& v) {
  double sum = 0.0, sq = 0.0;
  for (double x : v) sum += x, sq += x * x;
  const double n = static_cast<double>(v.size());
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(sq / n - mean * mean, 0.0) / (n - 1.0))};
}

}  // namespace cl::testing
