// The error policy: a failure on one rank inside a collective phase reaches every rank, with the
// failing rank's message and exit status, and nobody waits forever.
#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <vector>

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

// The environment's lane: the machine lacks what the job needs (no GL 4.5, no shared memory, a full
// disk) — neither the user's input nor a bug: status 3, on every rank.
TEST(ErrorPolicy, AnEnvironmentErrorGivesThree) {
  const mpi::Communicator world = mpi::Communicator::world();
  try {
    mpi::collectively(world, [&] {
      if (world.rank() == 0) throw EnvironmentError("OpenGL 4.5 is required; the context has 3.3");
    });
    FAIL() << "no JobFailure on rank " << world.rank();
  } catch (const mpi::JobFailure& f) {
    EXPECT_EQ(f.exitCode(), kExitEnvironment);
    EXPECT_EQ(f.failedRank(), 0);
  }
}

// A communicator's isolated duplicate is made once, is congruent with it, and its bytes count in
// the communicator's own total.
TEST(Communicator, TheIsolatedDuplicateIsMadeOnceAndCountsItsBytes) {
  const mpi::Communicator world = mpi::Communicator::world();
  const mpi::Communicator& a = world.isolated();
  const mpi::Communicator& b = world.isolated();
  EXPECT_EQ(&a, &b);
  EXPECT_TRUE(a.congruent(world));
  EXPECT_EQ(a.size(), world.size());
  EXPECT_EQ(a.rank(), world.rank());
  const std::uint64_t before = world.bytesSent(), ownBefore = a.bytesSent();
  std::vector<std::int32_t> v(16, world.rank());
  a.allreduce(std::span<std::int32_t>(v), mpi::ReduceOp::kMax);
  EXPECT_EQ(v[0], world.size() - 1);
  EXPECT_EQ(world.bytesSent() - before, a.bytesSent() - ownBefore);
  EXPECT_GT(a.bytesSent(), ownBefore);
}

TEST(ErrorPolicy, SuccessReturnsEveryRanksValue) {
  const mpi::Communicator world = mpi::Communicator::world();
  const int v = mpi::collectively(world, [&] { return world.rank() * 2; });
  EXPECT_EQ(v, world.rank() * 2);
}

}  // namespace
}  // namespace cl
