#include "compositor/bounds_cost.hpp"

#include <algorithm>
#include <tuple>
#include <vector>

#include "compositor/torus_cost.hpp"
#include "core/check.hpp"

namespace cl::compositor {

namespace {

struct ModelBand {
  int y0 = 0, y1 = 0;
  Region active;
};

// The active rectangle of `b` within rows [r0, r1) (frame coordinates).
Region within(const ModelBand& b, int r0, int r1) {
  return b.active.intersected(Region{b.active.x, r0, b.active.width, r1 - r0});
}

struct Piece {
  double bytes = 0.0;       // on the wire
  double composited = 0.0;  // bytes the receiver composites
  double scanned = 0.0;     // bytes the sender's encoder scans
  Region active;            // what the receiver's band takes (whole rows if raw without a header)
};

Piece pieceOf(const ModelBand& b, int r0, int r1, int width, std::size_t pixelBytes,
              bool compress) {
  const double raw = static_cast<double>(r1 - r0) * width * static_cast<double>(pixelBytes);
  const Region a = within(b, r0, r1);
  Piece p;
  if (!compress) {
    // Raw rows by message carry no header: the receiver composites and keeps them whole.
    p.bytes = p.composited = raw;
    p.active = Region{0, r0, width, r1 - r0};
    return p;
  }
  const double pixels = static_cast<double>(a.area());
  const double runs = a.empty() ? 1.0 : (a.width == width ? 1.0 : a.height) + 1.0;
  const double encoded = 4.0 + 8.0 * runs + pixels * static_cast<double>(pixelBytes);
  p.active = a;
  p.composited = pixels * static_cast<double>(pixelBytes);
  if (encoded > raw * 2.0 / 3.0) {
    // Sent raw, with a header that keeps its active rectangle; the encoder stopped scanning where
    // its output passed 2/3 of the raw rows.
    p.bytes = raw;
    p.scanned = std::min(p.composited, raw * 2.0 / 3.0);
  } else {
    p.bytes = encoded;
    p.scanned = p.composited;
  }
  return p;
}

// The time the round's messages (from, to, bytes) take on the links: with a torus, the busiest
// link's bytes over β, or the largest piece over a node's loopback (torus_cost.hpp); else every
// rank's own link, the largest sum a rank sends over β.
struct Links {
  const CostModel& model;
  std::vector<std::tuple<int, int, double>> messages;

