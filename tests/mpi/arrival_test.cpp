// mpi::Arrival, the non-blocking barrier that lets brick mode's ranks work while they wait for
// each other (node/frame/forward_rounds): done on no rank before the last one arrives, on every
// rank after; let go unfinished without blocking.
#include <gtest/gtest.h>

#include <cstdint>
#include <span>

#include "mpi/arrival.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

constexpr int kTag = 71;

TEST(Arrival, DoneOnlyOnceEveryRankHasArrived) {
  const mpi::Communicator world = mpi::Communicator::world();
  const int last = world.size() - 1;
  if (world.rank() == last && last > 0) {
    // The last rank arrives only once rank 0 has looked at its own arrival.
    std::int32_t word = 0;
    world.recv(std::span<std::int32_t>(&word, 1), 0, kTag);
  }
  mpi::Arrival arrived(world);
  if (world.rank() == 0 && last > 0) {
    for (int i = 0; i < 100; ++i) EXPECT_FALSE(arrived.done()) << "test " << i;
    const std::int32_t word = 1;
    world.send(std::span<const std::int32_t>(&word, 1), last, kTag);
  }
  arrived.wait();
  EXPECT_TRUE(arrived.done());
}

TEST(Arrival, LetGoUnfinishedWithoutBlocking) {
  const mpi::Communicator world = mpi::Communicator::world();
  if (world.rank() == 0) {
    // Destroyed before any other rank has arrived (they wait for rank 0's word): if the
    // destructor waited, no rank would ever go on.
    { mpi::Arrival arrived(world); }
    const std::int32_t word = 1;
    for (int r = 1; r < world.size(); ++r)
      world.send(std::span<const std::int32_t>(&word, 1), r, kTag);
  } else {
    std::int32_t word = 0;
    world.recv(std::span<std::int32_t>(&word, 1), 0, kTag);
    mpi::Arrival arrived(world);
    arrived.wait();
    EXPECT_TRUE(arrived.done());
  }
  world.barrier();
}

}  // namespace
}  // namespace cl
