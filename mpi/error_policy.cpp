#include "mpi/error_policy.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace cl::mpi {

Failure failureFrom(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return {kExitBadInput, e.what()};
  if (dynamic_cast<const EnvironmentError*>(&e) != nullptr) return {kExitEnvironment, e.what()};
  return {kExitInternal, e.what()};
}

void agree(const Communicator& comm, const std::optional<Failure>& local) {
  // The lowest failing rank speaks for the job; size() means "nobody failed".
  const int mine = local ? comm.rank() : comm.size();
  const int speaker = comm.allreduce(static_cast<std::int32_t>(mine), ReduceOp::kMin);
  if (speaker == comm.size()) return;
  std::int32_t code = local ? local->exitCode : 0;
  comm.broadcast(std::span<std::int32_t>(&code, 1), speaker);
  const std::string message = comm.broadcast(local ? local->message : std::string(), speaker);
  throw JobFailure(code, speaker, message);
}

void abortJob(const Communicator& comm, int exitCode, const std::string& message) {
  const int rank = comm.valid() ? comm.rank() : 0;
  std::fprintf(stderr, "clusterlight: rank %d: %s\n", rank, message.c_str());
  std::fflush(stderr);
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Abort(MPI_COMM_WORLD, exitCode);
  std::_Exit(exitCode);
}

}  // namespace cl::mpi
