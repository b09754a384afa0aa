#include "mpi/environment.hpp"

#include <mpi.h>

#include "core/errors.hpp"

namespace cl::mpi {

Environment::Environment(int& argc, char**& argv) {
  if (MPI_Init(&argc, &argv) != MPI_SUCCESS) throw InternalError("MPI_Init failed");
  // Return codes instead of the default abort, so every failed call reaches our error policy
  // with its message (docs/design.md, errors).
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

Environment::~Environment() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

}  // namespace cl::mpi
