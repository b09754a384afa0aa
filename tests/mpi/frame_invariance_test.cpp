// The design's invariant: N ranks give the one-rank image — in tile mode bit for bit, every channel
// (colour, depth, normal, albedo, ao, transfer, volume) of the default scene at a size no rank
// count divides, for every ambient method (its samples read across tile and band borders: the
// halo); in brick mode exactly for the surfaces, and within the Monte Carlo error for the volume;
// in tile mode the medium's work is shared evenly however little of the frame it covers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "compositor/frame_memory.hpp"
#include "node/app/output.hpp"
#include "node/config/config.hpp"
#include "node/frame/brick_frame.hpp"
#include "node/frame/bricks.hpp"
#include "node/frame/tile_frame.hpp"
#include "node/scene/scene.hpp"
#include "node/scene/volume_data.hpp"
#include "tests/common/estimate.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

// On a mismatch: the expected, actual and |difference| images beside the test, to look at.
void writeMismatch(const std::string& name, const compositor::Image& expected,
                   const compositor::Image& actual) {
  compositor::Image diff(expected.width(), expected.height(), expected.channels());
  for (std::size_t i = 0; i < diff.data().size(); ++i) {
    const float d = std::abs(actual.data()[i] - expected.data()[i]);
    diff.data()[i] = std::isnan(d) ? 0.0f : d;  // inf - inf: both without a surface
  }
  for (const auto& [suffix, image] :
       {std::pair{"expected", &expected}, {"actual", &actual}, {"diff", &diff}}) {
    const std::string base = name + "_" + suffix;
    writeOutputs(*image, {base + ".exr", base + ".png"}, nullptr, {});
  }
  std::printf("wrote %s_{expected,actual,diff}.{exr,png}\n", name.c_str());
}

// Every method with one depth layer, and the methods that read a second layer with it.
struct AoCase {
  const char* method;
  bool secondLayer;
  [[nodiscard]] std::string label() const {
    return std::string(method) + (secondLayer ? " (two layers)" : "");
  }
  [[nodiscard]] std::vector<std::string> overrides() const {
    return {std::string("ao.method=\"") + method + "\"",
            std::string("ao.second_layer=") + (secondLayer ? "true" : "false")};
  }
};
const AoCase kAoCases[] = {{"uniform", false},   {"importance", false}, {"vao", false},
                           {"vao-slope", false}, {"gtao", false},       {"uniform", true},
                           {"importance", true}, {"vao-slope", true}};

std::vector<std::string> withCase(std::vector<std::string> overrides, const AoCase& c) {
  for (std::string& o : c.overrides()) overrides.push_back(std::move(o));
  return overrides;
}

