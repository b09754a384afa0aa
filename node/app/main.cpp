// clusterlight: the one executable every rank runs, under mpirun or alone.
#include <cstdio>
#include <exception>

#include "core/host_memory.hpp"
#include "mpi/environment.hpp"
#include "mpi/error_policy.hpp"
#include "node/app/cli.hpp"
#include "node/app/partial_files.hpp"

int main(int argc, char** argv) {
  cl::retainFreedMemory();
  cl::mpi::Environment environment(argc, argv);
  cl::removePartialFilesOnSignal();
  const cl::mpi::Communicator world = cl::mpi::Communicator::world();
  try {
    return cl::runCli(world, argc, argv);
  } catch (const cl::mpi::JobFailure& failure) {
    // Every rank has the same failure; rank 0 says it once.
    if (world.rank() == 0) {
      if (failure.failedRank() != 0 && world.size() > 1)
        std::fprintf(stderr, "clusterlight: error (rank %d): %s\n", failure.failedRank(),
                     failure.what());
      else
        std::fprintf(stderr, "clusterlight: error: %s\n", failure.what());
    }
    return failure.exitCode();
  } catch (const std::exception& e) {
    // One rank's failure during the frame: end every rank now.
    cl::mpi::abortJob(world, cl::mpi::failureFrom(e).exitCode, e.what());
  }
}
