#pragma once
// What the benchmarks measure beside their results: medians, the MPI point-to-point time for a
// message of a given size between ranks 1 and 0 (the bound for moving image bytes), and the time
// for the two to swap such messages at once, by MPI_Wtime (under SMPI the simulated clock).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "mpi/clock.hpp"
#include "mpi/communicator.hpp"
#include "mpi/requests.hpp"

namespace cl::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Seconds for one `bytes` message from rank 1 to rank 0 (median of 5, the slower side's clock);
// 0 with one rank. Collective.
inline double pointToPointSeconds(const mpi::Communicator& world, std::size_t bytes) {
  if (world.size() < 2) return 0.0;
  std::vector<std::byte> buffer(bytes);
  std::vector<double> times;
  for (int i = 0; i < 5; ++i) {
    world.barrier();
    const double start = mpi::seconds();
    if (world.rank() == 1) world.send<std::byte>(buffer, 0, 9);
    if (world.rank() == 0) world.recv<std::byte>(buffer, 1, 9);
    const double s = mpi::seconds() - start;
    times.push_back(world.allreduce(s, mpi::ReduceOp::kMax));
  }
  return median(times);
}

// Seconds for ranks 0 and 1 to swap one `bytes` message each way at the same time, as a
// binary-swap round does (median of 5, the slower side's clock); 0 with one rank. Collective.
inline double exchangeSeconds(const mpi::Communicator& world, std::size_t bytes) {
  if (world.size() < 2) return 0.0;
  std::vector<std::byte> out(bytes), in(bytes);
  std::vector<double> times;
  for (int i = 0; i < 5; ++i) {
    world.barrier();
    const double start = mpi::seconds();
    if (world.rank() < 2) {
      mpi::RequestSet swap(world);
      swap.recv(in, 1 - world.rank(), 10);
      swap.send(out, 1 - world.rank(), 10);
      swap.waitAll();
    }
    const double s = mpi::seconds() - start;
    times.push_back(world.allreduce(s, mpi::ReduceOp::kMax));
  }
  return median(times);
}

}  // namespace cl::bench
