# Reference oracles: ambient occlusion ray traced with Embree (the only library that links it),
# image error metrics.
add_library(clusterlight_reference STATIC
  ao_reference.cpp
  embree_scene.cpp
  image_metrics.cpp)
target_link_libraries(clusterlight_reference
  PUBLIC clusterlight_scene clusterlight_compositor
  PRIVATE embree clusterlight_warnings)
