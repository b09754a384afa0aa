#include "mpi/clock.hpp"

#include <mpi.h>

namespace cl::mpi {

double seconds() {
  return MPI_Wtime();
}

}  // namespace cl::mpi
