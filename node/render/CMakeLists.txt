# The renderer of one rank's part of a frame: passes strung together, channels read back to host
# fragments, pass times.
add_library(clusterlight_render STATIC
  channels.cpp
  pass_timer.cpp
  renderer.cpp)
target_link_libraries(clusterlight_render PUBLIC clusterlight_passes PRIVATE clusterlight_warnings)
