// The error policy: a failure on one rank inside a collective phase reaches every rank, with the
// failing rank's message and exit status, and nobody waits forever.
#include <gtest/gtest.h>

#include "mpi/error_policy.hpp"
#include "tests/mpi/mpi_environment.hpp"

namespace cl {
namespace {

TEST(ErrorPolicy, OneRanksInputErrorEndsEveryRank) {
  const mpi::Communicator world = mpi::Communicator::world();
  const int culprit = world.size() - 1;
  try {
    mpi::collectively(world, [&] {
      if (world.rank() == culprit) throw InputError("scene.toml:3:1: image.width: bad");
    });
    FAIL() << "no JobFailure on rank " << world.rank();
  } catch (const mpi::JobFailure& f) {
    EXPECT_EQ(f.exitCode(), kExitBadInput);
    EXPECT_EQ(f.failedRank(), culprit);
    EXPECT_STREQ(f.what(), "scene.toml:3:1: image.width: bad");
  }
}

TEST(ErrorPolicy, LowestFailingRankSpeaksAndInternalErrorsGiveOne) {
  const mpi::Communicator world = mpi::Communicator::world();
  try {
    (void)mpi::collectively(world, [&]() -> int {
      if (world.rank() >= 1 || world.size() == 1)
        throw InternalError("rank " + std::to_string(world.rank()) + " broke");
      return 7;
    });
    FAIL() << "no JobFailure on rank " << world.rank();
  } catch (const mpi::JobFailure& f) {
    const int speaker = world.size() == 1 ? 0 : 1;
    EXPECT_EQ(f.exitCode(), kExitInternal);
    EXPECT_EQ(f.failedRank(), speaker);
    EXPECT_EQ(std::string(f.what()), "rank " + std::to_string(speaker) + " broke");
  }
}

TEST(ErrorPolicy, SuccessReturnsEveryRanksValue) {
  const mpi::Communicator world = mpi::Communicator::world();
  const int v = mpi::collectively(world, [&] { return world.rank() * 2; });
  EXPECT_EQ(v, world.rank() * 2);
}

}  // namespace
}  // namespace cl
