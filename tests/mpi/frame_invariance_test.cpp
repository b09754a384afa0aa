// The design's invariant in tile mode: N ranks give the one-rank image bit for bit — every channel
// (colour, depth, normal, albedo) of the default scene at a size no rank count divides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "node/brick_frame.hpp"
#include "node/bricks.hpp"
#include "node/frame.hpp"
#include "node/output.hpp"
#include "node/scene/scene.hpp"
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
    writeOutputs(*image, {base + ".exr", base + ".png", {}, {}}, 1.0f, {});
  }
  std::printf("wrote %s_{expected,actual,diff}.{exr,png}\n", name.c_str());
}

TEST(TileInvariance, DefaultSceneIsBitIdenticalOnEveryRankCount) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  const Config config =
      parseConfig(defaultConfigText(), kDefaultConfigName,
                  {"image.width=203", "image.height=157", "sun.shadow_map_size=1024"});
  const Scene scene = buildScene(config);
  Renderer renderer(config, scene, scene.bounds);

  compositor::Image reference;
  {
    const mpi::Communicator one = testing::firstRanks(world, 1);
    if (one.valid()) reference = renderFrame(one, renderer, config).image;
  }
  for (int n = 2; n <= world.size(); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    const FrameResult frame = renderFrame(comm, renderer, config);
    if (comm.rank() != 0) continue;
    ASSERT_EQ(frame.image.data().size(), reference.data().size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < reference.data().size(); ++i)
      differing += std::memcmp(&frame.image.data()[i], &reference.data()[i], sizeof(float)) != 0;
    EXPECT_EQ(differing, 0u) << n << " ranks: " << differing << " floats differ from 1 rank";
    if (differing != 0)
      writeMismatch("tile_invariance_n" + std::to_string(n), reference, frame.image);
  }
  if (world.rank() == 0) {
    // The image has substance: lit, shadowed and sky pixels.
    int sky = 0, surface = 0;
    for (int y = 0; y < reference.height(); ++y)
      for (int x = 0; x < reference.width(); ++x)
        (std::isinf(reference.at(x, y, 4)) ? sky : surface)++;
    EXPECT_GT(sky, 1000);
    EXPECT_GT(surface, 10000);
  }
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

// Brick mode against one rank: each rank draws only its kd-tree brick's triangles; shadow maps
// min-combined, G-buffers depth-composited. Exact up to depth ties between bricks: every pixel
// that differs must be such a tie (the two depths within 1e-5 relative), and they are counted.
TEST(BrickInvariance, DefaultSceneMatchesOneRankUpToCountedDepthTies) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  const Config config = parseConfig(defaultConfigText(), kDefaultConfigName,
                                    {"image.width=203", "image.height=157",
                                     "sun.shadow_map_size=1024", "render.mode=\"bricks\""});
  const Scene scene = buildScene(config);
  compositor::Image reference;
  {
    const mpi::Communicator one = testing::firstRanks(world, 1);
    if (one.valid()) {
      Renderer whole(config, scene, scene.bounds);
      reference = renderFrame(one, whole, config).image;
    }
  }
  for (int n = 2; n <= world.size(); ++n) {
    for (auto strategy : {compositor::Strategy::kBinarySwap, compositor::Strategy::kRadixK,
                          compositor::Strategy::kDirectSend}) {
      const mpi::Communicator comm = testing::firstRanks(world, n);
      if (!comm.valid()) continue;
      Config c = config;
      c.compositor.strategy = strategy;
      const Scene brick = brickScene(scene, brickTree(scene, n), comm.rank());
      EXPECT_LT(brick.triangleCount(), scene.triangleCount());
      Renderer renderer(c, brick, scene.bounds);
      const FrameResult frame = renderBrickFrame(comm, renderer, c);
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
      if (differing != ties)
        writeMismatch(
            "brick_invariance_n" + std::to_string(n) + "_" + compositor::strategyName(strategy),
            reference, frame.image);
      EXPECT_EQ(differing, ties) << n << " ranks, " << compositor::strategyName(strategy)
                                 << ": pixels that differ without a depth tie";
      std::printf(
          "bricks on %d ranks (%s): %zu pixels differ from 1 rank, %zu of them depth ties\n", n,
          frame.compositePlan.c_str(), differing, ties);
    }
  }
}

}  // namespace
}  // namespace cl
