// The design's invariant in tile mode: N ranks give the one-rank image bit for bit — every channel
// (colour, depth, normal, albedo) of the default scene at a size no rank count divides.
#include <gtest/gtest.h>

#include <cstring>

#include "node/frame.hpp"
#include "node/scene/scene.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

TEST(TileInvariance, DefaultSceneIsBitIdenticalOnEveryRankCount) {
  const mpi::Communicator world = mpi::Communicator::world();
  (void)testing::MpiGlEnvironment::context();
  const Config config =
      parseConfig(defaultConfigText(), kDefaultConfigName,
                  {"image.width=203", "image.height=157", "sun.shadow_map_size=1024"});
  const Scene scene = buildScene(config);
  Renderer renderer(config, scene);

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
