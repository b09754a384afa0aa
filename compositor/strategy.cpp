#include "compositor/strategy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <numeric>
#include <sstream>
#include <tuple>

#include "compositor/bounds_cost.hpp"
#include "compositor/exchange_window.hpp"
#include "compositor/fat_tree.hpp"
#include "compositor/gather.hpp"
#include "compositor/run_length.hpp"
#include "compositor/tags.hpp"
#include "compositor/torus_cost.hpp"
#include "compositor/transport.hpp"
#include "core/check.hpp"
#include "mpi/clock.hpp"
#include "mpi/simulation.hpp"

namespace cl::compositor {

namespace {

std::vector<int> smallFactors(int n) {
  std::vector<int> primes;
  for (int p = 2; p * p <= n; ++p)
    while (n % p == 0) primes.push_back(p), n /= p;
  if (n > 1) primes.push_back(n);
  // Combine primes greedily into factors of at most 8, largest first.
  std::sort(primes.rbegin(), primes.rend());
  std::vector<int> out;
  for (int p : primes) {
    auto fit = std::find_if(out.begin(), out.end(), [&](int f) { return f * p <= 8; });
    if (fit != out.end())
      *fit *= p;
    else
      out.push_back(p);
  }
  if (out.empty()) out.push_back(1);
  return out;
}

}  // namespace

std::pair<int, int> partRows(int y0, int y1, int k, int j) {
  const long n = y1 - y0;
  return {y0 + static_cast<int>(n * j / k), y0 + static_cast<int>(n * (j + 1) / k)};
}

std::string describe(const Plan& p) {
  std::ostringstream s;
  s << kStrategies.name(p.strategy);
  if (p.fold > 0) s << " fold " << p.fold << " +";
  s << ' ';
  for (std::size_t i = 0; i < p.factors.size(); ++i) s << (i ? "x" : "") << p.factors[i];
  return s.str();
}

int planRanks(const Plan& plan) {
  int product = 1;
  for (int k : plan.factors) product *= std::max(k, 1);
  return plan.fold + product;
}

namespace {

// A dense direct send (one round past one window) on a fat tree through its windows: every rank's
// part of the rows from every other, composited once it is in.
double windowedDenseSeconds(int ranks, std::size_t bytes, const CostModel& model, int rows) {
  const double b = static_cast<double>(bytes);
  std::vector<double> part(static_cast<std::size_t>(ranks), b / ranks);
  if (rows > 0)
    for (int j = 0; j < ranks; ++j) {
      const auto [r0, r1] = partRows(0, rows, ranks, j);
      part[j] = b / rows * (r1 - r0);
    }
  const std::vector<double> end = windowedExchange(
      std::vector<double>(part.size(), 0.0), [&](int, int j) { return part[j]; }, model);
  double t = 0.0;
  for (int j = 0; j < ranks; ++j) t = std::max(t, end[j] + (ranks - 1) * part[j] * model.compute);
  return allReduceLatency(ranks, model) + t;
}

}  // namespace

bool windowsSlide(const Plan& plan) {
  return plan.fold == 0 && plan.factors.size() == 1 &&
         plan.factors[0] - 1 > static_cast<int>(Transport::kExchangeWindow);
}

double modelSeconds(const Plan& plan, std::size_t bytes, const CostModel& model, int rows,
                    Windows windows) {
  const int ranks = planRanks(plan);
  if (!model.torus.empty()) return torusModelSeconds(plan, ranks, bytes, model);
  if (!model.fatTree.empty() && windows == Windows::kSimulated && windowsSlide(plan))
    return windowedDenseSeconds(ranks, bytes, model, rows);
  const double alpha = model.latency, gamma = model.compute;
  double t = allReduceLatency(ranks, model), b = static_cast<double>(bytes);
  const double rowBytes = rows > 0 ? b / rows : 0.0;
  long band = rows;  // the rows of the largest band, on the slowest rank's path
  if (plan.fold > 0) t += alpha + model.wireSeconds(b) + b * gamma;
  for (int k : plan.factors) {
    if (k <= 1) continue;
    double piece = b / k;
    if (rows > 0) {
      band = (band + k - 1) / k;
      piece = static_cast<double>(band) * rowBytes;
    }
    t += (k - 1) * (model.wireSeconds(piece) + piece * gamma) + exchangeLatency(k, model);
    b = piece;
  }
  return t;
}

double exchangeLatency(int k, const CostModel& model) {
  const auto window = static_cast<int>(Transport::kExchangeWindow);
  const int partners = std::max(k - 1, 0);
  if (partners <= window) return partners * model.latency;
  return ((partners + window - 1) / window) * model.latency;
}

double allReduceLatency(int ranks, const CostModel& model) {
  return std::ceil(std::log2(std::max(ranks, 1))) * model.latency;
}

namespace {

Plan binarySwapPlan(int ranks) {
  int pow2 = 1;
  while (pow2 * 2 <= ranks) pow2 *= 2;
  Plan p{Strategy::kBinarySwap, ranks - pow2, {}};
  for (int n = pow2; n > 1; n /= 2) p.factors.push_back(2);
  if (p.factors.empty()) p.factors.push_back(1);
  return p;
}

}  // namespace

std::vector<Plan> autoCandidates(int ranks) {
  CL_CHECK_GE(ranks, 1);
  // Radix-k with factors of at most 8, and with factors of 4 (groups of four ranks: a node of
  // four cores composites its round over its loopback).
  std::vector<int> fours;
  int rest = ranks;
  while (rest % 4 == 0 && rest > 1) fours.push_back(4), rest /= 4;
  for (int f : smallFactors(rest))
    if (f > 1) fours.push_back(f);
  if (fours.empty()) fours.push_back(1);
  return {binarySwapPlan(ranks), Plan{Strategy::kDirectSend, 0, {ranks}},
          Plan{Strategy::kRadixK, 0, smallFactors(ranks)}, Plan{Strategy::kRadixK, 0, fours}};
}

Plan planComposite(int ranks, const CompositeSettings& settings, std::size_t bytes, int rows) {
  CL_CHECK_GE(ranks, 1);
  if (!settings.model.torus.empty()) {
    double nodes = 1.0;
    for (int n : settings.model.torus) nodes *= n;
    if (nodes * settings.model.ranksPerNode < ranks)
      throw InputError("compositor.torus: " + std::to_string(static_cast<long long>(nodes)) +
                       " nodes × " + std::to_string(settings.model.ranksPerNode) +
                       " ranks a node (compositor.ranks_per_node) hold fewer than the " +
                       std::to_string(ranks) + " ranks");
  }
  if (!settings.model.fatTree.empty()) {
    if (settings.model.fatTree.size() > static_cast<std::size_t>(kMaxFatTreeLevels))
      throw InputError("compositor.fat_tree: at most " + std::to_string(kMaxFatTreeLevels) +
                       " levels");
    const long hosts = fatTreeHosts(settings.model.fatTree);
    if (hosts < ranks)
      throw InputError("compositor.fat_tree: " + std::to_string(hosts) +
                       " hosts hold fewer than the " + std::to_string(ranks) + " ranks");
  }
  auto radixK = [&] {
    Plan p{Strategy::kRadixK, 0,
           settings.radixFactors.empty() ? smallFactors(ranks) : settings.radixFactors};
    const long product =
        std::accumulate(p.factors.begin(), p.factors.end(), 1L, std::multiplies<>());
    for (int k : p.factors)
      if (k < 1) throw InputError("compositor.radix_factors: factors must be ≥ 1");
    if (product != ranks)
      throw InputError("compositor.radix_factors: the factors multiply to " +
                       std::to_string(product) + ", not the rank count " + std::to_string(ranks));
    return p;
  };
  switch (settings.strategy) {
    case Strategy::kDirectSend:
      return Plan{Strategy::kDirectSend, 0, {ranks}};
    case Strategy::kBinarySwap:
      return binarySwapPlan(ranks);
    case Strategy::kRadixK:
      return radixK();
    case Strategy::kAuto:
      break;
  }
  const std::vector<Plan> candidates = autoCandidates(ranks);
  std::vector<double> seconds;
  for (const Plan& p : candidates)
    seconds.push_back(modelSeconds(p, bytes, settings.model, rows, Windows::kBytesAlone));
  // On a fat tree, direct send by its windows where their simulation (every message a flow) fits
  // the planning's share of the cheapest plan's time.
  const double cheapest = *std::min_element(seconds.begin(), seconds.end());
  if (!settings.model.fatTree.empty() &&
      windowedExchangeSeconds(ranks, static_cast<double>(ranks) * (ranks - 1)) <=
          kPlanningShare * cheapest)
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (windowsSlide(candidates[i]))
        seconds[i] = modelSeconds(candidates[i], bytes, settings.model, rows);
  return candidates[cheapestIndex(candidates, seconds)];
}

int messagesPerRank(const Plan& plan) {
  int n = plan.fold > 0 ? 1 : 0;
  for (int k : plan.factors) n += std::max(k - 1, 0);
  return n;
}

std::size_t cheapestIndex(const std::vector<Plan>& plans, const std::vector<double>& seconds) {
  CL_CHECK(!plans.empty());
  CL_CHECK_EQ(plans.size(), seconds.size());
  const double least = *std::min_element(seconds.begin(), seconds.end());
  std::size_t best = plans.size();
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (seconds[i] > least * (1.0 + kModelResolution)) continue;
    if (best == plans.size() || messagesPerRank(plans[i]) < messagesPerRank(plans[best])) best = i;
  }
  return best;
}