TEST(TileInvariance, DefaultSceneIsBitIdenticalOnEveryRankCount) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  std::map<std::string, compositor::Image> oneLayer;  // each method's one-rank image
  for (const AoCase& aoCase : kAoCases) {
    const std::string method = aoCase.label();
    const Config config = parseConfig(
        defaultConfigText(), kDefaultConfigName,
        withCase({"image.width=203", "image.height=157", "sun.shadow_map_size=1024"}, aoCase));
    // The whole volume on every rank, as in tile mode.
    Scene scene = buildScene(config);
    const std::optional<VolumeData> volume = wholeVolume(config.volume, scene);
    Renderer renderer(config, scene, scene.bounds, volume ? &*volume : nullptr);

    compositor::Image reference;
    double referenceLogAverage = 0.0;
    {
      const mpi::Communicator one = testing::firstRanks(world, 1);
      if (one.valid()) {
        const FrameResult frame = renderFrame(one, renderer, config);
        reference = frame.image;
        referenceLogAverage = frame.logAverage;
        // The second layer is in play on this scene: it changes the obscurance of many pixels.
        if (!aoCase.secondLayer) {
          oneLayer[aoCase.method] = reference;
        } else {
          const compositor::Image& single = oneLayer.at(aoCase.method);
          const int ao = reference.channelIndex("ao");
          int changed = 0;
          for (int y = 0; y < reference.height(); ++y)
            for (int x = 0; x < reference.width(); ++x)
              changed += reference.at(x, y, ao) != single.at(x, y, ao);
          std::printf("%s: the ao of %d pixels differs from one layer's\n", method.c_str(),
                      changed);
          EXPECT_GT(changed, 1000) << method;
        }
      }
    }
    for (int n = 2; n <= world.size(); ++n) {
      const mpi::Communicator comm = testing::firstRanks(world, n);
      if (!comm.valid()) continue;
      const FrameResult frame = renderFrame(comm, renderer, config);
      // The medium's work is shared, though the cloud covers only part of the frame: each
      // rank's density look-ups within 10 % of an even share (measured: within 2.5 % at 2–4 ranks;
      // with the frame's tiles alone, the rank whose tile held the cloud did 85 % of it at 2).
      const auto lookups = static_cast<double>(frame.volume.lookups);
      const double most = comm.allreduce(lookups, mpi::ReduceOp::kMax);
      const double least = comm.allreduce(lookups, mpi::ReduceOp::kMin);
      const double even = comm.allreduce(lookups, mpi::ReduceOp::kSum) / n;
      EXPECT_GT(even, 0.0);
      EXPECT_LE(most, 1.1 * even) << method << ", " << n << " ranks";
      EXPECT_GE(least, 0.9 * even) << method << ", " << n << " ranks";
      // Chunks taken as ranks become free (the CLI's tile mode): the same image, bit for bit, over
      // two frames (the counter's two slots).
      std::vector<compositor::Image> dealt;
      if (&aoCase == &kAoCases[0]) {
        mpi::WorkCounter deal(comm);
        for (int f = 0; f < 2; ++f)
          dealt.push_back(renderFrame(comm, renderer, config, 0, &deal).image);
      }
      if (comm.rank() != 0) continue;
      for (const compositor::Image& image : dealt) {
        ASSERT_EQ(image.data().size(), reference.data().size());
        EXPECT_EQ(std::memcmp(image.data().data(), reference.data().data(),
                              reference.data().size() * sizeof(float)),
                  0)
            << n << " ranks, chunks taken from a counter";
      }
      ASSERT_EQ(frame.image.data().size(), reference.data().size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < reference.data().size(); ++i)
        differing += std::memcmp(&frame.image.data()[i], &reference.data()[i], sizeof(float)) != 0;
      EXPECT_EQ(differing, 0u) << method << ", " << n << " ranks: " << differing
                               << " floats differ from 1 rank";
      // The tone mapper's log-average is an exact reduction: the PNG's post-processing, which
      // runs on the gathered frame, sees the same input and the same Ȳ.
      EXPECT_EQ(frame.logAverage, referenceLogAverage) << method << ", " << n << " ranks";
      if (differing != 0)
        writeMismatch("tile_invariance_" + std::string(aoCase.method) +
                          (aoCase.secondLayer ? "_layer2" : "") + "_n" + std::to_string(n),
                      reference, frame.image);
    }
    if (world.rank() == 0) {
      // The image has substance: sky, surfaces, and occluded corners in the ao channel (O below
      // 0.9: the fuzzy measure weighs an occluder near R at nearly 1).
      int sky = 0, surface = 0, occluded = 0, cloud = 0;
      const int ao = reference.channelIndex("ao"), t = reference.channelIndex("volume.T");
      for (int y = 0; y < reference.height(); ++y)
        for (int x = 0; x < reference.width(); ++x) {
          (std::isinf(reference.at(x, y, 4)) ? sky : surface)++;
          occluded += reference.at(x, y, ao) < 0.9f;
          cloud += reference.at(x, y, t) < 0.9f;
        }
      EXPECT_GT(sky, 1000);
      EXPECT_GT(surface, 10000);
      EXPECT_GT(occluded, 100) << method;
      EXPECT_GT(cloud, 200) << "the cloud must be in view";
    }
  }
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

