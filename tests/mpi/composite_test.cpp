// Sort-last compositing in the manner of IceT's tests: every strategy × operator × image size ×
// compression × case gives the serial composite of the same fragments — exactly for every operator
// on values that floats and halves represent exactly, and on arbitrary values exactly for depth,
// within one rounding step of half for over and sum in half (composited in float, rounded once),
// and within the forward error bound of float for over and sum in float.
// Each rank can generate every rank's fragment (seeded), so it checks its owned band against the
// serial composite itself, and the root checks the gathered frame.
#include <gtest/gtest.h>

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include "compositor/bounds_cost.hpp"
#include "compositor/frame_memory.hpp"
#include "compositor/operators.hpp"
#include "compositor/strategy.hpp"
#include "core/errors.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl::compositor {
namespace {

// kSparseRuns: a quarter of the pixels active in runs of 5, where the encoding pays and is sent
// (the random and alternating cases cost more encoded than raw and go raw when compressed).
enum class Case { kRandom, kEmptyRanks, kAllBackground, kAlternating, kArbitrary, kSparseRuns };
const char* caseName(Case c) {
  switch (c) {
    case Case::kRandom:
      return "random";
    case Case::kEmptyRanks:
      return "empty-ranks";
    case Case::kAllBackground:
      return "all-background";
    case Case::kAlternating:
      return "alternating";
    case Case::kArbitrary:
      return "arbitrary";
    case Case::kSparseRuns:
      return "sparse-runs";
  }
  return "?";
}

PixelLayout layoutFor(Operator op, bool half) {
  const ChannelType c = half ? ChannelType::kFloat16 : ChannelType::kFloat32;
  switch (op) {
    case Operator::kOver:
      return PixelLayout({{"R", c}, {"G", c}, {"B", c}, {"A", c}});
    case Operator::kDepthNearest:
      return PixelLayout({{"R", c},
                          {"G", c},
                          {"B", c},
                          {"A", c},
                          {"Z", ChannelType::kFloat32},
                          {"normal.X", ChannelType::kFloat32}});
    case Operator::kSum:
      return PixelLayout({{"R", c}, {"G", c}, {"B", c}, {"A", c}, {"n", ChannelType::kFloat32}});
  }
  return {};
}

// Rank `r`'s fragment for a case; every value is a small dyadic number except in kArbitrary, where
// values are uniform reals (premultiplied colour ≤ alpha for over) and depths rarely tie.
Fragment makeFragment(Operator op, bool half, Case kase, int r, int w, int h, unsigned seed) {
  Fragment f(w, h, layoutFor(op, half));
  if (kase == Case::kAllBackground || (kase == Case::kEmptyRanks && r % 2 == 1)) return f;
  std::mt19937 rng(seed * 7919u + static_cast<unsigned>(r) * 104729u);
  std::uniform_int_distribution<int> q(0, 4), d(1, 40), on(0, 3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const PixelLayout& L = f.layout();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool active = kase == Case::kAlternating  ? (x + y) % 2 == 0
                          : kase == Case::kSparseRuns ? (x / 5 + y + r) % 4 == 0
                                                      : on(rng) != 0;
      if (!active) continue;
      std::byte* p = f.pixel(x, y);
      if (kase == Case::kArbitrary) {
        const float a = u(rng);
        for (int c = 0; c < 4; ++c)
          L.set(p, c, op == Operator::kOver && c < 3 ? a * u(rng) : u(rng));
        if (op == Operator::kOver) L.set(p, 3, a);
        if (op == Operator::kDepthNearest) {
          L.set(p, L.depth(), 1.0f + 100.0f * u(rng));
          L.set(p, 5, static_cast<float>(r));
        }
        if (op == Operator::kSum) L.set(p, 4, u(rng));
        continue;
      }
      const float a = 0.25f * q(rng);
      switch (op) {
        case Operator::kOver:
          for (int c = 0; c < 3; ++c) L.set(p, c, a * 0.25f * q(rng));
          L.set(p, 3, a);
          if (a == 0.0f && L.get(p, 0) == 0.0f) L.set(p, 0, 0.25f);  // active: not the identity
          break;
        case Operator::kDepthNearest:
          for (int c = 0; c < 4; ++c) L.set(p, c, 0.25f * q(rng));
          L.set(p, L.depth(), static_cast<float>(d(rng)));  // ties are frequent on purpose
          L.set(p, 5, static_cast<float>(r));
          break;
        case Operator::kSum:
          for (int c = 0; c < 5; ++c) L.set(p, c, 0.25f * (1 + q(rng)));
          break;
      }
    }
  // Every other case states its active bounds (the tight rectangle), as a renderer would; the
  // compositor must then give the same result without reading outside them.
  if (seed % 2 == 1) {
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (std::memcmp(f.pixel(x, y), L.identity().data(), L.pixelBytes()) != 0)
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    f.setActiveBounds(x1 < 0 ? Region{} : Region{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
  }
  return f;
}

struct Tally {
  std::size_t checked = 0, mismatched = 0;
  double worstUlps = 0.0;
  double worstAbs = 0.0;
};

// |a − b| in units of the last place of b's type.
double ulps(ChannelType t, float a, float b) {
  if (a == b) return 0.0;
  const float m = std::max(std::abs(a), std::abs(b));
  const int e = m > 0 ? std::ilogb(m) : -24;
  const double ulp =
      t == ChannelType::kFloat16 ? std::ldexp(1.0, std::max(e, -14) - 10) : std::ldexp(1.0, e - 23);
  return std::abs(a - b) / ulp;
}

// One case: every rank composites its fragment (in memory from `source`, nullptr: the heap),
// checks its band and the root the gathered frame against the serial composite. Returns the stats.
CompositeStats checkCase(const mpi::Communicator& comm, const std::string& label,
                         const CompositeSettings& settings, Operator op, bool half, int w, int h,
                         Case kase, unsigned seed, BufferSource* source, double& worstHalfOver) {
  const int P = comm.size();
  // A random front-to-back order for over (the same on every rank); rank order otherwise.
  std::vector<int> order(P);
  std::iota(order.begin(), order.end(), 0);
  if (op == Operator::kOver) std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  const Fragment mine = makeFragment(op, half, kase, comm.rank(), w, h, seed);
  const Composited got = composite(comm, copiedInto(mine, source), op,
                                   op == Operator::kOver ? order : std::vector<int>{}, settings);

  // The serial composite, folded front to back — in float for over and sum on half channels and
  // rounded once at the end, as the strategies do.
  const PixelLayout given = mine.layout();
  std::vector<std::string> names;
  for (const Channel& c : given.channels()) names.push_back(c.name);
  const PixelLayout wide =
      op == Operator::kDepthNearest || !half ? given : PixelLayout::floats(names);
  Fragment serial = converted(makeFragment(op, half, kase, order[0], w, h, seed), wide);
  for (int i = 1; i < P; ++i) {
    const Fragment back = converted(makeFragment(op, half, kase, order[i], w, h, seed), wide);
    compositeBehind(op, wide, serial.bytes().data(), back.bytes().data(), serial.pixelCount());
  }
  serial = converted(serial, given);
  const PixelLayout& L = serial.layout();
  const Plan plan = planComposite(P, settings, mine.pixelCount() * L.pixelBytes());
  int treeOps = plan.fold > 0 ? 1 : 0;
  for (int k : plan.factors) treeOps += k - 1;
  Tally tally;
  auto compare = [&](const Fragment& f, int y0) {
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x)
        for (int c = 0; c < L.count(); ++c) {
          const float a = f.get(x, y, c), b = serial.get(x, y0 + y, c);
          const ChannelType type = L.channels()[c].type;
          const bool exact =
              std::memcmp(f.pixel(x, y) + L.offset(c), serial.pixel(x, y0 + y) + L.offset(c),
                          type == ChannelType::kFloat32 ? 4 : 2) == 0;
          ++tally.checked;
          if (exact) continue;
          const double units = ulps(type, a, b);
          tally.worstUlps = std::max(tally.worstUlps, units);
          tally.worstAbs = std::max(tally.worstAbs, static_cast<double>(std::abs(a - b)));
          // Dyadic values and depth: exact. Arbitrary values under over and sum: half is
          // composited in float and rounded once, so the two results are the same composite
          // rounded to neighbouring halves at worst (one step). Float rounds at each of the
          // P − 1 serial and the tree's operations. Sum adds non-negative terms: each rounding
          // errs by 2^-24 of the result. Over's colour and alpha stay in [0, 1], but 1 − α
          // cancels when α is near 1, so its error is absolute: an operation f + b·(1 − α_f)
          // adds at most 2^-24 each for the product, the sum and α_f's own error carried into
          // 1 − α_f, and 2^-24 slack — 4·2^-24 per operation on either side.
          bool allowed = false;
          if (kase == Case::kArbitrary && op != Operator::kDepthNearest) {
            const double ops = P - 1 + treeOps, u = std::ldexp(1.0, -24);
            if (type == ChannelType::kFloat16)
              allowed = units <= 1.0;
            else if (op == Operator::kSum)
              allowed = std::abs(a - b) <= ops * u * std::max(std::abs(a), std::abs(b));
            else
              allowed = std::abs(a - b) <= 4.0 * ops * u;
          }
          if (!allowed) ++tally.mismatched;
        }
  };
  EXPECT_EQ(got.owned.width, w);
  compare(got.pixels, got.owned.y);
  const Fragment frame = gatherComposite(comm, got, w, h, 0);
  if (comm.rank() == 0) compare(frame, 0);
  EXPECT_EQ(tally.mismatched, 0u) << label << " / " << operatorName(op)
                                  << (half ? " half" : " float") << " / " << w << "x" << h
                                  << (settings.compress ? " compressed" : " raw") << " / "
                                  << caseName(kase) << " on " << P << " ranks (" << got.stats.plan
                                  << "): worst " << tally.worstUlps << " ulps, " << tally.worstAbs
                                  << " absolute";
  if (op == Operator::kOver && half) worstHalfOver = std::max(worstHalfOver, tally.worstUlps);
  return got.stats;
}

std::vector<std::pair<std::string, CompositeSettings>> strategiesFor(int P) {
  std::vector<std::pair<std::string, CompositeSettings>> strategies = {
      {"auto", {Strategy::kAuto, {}, true}},
      {"direct-send", {Strategy::kDirectSend, {}, true}},
      {"binary-swap", {Strategy::kBinarySwap, {}, true}},
      {"radix-k", {Strategy::kRadixK, {}, true}}};
  if (P == 8) strategies.push_back({"radix-k 2x4", {Strategy::kRadixK, {2, 4}, true}});
  if (P == 4) strategies.push_back({"radix-k 4", {Strategy::kRadixK, {4}, true}});
  return strategies;
}

TEST(Composite, EveryStrategyOperatorSizeAndCaseMatchesTheSerialComposite) {
  const mpi::Communicator comm = mpi::Communicator::world();
  const auto strategies = strategiesFor(comm.size());
  unsigned seed = 1;
  std::size_t runs = 0;
  double worstHalfOver = 0.0;
  for (const auto& [label, base] : strategies)
    for (Operator op : {Operator::kDepthNearest, Operator::kOver, Operator::kSum})
      for (bool half : {false, true})
        for (auto [w, h] : {std::pair{1, 1}, {257, 129}, {31, 2}})
          for (bool compress : {true, false})
            for (Case kase : {Case::kRandom, Case::kEmptyRanks, Case::kAllBackground,
                              Case::kAlternating, Case::kArbitrary, Case::kSparseRuns}) {
              CompositeSettings settings = base;
              settings.compress = compress;
              (void)checkCase(comm, label, settings, op, half, w, h, kase, ++seed, nullptr,
                              worstHalfOver);
              ++runs;
            }
  // Owned bands cover the frame exactly once across ranks (checked by the gather) — and the
  // test ran every combination.
  EXPECT_EQ(runs, strategies.size() * 3 * 2 * 3 * 2 * 6);
  if (comm.rank() == 0)
    std::printf("worst |tree - serial| for over in half: %g steps of half\n", worstHalfOver);
}

// Fragments in the node's shared memory: partners on the node read each other's rows in place.
// Three placements — every rank on one node; nodes of two ranks (the others reached by MPI); odd
// ranks' fragments on the heap (pairs with them go by MPI) — give the serial composite as above,
// the reads happen where they can (and only there), and every buffer goes back to the memory.
TEST(Composite, FragmentsInSharedMemoryAreReadInPlaceAndMatchTheSerialComposite) {
  const mpi::Communicator comm = mpi::Communicator::world();
  const int P = comm.size(), me = comm.rank();
  const auto strategies = strategiesFor(P);
  const std::size_t bytes = 4 * 257 * 129 * 24;  // a fragment, its float copy and the result
  unsigned seed = 100000;
  double worstHalfOver = 0.0;
  for (const char* placement : {"one node", "nodes of two", "odd ranks on the heap"}) {
    const bool pairs = std::strcmp(placement, "nodes of two") == 0;
    const bool oddOnHeap = std::strcmp(placement, "odd ranks on the heap") == 0;
    const bool oneNode = !pairs && !oddOnHeap;  // the large odd size here; a smaller one else
    FrameMemory memory(comm, bytes, pairs ? me / 2 : -1);
    BufferSource* source = oddOnHeap && me % 2 == 1 ? nullptr : &memory;
    // Whether this rank may read in place from some rank, and how many bytes it sent in all.
    const bool canRead =
        P > 1 && source != nullptr && !(pairs && (me ^ 1) >= P) && !(oddOnHeap && P < 3);
    std::uint64_t read = 0, rawSent = 0, rawBytes = 0;
    for (const auto& [label, base] : strategies)
      for (Operator op : {Operator::kDepthNearest, Operator::kOver, Operator::kSum})
        for (bool half : {false, true})
          for (auto [w, h] :
               {std::pair{1, 1}, oneNode ? std::pair{257, 129} : std::pair{67, 33}, {31, 2}})
            for (bool compress : {true, false})
              for (Case kase : {Case::kRandom, Case::kEmptyRanks, Case::kArbitrary}) {
                CompositeSettings settings = base;
                settings.compress = compress;
                const CompositeStats stats =
                    checkCase(comm, std::string(placement) + " / " + label, settings, op, half, w,
                              h, kase, ++seed, source, worstHalfOver);
                read += stats.bytesReadInPlace;
                if (!compress && kase == Case::kRandom && w > 31) {
                  rawSent += stats.bytesSent;
                  rawBytes += static_cast<std::size_t>(w) * h * layoutFor(op, half).pixelBytes();
                }
                EXPECT_EQ(memory.inUse(), 0u) << placement << ": a buffer was not given back";
              }
    if (canRead) {
      EXPECT_GT(read, 0u) << placement << ": rank " << me << " read nothing in place";
    } else {
      EXPECT_EQ(read, 0u) << placement << ": rank " << me << " has no partner to read in place";
    }
    // On one node no pixel goes by message: what a rank sends is headers (tens of bytes a
    // partner) against the image's bytes.
    if (oneNode && P > 1) {
      EXPECT_LT(rawSent * 100, rawBytes) << "rank " << me << " sent " << rawSent << " bytes";
    }
  }
}

// Rounds of three or more raw contributions are folded in blocks of rows that stay in cache;
// at 1023 × 120 a piece spans several blocks (of 256 KB: 10 rows of 24-byte pixels), and the
// partial last block and the active rectangles' clipping must still give the serial composite.
TEST(Composite, LargePiecesFoldedInBlocksMatchTheSerialComposite) {
  const mpi::Communicator comm = mpi::Communicator::world();
  const int P = comm.size();
  if (P < 3) GTEST_SKIP() << "blocks are used from three contributions a round";
  // Rounds of 3–5 contributions cover the blocking; more ranks add only serial reference work.
  if (P > 5) GTEST_SKIP() << "run at 3, 4 and 5 ranks";
  FrameMemory memory(comm, 3 * 1023 * 120 * 24);
  unsigned seed = 500000;
  double worstHalfOver = 0.0;
  for (BufferSource* source :
       {static_cast<BufferSource*>(nullptr), static_cast<BufferSource*>(&memory)})
    for (Strategy strategy : {Strategy::kDirectSend, Strategy::kRadixK})
      for (Operator op : {Operator::kDepthNearest, Operator::kOver, Operator::kSum})
        for (bool half : {false, true})
          for (Case kase : {Case::kRandom, Case::kArbitrary}) {
            // Raw (compression would encode the random case's runs and fold it whole).
            const CompositeSettings settings{strategy, {P}, false};
            (void)checkCase(comm, source ? "shared" : "heap", settings, op, half, 1023, 120, kase,
                            ++seed, source, worstHalfOver);
          }
}

// `auto` on sparse images plans on a crossbar by a rehearsal in which every rank follows only its
// own band and clock (compositor/bounds_cost.hpp): the latest clock over the ranks must be the
// model priced whole, for every candidate plan (folds included), compressed and raw, in rank
// order and in reverse; and its pick must be the whole model's over the same candidates.
TEST(Composite, RehearsedModelEqualsTheWholeModel) {
  const mpi::Communicator comm = mpi::Communicator::world();
  const int P = comm.size();
  CostModel m;
  m.latency = 1.7e-6, m.bandwidth = 4e9, m.compute = 1.5e-10, m.encode = 2.5e-10;
  std::mt19937 rng(23);  // the same rectangles on every rank
  int compared = 0;
  for (const auto& [W, H] : {std::pair{96, 64}, std::pair{40, 6}})
    for (bool reverse : {false, true})
      for (int trial = 0; trial < 3; ++trial) {
        std::vector<Region> boxes;
        for (int r = 0; r < P; ++r) {
          const int x = static_cast<int>(rng() % W), y = static_cast<int>(rng() % H);
          boxes.push_back(rng() % 4 == 0 ? Region{0, 0, 0, 0}
                                         : Region{x, y, 1 + static_cast<int>(rng() % (W - x)),
                                                  1 + static_cast<int>(rng() % (H - y))});
        }
        std::vector<int> rankAt(static_cast<std::size_t>(P));
        std::iota(rankAt.begin(), rankAt.end(), 0);
        if (reverse) std::reverse(rankAt.begin(), rankAt.end());
        const int v =
            static_cast<int>(std::find(rankAt.begin(), rankAt.end(), comm.rank()) - rankAt.begin());
        std::vector<Plan> plans = autoCandidates(P);
        if (P >= 3) plans.push_back(Plan{Strategy::kRadixK, 1, {P - 1}});  // a fold, one round
        for (const Plan& plan : plans) {
          int covered = plan.fold;
          int product = 1;
          for (int k : plan.factors) product *= k;
          if (covered + product != P) continue;
          for (bool compress : {true, false}) {
            double end = boundsModelClock(comm, plan, v, rankAt, W, H, 12, boxes, compress, m, 77);
            end = comm.allreduce(end, mpi::ReduceOp::kMax);
            const double whole = boundsModelSeconds(plan, W, H, 12, boxes, compress, m);
            EXPECT_NEAR(end, whole, 1e-12 * whole)
                << P << " ranks, " << describe(plan) << ", compress " << compress << ", reverse "
                << reverse;
            ++compared;
          }
        }
        CompositeSettings settings;
        settings.model = m;
        const int bigW = 4096, bigH = 2048;
        std::vector<Region> big;
        for (const Region& b : boxes)
          big.push_back({b.x * 40, b.y * 30, b.width * 40, b.height * 30});
        const Plan rehearsed = planByRehearsal(comm, settings, v, rankAt, bigW, bigH, 12, big, 78);
        EXPECT_EQ(rehearsed, planForActiveBounds(P, settings, bigW, bigH, 12, big))
            << describe(rehearsed);
      }
  EXPECT_GE(compared, 2 * 2 * 3 * 2);
}

TEST(Composite, CompressionSendsLessOnSparseImages) {
  const mpi::Communicator comm = mpi::Communicator::world();
  if (comm.size() < 2) GTEST_SKIP() << "needs 2 ranks";
  const int w = 256, h = 256;
  Fragment f(w, h, layoutFor(Operator::kDepthNearest, false));
  for (int y = 100; y < 116; ++y)  // 16 of 256 rows active: 6 %
    for (int x = 0; x < w; ++x) f.set(x, y, f.layout().depth(), 1.0f + comm.rank());
  const auto raw =
      composite(comm, f, Operator::kDepthNearest, {}, {Strategy::kBinarySwap, {}, false});
  const auto rle =
      composite(comm, f, Operator::kDepthNearest, {}, {Strategy::kBinarySwap, {}, true});
  EXPECT_LT(rle.stats.bytesSent * 4, raw.stats.bytesSent)
      << "compressed " << rle.stats.bytesSent << " vs raw " << raw.stats.bytesSent;
}

// Where 80 % of the pixels are active (scattered), the encoding would save about an eighth of
// the bytes but cost a copy of every active pixel on the sender: with compression on the pieces
// go raw, so the bytes sent are the raw bytes plus the headers (32 bytes a message) that announce
// each piece's form — and the result is the same.
TEST(Composite, CompressionSendsMostlyActiveImagesRaw) {
  const mpi::Communicator comm = mpi::Communicator::world();
  if (comm.size() < 2) GTEST_SKIP() << "needs 2 ranks";
  const int w = 256, h = 256;
  Fragment f(w, h, layoutFor(Operator::kDepthNearest, false));
  std::mt19937 rng(comm.rank() + 11);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rng() % 5 != 0) f.set(x, y, f.layout().depth(), 1.0f + rng() % 97);
  for (Strategy s : {Strategy::kDirectSend, Strategy::kBinarySwap, Strategy::kRadixK}) {
    const auto raw = composite(comm, f, Operator::kDepthNearest, {}, {s, {}, false});
    const auto rle = composite(comm, f, Operator::kDepthNearest, {}, {s, {}, true});
    const std::uint64_t headers = 32 * 2 * static_cast<std::uint64_t>(comm.size());  // generous
    EXPECT_GE(rle.stats.bytesSent, raw.stats.bytesSent) << kStrategies.name(s);
    EXPECT_LE(rle.stats.bytesSent, raw.stats.bytesSent + headers)
        << kStrategies.name(s) << ": compressed " << rle.stats.bytesSent << " vs raw "
        << raw.stats.bytesSent;
    // A rank folded away owns no rows (empty storage: no memcmp on null).
    const auto a = rle.pixels.bytes(), b = raw.pixels.bytes();
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << kStrategies.name(s);
  }
}

TEST(Composite, BadRadixFactorsAreBadInput) {
  const mpi::Communicator comm = mpi::Communicator::world();
  EXPECT_THROW((void)planComposite(comm.size(), {Strategy::kRadixK, {comm.size() + 1}, true}, 100),
               cl::InputError);
}

}  // namespace
}  // namespace cl::compositor
