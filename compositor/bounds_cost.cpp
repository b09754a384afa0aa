#include "compositor/bounds_cost.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "compositor/torus_cost.hpp"
#include "core/check.hpp"
#include "mpi/requests.hpp"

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

// One rank's share of a radix round (digit `digit` of k): its pieces out, to the group's other
// parts (`sentTo(j, piece)` for each), and in, `theirs(j)`'s band's rows of its own part.
struct RankRound {
  double work = 0.0;  // seconds of compositing and encoding
  double sent = 0.0;  // bytes
  ModelBand next;
};
template <class Theirs, class SentTo>
RankRound rankRound(const ModelBand& mine, int k, int digit, Theirs&& theirs, SentTo&& sentTo,
                    int width, std::size_t pixelBytes, bool compress, double gamma, double encode) {
  RankRound r;
  const auto [m0, m1] = partRows(mine.y0, mine.y1, k, digit);
  Region box = within(mine, m0, m1);
  for (int j = 0; j < k; ++j) {
    if (j == digit) continue;
    const auto [r0, r1] = partRows(mine.y0, mine.y1, k, j);
    const Piece out = pieceOf(mine, r0, r1, width, pixelBytes, compress);
    sentTo(j, out);
    r.sent += out.bytes;
    r.work += out.scanned * encode;
    // What member j sends this rank: its rows of my part (the group's bands are the same rows).
    const Piece in = pieceOf(theirs(j), m0, m1, width, pixelBytes, compress);
    r.work += in.composited * gamma;
    box = box.joined(in.active);
  }
  r.next = {m0, m1, compress ? box : Region{0, m0, width, m1 - m0}};
  return r;
}

// The time the round's messages (from, to, bytes) take on the links: with a torus, the busiest
// link's bytes over β, or the largest piece over a node's loopback (torus_cost.hpp); else every
// rank's own link, the largest sum a rank sends over β (summed as the messages come: no list).
struct Links {
  Links(const CostModel& m, int ranks)
      : model(m), sent(m.torus.empty() ? static_cast<std::size_t>(ranks) : 0, 0.0) {}
  void add(int from, int to, double bytes) {
    if (model.torus.empty())
      sent[static_cast<std::size_t>(from)] += bytes;
    else
      messages.emplace_back(from, to, bytes);
  }

  const CostModel& model;
  std::vector<double> sent;
  std::vector<std::tuple<int, int, double>> messages;

