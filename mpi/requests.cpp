#include "mpi/requests.hpp"

#include <mpi.h>

#include <vector>

#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

struct RequestSet::Impl {
  const Communicator::Impl& comm;
  std::vector<MPI_Request> requests;
  std::vector<std::size_t> expected;  // bytes, per request; SIZE_MAX for sends
};

RequestSet::RequestSet(const Communicator& comm) : impl_(new Impl{comm.impl(), {}, {}}) {}

RequestSet::~RequestSet() {
  // Never leave requests pending on a buffer that is about to go away.
  if (!impl_->requests.empty()) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized)
      MPI_Waitall(static_cast<int>(impl_->requests.size()), impl_->requests.data(),
                  MPI_STATUSES_IGNORE);
  }
}

void RequestSet::send(std::span<const std::byte> data, int dest, int tag) {
  MPI_Request r;
  detail::check(MPI_Isend(data.data(), detail::toInt(data.size(), "MPI_Isend"), MPI_BYTE, dest, tag,
                          impl_->comm.comm, &r),
                "MPI_Isend");
  impl_->requests.push_back(r);
  impl_->expected.push_back(SIZE_MAX);
  impl_->comm.bytesSent += data.size();
}

void RequestSet::recv(std::span<std::byte> data, int source, int tag) {
  MPI_Request r;
  detail::check(MPI_Irecv(data.data(), detail::toInt(data.size(), "MPI_Irecv"), MPI_BYTE, source,
                          tag, impl_->comm.comm, &r),
                "MPI_Irecv");
  impl_->requests.push_back(r);
  impl_->expected.push_back(data.size());
}

void RequestSet::waitAll() {
  std::vector<MPI_Status> statuses(impl_->requests.size());
  const int code = MPI_Waitall(static_cast<int>(impl_->requests.size()), impl_->requests.data(),
                               statuses.data());
  impl_->requests.clear();
  detail::check(code, "MPI_Waitall");
  for (std::size_t i = 0; i < statuses.size(); ++i) {
    if (impl_->expected[i] == SIZE_MAX) continue;
    int received = 0;
    MPI_Get_count(&statuses[i], MPI_BYTE, &received);
    if (static_cast<std::size_t>(received) != impl_->expected[i])
      throw InternalError("MPI_Irecv: expected " + std::to_string(impl_->expected[i]) +
                          " bytes from rank " + std::to_string(statuses[i].MPI_SOURCE) + ", got " +
                          std::to_string(received));
  }
  impl_->expected.clear();
}

}  // namespace cl::mpi
