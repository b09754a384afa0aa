// gtest main for tests under mpirun: ranks other than 0 print nothing, and the job passes only if
// every rank passed (the result is reduced over all ranks).
#include <gtest/gtest.h>

#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"
#include "tests/mpi/mpi_environment.hpp"

int main(int argc, char** argv) {
  cl::mpi::Environment environment(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const cl::mpi::Communicator world = cl::mpi::Communicator::world();
  if (world.rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  ::testing::AddGlobalTestEnvironment(new cl::testing::MpiGlEnvironment);
  const int mine = RUN_ALL_TESTS() == 0 ? 1 : 0;
  const int all = world.allreduce(mine, cl::mpi::ReduceOp::kMin);
  if (world.rank() == 0 && all != mine) std::fprintf(stderr, "a test failed on another rank\n");
  return all == 1 ? 0 : 1;
}
