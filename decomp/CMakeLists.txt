# How work is divided among ranks: tiles of the image, kd-tree bricks of the scene, blocks of
# pixels dealt round-robin. No MPI.
add_library(clusterlight_decomp STATIC
  block_interleave.cpp
  kd_tree.cpp
  tile_grid.cpp)
target_link_libraries(clusterlight_decomp PUBLIC clusterlight_core PRIVATE clusterlight_warnings)
