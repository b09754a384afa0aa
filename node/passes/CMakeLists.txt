# The GPU passes, one a file, with explicit texture inputs and outputs and their parameter blocks.
add_library(clusterlight_passes STATIC
  ao_params.cpp
  ao_pass.cpp
  forward_pass.cpp
  freepath_probe.cpp
  gbuffer_pass.cpp
  lighting_pass.cpp
  post_params.cpp
  post_pass.cpp
  scatter_params.cpp
  scatter_pass.cpp
  shadow_pass.cpp
  volume_pass.cpp)
target_link_libraries(clusterlight_passes
  PUBLIC clusterlight_gpu clusterlight_decomp clusterlight_compositor
  PRIVATE clusterlight_warnings)
