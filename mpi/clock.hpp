#pragma once
// The clock the compositor and the benchmarks time themselves by: MPI_Wtime. In a real run it is
// the node's monotonic clock; under SimGrid's SMPI (scripts/simulate) it is the simulated clock,
// so a stat in milliseconds is the simulated platform's time, not the time the simulation took.
namespace cl::mpi {

[[nodiscard]] double seconds();

}  // namespace cl::mpi
