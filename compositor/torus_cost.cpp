#include "compositor/torus_cost.hpp"

#include <algorithm>
#include <utility>

#include "compositor/strategy.hpp"
#include "core/check.hpp"

namespace cl::compositor {

namespace {

// Calls hop(node, dimension, +1/−1) for each directed link a message from node a to node b
// crosses, in order: dimension order, the first dimension first, each towards the nearer side as
// SimGrid's TorusZone decides it from the source's coordinate (ties to the right but for one case
// of its test, kept as it is).
template <class Hop>
void walkRoute(const std::vector<int>& torus, int a, int b, Hop&& hop) {
  int current = a;
  while (current != b) {
    int product = 1;
    for (std::size_t j = 0; j < torus.size(); ++j) {
      const int size = torus[j];
      const int here = (current / product) % size, there = (b / product) % size;
      if (here != there) {
        const int mine = (a / product) % size;
        const bool right = (there > mine && there <= mine + size / 2) ||
                           (mine > size / 2 && (mine + size / 2) % size >= there);
        hop(current, static_cast<int>(j), right ? 1 : -1);
        if (right)
          current = here == size - 1 ? current + product - product * size : current + product;
        else
          current = here == 0 ? current - product + product * size : current - product;
        break;
      }
      product *= size;
    }
  }
}

}  // namespace

std::vector<std::tuple<int, int, int>> torusRoute(const std::vector<int>& torus, int a, int b) {
  std::vector<std::tuple<int, int, int>> hops;
  walkRoute(torus, a, b, [&](int node, int dim, int dir) { hops.emplace_back(node, dim, dir); });
  return hops;
}

double torusModelSeconds(const Plan& plan, int ranks, std::size_t bytes, const CostModel& m) {
  const int cores = std::max(m.ranksPerNode, 1);
  const int dims = static_cast<int>(m.torus.size());
  long long nodes = 1;
  for (int n : m.torus) nodes *= n;
  CL_CHECK_LE((static_cast<long long>(ranks) + cores - 1) / cores, nodes);
  double total = allReduceLatency(ranks, m), b = static_cast<double>(bytes);
  const int pow2 = ranks - plan.fold;
  // Bytes on each directed link (node, dimension, direction), and per destination node the
  // messages from the source node at hand: the ranks' messages are routed once per node pair
  // (direct send at thousands of ranks is millions of messages but far fewer node pairs).
  std::vector<double> links(static_cast<std::size_t>(nodes) * dims * 2);
  std::vector<int> toNode(static_cast<std::size_t>(nodes), 0);
  std::vector<int> touched;
  // A round's time: its exchange's latencies (exchangeLatency), the busiest link's bytes (or a
  // piece over the loopback), γ per byte a rank receives.
  auto addRound = [&](double link, bool local, double piece, int perRank) {
    total += exchangeLatency(perRank + 1, m) +
             std::max(link / m.bandwidth, local ? piece / m.loopbackBandwidth : 0.0) +
             perRank * piece * m.compute;
  };
  // The busiest link of a round: ranks [first, end) each send pieces of `piece` bytes to the ranks
  // destinations(r, emit) names; sets `local` if some stay on their node.
  auto busiestLink = [&](int first, int end, double piece, bool& local, const auto& destinations) {
    std::fill(links.begin(), links.end(), 0.0);
    for (int a = first / cores; a * cores < end; ++a) {
      for (int r = std::max(a * cores, first); r < std::min((a + 1) * cores, end); ++r)
        destinations(r, [&](int to) {
          const int c = to / cores;
          if (c == a) {
            local = true;
          } else if (toNode[c]++ == 0) {
            touched.push_back(c);
          }
        });
      for (int c : touched) {
        const double load = toNode[c] * piece;
        walkRoute(m.torus, a, c, [&](int node, int dim, int dir) {
          links[(static_cast<std::size_t>(node) * dims + dim) * 2 + (dir > 0 ? 1 : 0)] += load;
        });
        toNode[c] = 0;
      }
      touched.clear();
    }
    return links.empty() ? 0.0 : *std::max_element(links.begin(), links.end());
  };
  // The same for a round in which every rank of a job that fills the torus sends to every other
  // (direct send): every node to every node, ranksPerNode² messages a pair. Dimension-order routing
  // crosses dimension j at the destination's coordinates before j and the source's after it, so a
  // link's load is the product of the other dimensions' sizes times the number of coordinate
  // pairs on its own ring whose route crosses it — the same loads as routing every pair, in
  // O(Σ size³) instead of O(nodes² · hops).
  auto busiestAllToAll = [&](double piece) {
    double busiest = 0.0;
    for (int j = 0; j < dims; ++j) {
      const int size = m.torus[j];
      const std::vector<int> alone{size};
      std::vector<double> ring(static_cast<std::size_t>(size) * 2, 0.0);
      for (int from = 0; from < size; ++from)
        for (int to = 0; to < size; ++to)
          walkRoute(alone, from, to, [&](int node, int, int dir) {
            ring[static_cast<std::size_t>(node) * 2 + (dir > 0 ? 1 : 0)] += 1.0;
          });
      const auto others = static_cast<double>(nodes / size);
      for (double crossings : ring) busiest = std::max(busiest, others * crossings);
    }
    return busiest * cores * cores * piece;
  };
  if (plan.fold > 0) {
    bool local = false;
    const double link =
        busiestLink(pow2, ranks, b, local, [&](int r, const auto& emit) { emit(r - pow2); });
    addRound(link, local, b, 1);
  }
  int stride = 1;
  for (int k : plan.factors) {
    if (k <= 1) continue;
    const double piece = b / k;
    bool local = false;
    double link = 0.0;
    if (k == ranks && static_cast<long long>(ranks) == nodes * cores) {
      link = busiestAllToAll(piece);
      local = cores > 1;
    } else {
      link = busiestLink(0, pow2, piece, local, [&](int r, const auto& emit) {
        const int digit = (r / stride) % k;
        for (int d = 0; d < k; ++d)
          if (d != digit) emit(r + (d - digit) * stride);
      });
    }
    addRound(link, local, piece, k - 1);
    b = piece;
    stride *= k;
  }
  return total;
}

}  // namespace cl::compositor
