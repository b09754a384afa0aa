#include "mpi/communicator.hpp"

#include <mpi.h>

#include <atomic>
#include <climits>
#include <cstring>

#include "core/errors.hpp"
#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

using detail::check;
using detail::toInt;

namespace {

MPI_Datatype datatype(detail::Type type) {
  switch (type) {
    case detail::Type::kByte:
      return MPI_BYTE;
    case detail::Type::kInt32:
      return MPI_INT32_T;
    case detail::Type::kInt64:
      return MPI_INT64_T;
    case detail::Type::kUInt64:
      return MPI_UINT64_T;
    case detail::Type::kFloat:
      return MPI_FLOAT;
    case detail::Type::kDouble:
      return MPI_DOUBLE;
  }
  return MPI_BYTE;
}

std::size_t sizeOf(detail::Type type) {
  switch (type) {
    case detail::Type::kByte:
      return 1;
    case detail::Type::kInt32:
    case detail::Type::kFloat:
      return 4;
    case detail::Type::kInt64:
    case detail::Type::kUInt64:
    case detail::Type::kDouble:
      return 8;
  }
  return 1;
}

MPI_Op reduceOp(ReduceOp op) {
  switch (op) {
    case ReduceOp::kMin:
      return MPI_MIN;
    case ReduceOp::kMax:
      return MPI_MAX;
    case ReduceOp::kSum:
      return MPI_SUM;
  }
  return MPI_SUM;
}

}  // namespace

Communicator Communicator::world() {
  auto impl = std::make_shared<Impl>();
  impl->comm = MPI_COMM_WORLD;
  check(MPI_Comm_rank(impl->comm, &impl->rank), "MPI_Comm_rank");
  check(MPI_Comm_size(impl->comm, &impl->size), "MPI_Comm_size");
  return Communicator(std::move(impl));
}

const Communicator::Impl& Communicator::impl() const {
  if (!impl_) throw InternalError("operation on a null communicator");
  return *impl_;
}

int Communicator::rank() const {
  return impl().rank;
}
int Communicator::size() const {
  return impl().size;
}

namespace {

// Owns a communicator made by a split: returns errors, knows its rank and size.
std::shared_ptr<Communicator::Impl> adopt(MPI_Comm comm) {
  auto impl = std::make_shared<Communicator::Impl>();
  impl->comm = comm;
  impl->owned = true;
  MPI_Comm_set_errhandler(comm, MPI_ERRORS_RETURN);
  check(MPI_Comm_rank(comm, &impl->rank), "MPI_Comm_rank");
  check(MPI_Comm_size(comm, &impl->size), "MPI_Comm_size");
  return impl;
}

}  // namespace

Communicator Communicator::split(int color, int key) const {
  MPI_Comm out = MPI_COMM_NULL;
  check(MPI_Comm_split(impl().comm, color < 0 ? MPI_UNDEFINED : color, key, &out),
        "MPI_Comm_split");
  if (out == MPI_COMM_NULL) return {};
  return Communicator(adopt(out));
}

Communicator Communicator::splitShared() const {
  MPI_Comm out = MPI_COMM_NULL;
  check(MPI_Comm_split_type(impl().comm, MPI_COMM_TYPE_SHARED, impl().rank, MPI_INFO_NULL, &out),
        "MPI_Comm_split_type");
  return Communicator(adopt(out));
}

const Communicator& Communicator::isolated() const {
  const Impl& self = impl();
  if (!self.isolated) {
    MPI_Comm out = MPI_COMM_NULL;
    check(MPI_Comm_dup(self.comm, &out), "MPI_Comm_dup");
    self.isolated.reset(new Communicator(adopt(out)));
  }
  return *self.isolated;
}

bool Communicator::congruent(const Communicator& other) const {
  int result = MPI_UNEQUAL;
  check(MPI_Comm_compare(impl().comm, other.impl().comm, &result), "MPI_Comm_compare");
  return result == MPI_IDENT || result == MPI_CONGRUENT;
}

void Communicator::barrier() const {
  check(MPI_Barrier(impl().comm), "MPI_Barrier");
}

void Communicator::sendRaw(const void* data, std::size_t bytes, int dest, int tag) const {
  check(MPI_Send(data, toInt(bytes, "MPI_Send"), MPI_BYTE, dest, tag, impl().comm), "MPI_Send");
  impl().bytesSent += bytes;
}

void Communicator::recvRaw(void* data, std::size_t bytes, int source, int tag) const {
  MPI_Status status;
  check(MPI_Recv(data, toInt(bytes, "MPI_Recv"), MPI_BYTE, source, tag, impl().comm, &status),
        "MPI_Recv");
  int received = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &received), "MPI_Get_count");
  if (static_cast<std::size_t>(received) != bytes)
    throw InternalError("MPI_Recv: expected " + std::to_string(bytes) + " bytes from rank " +
                        std::to_string(source) + ", got " + std::to_string(received));
}

void Communicator::recvRows(std::byte* first, int rows, std::size_t rowBytes,
                            std::size_t strideBytes, int source, int tag) const {
  if (rows <= 0 || rowBytes == 0) return;
  MPI_Datatype rowType = MPI_DATATYPE_NULL;
  check(MPI_Type_vector(rows, toInt(rowBytes, "MPI_Type_vector"),
                        toInt(strideBytes, "MPI_Type_vector"), MPI_BYTE, &rowType),
        "MPI_Type_vector");
  check(MPI_Type_commit(&rowType), "MPI_Type_commit");
  MPI_Status status;
  const int code = MPI_Recv(first, 1, rowType, source, tag, impl().comm, &status);
  int received = 0;
  if (code == MPI_SUCCESS) MPI_Get_count(&status, rowType, &received);
  MPI_Type_free(&rowType);
  check(code, "MPI_Recv");
  if (received != 1)
    throw InternalError("MPI_Recv: rank " + std::to_string(source) + " sent fewer than " +
                        std::to_string(rows) + " rows");
}

