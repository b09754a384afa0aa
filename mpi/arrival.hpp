#pragma once
// A non-blocking barrier (MPI_Ibarrier): a rank announces that it has arrived, goes on with other
// work while it tests whether every rank has, and waits when it has none left.
#include <memory>

#include "mpi/communicator.hpp"

namespace cl::mpi {

class Arrival {
 public:
  // This rank arrives (a collective: every rank of `comm` makes one in the same order).
  explicit Arrival(const Communicator& comm);
  ~Arrival();  // lets an unfinished barrier go (never blocks)
  Arrival(const Arrival&) = delete;
  Arrival& operator=(const Arrival&) = delete;

  // Whether every rank has arrived (does not block).
  [[nodiscard]] bool done();
  void wait();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cl::mpi
