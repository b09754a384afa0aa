#pragma once
// The log-average luminance of the frame for tone mapping, exp(mean log(δ + Y)) over every pixel
// of every rank's region: a reduction. Each term is summed in fixed point (2⁻²⁴ units, int64), so
// the all-reduce is exact and the result does not depend on how the frame is split.
#include <cstdint>

#include "compositor/image.hpp"
#include "mpi/communicator.hpp"

namespace cl {

struct LogLuminanceSum {
  std::int64_t fixedPointSum = 0;  // Σ round(log(δ + Y) · 2²⁴)
  std::int64_t pixels = 0;
};

// Over `region`'s pixels (R, G, B its first channels, linear HDR) scaled by `exposure`; δ = 1e-4
// keeps black pixels finite.
[[nodiscard]] LogLuminanceSum logLuminanceSum(const compositor::Image& region, float exposure);
[[nodiscard]] double logAverage(const LogLuminanceSum& sum);

// Collective: the log-average over every rank's region.
[[nodiscard]] double logAverageLuminance(const mpi::Communicator& comm,
                                         const compositor::Image& region, float exposure);

}  // namespace cl
