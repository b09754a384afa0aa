#include "mpi/shared_window.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "mpi/communicator_impl.hpp"

namespace cl::mpi {

struct SharedWindow::Impl {
  Communicator comm;
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Win window = MPI_WIN_NULL;
  std::span<std::byte> mine;
  std::vector<std::span<const std::byte>> segments;  // per comm rank; empty off the node
  std::vector<int> nodeOf;                           // per comm rank
};

SharedWindow::SharedWindow(const Communicator& comm, std::size_t bytes, int nodeColour)
    : impl_(new Impl) {
  Impl& s = *impl_;
  s.comm = comm;
  const MPI_Comm c = comm.impl().comm;
  const int P = comm.size(), me = comm.rank();
  MPI_Comm shared = MPI_COMM_NULL;
  detail::check(MPI_Comm_split_type(c, MPI_COMM_TYPE_SHARED, me, MPI_INFO_NULL, &shared),
                "MPI_Comm_split_type");
  const int code = MPI_Comm_split(shared, std::max(nodeColour, 0), me, &s.node);
  MPI_Comm_free(&shared);
  detail::check(code, "MPI_Comm_split");
  MPI_Comm_set_errhandler(s.node, MPI_ERRORS_RETURN);

  // Each segment on its own pages (near its rank where the system places pages by first touch).
  MPI_Info info = MPI_INFO_NULL;
  MPI_Info_create(&info);
  MPI_Info_set(info, "alloc_shared_noncontig", "true");
  void* base = nullptr;
  const int allocated =
      MPI_Win_allocate_shared(static_cast<MPI_Aint>(bytes), 1, info, s.node, &base, &s.window);
  MPI_Info_free(&info);
  detail::check(allocated, "MPI_Win_allocate_shared");
  s.mine = {static_cast<std::byte*>(base), bytes};

  // Which comm ranks share the node, and where their segments are mapped here.
  MPI_Group commGroup = MPI_GROUP_NULL, nodeGroup = MPI_GROUP_NULL;
  MPI_Comm_group(c, &commGroup);
  MPI_Comm_group(s.node, &nodeGroup);
  std::vector<int> all(P), inNode(P);
  for (int r = 0; r < P; ++r) all[r] = r;
  MPI_Group_translate_ranks(commGroup, P, all.data(), nodeGroup, inNode.data());
  MPI_Group_free(&commGroup);
  MPI_Group_free(&nodeGroup);
  // Each rank's size as asked for (the query gives it rounded up to whole pages).
  std::vector<std::uint64_t> sizes(P);
  const std::uint64_t asked = bytes;
  detail::check(MPI_Allgather(&asked, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, c),
                "MPI_Allgather");
  s.segments.assign(P, {});
  for (int r = 0; r < P; ++r) {
    if (inNode[r] == MPI_UNDEFINED) continue;
    MPI_Aint size = 0;
    int unit = 1;
    void* at = nullptr;
    detail::check(MPI_Win_shared_query(s.window, inNode[r], &size, &unit, &at),
                  "MPI_Win_shared_query");
    if (static_cast<std::uint64_t>(size) < sizes[r])
      throw InternalError("MPI_Win_shared_query: a segment smaller than asked for");
    s.segments[r] = {static_cast<const std::byte*>(at), static_cast<std::size_t>(sizes[r])};
  }
  // Every rank learns every rank's node: the smallest comm rank on it.
  int first = P;
  for (int r = 0; r < P; ++r)
    if (inNode[r] != MPI_UNDEFINED) first = std::min(first, r);
  s.nodeOf.assign(P, 0);
  detail::check(MPI_Allgather(&first, 1, MPI_INT, s.nodeOf.data(), 1, MPI_INT, c), "MPI_Allgather");
  // One passive epoch for the window's life: loads and stores are ordered by sync() and messages.
  detail::check(MPI_Win_lock_all(MPI_MODE_NOCHECK, s.window), "MPI_Win_lock_all");
}

SharedWindow::~SharedWindow() {
  if (detail::endWindow(impl_->window)) MPI_Comm_free(&impl_->node);
}

const Communicator& SharedWindow::comm() const {
  return impl_->comm;
}

std::span<std::byte> SharedWindow::mine() const {
  return impl_->mine;
}

std::span<const std::byte> SharedWindow::of(int rank) const {
  return impl_->segments.at(static_cast<std::size_t>(rank));
}

int SharedWindow::nodeOf(int rank) const {
  return impl_->nodeOf.at(static_cast<std::size_t>(rank));
}

void SharedWindow::sync() const {
  detail::check(MPI_Win_sync(impl_->window), "MPI_Win_sync");
}

}  // namespace cl::mpi
