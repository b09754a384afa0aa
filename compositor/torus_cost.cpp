#include "compositor/torus_cost.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace cl::compositor {

std::vector<std::tuple<int, int, int>> torusRoute(const std::vector<int>& torus, int a, int b) {
  std::vector<std::tuple<int, int, int>> hops;
  int current = a;
  while (current != b) {
    int product = 1;
    for (std::size_t j = 0; j < torus.size(); ++j) {
      const int size = torus[j];
      const int here = (current / product) % size, there = (b / product) % size;
      if (here != there) {
        // The direction from the source's coordinate, as SimGrid decides it.
        const int mine = (a / product) % size;
        const bool right = (there > mine && there <= mine + size / 2) ||
                           (mine > size / 2 && (mine + size / 2) % size >= there);
        hops.emplace_back(current, static_cast<int>(j), right ? 1 : -1);
        if (right)
          current = here == size - 1 ? current + product - product * size : current + product;
        else
          current = here == 0 ? current - product + product * size : current - product;
        break;
      }
      product *= size;
    }
  }
  return hops;
}

double torusModelSeconds(const Plan& plan, int ranks, std::size_t bytes, const CostModel& m) {
  const int cores = std::max(m.ranksPerNode, 1);
  double total = 0.0, b = static_cast<double>(bytes);
  const int pow2 = ranks - plan.fold;
  // One round: messages (from, to) of `piece` bytes each, `perRank` of them from a rank.
  auto round = [&](const std::vector<std::pair<int, int>>& messages, double piece, int perRank) {
    std::map<std::tuple<int, int, int>, double> links;
    bool local = false;
    for (const auto& [from, to] : messages) {
      const int a = from / cores, c = to / cores;
      if (a == c) {
        local = true;
        continue;
      }
      for (const auto& hop : torusRoute(m.torus, a, c)) links[hop] += piece;
    }
    double link = 0.0;
    for (const auto& [key, load] : links) link = std::max(link, load);
    total += perRank * m.latency +
             std::max(link / m.bandwidth, local ? piece / m.loopbackBandwidth : 0.0) +
             perRank * piece * m.compute;
  };
  if (plan.fold > 0) {
    std::vector<std::pair<int, int>> messages;
    for (int r = pow2; r < ranks; ++r) messages.emplace_back(r, r - pow2);
    round(messages, b, 1);
  }
  int stride = 1;
  for (int k : plan.factors) {
    if (k <= 1) continue;
    const double piece = b / k;
    std::vector<std::pair<int, int>> messages;
    for (int r = 0; r < pow2; ++r) {
      const int digit = (r / stride) % k;
      for (int d = 0; d < k; ++d)
        if (d != digit) messages.emplace_back(r, r + (d - digit) * stride);
    }
    round(messages, piece, k - 1);
    b = piece;
    stride *= k;
  }
  return total;
}

}  // namespace cl::compositor
