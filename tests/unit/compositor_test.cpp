// Compositing without MPI: the operators' closed forms, the background blend, the active-pixel
// encoding's round trip and its rejection of malformed data, and the strategy plans.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "compositor/active_mask.hpp"
#include "compositor/bounds_cost.hpp"
#include "compositor/depth_select.hpp"
#include "compositor/exchange_window.hpp"
#include "compositor/fat_tree.hpp"
#include "compositor/fragment.hpp"
#include "compositor/operators.hpp"
#include "compositor/run_length.hpp"
#include "compositor/strategy.hpp"
#include "compositor/torus_cost.hpp"
#include "compositor/transport.hpp"
#include "core/errors.hpp"
#include "decomp/block_interleave.hpp"

namespace cl::compositor {
namespace {

const PixelLayout kRgba = PixelLayout::floats({"R", "G", "B", "A"});

TEST(Operators, BackgroundUnderPremultipliedColour) {
  // Background (0.5, 0.5, 0.5, 1) under premultiplied (0, 0.25, 0.5, 0.5) is (0.25, 0.5, 0.75, 1).
  Fragment f(1, 1, kRgba);
  const float c[4] = {0.0f, 0.25f, 0.5f, 0.5f};
  for (int i = 0; i < 4; ++i) f.set(0, 0, i, c[i]);
  const float background[4] = {0.5f, 0.5f, 0.5f, 1.0f};
  blendBackground(kRgba, f.bytes().data(), 1, background);
  EXPECT_EQ(f.get(0, 0, 0), 0.25f);
  EXPECT_EQ(f.get(0, 0, 1), 0.5f);
  EXPECT_EQ(f.get(0, 0, 2), 0.75f);
  EXPECT_EQ(f.get(0, 0, 3), 1.0f);
}

TEST(Operators, OverDepthAndSumClosedForms) {
  Fragment a(1, 1, kRgba), b(1, 1, kRgba);
  const float front[4] = {0.2f, 0.1f, 0.0f, 0.5f}, back[4] = {0.4f, 0.4f, 0.8f, 1.0f};
  for (int i = 0; i < 4; ++i) a.set(0, 0, i, front[i]), b.set(0, 0, i, back[i]);
  compositeBehind(Operator::kOver, kRgba, a.bytes().data(), b.bytes().data(), 1);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(a.get(0, 0, i), front[i] + back[i] * 0.5f);

  const PixelLayout zl = PixelLayout::floats({"Z", "v"});
  Fragment n(2, 1, zl), m(2, 1, zl);
  n.set(0, 0, 0, 3.0f), n.set(0, 0, 1, 1.0f), m.set(0, 0, 0, 2.0f), m.set(0, 0, 1, 7.0f);
  n.set(1, 0, 0, 2.0f), n.set(1, 0, 1, 1.0f), m.set(1, 0, 0, 2.0f), m.set(1, 0, 1, 7.0f);
  compositeBehind(Operator::kDepthNearest, zl, n.bytes().data(), m.bytes().data(), 2);
  EXPECT_EQ(n.get(0, 0, 1), 7.0f);  // the nearer one's attributes
  EXPECT_EQ(n.get(1, 0, 1), 1.0f);  // a tie keeps the front fragment

  compositeBehind(Operator::kSum, zl, n.bytes().data(), m.bytes().data(), 2);
  EXPECT_EQ(n.get(0, 0, 1), 14.0f);

  // Nothing in front (the identity, Z = +inf) leaves the accumulator alone even where it is at
  // +inf too: a tie at +inf keeps the accumulator (tests/fuzz/run_length_fuzz's first finding).
  Fragment acc(1, 1, zl), nothing(1, 1, zl);
  acc.set(0, 0, 1, 3.0f);  // Z = +inf, an attribute set
  compositeInFront(Operator::kDepthNearest, zl, acc.bytes().data(), nothing.bytes().data(), 1);
  EXPECT_EQ(acc.get(0, 0, 1), 3.0f);
  // A sum carries no depth: the identity's +inf would not be neutral.
  EXPECT_THROW(checkLayoutFor(Operator::kSum, zl), InternalError);
}

// Both depth kernels against the operator's definition, byte for byte, over every pixel size the
// vector kernel handles (and some it hands back), Z at several places, counts around its groups of
// 8, and depths drawn from a small set so that ties, +inf, −0 = +0 and NaN all occur.
TEST(DepthSelect, KernelsFollowTheDefinitionBitForBit) {
  std::vector<DepthKernel> kernels = {DepthKernel::kPortable};
  if (fastestDepthKernel() == DepthKernel::kAvx2) kernels.push_back(DepthKernel::kAvx2);
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  const float depths[] = {1.0f, 2.0f, 2.0f, inf, inf, nan, 0.0f, -0.0f, 0.5f};
  std::mt19937 rng(7);
  int compared = 0;
  for (std::size_t stride : {4, 8, 12, 14, 16, 20, 28, 32, 36, 44, 60, 64, 68})
    for (std::size_t z : {std::size_t{0}, stride / 2 & ~std::size_t{3}, stride - 4})
      for (std::size_t pixels : {0, 1, 7, 8, 9, 17, 31, 200})
        for (bool inFront : {false, true})
          for (DepthKernel kernel : kernels) {
            std::vector<std::byte> acc(stride * pixels), other(stride * pixels);
            for (auto& b : acc) b = static_cast<std::byte>(rng());
            for (auto& b : other) b = static_cast<std::byte>(rng());
            for (std::size_t i = 0; i < pixels; ++i) {
              std::memcpy(&acc[i * stride + z], &depths[rng() % 9], 4);
              std::memcpy(&other[i * stride + z], &depths[rng() % 9], 4);
            }
            std::vector<std::byte> expected = acc;
            for (std::size_t i = 0; i < pixels; ++i) {
              float za, zo;
              std::memcpy(&za, &acc[i * stride + z], 4);
              std::memcpy(&zo, &other[i * stride + z], 4);
              const bool take = inFront ? zo < za || (zo == za && zo != inf) : zo < za;
              if (take) std::memcpy(&expected[i * stride], &other[i * stride], stride);
            }
            depthSelect(stride, z, acc.data(), other.data(), pixels, inFront, kernel);
            ASSERT_EQ(acc, expected)
                << "stride " << stride << ", Z at " << z << ", " << pixels << " pixels, in front "
                << inFront << ", kernel " << static_cast<int>(kernel);
            ++compared;
          }
  EXPECT_EQ(compared, 13 * 3 * 8 * 2 * static_cast<int>(kernels.size()));
}

TEST(RunLength, RoundTripAndSizes) {
  const PixelLayout zl = PixelLayout::floats({"Z", "v"});
  Fragment f(10, 3, zl);  // identity: Z = inf, v = 0
  EXPECT_TRUE(std::isinf(f.get(0, 0, 0)));
  f.set(2, 0, 0, 1.0f);
  f.set(3, 0, 1, 5.0f);  // active through an attribute alone
  f.set(9, 2, 0, 4.0f);
  ByteBuffer enc;
  encodeActive(zl, f.bytes().data(), f.pixelCount(), enc);
  EXPECT_EQ(enc.size(), 4u + 2 * 8 + 3 * zl.pixelBytes());  // runs: (2,2) (25,1)
  Fragment back(10, 3, zl);
  decodeActive(zl, enc, back.bytes().data(), back.pixelCount());
  EXPECT_EQ(std::memcmp(back.bytes().data(), f.bytes().data(), f.bytes().size()), 0);

  // Within a limit: the same encoding where it fits (exactly at the limit too), nothing where not.
  ByteBuffer rows, none(5, std::byte{1});
  EXPECT_TRUE(encodeActiveRowsWithin(zl, f.bytes().data(), 10, 3, {0, 0, 10, 3}, enc.size(), rows));
  EXPECT_EQ(rows, enc);
  EXPECT_FALSE(
      encodeActiveRowsWithin(zl, f.bytes().data(), 10, 3, {0, 0, 10, 3}, enc.size() - 1, none));
  EXPECT_EQ(none, ByteBuffer(5, std::byte{1}));
}

// A simulation's encoder works from a mask of the active pixels instead of the pixels
// (compositor/active_mask.hpp): on rows painted as a union of rectangles it must give what the
// pixel encoder gives — the same run table, the same size, the same stop past a limit and the same
// pixels scanned — and the masks must survive slicing, uniting and a trip through a run table.
TEST(RunLength, MaskEncoderMatchesThePixelEncoder) {
  const PixelLayout zl = PixelLayout::floats({"Z", "v"});
  std::mt19937 rng(7);
  int compared = 0, stopped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 40), h = 1 + static_cast<int>(rng() % 30);
    Fragment f(w, h, zl);
    std::vector<std::pair<ActiveMask, std::size_t>> parts;
    Region box;
    const int rects = static_cast<int>(rng() % 5);
    for (int r = 0; r < rects; ++r) {
      const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
      const Region a{x0, y0, 1 + static_cast<int>(rng() % (w - x0)),
                     1 + static_cast<int>(rng() % (h - y0))};
      for (int y = a.y; y < a.y + a.height; ++y)
        for (int x = a.x; x < a.x + a.width; ++x) f.set(x, y, 0, 1.0f + static_cast<float>(r));
      parts.emplace_back(ActiveMask::ofRegion(a, w), 0);
      box = box.joined(a);
    }
    const ActiveMask mask = ActiveMask::united(parts);
    // Block rows [r0, r1) of the frame, as the transport sends a piece.
    const int r0 = static_cast<int>(rng() % h), r1 = r0 + 1 + static_cast<int>(rng() % (h - r0));
    const std::size_t pixels = static_cast<std::size_t>(r1 - r0) * w;
    const ActiveMask piece = mask.slice(static_cast<std::size_t>(r0) * w, pixels);
    Region active = box.intersected({0, r0, w, r1 - r0});
    active.y -= r0;
    if (active.empty()) active = {0, 0, 0, 0};
    const std::byte* rows = f.pixel(0, r0);
    const std::size_t raw = pixels * zl.pixelBytes();
    for (const std::size_t limit : {raw * 2 / 3, raw / 4, std::size_t{40}}) {
      ByteBuffer byPixels, byMask;
      std::size_t scannedPixels = 7, scannedMask = 9;
      const bool fitsPixels =
          encodeActiveRowsWithin(zl, rows, w, r1 - r0, active, limit, byPixels, &scannedPixels);
      const bool fitsMask =
          encodeMaskWithin(zl, piece, w, r1 - r0, active, limit, byMask, &scannedMask);
      ASSERT_EQ(fitsPixels, fitsMask) << "trial " << trial << ", limit " << limit;
      ASSERT_EQ(scannedPixels, scannedMask) << "trial " << trial << ", limit " << limit;
      ASSERT_EQ(byPixels.size(), byMask.size());
      if (!fitsPixels) {
        ++stopped;
        continue;
      }
      const std::vector<std::byte> table = piece.runTable(pixels);
      ASSERT_LE(table.size(), byPixels.size());
      EXPECT_EQ(std::memcmp(table.data(), byPixels.data(), table.size()), 0) << "trial " << trial;
      EXPECT_EQ(std::memcmp(table.data(), byMask.data(), table.size()), 0) << "trial " << trial;
      EXPECT_EQ(activePixels(zl, byPixels, pixels), piece.pixels());
      const ActiveMask back = ActiveMask::ofRunTable(byPixels, pixels);
      ASSERT_EQ(back.runs().size(), piece.runs().size());
      for (std::size_t i = 0; i < back.runs().size(); ++i) {
        EXPECT_EQ(back.runs()[i].first, piece.runs()[i].first);
        EXPECT_EQ(back.runs()[i].count, piece.runs()[i].count);
      }
      ++compared;
    }
    // Uniting the mask's two halves, the second shifted back in place, gives the mask again.
    const std::size_t all = static_cast<std::size_t>(w) * h, half = all / 2;
    const ActiveMask again =
        ActiveMask::united({{mask.slice(0, half), 0}, {mask.slice(half, all - half), half}});
    ASSERT_EQ(again.runs().size(), mask.runs().size());
    EXPECT_EQ(again.pixels(), mask.pixels());
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(stopped, 50);
  EXPECT_THROW((void)ActiveMask::ofRunTable(ActiveMask::ofRegion({0, 0, 4, 1}, 4).runTable(4), 3),
               InternalError);
}

TEST(RunLength, MalformedDataIsRejected) {
  const PixelLayout zl = PixelLayout::floats({"Z"});
  Fragment f(4, 1, zl);
  f.set(1, 0, 0, 1.0f);
  ByteBuffer enc;
  encodeActive(zl, f.bytes().data(), 4, enc);
  std::vector<std::byte> out(4 * zl.pixelBytes());
  EXPECT_THROW(decodeActive(zl, std::span(enc).first(enc.size() - 1), out.data(), 4),
               InternalError);
  EXPECT_THROW(decodeActive(zl, enc, out.data(), 5), InternalError);
  EXPECT_THROW(decodeActive(zl, enc, out.data(), 3), InternalError);
  std::vector<std::byte> bogus(4, std::byte{0xff});
  EXPECT_THROW(decodeActive(zl, bogus, out.data(), 4), InternalError);
}

TEST(Plans, FactorsAndFolds) {
  const std::size_t mb = 4u << 20;
  EXPECT_EQ(planComposite(8, {Strategy::kBinarySwap, {}, true}, mb).factors,
            (std::vector<int>{2, 2, 2}));
  const Plan seven = planComposite(7, {Strategy::kBinarySwap, {}, true}, mb);
  EXPECT_EQ(seven.fold, 3);
  EXPECT_EQ(seven.factors, (std::vector<int>{2, 2}));
  EXPECT_EQ(planComposite(5, {Strategy::kDirectSend, {}, true}, mb).factors, (std::vector<int>{5}));
  EXPECT_EQ(planComposite(16, {Strategy::kRadixK, {}, true}, mb).factors, (std::vector<int>{8, 2}));
  EXPECT_EQ(planComposite(12, {Strategy::kRadixK, {3, 4}, true}, mb).factors,
            (std::vector<int>{3, 4}));
  EXPECT_THROW((void)planComposite(12, {Strategy::kRadixK, {5, 2}, true}, mb), InputError);
  // The model prefers fewer messages at equal bytes: binary swap at powers of two.
  EXPECT_EQ(planComposite(8, {Strategy::kAuto, {}, true}, mb).strategy, Strategy::kBinarySwap);
}

TEST(Plans, TiesGoToTheFewestMessages) {
  const Plan swap{Strategy::kBinarySwap, 0, {2, 2, 2, 2, 2}},
      direct{Strategy::kDirectSend, 0, {32}}, radix{Strategy::kRadixK, 0, {8, 4}};
  EXPECT_EQ(messagesPerRank(swap), 5);
  EXPECT_EQ(messagesPerRank(direct), 31);
  EXPECT_EQ(messagesPerRank(Plan{Strategy::kBinarySwap, 3, {2, 2}}), 3);
  const std::vector<Plan> plans{direct, radix, swap};
  // Within 2 % of the cheapest: the fewest messages; past it, the cheapest.
  EXPECT_EQ(cheapestIndex(plans, {1.00, 1.01, 1.015}), 2u);
  EXPECT_EQ(cheapestIndex(plans, {1.00, 1.01, 1.03}), 1u);
  EXPECT_EQ(cheapestIndex(plans, {1.00, 1.03, 1.03}), 0u);
  EXPECT_EQ(cheapestIndex(plans, {1.00, 1.00, 1.00}), 2u);
  // The EDR fat tree's α, β and a day's γ, 4 Mpx dense: the plans' model times differ by latencies
  // (direct send 5.411 ms, binary swap 5.413 at 32 ranks), where the simulation put direct send
  // 5 % and radix-k 8×4 18 % above binary swap (docs/scale.md): binary swap, not direct send.
  CompositeSettings fat;
  fat.model.latency = 1.8e-6, fat.model.bandwidth = 12.5e9, fat.model.compute = 3.6e-11;
  const std::size_t frame = 2048u * 2048u * 12u;
  EXPECT_LT(modelSeconds(direct, frame, fat.model), modelSeconds(swap, frame, fat.model));
  EXPECT_EQ(planComposite(32, fat, frame), swap);
}

TEST(Plans, PartsAreWholeRows) {
  // 4 Mpx (2 048 rows of 2 048 pixels) at 4 096 ranks: direct send's parts are one row or none,
  // so half the ranks take 4 095 rows in — twice the frame's bytes over N — and binary swap's
  // last round halves a band of one row into one and none.
  CostModel m;
  m.latency = 0.0, m.compute = 0.0, m.bandwidth = 1.0;
  const int rows = 2048;
  const std::size_t row = 2048u * 12u, frame = row * rows;
  const Plan direct{Strategy::kDirectSend, 0, {4096}};
  EXPECT_DOUBLE_EQ(modelSeconds(direct, frame, m), 4095.0 * frame / 4096.0);
  EXPECT_DOUBLE_EQ(modelSeconds(direct, frame, m, rows), 4095.0 * row);
  const Plan swap = planComposite(4096, {Strategy::kBinarySwap, {}, true}, frame);
  // Bands of 1 024, 512, …, 1 row, then a round of one row's halves: 1 row again.
  double swapBytes = 0.0;
  for (long band = rows; band > 1; band /= 2) swapBytes += static_cast<double>(band / 2) * row;
  swapBytes += row;
  EXPECT_DOUBLE_EQ(modelSeconds(swap, frame, m, rows), swapBytes);
  // Where the rows divide evenly, the same as bytes split evenly.
  EXPECT_DOUBLE_EQ(modelSeconds(Plan{Strategy::kRadixK, 0, {8, 4}}, frame, m, rows),
                   modelSeconds(Plan{Strategy::kRadixK, 0, {8, 4}}, frame, m));
  // The dev VM's rates with both: direct send at 256 ranks (its pieces at the small-message rate),
  // not at 4 096 (by bytes split evenly it would be: 10.4 ms against binary swap's 15.2).
  CompositeSettings vm;
  vm.model.latency = 0.5e-6, vm.model.bandwidth = 3.1e9, vm.model.compute = 1.1e-10;
  vm.model.smallBandwidth = 4.76e9, vm.model.smallMessage = 4194304;
  EXPECT_NE(planComposite(4096, vm, frame, rows).strategy, Strategy::kDirectSend);
  EXPECT_EQ(planComposite(4096, vm, frame).strategy, Strategy::kDirectSend);
  EXPECT_EQ(planComposite(256, vm, frame, rows).strategy, Strategy::kDirectSend);
}

TEST(Plans, SmallMessagesAtTheirOwnRate) {
  CostModel m;
  m.bandwidth = 3.1e9;
  EXPECT_DOUBLE_EQ(m.wireSeconds(1e6), 1e6 / 3.1e9);  // no small-message rate set
  m.smallBandwidth = 4.76e9, m.smallMessage = 4194304;
  EXPECT_DOUBLE_EQ(m.wireSeconds(1e6), 1e6 / 4.76e9);
  EXPECT_DOUBLE_EQ(m.wireSeconds(4194304), 4194304 / 3.1e9);
  // Direct send's 100 pieces of 1 % of a 4 Mpx frame go at the small rate, binary swap's first
  // round (half the frame) at β: the plans' model times by their pieces.
  m.latency = 0.5e-6, m.compute = 0.0;
  const double frame = 2048.0 * 2048.0 * 12.0;
  const Plan direct{Strategy::kDirectSend, 0, {100}};
  EXPECT_NEAR(modelSeconds(direct, static_cast<std::size_t>(frame), m),
              allReduceLatency(100, m) + exchangeLatency(100, m) + 99 * (frame / 100) / 4.76e9,
              1e-12);
  const Plan swap{Strategy::kBinarySwap, 0, {2}};
  EXPECT_NEAR(modelSeconds(swap, static_cast<std::size_t>(frame), m),
              allReduceLatency(2, m) + m.latency + (frame / 2) / 3.1e9, 1e-12);
}

TEST(Plans, TorusRoutesAndLinkSharing) {
  // A ring of 4 nodes: to the nearer side, ties to the right, across the wrap.
  using Hops = std::vector<std::tuple<int, int, int>>;
  EXPECT_EQ(torusRoute({4}, 0, 1), (Hops{{0, 0, 1}}));
  EXPECT_EQ(torusRoute({4}, 0, 2), (Hops{{0, 0, 1}, {1, 0, 1}}));
  EXPECT_EQ(torusRoute({4}, 2, 0), (Hops{{2, 0, -1}, {1, 0, -1}}));
  EXPECT_EQ(torusRoute({4}, 3, 0), (Hops{{3, 0, 1}}));  // the wrap link
  // 2×2: the first dimension first.
  EXPECT_EQ(torusRoute({2, 2}, 0, 3), (Hops{{0, 0, 1}, {1, 1, 1}}));
  // Binary swap on 4 ranks of a ring of 4, a rank a node, no latency or compute: round 1 (partners
  // 1 apart, 0↔1, 2↔3) uses each link once: half the image over β; round 2 (0↔2, 1↔3, pieces of a
  // quarter) puts 0→2 and 1→3 on the link 1→2: twice a quarter. The plain model: ½ + ¼.
  CostModel m;
  m.latency = 0.0, m.compute = 0.0, m.bandwidth = 1.0;
  const Plan swap{Strategy::kBinarySwap, 0, {2, 2}};
  EXPECT_DOUBLE_EQ(modelSeconds(swap, 1000, m), 750.0);
  m.torus = {4};
  EXPECT_DOUBLE_EQ(modelSeconds(swap, 1000, m), 500.0 + 500.0);
  // Four ranks a node on 16 ranks: radix-k 4×4's first round stays on the nodes (the loopback's
  // time for one piece), and `auto` takes it over binary swap, whose rounds cross links shared by
  // a node's four ranks.
  m.torus = {2, 2};
  m.ranksPerNode = 4;
  m.loopbackBandwidth = 8.0;
  const Plan radix{Strategy::kRadixK, 0, {4, 4}};
  const Plan swap16 = planComposite(16, {Strategy::kBinarySwap, {}, true}, 4096);
  EXPECT_LT(modelSeconds(radix, 4096, m), modelSeconds(swap16, 4096, m));
  CompositeSettings settings;
  settings.model = m;
  const Plan chosen = planComposite(16, settings, 4096);
  EXPECT_EQ(chosen.strategy, Strategy::kRadixK);
  EXPECT_EQ(chosen.factors, (std::vector<int>{4, 4}));
}

// The link-sharing model routes once per node pair (direct send over a full torus: ring by ring);
// the same time as routing every rank's message (the busiest link of each round, summed with α
// and γ), on tori of 1–3 dimensions, full and not, several ranks a node, folds, every plan kind.
TEST(Plans, TorusModelEqualsRoutingEveryMessage) {
  auto byMessage = [](const Plan& plan, int ranks, double b, const CostModel& m) {
    const int cores = m.ranksPerNode, pow2 = ranks - plan.fold;
    double total = allReduceLatency(ranks, m);
    auto round = [&](const std::vector<std::pair<int, int>>& messages, double piece, int perRank) {
      std::map<std::tuple<int, int, int>, double> links;
      bool local = false;
      for (const auto& [from, to] : messages) {
        if (from / cores == to / cores) {
          local = true;
          continue;
        }
        for (const auto& hop : torusRoute(m.torus, from / cores, to / cores)) links[hop] += piece;
      }
      double link = 0.0;
      for (const auto& [key, load] : links) link = std::max(link, load);
      total += exchangeLatency(perRank + 1, m) +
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
      std::vector<std::pair<int, int>> messages;
      for (int r = 0; r < pow2; ++r)
        for (int d = 0; d < k; ++d)
          if (d != (r / stride) % k) messages.emplace_back(r, r + (d - (r / stride) % k) * stride);
      b /= k;
      round(messages, b, k - 1);
      stride *= k;
    }
    return total;
  };
  CostModel m;
  m.latency = 2e-6, m.bandwidth = 425e6, m.compute = 0.4e-9, m.loopbackBandwidth = 3.4e9;
  for (const auto& [torus, cores] :
       {std::pair{std::vector<int>{5}, 1}, {{4, 3}, 2}, {{2, 3, 4}, 4}, {{4, 4, 2}, 1}})
    for (int ranks : {6, 12, 24, 32, 96}) {
      int nodes = 1;
      for (int n : torus) nodes *= n;
      if (ranks > nodes * cores) continue;
      m.torus = torus, m.ranksPerNode = cores;
      CompositeSettings settings;
      settings.model = m;
      for (Strategy s :
           {Strategy::kDirectSend, Strategy::kBinarySwap, Strategy::kRadixK, Strategy::kAuto}) {
        settings.strategy = s;
        const Plan plan = planComposite(ranks, settings, 48 << 20);
        const double expected = byMessage(plan, ranks, 48 << 20, m);
        EXPECT_NEAR(torusModelSeconds(plan, ranks, 48 << 20, m), expected, 1e-9 * expected)
            << static_cast<int>(plan.strategy) << " on " << ranks << " ranks";
      }
    }
}

// Dealt round-robin, the blocks cover every pixel once; each rank's blocks sit at distinct places
// inside its compact image; block counts differ by at most one between ranks.
TEST(Transport, PairwiseScheduleMatchesEveryPairOnceInBoundedBatches) {
  using compositor::Transport;
  constexpr std::size_t kWindow = Transport::kExchangeWindow;
  for (std::size_t k = 2; k <= 40; ++k) {
    // The member each member sends to and receives from, by (batch, step) — partner indices
    // turned back into members.
    std::vector<std::vector<std::vector<std::size_t>>> sendsTo(k), receivesFrom(k);
    for (std::size_t me = 0; me < k; ++me) {
      const auto batches = Transport::schedule(k - 1, static_cast<int>(me));
      auto member = [me](std::size_t j) { return j < me ? j : j + 1; };
      std::vector<int> sentTo(k, 0), heardFrom(k, 0);
      if (k - 1 <= kWindow) {
        // One batch of every partner, sent to and received from.
        ASSERT_EQ(batches.size(), 1u);
        ASSERT_EQ(batches[0].size(), k - 1);
        for (std::size_t j = 0; j < k - 1; ++j) {
          EXPECT_EQ(batches[0][j].to, j);
          EXPECT_EQ(batches[0][j].from, j);
        }
        continue;
      }
      for (const auto& batch : batches) {
        EXPECT_LE(batch.size(), kWindow);
        sendsTo[me].emplace_back();
        receivesFrom[me].emplace_back();
        for (const Transport::Step& step : batch) {
          ASSERT_LT(step.to, k - 1);
          ASSERT_LT(step.from, k - 1);
          sendsTo[me].back().push_back(member(step.to));
          receivesFrom[me].back().push_back(member(step.from));
          ++sentTo[member(step.to)];
          ++heardFrom[member(step.from)];
        }
      }
      // Every other member once each way.
      for (std::size_t q = 0; q < k; ++q) {
        EXPECT_EQ(sentTo[q], q == me ? 0 : 1) << k << " " << me << " " << q;
        EXPECT_EQ(heardFrom[q], q == me ? 0 : 1) << k << " " << me << " " << q;
      }
    }
    if (k - 1 <= kWindow) continue;
    // In the same batch and step the member sent to receives from the sender: no batch waits
    // on a message its partner posts in a later one.
    for (std::size_t me = 0; me < k; ++me)
      for (std::size_t b = 0; b < sendsTo[me].size(); ++b)
        for (std::size_t i = 0; i < sendsTo[me][b].size(); ++i) {
          const std::size_t q = sendsTo[me][b][i];
          ASSERT_LT(b, receivesFrom[q].size());
          ASSERT_LT(i, receivesFrom[q][b].size());
          EXPECT_EQ(receivesFrom[q][b][i], me) << k << " " << me << " batch " << b;
        }
  }
  // Without a place in a group, or with few partners: all at once.
  EXPECT_EQ(Transport::schedule(20, -1).size(), 1u);
}

TEST(BlockInterleave, BlocksCoverTheFrameOnce) {
  for (auto [w, h] : {std::pair{1, 1}, {257, 129}, {31, 2}, {800, 450}, {0, 5}})
    for (int ranks : {1, 2, 3, 7, 16})
      for (int size : {8, 5}) {
        const decomp::BlockInterleave plan(w, h, ranks, size);
        std::vector<int> covered(static_cast<std::size_t>(w) * h, 0);
        int total = 0;
        for (int r = 0; r < ranks; ++r) {
          const int count = plan.count(r);
          EXPECT_LE(std::abs(count - plan.count(0)), 1);
          total += count;
          std::vector<int> used(
              static_cast<std::size_t>(plan.compactWidth()) * plan.compactHeight(r), 0);
          for (int k = r; k < plan.blockCount(); k += ranks) {
            EXPECT_EQ(plan.owner(k), r);
            const Region b = plan.block(k);
            for (int y = 0; y < b.height; ++y)
              for (int x = 0; x < b.width; ++x) {
                ++covered[static_cast<std::size_t>(b.y + y) * w + b.x + x];
                const int cx = plan.compactX(k) + x, cy = plan.compactY(k) + y;
                ASSERT_LT(cx, plan.compactWidth());
                ASSERT_LT(cy, plan.compactHeight(r));
                ++used[static_cast<std::size_t>(cy) * plan.compactWidth() + cx];
              }
          }
          for (int u : used) EXPECT_LE(u, 1);
        }
        EXPECT_EQ(total, plan.blockCount());
        for (int c : covered) EXPECT_EQ(c, 1) << w << "x" << h << ", " << ranks << " ranks";
      }
}

// A group's exchange pays (k − 1)·α while its messages go all at once (up to the transport's
// window), ⌈(k − 1)/W⌉·α through the window past it; every composite's set-up all-reduce
// ⌈log₂ P⌉·α.
TEST(Plans, ExchangeLatencyFollowsTheTransportWindow) {
  CostModel m;
  m.latency = 2e-6;
  const int window = static_cast<int>(Transport::kExchangeWindow);
  EXPECT_EQ(exchangeLatency(1, m), 0.0);
  EXPECT_DOUBLE_EQ(exchangeLatency(2, m), 2e-6);
  EXPECT_DOUBLE_EQ(exchangeLatency(window + 1, m), window * 2e-6);
  EXPECT_DOUBLE_EQ(exchangeLatency(window + 2, m), 2 * 2e-6);
  EXPECT_DOUBLE_EQ(exchangeLatency(2 * window + 1, m), 2 * 2e-6);
  EXPECT_DOUBLE_EQ(exchangeLatency(2 * window + 2, m), 3 * 2e-6);
  EXPECT_DOUBLE_EQ(exchangeLatency(1024, m), 128 * 2e-6);
  EXPECT_EQ(allReduceLatency(1, m), 0.0);
  EXPECT_DOUBLE_EQ(allReduceLatency(2, m), 2e-6);
  EXPECT_DOUBLE_EQ(allReduceLatency(3, m), 2 * 2e-6);
  EXPECT_DOUBLE_EQ(allReduceLatency(1024, m), 10 * 2e-6);
  EXPECT_DOUBLE_EQ(allReduceLatency(1025, m), 11 * 2e-6);
}

// The model with active bounds: dense images reproduce the plain model (raw pieces by message),
// and the link-sharing one on a torus;
// compressed, a rank whose square is its band's only content sends just that square; pairs whose
// squares coincide keep their band's box through the rounds.
TEST(Plans, BoundsModelFollowsTheActiveRectangles) {
  CostModel m;
  m.latency = 1e-6, m.bandwidth = 1e9, m.compute = 1e-10;
  const int W = 64, H = 64;
  const std::size_t px = 12, bytes = static_cast<std::size_t>(W) * H * px;
  for (const Plan& plan :
       {Plan{Strategy::kBinarySwap, 0, {2, 2, 2}}, Plan{Strategy::kRadixK, 0, {4, 2}},
        Plan{Strategy::kDirectSend, 0, {8}}, Plan{Strategy::kBinarySwap, 2, {2, 2}}}) {
    int ranks = plan.fold;
    int product = 1;
    for (int k : plan.factors) product *= k;
    ranks += product;
    const std::vector<Region> dense(static_cast<std::size_t>(ranks), Region{0, 0, W, H});
    EXPECT_NEAR(boundsModelSeconds(plan, W, H, px, dense, false, m), modelSeconds(plan, bytes, m),
                1e-12)
        << "fold " << plan.fold << ", " << plan.factors.size() << " rounds";
  }
  // Dense on a torus: the link-sharing model's time (16 ranks, four a node, on 2×2 nodes).
  CostModel torus = m;
  torus.torus = {2, 2};
  torus.ranksPerNode = 4;
  torus.loopbackBandwidth = 4e9;
  const std::vector<Region> dense16(16, Region{0, 0, W, H});
  for (const Plan& plan : {Plan{Strategy::kBinarySwap, 0, {2, 2, 2, 2}},
                           Plan{Strategy::kRadixK, 0, {4, 4}}, Plan{Strategy::kRadixK, 0, {8, 2}}})
    EXPECT_NEAR(boundsModelSeconds(plan, W, H, px, dense16, false, torus),
                modelSeconds(plan, bytes, torus), 1e-12)
        << plan.factors.size() << " rounds";
  // Two ranks, binary swap, compressed: rank 0's square in the top half, rank 1's nothing. Rank 0
  // sends rows 32–63 (nothing active: the header and one run) and receives rank 1's top half
  // (empty); the round is rank 0's α + 12 bytes / β, after the set-up all-reduce (one α at two
  // ranks, two at three).
  const Plan two{Strategy::kBinarySwap, 0, {2}};
  const std::vector<Region> squares{{8, 8, 16, 16}, {0, 0, 0, 0}};
  EXPECT_NEAR(boundsModelSeconds(two, W, H, px, squares, true, m), 1e-6 + 1e-6 + 12.0 / 1e9, 1e-15);
  // Rank 1's square in the top half too: rank 1 encodes it (γ a byte scanned, model.encode being
  // 0) and sends it (16 rows: 4 + 8·17 + 16·16·12 bytes), and rank 0 composites it (γ a byte)
  // once it has come: one chain of the three; rank 0 scans nothing of its bottom half.
  const std::vector<Region> both{{8, 8, 16, 16}, {8, 8, 16, 16}};
  const double piece = 4.0 + 8.0 * 17 + 16.0 * 16 * 12;
  EXPECT_NEAR(boundsModelSeconds(two, W, H, px, both, true, m),
              1e-6 + 1e-6 + 16.0 * 16 * 12 * 1e-10 + piece / 1e9 + 16.0 * 16 * 12 * 1e-10, 1e-15);
  // Direct send on three ranks of 20-row bands, ranks 1 and 2 with the same square in band 0:
  // rank 0 sends only empty pieces but its link takes two squares in, after its partners have
  // encoded theirs — that chain, not the most any rank sends, is the composite's time.
  const Plan three{Strategy::kDirectSend, 0, {3}};
  const int H3 = 60;
  const std::vector<Region> twoSquares{{0, 0, 0, 0}, {0, 0, 16, 16}, {0, 0, 16, 16}};
  const double scan = 16.0 * 16 * 12 * 1e-10;
  const double expected = 2e-6 + scan + 2.0 * piece / 1e9 + 2e-6 + 2.0 * scan;
  EXPECT_NEAR(boundsModelSeconds(three, W, H3, px, twoSquares, true, m), expected, 1e-15);
  // The same through the rounds' loop (a factor of 1 after the round).
  EXPECT_NEAR(
      boundsModelSeconds(Plan{Strategy::kDirectSend, 0, {3, 1}}, W, H3, px, twoSquares, true, m),
      expected, 1e-15);
  // Dense and compressed: each half goes raw, after the encoder has read it up to 2/3 of its
  // bytes (encode a byte scanned): the plain round plus that scan.
  CostModel scanning = m;
  scanning.encode = 3e-10;
  const std::vector<Region> dense2(2, Region{0, 0, W, H});
  const double half = bytes / 2.0;
  EXPECT_NEAR(boundsModelSeconds(two, W, H, px, dense2, true, scanning),
              modelSeconds(two, bytes, m) + half * 2.0 / 3.0 * 3e-10, 1e-12);
}

// A plan of one round on a crossbar is priced without visiting its empty pieces; a factor of 1
// added after it (a round that does nothing) takes the rounds' loop over every piece: the same time
// for rectangles anywhere (empty ones, ones past the frame, whole rows), compressed and raw, with
// more ranks than rows (empty bands) and fewer.
TEST(Plans, OneRoundModelEqualsEveryPiece) {
  CostModel m;
  m.latency = 1.5e-6, m.bandwidth = 3e9, m.compute = 1.7e-10, m.encode = 2.9e-10;
  std::mt19937 rng(11);
  int compared = 0;
  for (const auto& [W, H] : {std::pair{64, 48}, std::pair{37, 5}, std::pair{300, 200}})
    for (int ranks : {2, 3, 7, 16, 61, 128})
      for (bool compress : {true, false})
        for (int trial = 0; trial < 6; ++trial) {
          std::vector<Region> boxes;
          for (int r = 0; r < ranks; ++r) {
            const int kind = static_cast<int>(rng() % 6);
            const int x = static_cast<int>(rng() % W), y = static_cast<int>(rng() % H);
            if (kind == 0)
              boxes.push_back({0, 0, 0, 0});
            else if (kind == 1)
              boxes.push_back({0, y, W, 1 + static_cast<int>(rng() % (H - y))});
            else if (kind == 2)
              boxes.push_back({x - 5, y - 3, W, H});  // past the frame: clipped
            else
              boxes.push_back({x, y, 1 + static_cast<int>(rng() % (W - x)),
                               1 + static_cast<int>(rng() % (H - y))});
          }
          const Plan one{Strategy::kDirectSend, 0, {ranks}};
          const double fast =
              boundsModelSeconds(one, W, H, 12, boxes, compress, m, Windows::kBytesAlone);
          const double slow = boundsModelSeconds(Plan{Strategy::kDirectSend, 0, {ranks, 1}}, W, H,
                                                 12, boxes, compress, m);
          ASSERT_NEAR(fast, slow, 1e-12 * slow)
              << W << "x" << H << ", " << ranks << " ranks, compress " << compress;
          // Within one window of partners the windows change nothing.
          if (ranks - 1 <= static_cast<int>(Transport::kExchangeWindow)) {
            ASSERT_EQ(boundsModelSeconds(one, W, H, 12, boxes, compress, m), fast);
          }
          ++compared;
        }
  EXPECT_EQ(compared, 3 * 6 * 2 * 6);
}

// The windows' simulation by hand (compositor/exchange_window.hpp), α = 1 µs, β = 1 GB/s.
TEST(ExchangeWindow, SharesALinkAmongItsFlows) {
  CostModel m;
  m.latency = 1e-6, m.bandwidth = 1e9;
  // Three ranks, all in one window: rank 0 sends 1 MB to each of the others, which send nothing.
  // Its two flows share its uplink, after the latency: α + 2 ms for all three.
  const std::vector<double> end = windowedExchange(
      {0.0, 0.0, 0.0}, [](int i, int) { return i == 0 ? 1e6 : 0.0; }, m);
  for (double e : end) EXPECT_NEAR(e, 1e-6 + 2e-3, 1e-12);
}

TEST(ExchangeWindow, AHeavyReceiverHoldsItsLastSender) {
  CostModel m;
  m.latency = 1e-6, m.bandwidth = 1e9;
  // Ten ranks each send rank 0 1 MB (the rest nothing). Rank 0 takes its first eight receives
  // (from ranks 9 … 2, steps 1 … 8) at β/8 each, until α + 8 ms; only then does it post step 9's
  // receive, from rank 1, whose send had waited since α: that flow begins α later, alone, and
  // ends at 2α + 9 ms. All at once (no window) it would be α + 9 ms.
  const int n = 10;
  const std::vector<double> end = windowedExchange(
      std::vector<double>(n, 0.0), [](int, int j) { return j == 0 ? 1e6 : 0.0; }, m);
  EXPECT_NEAR(end[0], 2e-6 + 9e-3, 1e-12);
  EXPECT_NEAR(end[1], 2e-6 + 9e-3, 1e-12);
  for (int r = 2; r < n; ++r) EXPECT_NEAR(end[r], 1e-6 + 8e-3, 1e-12) << "rank " << r;
  // Windows that open late: rank 3's at 20 ms. Every other rank's piece for rank 3 waits for its
  // receives, and rank 0's last flow is rank 3's, alone from 20 ms + α to 21 ms + α.
  std::vector<double> open(n, 0.0);
  open[3] = 20e-3;
  const std::vector<double> late = windowedExchange(
      open, [](int, int j) { return j == 0 ? 1e6 : 0.0; }, m);
  EXPECT_NEAR(late[0], 21e-3 + 1e-6, 1e-12);
  EXPECT_NEAR(late[3], 21e-3 + 1e-6, 1e-12);
  for (double e : late) EXPECT_GE(e, 20e-3 + 1e-6 - 1e-12);
}

TEST(ExchangeWindow, EqualLoadsGoAtTheLinkRate) {
  CostModel m;
  m.latency = 1e-6, m.bandwidth = 1e9;
  // 64 ranks, 100 kB every piece: every link carries eight flows at a time and moves 63 pieces,
  // 6.3 ms, plus a latency each time its windows move on (eight steps at a time: 8 of them).
  const int n = 64;
  const std::vector<double> end = windowedExchange(
      std::vector<double>(n, 0.0), [](int, int) { return 1e5; }, m);
  for (double e : end) {
    EXPECT_GE(e, 6.3e-3 + 1e-6);
    EXPECT_LE(e, 6.3e-3 + 8e-6 + 1e-12);
  }
}

// Routes on a fat tree as bench/dmodk_windows.py (SimGrid's FatTreeZone) routes them.
TEST(FatTree, RoutesUpByTheDestination) {
  const std::vector<int> tree{18, 18, 16};
  const int N = 1024, M = 2 * N;  // the ranks, and a level's block of ids each way
  EXPECT_EQ(fatTreeHosts(tree), 18 * 18 * 16);
  EXPECT_EQ(fatTreeLinks(tree, N), 6L * M);
  FatTreeRoute r{};
  // One leaf: the two host links.
  ASSERT_EQ(fatTreeRoute(tree, N, 0, 1, r), 2);
  EXPECT_EQ(r[0], 0);
  EXPECT_EQ(r[1], M + 1);
  // One pod, two leaves: up by port 40 mod 18 = 4 of leaf 0, down that switch to leaf 2.
  ASSERT_EQ(fatTreeRoute(tree, N, 5, 40, r), 4);
  EXPECT_EQ(r[0], 5);
  EXPECT_EQ(r[1], 2 * M + 4);
  EXPECT_EQ(r[2], 3 * M + 2 * 18 + 4);
  EXPECT_EQ(r[3], M + 40);
  // Destinations equal mod 18 take a leaf's same uplink, others another.
  FatTreeRoute a{}, b{};
  (void)fatTreeRoute(tree, N, 0, 36, a);
  (void)fatTreeRoute(tree, N, 1, 54, b);
  EXPECT_EQ(a[1], b[1]);
  (void)fatTreeRoute(tree, N, 1, 55, b);
  EXPECT_NE(a[1], b[1]);
  // Two pods: six links, the aggregation switch's parent by (d / 18) mod 18.
  const int d = 324 + 18 * 3 + 7;
  ASSERT_EQ(fatTreeRoute(tree, N, 0, d, r), 6);
  EXPECT_EQ(r[1], 2 * M + 7);
  EXPECT_EQ(r[2], 4 * M + 7 + 18 * (d / 18 % 18));
  EXPECT_EQ(r[3], 5 * M + 324 + 7 + 18 * (d / 18 % 18));
  // Every id of every route among the ranks is below fatTreeLinks, and no two links of a route
  // are one.
  for (int s = 0; s < N; s += 7)
    for (int t = 0; t < N; t += 5) {
      if (s == t) continue;
      const int n = fatTreeRoute(tree, N, s, t, r);
      for (int k = 0; k < n; ++k) {
        ASSERT_GE(r[k], 0);
        ASSERT_LT(r[k], fatTreeLinks(tree, N));
        for (int j = 0; j < k; ++j) ASSERT_NE(r[j], r[k]);
      }
    }
}

TEST(ExchangeWindow, FlowsShareAFatTreesUplink) {
  CostModel m;
  m.latency = 1e-6, m.bandwidth = 1e9;
  m.fatTree = {4, 4};  // 4 leaves of 4 hosts
  // Ranks 0 and 1 (leaf 0) send 1 MB to ranks 4 and 8: both destinations ≡ 0 mod 4, one uplink
  // of leaf 0 for both — each at β/2 — where 4 and 9 go by two.
  const int n = 16;
  const std::vector<double> open(n, 0.0);
  auto sending = [](int to1) {
    return [to1](int i, int j) { return (i == 0 && j == 4) || (i == 1 && j == to1) ? 1e6 : 0.0; };
  };
  const std::vector<double> shared = windowedExchange(open, sending(8), m);
  EXPECT_NEAR(shared[0], 1e-6 + 2e-3, 1e-12);
  EXPECT_NEAR(shared[8], 1e-6 + 2e-3, 1e-12);
  const std::vector<double> apart = windowedExchange(open, sending(9), m);
  EXPECT_NEAR(apart[0], 1e-6 + 1e-3, 1e-12);
  EXPECT_NEAR(apart[9], 1e-6 + 1e-3, 1e-12);
  // Within one leaf the tree is a crossbar.
  m.fatTree = {16, 2};
  const std::vector<double> leaf = windowedExchange(open, sending(8), m);
  m.fatTree.clear();
  EXPECT_EQ(leaf, windowedExchange(open, sending(8), m));
}

TEST(Plans, DenseDirectSendOnAFatTree) {
  CostModel m;
  m.latency = 1.8e-6, m.bandwidth = 12.5e9, m.compute = 5e-11;
  const std::size_t bytes = std::size_t{2667} * 1500 * 12;
  const int rows = 1500;
  CostModel tree = m;
  tree.fatTree = {18, 18, 16};
  for (int ranks : {16, 128}) {
    const Plan ds{Strategy::kDirectSend, 0, {ranks}};
    const double crossbar = modelSeconds(ds, bytes, m, rows);
    const double windowed = modelSeconds(ds, bytes, tree, rows);
    const double alone = modelSeconds(ds, bytes, tree, rows, Windows::kBytesAlone);
    EXPECT_EQ(alone, crossbar);
    if (ranks == 16) {
      // One leaf: the windows add their latencies only.
      EXPECT_GE(windowed, crossbar - 1e-12);
      EXPECT_LE(windowed, crossbar + 2 * exchangeLatency(ranks, m));
    } else {
      // 128 ranks on 8 leaves: the wrapped destinations collide on the leaves' uplinks.
      EXPECT_GT(windowed, 1.2 * crossbar);
    }
  }
}

TEST(Plans, DirectSendThroughItsWindows) {
  CostModel m;
  m.latency = 1.8e-6, m.bandwidth = 12.5e9, m.compute = 5e-11, m.encode = 9e-11;
  const int W = 1024, H = 512, ranks = 64;
  const Plan ds{Strategy::kDirectSend, 0, {ranks}};
  // Equal rectangles (dense): the windows add latencies only — the pieces' ⌈63/8⌉·α after the
  // headers' as many.
  const std::vector<Region> dense(ranks, Region{0, 0, W, H});
  const double alone = boundsModelSeconds(ds, W, H, 12, dense, true, m, Windows::kBytesAlone);
  const double windowed = boundsModelSeconds(ds, W, H, 12, dense, true, m);
  EXPECT_GT(windowed, alone);
  EXPECT_LE(windowed - alone, exchangeLatency(ranks, m) + 1e-12);
  // Rank i's rectangle the quarter i mod 4 of the rows (the interleave of bricks along the view):
  // every fourth step of a rank's schedule is a large piece, and a band's receives, each taken in
  // its turn, hold its senders' windows (the bytes alone: 0.32 ms; through the windows 1.48×).
  std::vector<Region> quarters;
  for (int i = 0; i < ranks; ++i) quarters.push_back({0, (i % 4) * H / 4, W, H / 4});
  const double qAlone = boundsModelSeconds(ds, W, H, 12, quarters, true, m, Windows::kBytesAlone);
  const double qWindowed = boundsModelSeconds(ds, W, H, 12, quarters, true, m);
  EXPECT_GT(qWindowed, 1.3 * qAlone);
}

TEST(Plans, AutoPlansByActiveBoundsAmongItsCandidates) {
  CompositeSettings settings;
  settings.model.latency = 2e-6, settings.model.bandwidth = 5e9, settings.model.compute = 1e-10;
  // A large frame (the model does not touch pixels): every candidate's evaluation fits 5 % of
  // the composite's predicted time.
  const int W = 6144, H = 4096;
  const std::size_t px = 12, bytes = static_cast<std::size_t>(W) * H * px;
  std::mt19937 rng(7);
  for (int ranks : {2, 3, 6, 8, 16, 64}) {
    // Dense: the dense model's plan.
    const std::vector<Region> dense(static_cast<std::size_t>(ranks), Region{0, 0, W, H});
    EXPECT_EQ(planForActiveBounds(ranks, settings, W, H, px, dense),
              planComposite(ranks, settings, bytes, H))
        << ranks << " ranks";
    for (bool compress : {false, true}) {
      settings.compress = compress;
      for (int trial = 0; trial < 4; ++trial) {
        std::vector<Region> boxes;
        for (int r = 0; r < ranks; ++r) {
          const int x = static_cast<int>(rng() % W), y = static_cast<int>(rng() % H);
          boxes.push_back(
              {x, y, 1 + static_cast<int>(rng() % (W - x)), 1 + static_cast<int>(rng() % (H - y))});
        }
        const Plan plan = planForActiveBounds(ranks, settings, W, H, px, boxes);
        const double chosen = boundsModelSeconds(plan, W, H, px, boxes, compress, settings.model);
        bool among = false;
        // Within the model's resolution of the cheapest candidate, and no candidate within it with
        // fewer messages a rank.
        const std::vector<Plan> candidates = autoCandidates(ranks);
        std::vector<double> t;
        for (const Plan& c : candidates)
          t.push_back(boundsModelSeconds(c, W, H, px, boxes, compress, settings.model));
        const double least = *std::min_element(t.begin(), t.end());
        EXPECT_LE(chosen, least * (1.0 + kModelResolution))
            << ranks << " ranks, " << describe(plan);
        for (std::size_t i = 0; i < t.size(); ++i) {
          const Plan& c = candidates[i];
          among = among || c == plan;
          if (t[i] <= least * (1.0 + kModelResolution)) {
            EXPECT_GE(messagesPerRank(c), messagesPerRank(plan))
                << ranks << " ranks, " << describe(plan) << " against " << describe(c);
          }
        }
        EXPECT_TRUE(among) << describe(plan);
      }
    }
  }
  // On a frame of 8×8 pixels the evaluation would cost more than the composite: the dense pick.
  const std::vector<Region> one(8, Region{0, 0, 4, 4});
  EXPECT_EQ(planForActiveBounds(8, settings, 8, 8, px, one),
            planComposite(8, settings, 8 * 8 * px));
  // A strategy named in the settings is planComposite's whatever the images.
  settings.strategy = Strategy::kDirectSend;
  EXPECT_EQ(planForActiveBounds(8, settings, W, H, px, one), (Plan{Strategy::kDirectSend, 0, {8}}));
}

}  // namespace
}  // namespace cl::compositor
