#pragma once
// Work taken, not dealt: a frame's work in numbered pieces, which ranks draw one at a time from a
// shared counter on rank 0 (an MPI window, atomic fetch-and-add) as they become free — so a rank
// that is slower (a busier core, the root's extra work, a later start) simply takes fewer pieces.
// Two counters alternate from frame to frame: a rank may start drawing frame f + 1's pieces while
// another is still in frame f. Every piece is drawn exactly once.
#include <memory>

#include "mpi/communicator.hpp"

namespace cl::mpi {

class WorkCounter {
 public:
  // Collective over `comm`.
  explicit WorkCounter(const Communicator& comm);
  // Collective (frees the window).
  ~WorkCounter();
  WorkCounter(const WorkCounter&) = delete;
  WorkCounter& operator=(const WorkCounter&) = delete;

  // The next piece of this frame's `pieces`, or −1 once all are drawn. Not collective.
  [[nodiscard]] int next(int pieces);
  // Ends the frame: call on every rank after a barrier that follows every rank's last next()
  // (rank 0 then clears this frame's counter; the next frame uses the other one).
  void frameDone();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cl::mpi
