#include "compositor/bounds_cost.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "compositor/exchange_window.hpp"
#include "compositor/torus_cost.hpp"
#include "compositor/transport.hpp"
#include "core/check.hpp"
#include "mpi/requests.hpp"

namespace cl::compositor {

namespace {

// A band of rows [y0, y1): the bounding box of its active pixels and how many there are (a rank's
// rectangle is all active; after a round, the union of its contributions, estimated by Union).
struct ModelBand {
  int y0 = 0, y1 = 0;
  Region active;
  double pixels = 0.0;
};

// A rank's band at the start: its rectangle, clipped to the frame, all active.
ModelBand startBand(const Region& r, int width, int height) {
  const Region a = r.intersected({0, 0, width, height});
  return {0, height, a, static_cast<double>(a.area())};
}
std::vector<ModelBand> startBands(std::span<const Region> active, int width, int height) {
  std::vector<ModelBand> bands;
  bands.reserve(active.size());
  for (const Region& r : active) bands.push_back(startBand(r, width, height));
  return bands;
}

// The active rectangle of `b` within rows [r0, r1) (frame coordinates).
Region within(const ModelBand& b, int r0, int r1) {
  return b.active.intersected(Region{b.active.x, r0, b.active.width, r1 - r0});
}

// The active pixels of `b` inside `a` (a part of its box): its pixels taken as spread evenly over
// its box.
double pixelsIn(const ModelBand& b, const Region& a) {
  const double box = static_cast<double>(b.active.area());
  return box > 0.0 ? b.pixels * static_cast<double>(a.area()) / box : 0.0;
}

// The active pixels of a part of `area` pixels after a round: the union of its own and its
// pieces', estimated as the union of independent sets spread at random over the part — each
// pixel free of all of them with probability Π (1 − pixels/area) — and at most their bounding
// box. (The compositor's bands keep the exact union, compositor/active_mask.hpp; overlapping
// images composite to one pixel each, so the sum of the contributions would overcount.)
struct Union {
  explicit Union(double partArea) : area(partArea) {}
  void add(double pixels) {
    if (area > 0.0) free *= std::max(0.0, 1.0 - pixels / area);
  }
  [[nodiscard]] double pixels(const Region& box) const {
    return std::min(static_cast<double>(box.area()), area * (1.0 - free));
  }
  double area, free = 1.0;
};

struct Piece {
  double bytes = 0.0;       // on the wire
  double composited = 0.0;  // bytes the receiver composites
  double scanned = 0.0;     // bytes the sender's encoder scans
  double pixels = 0.0;      // its active pixels
  Region active;            // what the receiver's band takes (whole rows if raw without a header)
};

Piece pieceOf(const ModelBand& b, int r0, int r1, int width, std::size_t pixelBytes,
              bool compress) {
  const double px = static_cast<double>(pixelBytes);
  const double raw = static_cast<double>(r1 - r0) * width * px;
  const Region a = within(b, r0, r1);
  Piece p;
  if (!compress) {
    // Raw rows by message carry no header: the receiver composites and keeps them whole.
    p.bytes = p.composited = raw;
    p.pixels = static_cast<double>(r1 - r0) * width;
    p.active = Region{0, r0, width, r1 - r0};
    return p;
  }
  // The encoder reads the box; its output is the active pixels.
  const double box = static_cast<double>(a.area()) * px;
  p.pixels = pixelsIn(b, a);
  const double runs = a.empty() ? 1.0 : (a.width == width ? 1.0 : a.height) + 1.0;
  const double encoded = 4.0 + 8.0 * runs + p.pixels * px;
  p.active = a;
  if (encoded > raw * 2.0 / 3.0) {
    // Sent raw, with a header that keeps its active rectangle (the receiver composites all of
    // it); the encoder stopped scanning where its output passed 2/3 of the raw rows.
    p.bytes = raw;
    p.composited = box;
    p.scanned = p.pixels > 0.0 ? std::min(box, raw * 2.0 / 3.0 * box / (p.pixels * px)) : box;
  } else {
    p.bytes = encoded;
    p.composited = p.pixels * px;
    p.scanned = box;
  }
  return p;
}

// Seconds a byte the encoder scans: model.encode, or γ where that is 0.
double encodeCost(const CostModel& model) {
  return model.encode > 0.0 ? model.encode : model.compute;
}

// What a band sends in a radix round (digit `digit` of k): its encoder's seconds and its pieces'
// bytes, the pieces to the group's other parts (`sentTo(j, piece)` for each).
struct SendSide {
  double encode = 0.0;  // seconds
  double wire = 0.0;    // seconds its pieces take on the wire, one after another
};
template <class SentTo>
SendSide sendSide(const ModelBand& b, int k, int digit, SentTo&& sentTo, int width,
                  std::size_t pixelBytes, bool compress, const CostModel& model) {
  SendSide s;
  const double encode = encodeCost(model);
  for (int j = 0; j < k; ++j) {
    if (j == digit) continue;
    const auto [r0, r1] = partRows(b.y0, b.y1, k, j);
    const Piece out = pieceOf(b, r0, r1, width, pixelBytes, compress);
    sentTo(j, out);
    s.wire += model.wireSeconds(out.bytes);
    s.encode += out.scanned * encode;
  }
  return s;
}
SendSide sendSide(const ModelBand& b, int k, int digit, int width, std::size_t pixelBytes,
                  bool compress, const CostModel& model) {
  return sendSide(
      b, k, digit, [](int, const Piece&) {}, width, pixelBytes, compress, model);
}

// One rank's share of a radix round: its send side, and in, `theirs(j)`'s band's rows of its own
// part (digit `digit`).
struct RankRound {
  SendSide out;
  double composite = 0.0;  // seconds
  double receiving = 0.0;  // seconds its pieces in take on the wire
  ModelBand next;
};
template <class Theirs>
void receiveSide(RankRound& r, const ModelBand& mine, int k, int digit, Theirs&& theirs, int width,
                 std::size_t pixelBytes, bool compress, const CostModel& model) {
  const auto [m0, m1] = partRows(mine.y0, mine.y1, k, digit);
  Region box = within(mine, m0, m1);
  Union active(static_cast<double>(m1 - m0) * width);
  active.add(pixelsIn(mine, box));
  for (int j = 0; j < k; ++j) {
    if (j == digit) continue;
    // What member j sends this rank: its rows of my part (the group's bands are the same rows).
    const Piece in = pieceOf(theirs(j), m0, m1, width, pixelBytes, compress);
    r.composite += in.composited * model.compute;
    r.receiving += model.wireSeconds(in.bytes);
    box = box.joined(in.active);
    active.add(in.pixels);
  }
  if (!compress) box = Region{0, m0, width, m1 - m0};
  r.next = {m0, m1, box, active.pixels(box)};
}
template <class Theirs, class SentTo>
RankRound rankRound(const ModelBand& mine, int k, int digit, Theirs&& theirs, SentTo&& sentTo,
                    int width, std::size_t pixelBytes, bool compress, const CostModel& model) {
  RankRound r;
  r.out = sendSide(mine, k, digit, sentTo, width, pixelBytes, compress, model);
  receiveSide(r, mine, k, digit, theirs, width, pixelBytes, compress, model);
  return r;
}

// When a member of a round's group is done (a crossbar: every rank its own link each way). Each
// member's pieces are ready when it has encoded them (`ready`: its clock + its encoder); its
// receives are posted then too. The round ends for a member once every member's sends have left
// over its own uplink (`released`: the group's latest ready + sent/β) and its own downlink has
// taken its pieces, which it cannot start before the group's last member is ready (`lastReady`);
// then its exchange's latencies (exchangeLatency) and its compositing.
double roundEnd(double released, double lastReady, const RankRound& r, int k,
                const CostModel& model) {
  return std::max(released, lastReady + r.receiving) + exchangeLatency(k, model) + r.composite;
}

// The time a round's messages (from, to, bytes) take on a torus: the busiest link's bytes over β,
// or the largest piece over a node's loopback (torus_cost.hpp).
struct TorusLinks {
  explicit TorusLinks(const CostModel& m) : model(m) {}
  void add(int from, int to, double bytes) { messages.emplace_back(from, to, bytes); }