  double seconds() const {
    double longest = 0.0;
    if (model.torus.empty()) {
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

// The cost of pricing a piece: in a rehearsal (no message list; measured on the dev VM on
// 2026-12-20, 256–4096 ranks, 10 % squares, the largest of two runs: 19–25 ns for radix-k 8s,
// 29–32 for binary swap) and in the whole evaluation on a torus (the list and its routing: 41–47
// ns, 2026-12-18); and the share of the composite's predicted time the planning may take.
constexpr double kPieceSeconds = 32e-9;
constexpr double kTorusPieceSeconds = 45e-9;
constexpr double kPlanningShare = 0.05;

// The band of frame rows split P ways (partRows) that holds row y: the last whose first row is at
// or before y (empty bands, where P > height, start where the next one does).
int bandOf(int y, int P, int height) {
  const long n = (static_cast<long>(y) + 1) * P;
  return static_cast<int>((n + height - 1) / height) - 1;
}

// The one-round plan (direct send, or any plan of one factor) on a crossbar, in O(P + height +
// the bands the rectangles reach) instead of P² pieces: a rank's pieces outside its rectangle's
// rows are empty and priced by their heights alone (q or q + 1 rows, counted from the rows
// before them), and what a rank composites is read from prefix sums of the rectangles' widths a
// row. The same pieces and sums as the rounds' loop below (Plans.OneRoundModelEqualsEveryPiece).
double oneRoundSeconds(int width, int height, std::size_t pixelBytes,
                       const std::vector<ModelBand>& bands, bool compress, const CostModel& model) {
  const int P = static_cast<int>(bands.size());
  const double alpha = model.latency, gamma = model.compute;
  const double encode = model.encode > 0.0 ? model.encode : gamma;
  const int q = height / P;
  // The empty pieces for bands [j0, j1): their bytes on the wire. The bands are q or q + 1 rows
  // high; of `count` bands holding `rows` rows, rows − count·q are q + 1 high.
  auto rowsBefore = [&](int j) { return partRows(0, height, P, j).first; };
  const ModelBand none{0, height, Region{0, 0, 0, 0}};
  const double emptyQ = pieceOf(none, 0, q, width, pixelBytes, compress).bytes;
  const double emptyQ1 = pieceOf(none, 0, q + 1, width, pixelBytes, compress).bytes;
  auto emptyBytes = [&](int j0, int j1) {
    if (j1 <= j0) return 0.0;
    const long count = j1 - j0, rows = rowsBefore(j1) - rowsBefore(j0);
    const long high = rows - count * q;
    return static_cast<double>(count - high) * emptyQ + static_cast<double>(high) * emptyQ1;
  };
  // Per row, the sum of the rectangles' widths, and its prefix sums.
  std::vector<double> widths(static_cast<std::size_t>(height) + 1, 0.0);
  for (const ModelBand& b : bands)
    if (!b.active.empty()) {
      widths[static_cast<std::size_t>(b.active.y)] += b.active.width;
      widths[static_cast<std::size_t>(b.active.y + b.active.height)] -= b.active.width;
    }
  std::vector<double> prefix(static_cast<std::size_t>(height) + 1, 0.0);
  double running = 0.0;
  for (int y = 0; y < height; ++y) {
    running += widths[static_cast<std::size_t>(y)];
    prefix[static_cast<std::size_t>(y) + 1] = prefix[static_cast<std::size_t>(y)] + running;
  }
  double work = 0.0, sent = 0.0;
  for (int i = 0; i < P; ++i) {
    const ModelBand& mine = bands[static_cast<std::size_t>(i)];
    const auto [m0, m1] = partRows(0, height, P, i);
    double out = 0.0, scanned = 0.0;
    int j0 = P, j1 = P;  // the bands the rectangle's rows reach
    if (!mine.active.empty() && compress) {
      j0 = bandOf(mine.active.y, P, height);
      j1 = bandOf(mine.active.y + mine.active.height - 1, P, height) + 1;
    } else if (!compress) {
      j0 = 0;  // raw rows: every piece is its band's rows
    }
    for (int j = j0; j < j1; ++j) {
      if (j == i) continue;
      const auto [r0, r1] = partRows(0, height, P, j);
      const Piece p = pieceOf(mine, r0, r1, width, pixelBytes, compress);
      out += p.bytes;
      scanned += p.scanned;
    }
    out += emptyBytes(0, std::min(i, j0)) + emptyBytes(std::min(std::max(i + 1, j1), P), P);
    if (i < j0) out += emptyBytes(i + 1, j0);
    if (i >= j1) out += emptyBytes(j1, i);
    // What this rank composites: every other rectangle's pixels in its part.
    double composited = 0.0;
    if (compress) {
      const Region own = within(mine, m0, m1);
      composited = (prefix[static_cast<std::size_t>(m1)] - prefix[static_cast<std::size_t>(m0)] -
                    static_cast<double>(own.area())) *
                   static_cast<double>(pixelBytes);
    } else {
      composited = static_cast<double>(P - 1) * (m1 - m0) * width * static_cast<double>(pixelBytes);
    }
    work = std::max(work, scanned * encode + composited * gamma);
    sent = std::max(sent, out);
  }
  return (P - 1) * alpha + work + sent / model.bandwidth;
}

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
  if (plan.fold == 0 && plan.factors.size() == 1 && P > 1 && model.torus.empty())
    return oneRoundSeconds(width, height, pixelBytes, bands, compress, model);
  double total = 0.0;
  // The fold: the back one of each of the first `fold` pairs hands its whole image forward.
  std::vector<int> survivors;
  double foldTime = 0.0;
  Links foldLinks(model, P);
  for (int u = 0; u < P; ++u) {
    if (u < 2 * plan.fold && u % 2 == 1) continue;
    if (u < 2 * plan.fold) {
      const Piece p = pieceOf(bands[u + 1], 0, height, width, pixelBytes, compress);
      foldTime = std::max(foldTime, alpha + p.composited * gamma + p.scanned * encode);
      foldLinks.add(u + 1, u, p.bytes);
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
    Links links(model, P);
    for (int w = 0; w < W; ++w) {
      const int digit = (w / stride) % k;
      auto partner = [&](int j) { return survivors[w + (j - digit) * stride]; };
      const RankRound r = rankRound(
          bands[survivors[w]], k, digit,
          [&](int j) -> const ModelBand& { return bands[partner(j)]; },
          [&](int j, const Piece& p) { links.add(survivors[w], partner(j), p.bytes); }, width,
          pixelBytes, compress, gamma, encode);
      round = std::max(round, (k - 1) * alpha + r.work);
      next[survivors[w]] = r.next;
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
  if (settings.model.torus.empty()) {
    // The candidates planByRehearsal weighs, each priced whole here: the same pick.
    Plan best = dense;
    double bestSeconds = cost(dense);
    for (const Plan& p : rehearsalCandidates(ranks, settings, bytes))
      if (const double t = p == dense ? bestSeconds : cost(p); t < bestSeconds)
        best = p, bestSeconds = t;
    return best;
  }
  // On a torus the model prices every piece of a plan (radix-k's (k − 1)·N a round): the
  // candidates are evaluated, the dense model's pick first, while their evaluations cost at most
  // kPlanningShare of the dense model's time for the composite; past it, the dense pick stands.
  const auto evaluation = [&](const Plan& p) {
    double n = 0.0;
    for (int k : p.factors) n += static_cast<double>(std::max(k - 1, 0)) * ranks;
    return (n + static_cast<double>(p.fold)) * kTorusPieceSeconds;
  };
  const double allowed = kPlanningShare * modelSeconds(dense, bytes, settings.model);
  double spent = evaluation(dense);
  if (spent > allowed) return dense;
  Plan best = dense;
  double bestSeconds = cost(dense);
  for (const Plan& p : autoCandidates(ranks)) {
    if (p == dense) continue;
    if (spent + evaluation(p) > allowed) continue;
    spent += evaluation(p);
    if (const double t = cost(p); t < bestSeconds) best = p, bestSeconds = t;
  }
  return best;
}

namespace {

// A fold front's band after the fold: its own rectangle and its back neighbour's piece's.
ModelBand afterFold(std::span<const Region> active, int u, int fold, int width, int height,
                    std::size_t pixelBytes, bool compress) {
  ModelBand b{0, height, active[u].intersected({0, 0, width, height})};
  if (u < 2 * fold && u % 2 == 0) {
    const ModelBand back{0, height, active[u + 1].intersected({0, 0, width, height})};
    const Piece p = pieceOf(back, 0, height, width, pixelBytes, compress);
    b.active = compress ? b.active.joined(p.active) : Region{0, 0, width, height};
  }
  return b;
}

}  // namespace

std::vector<double> boundsModelTerms(const mpi::Communicator& comm, const Plan& plan, int v,
                                     const std::vector<int>& rankAt, int width, int height,
                                     std::size_t pixelBytes, std::span<const Region> active,
                                     bool compress, const CostModel& model, int tag) {
  const int P = static_cast<int>(active.size());
  CL_CHECK_EQ(static_cast<int>(rankAt.size()), P);
  const double alpha = model.latency, gamma = model.compute;
  const double encode = model.encode > 0.0 ? model.encode : gamma;
  std::vector<double> terms;
  ModelBand mine{0, height, active[v].intersected({0, 0, width, height})};
  // The fold: a front composites its back neighbour's image (both charged to it, as the model's
  // fold), the back sends it and takes no further part.
  bool taking = true;
  int w = v;
  if (plan.fold > 0) {
    double time = 0.0, sent = 0.0;
    if (v < 2 * plan.fold) {
      const ModelBand back{0, height, active[v | 1].intersected({0, 0, width, height})};
      const Piece p = pieceOf(back, 0, height, width, pixelBytes, compress);
      if (v % 2 == 0) {
        time = alpha + p.composited * gamma + p.scanned * encode;
        mine = afterFold(active, v, plan.fold, width, height, pixelBytes, compress);
        w = v / 2;
      } else {
        sent = p.bytes;
        taking = false;
      }
    } else {
      w = v - plan.fold;
    }
    terms.push_back(time);
    terms.push_back(sent);
  }
  // Survivor index → place in the order.
  auto placeOf = [&](int s) { return s < plan.fold ? 2 * s : s + plan.fold; };
  int stride = 1;
  bool first = true;
  for (int k : plan.factors) {
    if (k <= 1) {
      stride *= std::max(k, 1);
      continue;
    }
    if (!taking) {
      terms.push_back(0.0);
      terms.push_back(0.0);
      stride *= k;
      continue;
    }
    const int digit = (w / stride) % k;
    // The partners' bands: known from the start in the first round, else by a message each way.
    std::vector<ModelBand> theirs(static_cast<std::size_t>(k), mine);
    if (first) {
      for (int j = 0; j < k; ++j)
        if (j != digit)
          theirs[j] = afterFold(active, placeOf(w + (j - digit) * stride), plan.fold, width, height,
                                pixelBytes, compress);
    } else {
      std::array<std::int32_t, 4> out{mine.active.x, mine.active.y, mine.active.width,
                                      mine.active.height};
      std::vector<std::array<std::int32_t, 4>> in(static_cast<std::size_t>(k));
      mpi::RequestSet messages(comm);
      for (int j = 0; j < k; ++j) {
        if (j == digit) continue;
        const int partner = rankAt[placeOf(w + (j - digit) * stride)];
        messages.recv(std::as_writable_bytes(std::span(in[j])), partner, tag);
        messages.send(std::as_bytes(std::span(out)), partner, tag);
      }
      messages.waitAll();
      for (int j = 0; j < k; ++j)
        if (j != digit) theirs[j].active = {in[j][0], in[j][1], in[j][2], in[j][3]};
    }
    const RankRound r = rankRound(
        mine, k, digit, [&](int j) -> const ModelBand& { return theirs[j]; },
        [](int, const Piece&) {}, width, pixelBytes, compress, gamma, encode);
    terms.push_back((k - 1) * alpha + r.work);
    terms.push_back(r.sent);
    mine = r.next;
    stride *= k;
    first = false;
  }
  return terms;
}

double secondsFromTerms(std::span<const double> maxima, const CostModel& model) {
  CL_CHECK_EQ(maxima.size() % 2, 0u);
  double total = 0.0;
  for (std::size_t i = 0; i < maxima.size(); i += 2)
    total += maxima[i] + maxima[i + 1] / model.bandwidth;
  return total;
}

std::vector<Plan> rehearsalCandidates(int ranks, const CompositeSettings& settings,
                                      std::size_t bytes) {
  const Plan dense = planComposite(ranks, settings, bytes);
  if (settings.strategy != Strategy::kAuto || ranks == 1) return {dense};
  // A rank's share of a candidate: two pieces priced per partner a round, and a message each way
  // per partner in the rounds past the first; the candidates are rehearsed, the dense pick first,
  // while that and the all-reduce of their terms cost at most kPlanningShare of the dense model's
  // time for the composite.
  const auto cost = [&](const Plan& p) {
    double pieces = static_cast<double>(p.fold > 0), messages = 0.0;
    bool first = true;
    for (int k : p.factors) {
      if (k <= 1) continue;
      pieces += 2.0 * (k - 1);
      if (!first) messages += 2.0 * (k - 1);
      first = false;
    }
    return pieces * kPieceSeconds + messages * settings.model.latency;
  };
  const double allowed = kPlanningShare * modelSeconds(dense, bytes, settings.model);
  std::vector<Plan> candidates{dense};
  double spent = cost(dense) + 2.0 * std::ceil(std::log2(ranks)) * settings.model.latency;
  for (const Plan& p : autoCandidates(ranks))
    if (!(p == dense) && spent + cost(p) <= allowed) {
      candidates.push_back(p);
      spent += cost(p);
    }
  return candidates;
}

Plan planByRehearsal(const mpi::Communicator& comm, const CompositeSettings& settings, int v,
                     const std::vector<int>& rankAt, int width, int height, std::size_t pixelBytes,
                     std::span<const Region> active, int tag) {
  CL_CHECK(settings.model.torus.empty());
  const std::size_t bytes = static_cast<std::size_t>(width) * height * pixelBytes;
  const std::vector<Plan> candidates = rehearsalCandidates(comm.size(), settings, bytes);
  const Plan& dense = candidates.front();
  if (candidates.size() == 1) return dense;
  std::vector<double> all;
  std::vector<std::size_t> starts;
  for (const Plan& p : candidates) {
    starts.push_back(all.size());
    const std::vector<double> t = boundsModelTerms(comm, p, v, rankAt, width, height, pixelBytes,
                                                   active, settings.compress, settings.model, tag);
    all.insert(all.end(), t.begin(), t.end());
  }
  starts.push_back(all.size());
  comm.allreduce(std::span<double>(all), mpi::ReduceOp::kMax);
  Plan best = dense;
  double bestSeconds = 0.0;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const double t = secondsFromTerms(
        std::span<const double>(all).subspan(starts[c], starts[c + 1] - starts[c]), settings.model);
    if (c == 0 || t < bestSeconds) best = candidates[c], bestSeconds = t;
  }
  return best;
}

}  // namespace cl::compositor
