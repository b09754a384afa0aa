#pragma once
// The error policy: an error on any rank ends every rank with that rank's message; nothing waits
// for a rank that has failed.
//  - Work that every rank does in step (reading the config, loading the scene, creating the GL
//    context, writing output) runs inside `collectively`: each rank's failure is exchanged, and if
//    any rank failed, every rank throws the same JobFailure (the lowest failing rank's message
//    and exit status); rank 0 reports it once and every rank returns that status.
//  - A failure outside such a phase (a rank that may be alone in its error) goes to `abortJob`,
//    which prints the message with the rank and ends the whole job through MPI_Abort.
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/errors.hpp"
#include "mpi/communicator.hpp"

namespace cl::mpi {

struct Failure {
  int exitCode = kExitInternal;
  std::string message;
};

class JobFailure : public std::runtime_error {
 public:
  JobFailure(int exitCode, int rank, const std::string& message)
      : std::runtime_error(message), exitCode_(exitCode), rank_(rank) {}
  [[nodiscard]] int exitCode() const { return exitCode_; }
  [[nodiscard]] int failedRank() const { return rank_; }

 private:
  int exitCode_;
  int rank_;
};

// Collective: throws JobFailure on every rank if any rank passes a failure.
void agree(const Communicator& comm, const std::optional<Failure>& local);

// The failure an exception stands for: InputError → status 2, EnvironmentError → 3, anything
// else → 1.
Failure failureFrom(const std::exception& e);

// Runs f on every rank, then agrees on the outcome (see above).
template <class F>
auto collectively(const Communicator& comm, F&& f) -> std::invoke_result_t<F> {
  using R = std::invoke_result_t<F>;
  std::optional<Failure> failure;
  if constexpr (std::is_void_v<R>) {
    try {
      f();
    } catch (const JobFailure&) {
      throw;
    } catch (const std::exception& e) {
      failure = failureFrom(e);
    }
    agree(comm, failure);
  } else {
    std::optional<R> result;
    try {
      result.emplace(f());
    } catch (const JobFailure&) {
      throw;
    } catch (const std::exception& e) {
      failure = failureFrom(e);
    }
    agree(comm, failure);
    return std::move(*result);
  }
}

// Prints "rank R: message" to stderr and ends every rank of the job with the exit status.
[[noreturn]] void abortJob(const Communicator& comm, int exitCode, const std::string& message);

}  // namespace cl::mpi
