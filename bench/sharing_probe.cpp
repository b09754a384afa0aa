// How a simulated network shares its links (docs/scale.md, Session 24): the ranks of one group,
// [FIRST, FIRST + SIZE), each send BYTES to every other member at once and receive as much from
// each; the rest of the job waits. Prints the group's time (the slowest member's) beside the time
// the bytes take on one link at BANDWIDTH (a member's own link carries SIZE − 1 messages each way).
// Placing the group across a fat tree's leaf switches shows SimGrid sharing a link by the flows'
// route latency, not evenly; `scripts/simulate --probe FIRST,SIZE,BYTES` runs it on a platform.
//
//   sharing_probe FIRST SIZE BYTES [BANDWIDTH]
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "mpi/clock.hpp"
#include "mpi/communicator.hpp"
#include "mpi/environment.hpp"
#include "mpi/requests.hpp"

int main(int argc, char** argv) {
  cl::mpi::Environment env(argc, argv);
  const cl::mpi::Communicator world = cl::mpi::Communicator::world();
  if (argc < 4) {
    if (world.rank() == 0) std::fprintf(stderr, "sharing_probe: FIRST SIZE BYTES [BANDWIDTH]\n");
    return 2;
  }
  const int first = std::atoi(argv[1]), size = std::atoi(argv[2]);
  const long bytes = std::atol(argv[3]);
  const double bandwidth = argc > 4 ? std::atof(argv[4]) : 12.5e9;
  if (first < 0 || size < 1 || first + size > world.size() || bytes < 1) {
    if (world.rank() == 0)
      std::fprintf(stderr, "sharing_probe: the group [%d, %d) is not within the %d ranks\n", first,
                   first + size, world.size());
    return 2;
  }
  const int me = world.rank();
  const bool member = me >= first && me < first + size;
  std::vector<std::byte> out(member ? static_cast<std::size_t>(bytes) : 0);
  std::vector<std::byte> in(member ? static_cast<std::size_t>(bytes) * size : 0);
  // Twice, the second timed: a real MPI's first messages between two ranks also set up their
  // connection.
  double took = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    world.barrier();
    const double start = cl::mpi::seconds();
    if (member) {
      cl::mpi::RequestSet messages(world);
      for (int j = first; j < first + size; ++j) {
        if (j == me) continue;
        messages.recv(std::span(in).subspan(static_cast<std::size_t>(j - first) * bytes, bytes), j,
                      0);
        messages.send(out, j, 0);
      }
      messages.waitAll();
    }
    took = world.allreduce(cl::mpi::seconds() - start, cl::mpi::ReduceOp::kMax);
  }
  if (me == 0)
    std::printf(
        "sharing_probe: ranks %d-%d, %ld B to each other at once: %.3f ms (%.3f ms on one "
        "link at %.3g B/s)\n",
        first, first + size - 1, bytes, took * 1e3,
        (size - 1) * static_cast<double>(bytes) / bandwidth * 1e3, bandwidth);
  return 0;
}
