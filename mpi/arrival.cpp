#include "mpi/arrival.hpp"

#include <mpi.h>

#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

namespace {
constexpr int kTestsPerCheck = 16;
}  // namespace

struct Arrival::Impl {
  MPI_Request request = MPI_REQUEST_NULL;
  bool complete = false;
};

Arrival::Arrival(const Communicator& comm) : impl_(new Impl) {
  detail::check(MPI_Ibarrier(comm.impl().comm, &impl_->request), "MPI_Ibarrier");
}

Arrival::~Arrival() {
  // Never blocks (an exception may be on its way out while another rank never arrives): a barrier
  // has no buffer to keep alive, so its request can be let go unfinished.
  if (impl_->complete) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Request_free(&impl_->request);
}

bool Arrival::done() {
  if (impl_->complete) return true;
  // Open MPI advances non-blocking collectives in a low-priority progress callback, run once in
  // several progress calls: a test is a few calls of MPI_Test (microseconds).
  int flag = 0;
  for (int i = 0; i < kTestsPerCheck && !flag; ++i)
    detail::check(MPI_Test(&impl_->request, &flag, MPI_STATUS_IGNORE), "MPI_Test");
  impl_->complete = flag != 0;
  return impl_->complete;
}

void Arrival::wait() {
  if (impl_->complete) return;
  detail::check(MPI_Wait(&impl_->request, MPI_STATUS_IGNORE), "MPI_Wait");
  impl_->complete = true;
}

}  // namespace cl::mpi