  const CostModel& model;
  std::vector<std::tuple<int, int, double>> messages;

  double seconds() const {
    double longest = 0.0;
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

// The cost of pricing a piece: in a rehearsal (measured on the dev VM on 2026-12-20, 256–4096
// ranks, 10 % squares, the largest of two runs: 19–25 ns for radix-k 8s, 29–32 for binary swap)
// and in the whole evaluation on a torus (the message list and its routing: 41–47 ns,
// 2026-12-18); and the share of the composite's predicted time the planning may take.
constexpr double kPieceSeconds = 32e-9;
constexpr double kTorusPieceSeconds = 45e-9;

// Plans in the order of their planning cost, cheapest first (ties in their given order), so that
// under a budget one costly candidate (direct send's N − 1 pieces a rank) does not crowd out
// several cheap ones.
template <class Cost>
std::vector<Plan> cheapestFirst(std::vector<Plan> plans, Cost&& cost) {
  std::stable_sort(plans.begin(), plans.end(),
                   [&](const Plan& a, const Plan& b) { return cost(a) < cost(b); });
  return plans;
}

// The band of frame rows split P ways (partRows) that holds row y: the last whose first row is at
// or before y (empty bands, where P > height, start where the next one does).
int bandOf(int y, int P, int height) {
  const long n = (static_cast<long>(y) + 1) * P;
  return static_cast<int>((n + height - 1) / height) - 1;
}

// The bands [j0, j1) whose pieces of a rank's band (its rectangle clipped to the frame, `active`)
// are not empty: those its rows reach compressed, every band raw, none for an empty rectangle
// compressed (j0 = j1 = P).
std::pair<int, int> bandsReached(const Region& active, int P, int height, bool compress) {
  if (!compress) return {0, P};
  if (active.empty()) return {P, P};
  return {bandOf(active.y, P, height), bandOf(active.y + active.height - 1, P, height) + 1};
}

// The one-round plan (direct send, or any plan of one factor) on a crossbar: when each rank is
// done. Its bytes alone (`windows` false): in O(P + height + the
// bands the rectangles reach) instead of P² pieces — a rank's pieces outside its rectangle's rows
// are empty and priced by their rows alone, what a rank receives is its band's empty pieces
// counted plus the pieces of the rectangles that reach it, and what it composites is read from
// prefix sums of the rectangles' widths a row; the same pieces, sums and clocks as the rounds'
// loop below (Plans.OneRoundModelEqualsEveryPiece). With `windows` (the caller's: past one window
// of partners, windowsSlide), the exchange through the transport's sliding windows
// (compositor/exchange_window.hpp), its windows open once every rank has encoded and the headers'
// batches have gone (compressed; raw pieces go without headers, a rank's once it is ready), then
// each rank's compositing.
std::vector<double> oneRoundEnds(int width, int height, std::size_t pixelBytes,
                                 const std::vector<ModelBand>& bands, bool compress,
                                 const CostModel& model, bool windows) {
  const int P = static_cast<int>(bands.size());
  const double gamma = model.compute;
  const double encode = encodeCost(model);
  const ModelBand none{0, height, Region{0, 0, 0, 0}, 0.0};
  // Every band's empty piece (a header and one run, or raw where that passes 2/3 of its rows): its
  // bytes and its seconds on the wire.
  std::vector<double> emptyBytes(static_cast<std::size_t>(P)), empty(emptyBytes.size());
  for (int j = 0; j < P; ++j) {
    const auto [r0, r1] = partRows(0, height, P, j);
    emptyBytes[j] = pieceOf(none, r0, r1, width, pixelBytes, compress).bytes;
    empty[j] = model.wireSeconds(emptyBytes[j]);
  }
  std::vector<double> emptyPrefix(static_cast<std::size_t>(P) + 1, 0.0);
  for (int j = 0; j < P; ++j) emptyPrefix[j + 1] = emptyPrefix[j] + empty[j];
  auto emptyWire = [&](int j0, int j1) {
    return j1 > j0 ? emptyPrefix[j1] - emptyPrefix[j0] : 0.0;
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
  // Each band's pieces from the rectangles that reach it (their seconds on the wire), and how many
  // reach it; for the windows, each rank's pieces' bytes to the bands [reach[i], reach[i + 1]) at
  // sent[offset[i]...] and when it is ready.
  std::vector<double> receiving(static_cast<std::size_t>(P), 0.0);
  std::vector<int> reaching(static_cast<std::size_t>(P), 0);
  std::vector<int> first(static_cast<std::size_t>(P)), last(first.size());
  std::vector<std::size_t> offset(first.size());
  std::vector<double> sent, ready(first.size());
  double released = 0.0, lastReady = 0.0;
  for (int i = 0; i < P; ++i) {
    const ModelBand& mine = bands[static_cast<std::size_t>(i)];
    double out = 0.0, scanned = 0.0;
    const auto [j0, j1] = bandsReached(mine.active, P, height, compress);
    first[i] = j0, last[i] = j1, offset[i] = sent.size();
    for (int j = j0; j < j1; ++j) {
      if (j == i) {
        if (windows) sent.push_back(0.0);
        continue;
      }
      const auto [r0, r1] = partRows(0, height, P, j);
      const Piece p = pieceOf(mine, r0, r1, width, pixelBytes, compress);
      const double wire = model.wireSeconds(p.bytes);
      if (windows) sent.push_back(p.bytes);
      out += wire;
      scanned += p.scanned;
      receiving[j] += wire;
      ++reaching[j];
    }
    out += emptyWire(0, std::min(i, j0)) + emptyWire(std::min(std::max(i + 1, j1), P), P);
    if (i < j0) out += emptyWire(i + 1, j0);
    if (i >= j1) out += emptyWire(j1, i);
    ready[i] = scanned * encode;
    released = std::max(released, ready[i] + out);
    lastReady = std::max(lastReady, ready[i]);
  }
  std::vector<double> exchanged;
  if (windows) {
    std::vector<double> open(ready);
    if (compress) open.assign(open.size(), lastReady + exchangeLatency(P, model));
    exchanged = windowedExchange(
        open,
        [&](int i, int j) {
          return j >= first[i] && j < last[i] ? sent[offset[i] + (j - first[i])] : emptyBytes[j];
        },
        model);
  }
  std::vector<double> end(static_cast<std::size_t>(P));
  for (int w = 0; w < P; ++w) {
    const ModelBand& mine = bands[static_cast<std::size_t>(w)];
    const auto [m0, m1] = partRows(0, height, P, w);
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
    if (windows) {
      end[w] = exchanged[w] + composited * gamma;
      continue;
    }
    RankRound r;
    r.receiving = receiving[w] + static_cast<double>(P - 1 - reaching[w]) * empty[w];
    r.composite = composited * gamma;
    end[w] = roundEnd(released, lastReady, r, P, model);
  }
  return end;
}

// A fold front's band after its back neighbour's whole image `p` has come.
void absorb(ModelBand& front, const Piece& p, int width, int height, bool compress) {
  Union active(static_cast<double>(width) * height);
  active.add(front.pixels);
  active.add(p.pixels);
  front.active = compress ? front.active.joined(p.active) : Region{0, 0, width, height};
  front.pixels = active.pixels(front.active);
}

// The rounds of `plan` over the survivors' bands (indices into `bands`), factors of 1 skipped:
// every member's share of a round (rankRound, its pieces out given to `sent(from, to, bytes)`),
// handed to `visit(k, stride, shares)` before the bands move on to the round's parts.
template <class Sent, class Visit>
void forEachRound(const Plan& plan, const std::vector<int>& survivors,
                  std::vector<ModelBand>& bands, int width, std::size_t pixelBytes, bool compress,
                  const CostModel& model, Sent&& sent, Visit&& visit) {
  const int W = static_cast<int>(survivors.size());
  int stride = 1;
  for (int k : plan.factors) {
    if (k <= 1) {
      stride *= std::max(k, 1);
      continue;
    }
    std::vector<ModelBand> next(bands);
    std::vector<RankRound> shares(static_cast<std::size_t>(W));
    for (int w = 0; w < W; ++w) {
      const int digit = (w / stride) % k;
      auto partner = [&](int j) { return survivors[w + (j - digit) * stride]; };
      shares[w] = rankRound(
          bands[survivors[w]], k, digit,
          [&](int j) -> const ModelBand& { return bands[partner(j)]; },
          [&](int j, const Piece& p) { sent(survivors[w], partner(j), p.bytes); }, width,
          pixelBytes, compress, model);
      next[survivors[w]] = shares[w].next;
    }
    visit(k, stride, shares);
    bands = std::move(next);
    stride *= k;
  }
}

// On a torus: a round lasts exchangeLatency(k) + the busiest rank's compositing and encoding, + the
// time its messages take on the torus's links (TorusLinks); the fold likewise.
double torusSeconds(const Plan& plan, int width, int height, std::size_t pixelBytes,
                    std::vector<ModelBand> bands, bool compress, const CostModel& model) {
  const int P = static_cast<int>(bands.size());
  const double alpha = model.latency, gamma = model.compute;
  const double encode = encodeCost(model);
  double total = 0.0;
  // The fold: the back one of each of the first `fold` pairs hands its whole image forward.
  std::vector<int> survivors;
  double foldTime = 0.0;
  TorusLinks foldLinks(model);
  for (int u = 0; u < P; ++u) {
    if (u < 2 * plan.fold && u % 2 == 1) continue;
    if (u < 2 * plan.fold) {
      const Piece p = pieceOf(bands[u + 1], 0, height, width, pixelBytes, compress);
      foldTime = std::max(foldTime, alpha + p.composited * gamma + p.scanned * encode);
      foldLinks.add(u + 1, u, p.bytes);
      absorb(bands[u], p, width, height, compress);
    }
    survivors.push_back(u);
  }
  if (plan.fold > 0) total += foldTime + foldLinks.seconds();
  TorusLinks links(model);
  forEachRound(
      plan, survivors, bands, width, pixelBytes, compress, model,
      [&](int from, int to, double bytes) { links.add(from, to, bytes); },
      [&](int k, int, const std::vector<RankRound>& shares) {
        double round = 0.0;
        for (const RankRound& r : shares)
          round = std::max(round, exchangeLatency(k, model) + r.out.encode + r.composite);
        total += round + links.seconds();
        links.messages.clear();
      });
  return total;
}

// A fold front's clock after the fold: its back neighbour encodes its whole image and sends it, the
// front composites it (α for the message); 0 for the other ranks. The back's piece goes to the
// front's band.
double foldClock(const ModelBand& back, ModelBand& front, int width, int height,
                 std::size_t pixelBytes, bool compress, const CostModel& model) {
  const double encode = encodeCost(model);
  const Piece p = pieceOf(back, 0, height, width, pixelBytes, compress);
  absorb(front, p, width, height, compress);
  return p.scanned * encode + model.wireSeconds(p.bytes) + model.latency +
         p.composited * model.compute;
}

}  // namespace

double boundsModelSeconds(const Plan& plan, int width, int height, std::size_t pixelBytes,
                          std::span<const Region> active, bool compress, const CostModel& model,
                          Windows windows) {
  const int P = planRanks(plan);
  CL_CHECK_EQ(static_cast<int>(active.size()), P);
  std::vector<ModelBand> bands = startBands(active, width, height);
  // Every plan begins with the composite's set-up all-reduce.
  const double setup = allReduceLatency(P, model);
  if (!model.torus.empty())
    return setup + torusSeconds(plan, width, height, pixelBytes, std::move(bands), compress, model);
  if (plan.fold == 0 && plan.factors.size() == 1 && P > 1) {
    const std::vector<double> ends =
        oneRoundEnds(width, height, pixelBytes, bands, compress, model,
                     windows == Windows::kSimulated && windowsSlide(plan));
    return setup + *std::max_element(ends.begin(), ends.end());
  }
  // Every survivor's clock through the fold and the rounds (roundEnd).
  std::vector<int> survivors;
  std::vector<double> clock(static_cast<std::size_t>(P), 0.0);
  for (int u = 0; u < P; ++u) {
    if (u < 2 * plan.fold && u % 2 == 1) continue;
    if (u < 2 * plan.fold)
      clock[u] = foldClock(bands[u + 1], bands[u], width, height, pixelBytes, compress, model);
    survivors.push_back(u);
  }
  forEachRound(
      plan, survivors, bands, width, pixelBytes, compress, model, [](int, int, double) {},
      [&](int k, int stride, const std::vector<RankRound>& shares) {
        // The groups' latest release and ready times, a group by its members' other digits.
        const int W = static_cast<int>(shares.size());
        std::vector<double> released(static_cast<std::size_t>(W / k), 0.0), lastReady(released);
        auto groupOf = [&](int w) { return (w / (stride * k)) * stride + w % stride; };
        for (int w = 0; w < W; ++w) {
          const double ready = clock[survivors[w]] + shares[w].out.encode;
          released[groupOf(w)] = std::max(released[groupOf(w)], ready + shares[w].out.wire);
          lastReady[groupOf(w)] = std::max(lastReady[groupOf(w)], ready);
        }
        for (int w = 0; w < W; ++w)
          clock[survivors[w]] =
              roundEnd(released[groupOf(w)], lastReady[groupOf(w)], shares[w], k, model);
      });
  double end = 0.0;
  for (int s : survivors) end = std::max(end, clock[s]);
  return setup + end;
}

Plan planForActiveBounds(int ranks, const CompositeSettings& settings, int width, int height,
                         std::size_t pixelBytes, std::span<const Region> active) {
  CL_CHECK_EQ(active.size(), static_cast<std::size_t>(ranks));
  const std::size_t bytes = static_cast<std::size_t>(width) * height * pixelBytes;
  const Plan dense = planComposite(ranks, settings, bytes, height);
  if (settings.strategy != Strategy::kAuto) return dense;
  const auto cost = [&](const Plan& p) {
    return boundsModelSeconds(p, width, height, pixelBytes, active, settings.compress,
                              settings.model);
  };
  if (settings.model.torus.empty()) {
    // The candidates planByRehearsal weighs, each priced whole here: the same pick.
    const Rehearsal rehearsal = rehearsalCandidates(ranks, settings, bytes, height);
    const Windows windows = rehearsalWindows(rehearsal, width, height, active, settings.compress);
    std::vector<double> seconds;
    for (const Plan& p : rehearsal.plans)
      seconds.push_back(boundsModelSeconds(p, width, height, pixelBytes, active, settings.compress,
                                           settings.model, windows));
    return rehearsal.plans[cheapestIndex(rehearsal.plans, seconds)];
  }
  // On a torus the model prices every piece of a plan (radix-k's (k − 1)·N a round): the
  // candidates are evaluated, the dense model's pick first, while their evaluations cost at most
  // kPlanningShare of the dense model's time for the composite; past it, the dense pick stands.
  const auto evaluation = [&](const Plan& p) {
    double n = 0.0;
    for (int k : p.factors) n += static_cast<double>(std::max(k - 1, 0)) * ranks;
    return (n + static_cast<double>(p.fold)) * kTorusPieceSeconds;
  };
  const double allowed = kPlanningShare * modelSeconds(dense, bytes, settings.model, height);
  double spent = evaluation(dense);
  if (spent > allowed) return dense;
  std::vector<Plan> evaluated{dense};
  std::vector<double> seconds{cost(dense)};
  for (const Plan& p : cheapestFirst(autoCandidates(ranks), evaluation)) {
    if (p == dense) continue;
    if (spent + evaluation(p) > allowed) continue;
    spent += evaluation(p);
    evaluated.push_back(p);
    seconds.push_back(cost(p));
  }
  return evaluated[cheapestIndex(evaluated, seconds)];
}

namespace {

// A place's band and clock after the fold (afterFold): a front's has its back neighbour's piece
// and foldClock's time, every other place its own rectangle and 0.
struct Start {
  ModelBand band;
  double clock = 0.0;
};
Start afterFold(std::span<const Region> active, int u, int fold, int width, int height,
                std::size_t pixelBytes, bool compress, const CostModel& model) {
  Start s{startBand(active[u], width, height), 0.0};
  if (u < 2 * fold && u % 2 == 0) {
    const ModelBand back = startBand(active[u + 1], width, height);
    s.clock = foldClock(back, s.band, width, height, pixelBytes, compress, model);
  }
  return s;
}

// What a member tells its group in a rehearsal's round past the first: its band, and when its
// pieces are ready and when they have all left.
struct Announcement {
  std::int32_t x = 0, y = 0, width = 0, height = 0;
  double pixels = 0.0, ready = 0.0, released = 0.0;
};

}  // namespace

double boundsModelClock(const mpi::Communicator& comm, const Plan& plan, int v,
                        const std::vector<int>& rankAt, int width, int height,
                        std::size_t pixelBytes, std::span<const Region> active, bool compress,
                        const CostModel& model, int tag, Windows windows) {
  const int P = static_cast<int>(active.size());
  CL_CHECK_EQ(static_cast<int>(rankAt.size()), P);
  CL_CHECK(model.torus.empty());
  if (windows == Windows::kSimulated && windowsSlide(plan))
    return allReduceLatency(P, model) + oneRoundEnds(width, height, pixelBytes,
                                                     startBands(active, width, height), compress,
                                                     model, true)[v];
  // The fold: a front composites its back neighbour's image; the back sends it and takes no
  // further part (its clock is below its front's).
  const bool taking = !(v < 2 * plan.fold && v % 2 == 1);
  Start mine = afterFold(active, v, plan.fold, width, height, pixelBytes, compress, model);
  const int w = v < 2 * plan.fold ? v / 2 : v - plan.fold;
  const int survivors = P - plan.fold;
  // Survivor index → place in the order.
  auto placeOf = [&](int s) { return s < plan.fold ? 2 * s : s + plan.fold; };
  int stride = 1;
  bool first = true;
  for (int k : plan.factors) {
    if (k <= 1) {
      stride *= std::max(k, 1);
      continue;
    }
    const int digit = (w / stride) % k;
    RankRound r;
    double released = 0.0, lastReady = 0.0;
    if (k == survivors) {
      // One group of every survivor (direct send): its latest times by an all-reduce, which the
      // back ranks of a fold join with nothing.
      std::array<double, 2> times{0.0, 0.0};
      if (taking) {
        std::vector<ModelBand> theirs(static_cast<std::size_t>(k), mine.band);
        for (int j = 0; j < k; ++j)
          if (j != digit)
            theirs[j] = afterFold(active, placeOf(w + (j - digit) * stride), plan.fold, width,
                                  height, pixelBytes, compress, model)
                            .band;
        r = rankRound(
            mine.band, k, digit, [&](int j) -> const ModelBand& { return theirs[j]; },
            [](int, const Piece&) {}, width, pixelBytes, compress, model);
        const double ready = mine.clock + r.out.encode;
        times = {ready + r.out.wire, ready};
      }
      comm.allreduce(std::span<double>(times), mpi::ReduceOp::kMax);
      released = times[0], lastReady = times[1];
    } else if (!taking) {
      stride *= k;
      first = false;
      continue;
    } else {
      // The partners' bands and times: in the first round from the all-gathered rectangles (each
      // partner's send side priced here), later by a message each way.
      std::vector<ModelBand> theirs(static_cast<std::size_t>(k), mine.band);
      std::vector<Announcement> heard(static_cast<std::size_t>(k));
      r.out = sendSide(mine.band, k, digit, width, pixelBytes, compress, model);
      const double ready = mine.clock + r.out.encode;
      if (first) {
        for (int j = 0; j < k; ++j) {
          if (j == digit) continue;
          const Start s = afterFold(active, placeOf(w + (j - digit) * stride), plan.fold, width,
                                    height, pixelBytes, compress, model);
          theirs[j] = s.band;
          const SendSide out = sendSide(s.band, k, j, width, pixelBytes, compress, model);
          heard[j].ready = s.clock + out.encode;
          heard[j].released = heard[j].ready + out.wire;
        }
      } else {
        const Announcement said{mine.band.active.x,      mine.band.active.y, mine.band.active.width,
                                mine.band.active.height, mine.band.pixels,   ready,
                                ready + r.out.wire};
        mpi::RequestSet messages(comm);
        for (int j = 0; j < k; ++j) {
          if (j == digit) continue;
          const int partner = rankAt[placeOf(w + (j - digit) * stride)];
          messages.recv(std::as_writable_bytes(std::span(&heard[j], 1)), partner, tag);
          messages.send(std::as_bytes(std::span(&said, 1)), partner, tag);
        }
        messages.waitAll();
        for (int j = 0; j < k; ++j)
          if (j != digit)
            theirs[j].active = {heard[j].x, heard[j].y, heard[j].width, heard[j].height},
            theirs[j].pixels = heard[j].pixels;
      }
      // What this rank receives and composites, now that it knows its partners' bands.
      receiveSide(
          r, mine.band, k, digit, [&](int j) -> const ModelBand& { return theirs[j]; }, width,
          pixelBytes, compress, model);
      released = ready + r.out.wire, lastReady = ready;
      for (int j = 0; j < k; ++j)
        if (j != digit)
          released = std::max(released, heard[j].released),
          lastReady = std::max(lastReady, heard[j].ready);
    }
    if (taking) {
      mine.clock = roundEnd(released, lastReady, r, k, model);
      mine.band = r.next;
    }
    stride *= k;
    first = false;
  }
  return taking ? allReduceLatency(P, model) + mine.clock : 0.0;
}

Rehearsal rehearsalCandidates(int ranks, const CompositeSettings& settings, std::size_t bytes,
                              int rows) {
  const Plan dense = planComposite(ranks, settings, bytes, rows);
  if (settings.strategy != Strategy::kAuto || ranks == 1) return {{dense}, 0.0};
  // A rank's share of a candidate: two pieces priced per partner a round; in the first round the
  // partners' send sides too ((k − 1)² pieces), or, where the round is one group of every rank,
  // an all-reduce; a message each way per partner in the rounds past the first. The candidates
  // are rehearsed, the dense pick first, while that and the all-reduce of their clocks cost at
  // most kPlanningShare of the dense model's time for the composite.
  const double reduce = 2.0 * allReduceLatency(ranks, settings.model);
  const auto cost = [&](const Plan& p) {
    double pieces = static_cast<double>(p.fold > 0), messages = 0.0, reductions = 0.0;
    bool first = true;
    for (int k : p.factors) {
      if (k <= 1) continue;
      pieces += 2.0 * (k - 1);
      if (k == ranks - p.fold)
        reductions += reduce;
      else if (first)
        pieces += static_cast<double>(k - 1) * (k - 1);
      else
        messages += 2.0 * (k - 1);
      first = false;
    }
    return pieces * kPieceSeconds + messages * settings.model.latency + reductions;
  };
  const double allowed = kPlanningShare * modelSeconds(dense, bytes, settings.model, rows);
  Rehearsal r{{dense}, 0.0};
  double spent = cost(dense) + reduce;
  for (const Plan& p : cheapestFirst(autoCandidates(ranks), cost))
    if (!(p == dense) && spent + cost(p) <= allowed) {
      r.plans.push_back(p);
      spent += cost(p);
    }
  r.left = allowed - spent;
  return r;
}

Windows rehearsalWindows(const Rehearsal& rehearsal, int width, int height,
                         std::span<const Region> active, bool compress) {
  const int P = static_cast<int>(active.size());
  if (std::none_of(rehearsal.plans.begin(), rehearsal.plans.end(), windowsSlide))
    return Windows::kBytesAlone;
  // The pieces that are not empty: every one raw, else the bands each rectangle's rows reach.
  double flows = static_cast<double>(P) * (P - 1);
  if (compress) {
    flows = 0.0;
    for (const ModelBand& b : startBands(active, width, height)) {
      const auto [j0, j1] = bandsReached(b.active, P, height, compress);
      flows += j1 - j0;
    }
  }
  return windowedExchangeSeconds(P, flows) <= rehearsal.left ? Windows::kSimulated
                                                             : Windows::kBytesAlone;
}

Plan planByRehearsal(const mpi::Communicator& comm, const CompositeSettings& settings, int v,
                     const std::vector<int>& rankAt, int width, int height, std::size_t pixelBytes,
                     std::span<const Region> active, int tag) {
  CL_CHECK(settings.model.torus.empty());
  const std::size_t bytes = static_cast<std::size_t>(width) * height * pixelBytes;
  const Rehearsal rehearsal = rehearsalCandidates(comm.size(), settings, bytes, height);
  const std::vector<Plan>& candidates = rehearsal.plans;
  if (candidates.size() == 1) return candidates.front();
  std::vector<double> ends;
  const Windows windows = rehearsalWindows(rehearsal, width, height, active, settings.compress);
  for (const Plan& p : candidates)
    ends.push_back(boundsModelClock(comm, p, v, rankAt, width, height, pixelBytes, active,
                                    settings.compress, settings.model, tag, windows));
  comm.allreduce(std::span<double>(ends), mpi::ReduceOp::kMax);
  return candidates[cheapestIndex(candidates, ends)];
}

}  // namespace cl::compositor
