# The distributed frame: tile mode and brick mode around the renderer, the bricks' scenes, the
# frame's log-average.
add_library(clusterlight_frame STATIC
  brick_frame.cpp
  bricks.cpp
  forward_rounds.cpp
  log_average.cpp
  tile_frame.cpp)
target_link_libraries(clusterlight_frame
  PUBLIC clusterlight_render clusterlight_compositor clusterlight_decomp clusterlight_mpi
  PRIVATE clusterlight_warnings)
