#pragma once
// Memory that the ranks of one node can all read: an MPI shared-memory window
// (MPI_Win_allocate_shared on the node's ranks), one segment a rank. A rank stores into its own
// segment and reads a node partner's segment in place — the bytes move once, by the reader's
// loads, not by a message's copy. Ordering is the caller's: sync() before telling a partner the
// bytes are ready (by any message) and after hearing it.
#include <cstddef>
#include <memory>
#include <span>

#include "mpi/communicator.hpp"

namespace cl::mpi {

class SharedWindow {
 public:
  // Collective over `comm`: every rank gets `bytes` (may differ between ranks). Ranks share a
  // window with the ranks of their node; with `nodeColour` ≥ 0 a node is further split by colour
  // (ranks whose colours differ act as ranks of different nodes: how tests stand in for several).
  SharedWindow(const Communicator& comm, std::size_t bytes, int nodeColour = -1);
  // Collective over the node's ranks (frees the window).
  ~SharedWindow();
  SharedWindow(const SharedWindow&) = delete;
  SharedWindow& operator=(const SharedWindow&) = delete;

  [[nodiscard]] const Communicator& comm() const;
  // This rank's segment.
  [[nodiscard]] std::span<std::byte> mine() const;
  // Rank `rank` (of comm)'s segment in this process's address space; empty where that rank is
  // on another node.
  [[nodiscard]] std::span<const std::byte> of(int rank) const;
  // The node of rank `rank` (of comm), as the comm rank of that node's first rank.
  [[nodiscard]] int nodeOf(int rank) const;
  // A memory barrier for the window (MPI_Win_sync).
  void sync() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cl::mpi
