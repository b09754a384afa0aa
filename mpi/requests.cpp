#include "mpi/requests.hpp"

#include <mpi.h>

#include <vector>

#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

namespace {

// Synchronous: the send completes once the receiver has matched it (MPI_Issend), not as soon as
// the library has buffered it.
MPI_Request postSend(const Communicator::Impl& comm, std::span<const std::byte> data, int dest,
                     int tag, bool synchronous = false) {
  MPI_Request r;
  const int count = detail::toInt(data.size(), "MPI_Isend");
  if (synchronous)
    detail::check(MPI_Issend(data.data(), count, MPI_BYTE, dest, tag, comm.comm, &r), "MPI_Issend");
  else
    detail::check(MPI_Isend(data.data(), count, MPI_BYTE, dest, tag, comm.comm, &r), "MPI_Isend");
  comm.bytesSent += data.size();
  return r;
}

MPI_Request postRecv(const Communicator::Impl& comm, std::span<std::byte> data, int source,
                     int tag) {
  MPI_Request r;
  detail::check(MPI_Irecv(data.data(), detail::toInt(data.size(), "MPI_Irecv"), MPI_BYTE, source,
                          tag, comm.comm, &r),
                "MPI_Irecv");
  return r;
}

// A completed receive filled exactly its buffer of `expected` bytes.
void checkReceived(const MPI_Status& status, std::size_t expected) {
  int received = 0;
  MPI_Get_count(&status, MPI_BYTE, &received);
  if (static_cast<std::size_t>(received) != expected)
    throw InternalError("MPI_Irecv: expected " + std::to_string(expected) + " bytes from rank " +
                        std::to_string(status.MPI_SOURCE) + ", got " + std::to_string(received));
}

}  // namespace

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
  impl_->requests.push_back(postSend(impl_->comm, data, dest, tag));
  impl_->expected.push_back(SIZE_MAX);
}

void RequestSet::recv(std::span<std::byte> data, int source, int tag) {
  impl_->requests.push_back(postRecv(impl_->comm, data, source, tag));
  impl_->expected.push_back(data.size());
}

void RequestSet::waitAll() {
  std::vector<MPI_Status> statuses(impl_->requests.size());
  const int code = MPI_Waitall(static_cast<int>(impl_->requests.size()), impl_->requests.data(),
                               statuses.data());
  impl_->requests.clear();
  detail::check(code, "MPI_Waitall");
  for (std::size_t i = 0; i < statuses.size(); ++i)
    if (impl_->expected[i] != SIZE_MAX) checkReceived(statuses[i], impl_->expected[i]);
  impl_->expected.clear();
}

struct RequestWindow::Impl {
  const Communicator::Impl& comm;
  std::vector<MPI_Request> requests;  // MPI_REQUEST_NULL: a free slot
  std::vector<std::size_t> ids;
  std::vector<std::size_t> expected;  // bytes, per slot; SIZE_MAX for sends
  std::size_t inFlight = 0;

  // Puts a posted message in a free slot.
  void take(MPI_Request r, std::size_t id, std::size_t bytes) {
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (requests[i] == MPI_REQUEST_NULL) {
        requests[i] = r, ids[i] = id, expected[i] = bytes;
        ++inFlight;
        return;
      }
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

void RequestWindow::send(std::span<const std::byte> data, int dest, int tag, std::size_t id) {
  impl_->take(postSend(impl_->comm, data, dest, tag, true), id, SIZE_MAX);
}

void RequestWindow::recv(std::span<std::byte> data, int source, int tag, std::size_t id) {
  impl_->take(postRecv(impl_->comm, data, source, tag), id, data.size());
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
  if (impl_->expected[slot] != SIZE_MAX) checkReceived(status, impl_->expected[slot]);
  return impl_->ids[slot];
}

}  // namespace cl::mpi