// Brick mode against one rank: each rank draws only its kd-tree brick's triangles; shadow maps
// min-combined, G-buffers depth-composited. Exact up to depth ties between bricks: every pixel
// that differs must be such a tie (the two depths within 1e-5 relative), and they are counted.
// The ambient pass reads a halo of the composited G-buffer from neighbouring bands, so a depth tie
// would also change the AO of pixels around it: the count of ties must be 0 for the rest to be
// compared exactly, and on this scene it is. Without the volume (the next test is its own).
TEST(BrickInvariance, DefaultSceneMatchesOneRankUpToCountedDepthTies) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  for (const AoCase& aoCase : kAoCases) {
    const std::string method = aoCase.label();
    const Config config =
        parseConfig(defaultConfigText(), kDefaultConfigName,
                    withCase({"image.width=203", "image.height=157", "sun.shadow_map_size=1024",
                              "render.mode=\"bricks\"", "volume.type=\"none\""},
                             aoCase));
    const Scene scene = buildScene(config);
    compositor::Image reference;
    {
      const mpi::Communicator one = testing::firstRanks(world, 1);
      if (one.valid()) {
        Renderer whole(config, scene, scene.bounds);
        reference = renderFrame(one, whole, config).image;
      }
    }
    // Every strategy with the default method; binary swap for the others.
    std::vector<compositor::Strategy> strategies = {compositor::Strategy::kBinarySwap};
    if (method == "importance")
      strategies = {compositor::Strategy::kBinarySwap, compositor::Strategy::kRadixK,
                    compositor::Strategy::kDirectSend};
    // Fragments on the heap (pieces by message) and in the node's shared memory (read in place).
    for (int n = 2; n <= world.size(); ++n) {
      for (auto strategy : strategies)
        for (bool shared : {false, true}) {
          const mpi::Communicator comm = testing::firstRanks(world, n);
          if (!comm.valid()) continue;
          Config c = config;
          c.compositor.strategy = strategy;
          const decomp::KdTree tree = brickTree(scene, n);
          const Scene brick = brickScene(scene, tree, comm.rank());
          EXPECT_LT(brick.triangleCount(), scene.triangleCount());
          Renderer renderer(c, brick, scene.bounds);
          std::unique_ptr<compositor::FrameMemory> memory;
          if (shared)
            memory = std::make_unique<compositor::FrameMemory>(
                comm, static_cast<std::size_t>(c.image.width) * c.image.height *
                              gbufferLayout().pixelBytes() +
                          64);
          renderer.setFragmentMemory(memory.get());
          const FrameResult frame = renderBrickFrame(comm, renderer, c, tree);
          const std::uint64_t read =
              comm.allreduce(frame.compositeBytesReadInPlace, mpi::ReduceOp::kSum);
          if (shared) {
            EXPECT_GT(read, 0u);
          } else {
            EXPECT_EQ(read, 0u);
          }
          if (comm.rank() != 0) continue;
          std::size_t differing = 0, ties = 0;
          for (int y = 0; y < reference.height(); ++y)
            for (int x = 0; x < reference.width(); ++x) {
              bool same = true;
              for (int ch = 0; ch < reference.channelCount(); ++ch) {
                const float a = frame.image.at(x, y, ch), b = reference.at(x, y, ch);
                same &= std::memcmp(&a, &b, sizeof(float)) == 0;
              }
              if (same) continue;
              ++differing;
              const float a = frame.image.at(x, y, 4), b = reference.at(x, y, 4);
              if (std::abs(a - b) <= 1e-5f * std::max(a, b)) ++ties;
            }
          const std::string label = method + ", " + std::to_string(n) + " ranks, " +
                                    compositor::kStrategies.name(strategy) +
                                    (shared ? ", shared memory" : ", heap");
          if (differing != 0)
            writeMismatch("brick_invariance_" + std::string(aoCase.method) +
                              (aoCase.secondLayer ? "_layer2" : "") + "_n" + std::to_string(n) +
                              "_" + compositor::kStrategies.name(strategy) +
                              (shared ? "_shared" : ""),
                          reference, frame.image);
          EXPECT_EQ(ties, 0u) << label << ": depth ties between bricks";
          EXPECT_EQ(differing, 0u) << label << ": pixels that differ from 1 rank";
          std::printf("bricks, %s: %zu pixels differ from 1 rank (%s), %zu depth ties\n",
                      label.c_str(), differing, frame.compositePlan.c_str(), ties);
        }
    }
  }
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

using testing::Estimate;
using testing::meanOf;

