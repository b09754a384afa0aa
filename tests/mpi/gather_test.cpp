// Gathering owned regions: for every sub-communicator size and odd image sizes, the gathered frame
// equals the frame the ranks' tiles were cut from, exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "compositor/gather.hpp"
#include "decomp/tile_grid.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

compositor::Image randomFrame(int w, int h, unsigned seed) {
  compositor::Image frame(w, h, {"R", "G", "B", "A", "Z"});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  for (float& v : frame.data()) v = u(rng);
  if (!frame.empty()) frame.at(0, 0, 4) = std::numeric_limits<float>::infinity();
  return frame;
}

TEST(Gather, TilesReassembleExactly) {
  const mpi::Communicator world = mpi::Communicator::world();
  for (int n = 1; n <= world.size(); ++n) {
    const mpi::Communicator comm = testing::firstRanks(world, n);
    if (!comm.valid()) continue;
    for (auto [w, h] : {std::pair{1, 1}, {203, 157}, {257, 129}, {2, 9}}) {
      const compositor::Image frame = randomFrame(w, h, static_cast<unsigned>(w * 31 + h));
      const Region mine = decomp::tileRegions(comm.size(), w, h)[comm.rank()];
      const compositor::Image tile = frame.crop(mine);
      const std::uint64_t before = comm.bytesSent();
      const compositor::Image got = compositor::gatherRegions(comm, tile, mine, w, h, 0);
      if (comm.rank() == 0) {
        // No ASSERT inside the loop: every rank must reach the next collective.
        EXPECT_EQ(got.width(), w);
        EXPECT_EQ(got.height(), h);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < std::min(got.data().size(), frame.data().size()); ++i)
          differing += std::memcmp(&got.data()[i], &frame.data()[i], sizeof(float)) != 0;
        EXPECT_EQ(differing, 0u) << n << " ranks, " << w << "x" << h;
      } else {
        EXPECT_TRUE(got.empty());
        // A non-root sends its 16-byte region header and its tile.
        EXPECT_EQ(comm.bytesSent() - before, tile.data().size() * sizeof(float) + 16);
      }
    }
  }
}

}  // namespace
}  // namespace cl
