#include "mpi/work_counter.hpp"

#include <mpi.h>

#include <cstdint>

#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

struct WorkCounter::Impl {
  MPI_Win window = MPI_WIN_NULL;
  std::int64_t* counters = nullptr;  // rank 0: the two counters
  int rank = 0;
  int slot = 0;  // this frame's counter
};

WorkCounter::WorkCounter(const Communicator& comm) : impl_(new Impl) {
  const MPI_Comm c = comm.impl().comm;
  impl_->rank = comm.rank();
  const MPI_Aint bytes = impl_->rank == 0 ? 2 * sizeof(std::int64_t) : 0;
  detail::check(MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, c, &impl_->counters,
                                 &impl_->window),
                "MPI_Win_allocate");
  if (impl_->rank == 0) impl_->counters[0] = impl_->counters[1] = 0;
  // The counters are set before anyone draws; then one passive epoch for the window's life.
  detail::check(MPI_Barrier(c), "MPI_Barrier");
  detail::check(MPI_Win_lock_all(MPI_MODE_NOCHECK, impl_->window), "MPI_Win_lock_all");
}

WorkCounter::~WorkCounter() {
  (void)detail::endWindow(impl_->window);
}

int WorkCounter::next(int pieces) {
  const std::int64_t one = 1;
  std::int64_t drawn = 0;
  detail::check(MPI_Fetch_and_op(&one, &drawn, MPI_INT64_T, 0, impl_->slot, MPI_SUM, impl_->window),
                "MPI_Fetch_and_op");
  detail::check(MPI_Win_flush(0, impl_->window), "MPI_Win_flush");
  return drawn < pieces ? static_cast<int>(drawn) : -1;
}

void WorkCounter::frameDone() {
  if (impl_->rank == 0) {
    // Atomic with the others' fetch-and-adds: nobody draws from this counter until frame f + 2,
    // which no rank reaches before rank 0 has gone past here.
    const std::int64_t zero = 0;
    detail::check(MPI_Accumulate(&zero, 1, MPI_INT64_T, 0, impl_->slot, 1, MPI_INT64_T, MPI_REPLACE,
                                 impl_->window),
                  "MPI_Accumulate");
    detail::check(MPI_Win_flush(0, impl_->window), "MPI_Win_flush");
  }
  impl_->slot = 1 - impl_->slot;
}

}  // namespace cl::mpi
