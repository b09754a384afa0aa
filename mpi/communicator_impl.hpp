#pragma once
// Private to mpi/: the MPI handle behind a Communicator, and the call checks.
#include <mpi.h>

#include <atomic>
#include <climits>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>

#include "core/errors.hpp"
#include "mpi/communicator.hpp"

namespace cl::mpi {

struct Communicator::Impl {
  MPI_Comm comm = MPI_COMM_NULL;
  bool owned = false;
  int rank = 0;
  int size = 1;
  mutable std::atomic<std::uint64_t> bytesSent{0};
  mutable std::unique_ptr<Communicator> isolated;  // Communicator::isolated(), once made

  ~Impl() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owned && !finalized) MPI_Comm_free(&comm);
  }
};

namespace detail {

inline void check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw InternalError(std::string(call) + " failed: " + std::string(text, length));
}

inline int toInt(std::size_t bytes, const char* call) {
  // MPI counts are int; images beyond 2 GiB per message would need MPI 4's large counts.
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw InternalError(std::string(call) + ": message of " + std::to_string(bytes) +
                        " bytes exceeds the MPI count limit");
  return static_cast<int>(bytes);
}

// Ends a window's passive epoch and frees it (collective), unless MPI is finalized or an exception
// is unwinding (a rank's own failure, which ends the job: the other ranks may never come to the
// free, so the window is left to the end of the process). Whether it was freed.
inline bool endWindow(MPI_Win& window) {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized || window == MPI_WIN_NULL || std::uncaught_exceptions() > 0) return false;
  MPI_Win_unlock_all(window);
  MPI_Win_free(&window);
  return true;
}

}  // namespace detail

}  // namespace cl::mpi
