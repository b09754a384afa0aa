# The only library that includes <mpi.h>: environment, communicator, error policy, request sets,
# non-blocking arrivals, the node's shared-memory window, the shared work counter, the clock and
# what a simulation samples.
add_library(clusterlight_mpi STATIC
  arrival.cpp
  clock.cpp
  communicator.cpp
  environment.cpp
  error_policy.cpp
  requests.cpp
  simulation.cpp
  shared_window.cpp
  work_counter.cpp)
target_link_libraries(clusterlight_mpi PUBLIC clusterlight_core PRIVATE MPI::MPI_C clusterlight_warnings)
# Only the C API: keep Open MPI's deprecated C++ bindings out of our translation units.
target_compile_definitions(clusterlight_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
