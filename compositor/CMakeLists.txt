# Image fragments, compositing operators and strategies, active-pixel encoding, gather. Links mpi
# (through the communicator interface), never GL.
add_library(clusterlight_compositor STATIC
  active_mask.cpp
  bounds_cost.cpp
  depth_select.cpp
  exchange_window.cpp
  fat_tree.cpp
  fragment.cpp
  frame_memory.cpp
  gather.cpp
  halo.cpp
  image.cpp
  operators.cpp
  pixel_layout.cpp
  redistribute.cpp
  run_length.cpp
  strategy.cpp
  torus_cost.cpp
  transport.cpp)
target_link_libraries(clusterlight_compositor PUBLIC clusterlight_core clusterlight_decomp clusterlight_mpi
                                               PRIVATE Imath::Imath clusterlight_warnings)
