# The scene on the host: camera and its path, meshes (procedural and imported), the volume and its
# majorant grid.
add_library(clusterlight_scene STATIC
  camera.cpp
  camera_path.cpp
  control_grid.cpp
  majorant_grid.cpp
  mesh.cpp
  mesh_import.cpp
  procedural.cpp
  scene.cpp
  volume.cpp
  volume_data.cpp)
target_link_libraries(clusterlight_scene
  PUBLIC clusterlight_settings glm::glm
  PRIVATE assimp::assimp OpenVDB::openvdb clusterlight_warnings)
