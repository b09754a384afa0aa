#include "node/frame/log_average.hpp"

#include <cmath>

namespace cl {

namespace {
constexpr double kDelta = 1e-4, kUnit = 16777216.0;  // 2^24
}  // namespace

LogLuminanceSum logLuminanceSum(const compositor::Image& region, float exposure) {
  LogLuminanceSum sum;
  for (int y = 0; y < region.height(); ++y)
    for (int x = 0; x < region.width(); ++x) {
      const double lum = exposure * (0.2126 * region.at(x, y, 0) + 0.7152 * region.at(x, y, 1) +
                                     0.0722 * region.at(x, y, 2));
      sum.fixedPointSum +=
          std::llround(std::log(kDelta + (std::isfinite(lum) && lum > 0.0 ? lum : 0.0)) * kUnit);
      ++sum.pixels;
    }
  return sum;
}

double logAverage(const LogLuminanceSum& sum) {
  if (sum.pixels == 0) return 1.0;
  return std::exp(static_cast<double>(sum.fixedPointSum) / kUnit / static_cast<double>(sum.pixels));
}

double logAverageLuminance(const mpi::Communicator& comm, const compositor::Image& region,
                           float exposure) {
  const LogLuminanceSum mine = logLuminanceSum(region, exposure);
  std::int64_t terms[2] = {mine.fixedPointSum, mine.pixels};
  comm.allreduce(std::span<std::int64_t>(terms), mpi::ReduceOp::kSum);
  return logAverage({terms[0], terms[1]});
}

}  // namespace cl