namespace {

// Over and sum round at every operation, and the strategies apply them in other groupings than a
// serial fold: on half channels those roundings would add up to several steps of half. Such
// fragments are composited in float and rounded to half once at the end, so the result is the
// exact composite within one rounding step. Depth only selects and stays in the given layout.
bool accumulatesInFloat(Operator op, const PixelLayout& layout) {
  if (op == Operator::kDepthNearest) return false;
  return std::any_of(layout.channels().begin(), layout.channels().end(),
                     [](const Channel& c) { return c.type == ChannelType::kFloat16; });
}

PixelLayout floatLayout(const PixelLayout& layout) {
  std::vector<std::string> names;
  for (const Channel& c : layout.channels()) names.push_back(c.name);
  return PixelLayout::floats(names);
}

Composited compositeInLayout(const mpi::Communicator& comm, Fragment mine, Operator op,
                             const std::vector<int>& order, const CompositeSettings& settings);

}  // namespace

Composited composite(const mpi::Communicator& comm, Fragment mine, Operator op,
                     const std::vector<int>& order, const CompositeSettings& settings) {
  if (!accumulatesInFloat(op, mine.layout()))
    return compositeInLayout(comm, std::move(mine), op, order, settings);
  const double start = mpi::seconds();
  const PixelLayout given = mine.layout();
  Fragment wide = converted(mine, floatLayout(given));
  mine = Fragment();  // its memory free before compositing (room in the node's shared memory)
  Composited out = compositeInLayout(comm, std::move(wide), op, order, settings);
  out.pixels = converted(out.pixels, given);
  out.stats.milliseconds = (mpi::seconds() - start) * 1e3;
  return out;
}