// Brick mode's volume: each rank traces its brick's part of the cloud (single scattering, the sun
// across the other bricks through the summed light map), joined with over in front-to-back order.
// Against one rank in brick mode (the whole cloud, exact single scattering): the per-pixel
// differences of the two independent estimates must have mean 0 within 3 standard errors, over
// the pixels the cloud covers and over each of its halves.
TEST(VolumeBrickInvariance, SingleScatteringMatchesOneRankWithinItsError) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  const Config config =
      parseConfig(defaultConfigText(), kDefaultConfigName,
                  {"image.width=240", "image.height=135", "sun.shadow_map_size=1024",
                   "render.mode=\"bricks\"", "volume.brick_scattering=\"single\"",
                   "volume.samples=64", "ao.method=\"off\"", "fog.enabled=false"});
  Scene scene = buildScene(config);
  const VolumeExtent extent = volumeExtent(config.volume);
  scene.bounds.extend(extent.bounds);
  // At 3 ranks the fragments are in the node's shared memory (read in place), at 2 on the heap.
  auto render = [&](const mpi::Communicator& comm) {
    const decomp::KdTree tree = brickTree(scene, comm.size(), &extent.bounds);
    const Scene brick = brickScene(scene, tree, comm.rank());
    const Bounds box = brickBounds(tree, comm.rank());
    const VolumeData volume = volumeData(config.volume, extent, &box, comm.rank());
    // The bricks split the cloud: every rank holds a part of it.
    const int tracing =
        comm.allreduce(volume.traced.hi.x > volume.traced.lo.x ? 1 : 0, mpi::ReduceOp::kSum);
    EXPECT_EQ(tracing, comm.size());
    Renderer renderer(config, brick, scene.bounds, &volume);
    std::unique_ptr<compositor::FrameMemory> memory;
    if (comm.size() == 3)
      memory = std::make_unique<compositor::FrameMemory>(
          comm, static_cast<std::size_t>(config.image.width) * config.image.height *
                        (gbufferLayout().pixelBytes() + volumeLayout().pixelBytes()) +
                    128);
    renderer.setFragmentMemory(memory.get());
    const FrameResult frame = renderBrickFrame(comm, renderer, config, tree);
    if (comm.size() == 3) {
      EXPECT_GT(comm.allreduce(frame.compositeBytesReadInPlace, mpi::ReduceOp::kSum), 0u);
    }
    return frame.image;
  };
  compositor::Image reference;
  {
    const mpi::Communicator one = testing::firstRanks(world, 1);
    if (one.valid()) reference = render(one);
  }
  for (int n = 2; n <= std::min(world.size(), 3); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    const compositor::Image image = render(comm);
    if (comm.rank() != 0) continue;
    // The cloud's pixels, and the middle of their columns (the halves: the bricks split it).
    const int t = reference.channelIndex("volume.T");
    int x0 = reference.width(), x1 = 0;
    auto inCloud = [&](int x, int y) {
      return reference.at(x, y, t) < 0.99f || image.at(x, y, t) < 0.99f;
    };
    for (int y = 0; y < reference.height(); ++y)
      for (int x = 0; x < reference.width(); ++x)
        if (inCloud(x, y)) x0 = std::min(x0, x), x1 = std::max(x1, x);
    const int middle = (x0 + x1) / 2;
    for (const char* channel : {"volume.R", "volume.B", "volume.T", "G"}) {
      const int c = reference.channelIndex(channel);
      for (int half = -1; half < 2; ++half) {
        std::vector<double> d;
        for (int y = 0; y < reference.height(); ++y)
          for (int x = 0; x < reference.width(); ++x) {
            if (!inCloud(x, y)) continue;
            if (half >= 0 && (x > middle) != (half == 1)) continue;
            d.push_back(static_cast<double>(image.at(x, y, c)) - reference.at(x, y, c));
          }
        // No ASSERT: the other ranks go on to the next collective.
        EXPECT_GT(d.size(), 100u) << "the cloud must cover enough of the image";
        if (d.size() < 3) continue;
        const Estimate e = meanOf(d);
        std::printf(
            "bricks, %d ranks, %s, %s: mean difference from 1 rank %+.6f ± %.6f over %zu "
            "pixels\n",
            n, channel, half < 0 ? "cloud" : (half == 0 ? "left half" : "right half"), e.mean,
            e.standardError, d.size());
        EXPECT_LT(std::abs(e.mean), 3.0 * e.standardError) << n << " ranks, " << channel;
      }
    }
  }
}

}  // namespace
}  // namespace cl
