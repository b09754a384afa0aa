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

struct RequestWindow::Impl {
  const Communicator::Impl& comm;
  std::vector<MPI_Request> requests;  // MPI_REQUEST_NULL: a free slot
  std::vector<std::size_t> ids;
  std::vector<std::size_t> expected;  // bytes, per slot; SIZE_MAX for sends
  std::size_t inFlight = 0;

  std::size_t freeSlot() const {
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (requests[i] == MPI_REQUEST_NULL) return i;
    throw InternalError("mpi::RequestWindow: no free slot");
  }
};

RequestWindow::RequestWindow(const Communicator& comm, std::size_t slots)
    : impl_(new Impl{comm.impl(), std::vector<MPI_Request>(slots, MPI_REQUEST_NULL),
                     std::vector<std::size_t>(slots, 0), std::vector<std::size_t>(slots, SIZE_MAX),
                     0}) {}

RequestWindow::~RequestWindow() {
  if (impl_->inFlight == 0) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized)
    MPI_Waitall(static_cast<int>(impl_->requests.size()), impl_->requests.data(),
                MPI_STATUSES_IGNORE);
}

bool RequestWindow::full() const {
  return impl_->inFlight == impl_->requests.size();
}

void RequestWindow::send(std::span<const std::byte> data, int dest, int tag, std::size_t id) {
  const std::size_t slot = impl_->freeSlot();
  detail::check(MPI_Isend(data.data(), detail::toInt(data.size(), "MPI_Isend"), MPI_BYTE, dest, tag,
                          impl_->comm.comm, &impl_->requests[slot]),
                "MPI_Isend");
  impl_->ids[slot] = id;
  impl_->expected[slot] = SIZE_MAX;
  ++impl_->inFlight;
  impl_->comm.bytesSent += data.size();
}

void RequestWindow::recv(std::span<std::byte> data, int source, int tag, std::size_t id) {
  const std::size_t slot = impl_->freeSlot();
  detail::check(MPI_Irecv(data.data(), detail::toInt(data.size(), "MPI_Irecv"), MPI_BYTE, source,
                          tag, impl_->comm.comm, &impl_->requests[slot]),
                "MPI_Irecv");
  impl_->ids[slot] = id;
  impl_->expected[slot] = data.size();
  ++impl_->inFlight;
}

std::size_t RequestWindow::waitAny() {
  if (impl_->inFlight == 0) return kNone;
  int index = MPI_UNDEFINED;
  MPI_Status status;
  detail::check(MPI_Waitany(static_cast<int>(impl_->requests.size()), impl_->requests.data(),
                            &index, &status),
                "MPI_Waitany");
  if (index == MPI_UNDEFINED) throw InternalError("mpi::RequestWindow: nothing completed");
  const auto slot = static_cast<std::size_t>(index);
  --impl_->inFlight;
  if (impl_->expected[slot] != SIZE_MAX) {
    int received = 0;
    MPI_Get_count(&status, MPI_BYTE, &received);
    if (static_cast<std::size_t>(received) != impl_->expected[slot])
      throw InternalError("MPI_Irecv: expected " + std::to_string(impl_->expected[slot]) +
                          " bytes from rank " + std::to_string(status.MPI_SOURCE) + ", got " +
                          std::to_string(received));
  }
  return impl_->ids[slot];
}

}  // namespace cl::mpi