namespace {

// What every round of one composite shares.
struct Rounds {
  Operator op;
  const PixelLayout& layout;
  int width, height;
  std::size_t rowBytes;
  Transport& transport;
  std::uint64_t bytesRead = 0;  // composited straight from node partners' memory
  std::uint64_t bytesReceived = 0;
  double exchangeSeconds = 0.0;
  std::string kernel;  // what a simulation samples the pixel loop by (mpi/simulation.hpp)
};

// Transport::exchange, its time and the bytes it took in counted.
std::vector<ReceivedPiece> exchange(Rounds& c, const Band& band, const std::vector<int>& partners,
                                    const std::vector<std::pair<int, int>>& sendRows,
                                    std::size_t receiveBytes, int tag, int self = -1) {
  const double start = mpi::seconds();
  std::vector<ReceivedPiece> got =
      c.transport.exchange(band, partners, sendRows, receiveBytes, tag, self);
  c.exchangeSeconds += mpi::seconds() - start;
  for (const ReceivedPiece& p : got) c.bytesReceived += p.bytes.size();
  return got;
}

bool allWithHeader(const std::vector<ReceivedPiece>& pieces) {
  return std::all_of(pieces.begin(), pieces.end(),
                     [](const ReceivedPiece& p) { return p.withHeader; });
}

// Composites `count` raw pixels of `src` behind or in front of `acc`. A simulation that
// approximates charges this from the kernel's measured cost instead (mpi/simulation.hpp): its
// calibration runs the same kernel on fresh fragments of its own, with random depths.
void compositeRaw(const Rounds& c, bool inFront, std::byte* acc, const std::byte* src,
                  std::size_t count) {
  const Operator op = c.op;
  const PixelLayout& layout = c.layout;
  auto kernel = [op, &layout, inFront](std::byte* a, const std::byte* s, std::size_t n) {
    if (inFront)
      compositeInFront(op, layout, a, s, n);
    else
      compositeBehind(op, layout, a, s, n);
  };
  auto prepare = [kernel, &layout](std::size_t n) -> std::function<void()> {
    auto a = std::make_shared<Fragment>(static_cast<int>(n), 1, layout);
    auto b = std::make_shared<Fragment>(static_cast<int>(n), 1, layout);
    if (layout.depth() >= 0)
      for (std::size_t i = 0; i < n; ++i) {
        const auto x = static_cast<int>(i);
        a->set(x, 0, layout.depth(), 1.0f + static_cast<float>((i * 2654435761u) % 1000));
        b->set(x, 0, layout.depth(), 1.0f + static_cast<float>((i * 40503u + 7) % 1000));
      }
    return [kernel, a, b, n] { kernel(a->bytes().data(), b->bytes().data(), n); };
  };
  // The compositing loop is the hot path: no std::function or name built outside a simulation.
  if (!mpi::approximating()) {
    kernel(acc, src, count);
    return;
  }
  mpi::chargeCompute(c.kernel + (inFront ? "front" : "behind"), count, prepare);
}

// Folds `bytes` (of `piece`), frame rows [r0, r1), behind or in front of `acc` (the same rows).
// A raw piece is composited only inside its active rectangle: outside it the piece is the
// identity, as the encoded form skips it.
void foldPiece(Rounds& c, bool inFront, std::byte* acc, int r0, int r1,
               std::span<const std::byte> bytes, const ReceivedPiece& piece) {
  const std::size_t pixels = static_cast<std::size_t>(r1 - r0) * c.width;
  if (!piece.raw && mpi::approximating()) {
    // Charged as the raw kernel over the piece's active pixels (its run table is in the buffer's
    // private part; the pixels, in shared memory, are not read).
    compositeRaw(c, inFront, acc, acc, activePixels(c.layout, bytes, pixels));
    return;
  }
  if (!piece.raw) {
    if (inFront)
      compositeEncodedInFront(c.op, c.layout, acc, pixels, bytes);
    else
      compositeEncodedBehind(c.op, c.layout, acc, pixels, bytes);
    return;
  }
  const Region& a = piece.active;
  const int top = std::max(r0, a.y), bottom = std::min(r1, a.y + a.height);
  if (a.empty() || bottom <= top) return;
  auto apply = [&](std::size_t at, std::size_t count) {
    if (piece.inPlace) c.bytesRead += count * c.layout.pixelBytes();
    compositeRaw(c, inFront, acc + at, bytes.data() + at, count);
  };
  if (a.x == 0 && a.width == c.width) {
    apply(static_cast<std::size_t>(top - r0) * c.rowBytes,
          static_cast<std::size_t>(bottom - top) * c.width);
    return;
  }
  for (int y = top; y < bottom; ++y)
    apply(static_cast<std::size_t>(y - r0) * c.rowBytes +
              static_cast<std::size_t>(a.x) * c.layout.pixelBytes(),
          static_cast<std::size_t>(a.width));
}

// A simulation that approximates: the active pixels of frame rows [r0, r1) after a round — the
// band's own there and every piece's (its run table; a raw piece without one: its active
// rectangle; a piece without a header: all of it) — in the rows' own coordinates.
ActiveMask maskAfter(const Rounds& c, const Band& band, int r0, int r1,
                     const std::vector<ReceivedPiece>& got) {
  const std::size_t pixels = static_cast<std::size_t>(r1 - r0) * c.width;
  std::vector<std::pair<ActiveMask, std::size_t>> parts;
  parts.emplace_back(band.mask.slice(static_cast<std::size_t>(r0 - band.y0) * c.width, pixels), 0);
  for (const ReceivedPiece& p : got) {
    if (!p.raw || p.runTable) {
      parts.emplace_back(ActiveMask::ofRunTable(p.bytes, pixels), 0);
      continue;
    }
    Region a = p.withHeader ? p.active.intersected({0, r0, c.width, r1 - r0})
                            : Region{0, r0, c.width, r1 - r0};
    a.y -= r0;
    parts.emplace_back(ActiveMask::ofRegion(a, c.width), 0);
  }
  return ActiveMask::united(parts);
}

// The fold before the rounds: of each pair (2i, 2i+1) with 2i+1 < 2·fold, the back one hands its
// whole image forward. `v`: this rank's place in the front-to-back order. Returns whether this
// rank takes part in the rounds (and sets `w`, its index among those that do).
bool foldRound(Rounds& c, Band& band, const Plan& plan, const std::vector<int>& rankAt, int v,
               int tag, int& w) {
  w = v;
  if (plan.fold == 0) return true;
  if (v >= 2 * plan.fold) {
    w = v - plan.fold;
    return true;
  }
  if (v % 2 == 1) {
    const auto sent = exchange(c, band, {rankAt[v - 1]}, {{0, c.height}}, 0, tag);
    c.transport.doneReading({rankAt[v - 1]}, sent, tag);
    return false;
  }
  const auto got = exchange(c, band, {rankAt[v + 1]}, {{0, 0}},
                            static_cast<std::size_t>(c.height) * c.rowBytes, tag);
  foldPiece(c, false, band.data, 0, c.height, got[0].bytes, got[0]);
  c.transport.doneReading({rankAt[v + 1]}, got, tag);
  if (mpi::approximating()) band.mask = maskAfter(c, band, 0, c.height, got);
  band.active =
      allWithHeader(got) ? band.active.joined(got[0].active) : Region{0, 0, c.width, c.height};
  w = v / 2;
  return true;
}

// One radix round: this rank (digit `digit` of a group of k) sends the group's other parts of its
// band to `partners` and composites its own part of all k contributions, in front-to-back (digit)
// order, into storage that can be reused: its own band (in place) when it is in front, else the
// front piece.
void radixRound(Rounds& c, Band& band, int k, int digit, const std::vector<int>& partners,
                int tag) {
  std::vector<std::pair<int, int>> sendRows;
  for (int j = 0; j < k; ++j)
    if (j != digit) sendRows.push_back(partRows(band.y0, band.y1, k, j));
  // (Plain ints, not a structured binding: the lambdas below capture them.)
  const std::pair<int, int> myPart = partRows(band.y0, band.y1, k, digit);
  const int m0 = myPart.first, m1 = myPart.second;
  const std::vector<ReceivedPiece> got = exchange(
      c, band, partners, sendRows, static_cast<std::size_t>(m1 - m0) * c.rowBytes, tag, digit);
  ActiveMask mask;  // read before the pieces' storage is reused
  if (mpi::approximating()) mask = maskAfter(c, band, m0, m1, got);
  std::byte* myRows = band.data + static_cast<std::size_t>(m0 - band.y0) * c.rowBytes;
  Band next{m0, m1, {0, m0, c.width, m1 - m0}, {}, nullptr};
  std::byte* acc = nullptr;
  int at = digit;  // the contribution whose storage holds the result
  // (A band in shared memory stays there: partners may read it in place next round.)
  if (digit == 0 || !got[0].raw || got[0].inPlace || c.transport.shareable()) {
    acc = myRows;  // in place, inside the band's storage
    next.own = std::move(band.own);
  } else {
    // The front piece came raw: fold into it as received (no copy of mine).
    at = 0;
    next.own = c.transport.takeReceived(0);
    acc = next.own.data();
  }
  // got[] holds the contributions of every digit but mine, in digit order.
  auto index = [&](int j) { return static_cast<std::size_t>(j < digit ? j : j - 1); };
  // Behind the result's own piece, in order; then in front of it, nearest last — rows [b0, b1)
  // of every contribution at a time.
  auto foldRows = [&](int b0, int b1) {
    const std::size_t skip = static_cast<std::size_t>(b0 - m0) * c.rowBytes;
    const std::size_t count = static_cast<std::size_t>(b1 - b0) * c.width;
    for (int j = at + 1; j < k; ++j) {
      if (j == digit)
        compositeRaw(c, false, acc + skip, myRows + skip, count);
      else
        foldPiece(c, false, acc + skip, b0, b1, got[index(j)].bytes.subspan(skip), got[index(j)]);
    }
    for (int j = at - 1; j >= 0; --j) {
      if (j == digit)
        compositeRaw(c, true, acc + skip, myRows + skip, count);
      else
        foldPiece(c, true, acc + skip, b0, b1, got[index(j)].bytes.subspan(skip), got[index(j)]);
    }
  };
  // With three or more contributions of raw rows, in blocks of about 256 KB that stay in cache
  // from one contribution to the next (the result is read and written once per block, not once
  // per contribution); encoded pieces are folded whole.
  const bool allRaw =
      std::all_of(got.begin(), got.end(), [](const ReceivedPiece& p) { return p.raw; });
  const int blockRows = k > 2 && allRaw
                            ? std::max(1, static_cast<int>((std::size_t{256} << 10) /
                                                           std::max<std::size_t>(c.rowBytes, 1)))
                            : std::max(m1 - m0, 1);
  for (int b0 = m0; b0 < m1; b0 += blockRows) foldRows(b0, std::min(m1, b0 + blockRows));
  c.transport.doneReading(partners, got, tag);
  // The band's active rectangle: the bounding box of every contribution's.
  Region box = activeIn(band, m0, m1);
  if (!box.empty()) box.y += m0;
  for (const ReceivedPiece& p : got) box = box.joined(p.active);
  next.active = allWithHeader(got) ? box : Region{0, m0, c.width, m1 - m0};
  next.data = acc;
  next.mask = std::move(mask);
  band = std::move(next);
}

// Position in the front-to-back order → rank (`order` checked to be a permutation).
std::vector<int> ranksInOrder(const std::vector<int>& order, int P) {
  std::vector<int> rankAt(P);
  std::iota(rankAt.begin(), rankAt.end(), 0);
  if (order.empty()) return rankAt;
  CL_CHECK_EQ(static_cast<int>(order.size()), P);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < P; ++i) CL_CHECK_EQ(sorted[i], i);
  return order;
}