void Communicator::allreduceRaw(void* data, std::size_t count, detail::Type type,
                                ReduceOp op) const {
  check(MPI_Allreduce(MPI_IN_PLACE, data, toInt(count, "MPI_Allreduce"), datatype(type),
                      reduceOp(op), impl().comm),
        "MPI_Allreduce");
  impl().bytesSent += count * sizeOf(type);
}

void Communicator::broadcastRaw(void* data, std::size_t bytes, int root) const {
  check(MPI_Bcast(data, toInt(bytes, "MPI_Bcast"), MPI_BYTE, root, impl().comm), "MPI_Bcast");
  if (impl().rank == root) impl().bytesSent += bytes;
}

std::string Communicator::broadcast(const std::string& text, int root) const {
  std::uint64_t length = text.size();
  broadcast(std::span<std::uint64_t>(&length, 1), root);
  std::string out = rank() == root ? text : std::string(length, '\0');
  broadcastRaw(out.data(), out.size(), root);
  return out;
}

std::vector<std::vector<std::byte>> Communicator::gather(std::span<const std::byte> block,
                                                         int root) const {
  const Impl& c = impl();
  int mine = toInt(block.size(), "MPI_Gatherv");
  std::vector<int> counts(c.rank == root ? c.size : 0);
  check(MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, root, c.comm), "MPI_Gather");
  std::vector<int> displs(counts.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    displs[i] = toInt(total, "MPI_Gatherv");
    total += static_cast<std::size_t>(counts[i]);
  }
  std::vector<std::byte> all(total);
  check(MPI_Gatherv(block.data(), mine, MPI_BYTE, all.data(), counts.data(), displs.data(),
                    MPI_BYTE, root, c.comm),
        "MPI_Gatherv");
  if (c.rank != root) {
    c.bytesSent += block.size();
    return {};
  }
  std::vector<std::vector<std::byte>> out(c.size);
  for (int i = 0; i < c.size; ++i)
    out[i].assign(all.begin() + displs[i], all.begin() + displs[i] + counts[i]);
  return out;
}

void Communicator::allgatherRaw(const void* mine, std::size_t bytes, void* all) const {
  const Impl& c = impl();
  const int count = toInt(bytes, "MPI_Allgather");
  check(MPI_Allgather(mine, count, MPI_BYTE, all, count, MPI_BYTE, c.comm), "MPI_Allgather");
  c.bytesSent += bytes;
}

std::vector<std::string> Communicator::gather(const std::string& text, int root) const {
  auto blocks = gather(std::as_bytes(std::span(text.data(), text.size())), root);
  std::vector<std::string> out;
  out.reserve(blocks.size());
  for (const auto& b : blocks) out.emplace_back(reinterpret_cast<const char*>(b.data()), b.size());
  return out;
}

std::vector<std::byte> Communicator::exchange(std::span<const std::byte> data,
                                              std::span<const std::uint64_t> counts,
                                              std::size_t elementBytes,
                                              std::vector<std::uint64_t>& received) const {
  const Impl& c = impl();
  if (counts.size() != static_cast<std::size_t>(c.size) || elementBytes == 0)
    throw InternalError("exchange: one count per rank and elements of at least a byte");
  std::vector<std::uint64_t> from(static_cast<std::size_t>(c.size));
  check(MPI_Alltoall(counts.data(), 1, MPI_UINT64_T, from.data(), 1, MPI_UINT64_T, c.comm),
        "MPI_Alltoall");
  MPI_Datatype element;
  check(MPI_Type_contiguous(toInt(elementBytes, "MPI_Type_contiguous"), MPI_BYTE, &element),
        "MPI_Type_contiguous");
  check(MPI_Type_commit(&element), "MPI_Type_commit");
  std::vector<int> sendCounts(counts.size()), sendDispls(counts.size()), recvCounts(counts.size()),
      recvDispls(counts.size());
  std::uint64_t sent = 0, got = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    sendCounts[r] = toInt(counts[r], "MPI_Alltoallv");
    sendDispls[r] = toInt(sent, "MPI_Alltoallv");
    recvCounts[r] = toInt(from[r], "MPI_Alltoallv");
    recvDispls[r] = toInt(got, "MPI_Alltoallv");
    sent += counts[r];
    got += from[r];
  }
  if (data.size() != sent * elementBytes) {
    MPI_Type_free(&element);
    throw InternalError("exchange: the data does not match the counts");
  }
  std::vector<std::byte> out(got * elementBytes);
  const int rc = MPI_Alltoallv(data.data(), sendCounts.data(), sendDispls.data(), element,
                               out.data(), recvCounts.data(), recvDispls.data(), element, c.comm);
  MPI_Type_free(&element);
  check(rc, "MPI_Alltoallv");
  c.bytesSent += (sent - counts[static_cast<std::size_t>(c.rank)]) * elementBytes +
                 counts.size() * sizeof(std::uint64_t);
  received = std::move(from);
  return out;
}

std::uint64_t Communicator::bytesSent() const {
  return impl().bytesSent.load() + (impl().isolated ? impl().isolated->bytesSent() : 0);
}

}  // namespace cl::mpi
