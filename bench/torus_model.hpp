#pragma once
// The α-β-γ model with link sharing on a torus (issue 20, docs/scale.md): compositor::modelSeconds
// prices each round's messages as if every rank had a link of its own; on a torus a node's ranks
// share its links and a round's routes share the links between. Here every message of a round is
// routed as SimGrid's TorusZone routes it — dimension order, the first dimension first, towards
// the nearer side (ties to the right) — ranks `cores` to a node (rank r on node r / cores), a
// node's messages to itself over its loopback (a FATPIPE link in SimGrid's clusters: every flow at
// its full bandwidth), and the round lasts while the busiest torus link carries its bytes: α per
// message a rank sends, + max(busiest link's bytes / β, a piece / loopback bandwidth), + γ per
// byte a rank receives. Rounds as compositor::Plan lays them out:
// round i with factor k groups ranks differing only in their i-th mixed-radix digit (stride the
// product of the earlier factors), each sending (k − 1) pieces of b/k; a fold sends whole images
// from the ranks past the largest power of two to their partners below it.
#include <algorithm>
#include <cstddef>
#include <map>
#include <tuple>
#include <vector>

#include "compositor/strategy.hpp"

namespace cl::bench {

struct Torus {
  std::vector<int> dims;  // nodes along each dimension, SimGrid's order (the first varies fastest)
  int cores = 1;          // ranks a node
  double loopback = 1e9;  // B/s, each of a node's messages to itself
};

// The directed links a message from node a to node b crosses, each as (node, dimension, +1/−1).
inline std::vector<std::tuple<int, int, int>> torusRoute(const Torus& t, int a, int b) {
  std::vector<std::tuple<int, int, int>> hops;
  int current = a;
  while (current != b) {
    int product = 1;
    for (std::size_t j = 0; j < t.dims.size(); ++j) {
      const int size = t.dims[j];
      const int here = (current / product) % size, there = (b / product) % size;
      if (here != there) {
        const int mine = (a / product) % size, target = there;  // SimGrid compares the source's
        const bool right = (target > mine && target <= mine + size / 2) ||
                           (mine > size / 2 && (mine + size / 2) % size >= target);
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

inline double torusModelSeconds(const compositor::Plan& plan, int ranks, std::size_t bytes,
                                const compositor::CostModel& m, const Torus& t) {
  double total = 0.0, b = static_cast<double>(bytes);
  int pow2 = ranks - plan.fold;
  // One round: messages (from, to) of `piece` bytes each, `perRank` of them from a rank.
  auto round = [&](const std::vector<std::pair<int, int>>& messages, double piece, int perRank) {
    std::map<std::tuple<int, int, int>, double> links;
    bool local = false;
    for (const auto& [from, to] : messages) {
      const int a = from / t.cores, c = to / t.cores;
      if (a == c) {
        local = true;
        continue;
      }
      for (const auto& hop : torusRoute(t, a, c)) links[hop] += piece;
    }
    double link = 0.0;
    for (const auto& [key, load] : links) link = std::max(link, load);
    total += perRank * m.latency + std::max(link / m.bandwidth, local ? piece / t.loopback : 0.0) +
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

}  // namespace cl::bench
