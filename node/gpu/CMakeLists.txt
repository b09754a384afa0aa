# The scene and the volume on the GPU: vertex buffers, density and majorant textures, the std140
# blocks the shaders share.
add_library(clusterlight_gpu STATIC
  gpu_scene.cpp
  gpu_volume.cpp)
target_link_libraries(clusterlight_gpu PUBLIC clusterlight_gl clusterlight_scene PRIVATE clusterlight_warnings)
