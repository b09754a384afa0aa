# The only library that includes <mpi.h>: environment, communicator, error policy, decompositions.
add_library(clusterlight_mpi STATIC
  environment.cpp
  communicator.cpp
  error_policy.cpp
  kd_tree.cpp
  errors.cpp
  check.cpp
  requests.cpp
  tile_grid.cpp
  shared_window.cpp
  work_counter.cpp)
target_include_directories(clusterlight_mpi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clusterlight_mpi PRIVATE MPI::MPI_C clusterlight_warnings)
# Only the C API: keep Open MPI's deprecated C++ bindings out of our translation units.
target_compile_definitions(clusterlight_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
