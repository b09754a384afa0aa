# Image fragments and their exchange between ranks. Links mpi (through the communicator
# interface), never GL.
add_library(clusterlight_compositor STATIC
  image.cpp
  gather.cpp)
target_link_libraries(clusterlight_compositor PUBLIC clusterlight_mpi PRIVATE clusterlight_warnings)