namespace {

// The plan: kAuto's by the dense model where every rank's image is dense (`anySparse` false: the
// caller's set-up all-reduce asked), else by the model that follows every rank's active
// rectangle (an all-gather of them, 16 bytes a rank, taken in the composite's front-to-back
// order) — on a crossbar rehearsed by every rank for its own pieces, on a torus (link sharing
// needs every message) evaluated whole by each.
Plan planFor(const mpi::Communicator& comm, const CompositeSettings& settings, int W, int H,
             std::size_t pixelBytes, const Region& active, bool anySparse,
             const std::vector<int>& rankAt, int v) {
  const int P = comm.size();
  const Region full{0, 0, W, H};
  if (settings.strategy != Strategy::kAuto || P == 1 || !anySparse)
    return planComposite(P, settings, full.area() * pixelBytes, H);
  // The all-gathered boxes go once they are in order (under SMPI every rank's copy is one
  // process's memory: 16 B × N² at once while the ranks plan).
  const std::vector<Region> inOrder = [&] {
    const std::array<std::int32_t, 4> mineBox = {active.x, active.y, active.width, active.height};
    const std::vector<std::int32_t> boxes = comm.allgather(std::span<const std::int32_t>(mineBox));
    std::vector<Region> ordered(static_cast<std::size_t>(P));
    for (int u = 0; u < P; ++u) {
      const std::int32_t* b = &boxes[4 * static_cast<std::size_t>(rankAt[u])];
      ordered[u] = {b[0], b[1], b[2], b[3]};
    }
    return ordered;
  }();
  if (settings.model.torus.empty())
    return planByRehearsal(comm, settings, v, rankAt, W, H, pixelBytes, inOrder, tags::kRehearsal);
  return planForActiveBounds(P, settings, W, H, pixelBytes, inOrder);
}

}  // namespace