  double seconds() const {
    double longest = 0.0;
    if (model.torus.empty()) {
      std::vector<double> sent;
      for (const auto& [from, to, bytes] : messages) {
        if (static_cast<int>(sent.size()) <= from) sent.resize(static_cast<std::size_t>(from) + 1);
        sent[static_cast<std::size_t>(from)] += bytes;
      }
      for (double b : sent) longest = std::max(longest, b / model.bandwidth);
      return longest;
    }
    const int cores = std::max(model.ranksPerNode, 1), dims = static_cast<int>(model.torus.size());
    std::vector<double> load;
    for (const auto& [from, to, bytes] : messages) {
      const int a = from / cores, b = to / cores;
      if (a == b) {
        longest = std::max(longest, bytes / model.loopbackBandwidth);
        continue;
      }
      for (const auto& [node, dim, dir] : torusRoute(model.torus, a, b)) {
        const std::size_t i = (static_cast<std::size_t>(node) * dims + dim) * 2 + (dir > 0);
        if (load.size() <= i) load.resize(i + 1);
        load[i] += bytes;
      }
    }
    for (double b : load) longest = std::max(longest, b / model.bandwidth);
    return longest;
  }
};

// The evaluation's cost a piece (measured on the dev VM, 256–4096 ranks: 41–47 ns) and the share
// of the composite's predicted time it may take.
constexpr double kPieceSeconds = 45e-9;
constexpr double kPlanningShare = 0.05;

}  // namespace

double boundsModelSeconds(const Plan& plan, int width, int height, std::size_t pixelBytes,
                          std::span<const Region> active, bool compress, const CostModel& model) {
  int product = 1;
  for (int k : plan.factors) product *= std::max(k, 1);
  const int P = plan.fold + product;
  CL_CHECK_EQ(static_cast<int>(active.size()), P);
  const double alpha = model.latency, gamma = model.compute;
  const double encode = model.encode > 0.0 ? model.encode : gamma;
  std::vector<ModelBand> bands(static_cast<std::size_t>(P));
  for (int u = 0; u < P; ++u) bands[u] = {0, height, active[u].intersected({0, 0, width, height})};
  double total = 0.0;
  // The fold: the back one of each of the first `fold` pairs hands its whole image forward.
  std::vector<int> survivors;
  double foldTime = 0.0;
  Links foldLinks{model, {}};
  for (int u = 0; u < P; ++u) {
    if (u < 2 * plan.fold && u % 2 == 1) continue;
    if (u < 2 * plan.fold) {
      const Piece p = pieceOf(bands[u + 1], 0, height, width, pixelBytes, compress);
      foldTime = std::max(foldTime, alpha + p.composited * gamma + p.scanned * encode);
      foldLinks.messages.emplace_back(u + 1, u, p.bytes);
      bands[u].active = compress ? bands[u].active.joined(p.active) : Region{0, 0, width, height};
    }
    survivors.push_back(u);
  }
  if (plan.fold > 0) total += foldTime + foldLinks.seconds();
  const int W = static_cast<int>(survivors.size());
  int stride = 1;
  for (int k : plan.factors) {
    if (k <= 1) {
      stride *= std::max(k, 1);
      continue;
    }
    std::vector<ModelBand> next(bands);
    double round = 0.0;
    Links links{model, {}};
    for (int w = 0; w < W; ++w) {
      const int digit = (w / stride) % k;
      const ModelBand& mine = bands[survivors[w]];
      double work = 0.0;  // seconds of compositing and encoding
      const auto [m0, m1] = partRows(mine.y0, mine.y1, k, digit);
      Region box = within(mine, m0, m1);
      for (int j = 0; j < k; ++j) {
        if (j == digit) continue;
        const auto [r0, r1] = partRows(mine.y0, mine.y1, k, j);
        const Piece out = pieceOf(mine, r0, r1, width, pixelBytes, compress);
        const int partner = survivors[w + (j - digit) * stride];
        links.messages.emplace_back(survivors[w], partner, out.bytes);
        work += out.scanned * encode;
        // What partner j sends this rank: its rows of my part (the group's bands are the same
        // rows).
        const ModelBand& theirs = bands[partner];
        const Piece in = pieceOf(theirs, m0, m1, width, pixelBytes, compress);
        work += in.composited * gamma;
        box = box.joined(in.active);
      }
      round = std::max(round, (k - 1) * alpha + work);
      next[survivors[w]] = {m0, m1, compress ? box : Region{0, m0, width, m1 - m0}};
    }
    bands = std::move(next);
    total += round + links.seconds();
    stride *= k;
  }
  return total;
}

Plan planForActiveBounds(int ranks, const CompositeSettings& settings, int width, int height,
                         std::size_t pixelBytes, std::span<const Region> active) {
  CL_CHECK_EQ(active.size(), static_cast<std::size_t>(ranks));
  const std::size_t bytes = static_cast<std::size_t>(width) * height * pixelBytes;
  const Plan dense = planComposite(ranks, settings, bytes);
  if (settings.strategy != Strategy::kAuto) return dense;
  const auto cost = [&](const Plan& p) {
    return boundsModelSeconds(p, width, height, pixelBytes, active, settings.compress,
                              settings.model);
  };
  // The model prices every piece of a plan (direct send's N², radix-k's (k − 1)·N a round): the
  // candidates are evaluated, the dense model's pick first, while their pieces cost at most
  // kPlanningShare of the dense model's time for the composite; past it, the dense pick stands.
  const auto pieces = [&](const Plan& p) {
    double n = 0.0;
    for (int k : p.factors) n += static_cast<double>(std::max(k - 1, 0)) * ranks;
    return n + static_cast<double>(p.fold);
  };
  const double allowed =
      kPlanningShare * modelSeconds(dense, bytes, settings.model) / kPieceSeconds;
  double spent = pieces(dense);
  if (spent > allowed) return dense;
  Plan best = dense;
  double bestSeconds = cost(dense);
  for (const Plan& p : autoCandidates(ranks)) {
    if (p == dense) continue;
    if (spent + pieces(p) > allowed) continue;
    spent += pieces(p);
    if (const double t = cost(p); t < bestSeconds) best = p, bestSeconds = t;
  }
  return best;
}

}  // namespace cl::compositor