Composited compositeInLayout(const mpi::Communicator& given, Fragment mine, Operator op,
                             const std::vector<int>& order, const CompositeSettings& settings) {
  const mpi::Communicator& comm = given.isolated();
  const double start = mpi::seconds();
  const std::uint64_t sentBefore = comm.bytesSent();
  const PixelLayout layout = mine.layout();  // a copy: mine gives up its storage below
  checkLayoutFor(op, layout);
  const int P = comm.size(), W = mine.width(), H = mine.height();
  const std::vector<int> rankAt = ranksInOrder(order, P);
  const int v =
      static_cast<int>(std::find(rankAt.begin(), rankAt.end(), comm.rank()) - rankAt.begin());
  const std::size_t rowBytes = static_cast<std::size_t>(W) * layout.pixelBytes();

  // The band works in mine's storage from the start: no copy, and the empty parts stay untouched.
  const Region mineActive = mine.activeBounds();
  Band band{0, H, mineActive, {}, nullptr};
  std::size_t offset = 0;
  std::tie(band.own, offset) = std::move(mine).takeStorage();
  band.data = band.own.data() + offset;
  // A simulation that approximates takes the whole active rectangle as active (its pixels hold
  // nothing to tell otherwise).
  if (mpi::approximating()) band.mask = ActiveMask::ofRegion(mineActive, W);
  // One all-reduce of two ints sets up both: whether some rank's image is not dense (auto then
  // plans by the active rectangles) and whether some rank's band is in shared memory.
  const bool dense =
      mineActive.x == 0 && mineActive.y == 0 && mineActive.width == W && mineActive.height == H;
  const bool shareable = Transport::shareable(comm, band, rowBytes);
  std::array<std::int32_t, 2> any = {dense ? 0 : 1, shareable ? 1 : 0};
  comm.allreduce(std::span<std::int32_t>(any), mpi::ReduceOp::kMax);
  const Plan plan =
      planFor(comm, settings, W, H, layout.pixelBytes(), mineActive, any[0] != 0, rankAt, v);
  Transport transport(comm, layout, W, H, band, settings.compress, shareable, any[1] != 0);
  Rounds rounds{op, layout, W, H, rowBytes, transport};
  rounds.kernel = operatorName(op) + ":" + std::to_string(layout.pixelBytes()) + ":";

  int tag = tags::kRoundBase;
  int w = v;  // index among the ranks that take part in the rounds
  const bool active = foldRound(rounds, band, plan, rankAt, v, tag, w);
  if (plan.fold > 0) tag += 2;
  // Round index → rank for the survivors: the fold's fronts (even places below 2·fold), then
  // every place past the fold (no table of N: at 32 768 simulated ranks, 4 GB).
  auto rankOfW = [&](int i) { return rankAt[i < plan.fold ? 2 * i : i + plan.fold]; };
  int stride = 1;
  for (int k : plan.factors) {
    if (active && k > 1) {
      const int digit = (w / stride) % k;
      std::vector<int> partners;
      for (int j = 0; j < k; ++j)
        if (j != digit) partners.push_back(rankOfW(w + (j - digit) * stride));
      radixRound(rounds, band, k, digit, partners, tag);
    }
    stride *= k;
    tag += 2;
  }

  // Nobody reads this rank's memory past here.
  transport.finish();
  Composited out;
  if (active) {
    const int rows = band.y1 - band.y0;
    out.owned = {0, band.y0, W, rows};
    // The band may sit inside older storage: keep it there and say where.
    const auto at = static_cast<std::size_t>(band.data - band.own.data());
    out.pixels = Fragment(W, rows, layout, std::move(band.own), at);
  } else {
    out.owned = {0, 0, W, 0};
    out.pixels = Fragment(W, 0, layout);
  }
  out.stats.plan = describe(plan);
  out.stats.bytesSent = comm.bytesSent() - sentBefore;
  out.stats.bytesReadInPlace = rounds.bytesRead;
  out.stats.bytesReceived = rounds.bytesReceived;
  out.stats.exchangeMilliseconds = rounds.exchangeSeconds * 1e3;
  out.stats.milliseconds = (mpi::seconds() - start) * 1e3;
  return out;
}

}  // namespace

Fragment gatherComposite(const mpi::Communicator& comm, const Composited& part, int width,
                         int height, int root) {
  const PixelLayout& layout = part.pixels.layout();
  Fragment frame = comm.rank() == root ? Fragment(width, height, layout) : Fragment();
  gatherRows(comm, part.pixels.bytes().data(), part.owned, layout.pixelBytes(),
             comm.rank() == root ? frame.bytes().data() : nullptr, width, height, root);
  return frame;
}

}  // namespace cl::compositor
