# The rank's renderer: GL context and objects, scene and config, passes, the frame, the CLI.
add_library(clusterlight_node STATIC
  background_writer.cpp
  brick_frame.cpp
  bricks.cpp
  cli.cpp
  config_file.cpp
  frame.cpp
  gpu_scene.cpp
  log_average.cpp
  logging.cpp
  memory.cpp
  output.cpp
  progress.cpp
  renderer.cpp
  resources.cpp
  stats.cpp
  gl/egl_context.cpp
  gl/limits.cpp
  gl/program.cpp
  gl/readback.cpp
  gl/shader_source.cpp
  passes/ao_params.cpp
  passes/ao_pass.cpp
  passes/gbuffer_pass.cpp
  passes/lighting_pass.cpp
  passes/post_params.cpp
  passes/post_pass.cpp
  passes/scatter_params.cpp
  passes/scatter_pass.cpp
  passes/shadow_pass.cpp
  reference/ao_reference.cpp
  reference/embree_scene.cpp
  reference/image_metrics.cpp
  reference/reference_command.cpp
  scene/camera.cpp
  scene/camera_path.cpp
  scene/config.cpp
  scene/config_reader.cpp
  scene/majorant_grid.cpp
  scene/mesh.cpp
  scene/mesh_import.cpp
  scene/procedural.cpp
  scene/scene.cpp
  scene/volume.cpp
  passes/volume_params.cpp
  passes/volume_pass.cpp
  passes/freepath_probe.cpp
  gpu_volume.cpp
  volume_data.cpp)
target_link_libraries(clusterlight_node
  PUBLIC clusterlight_compositor clusterlight_mpi PkgConfig::EPOXY PkgConfig::EGL glm::glm
         tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE CLI11::CLI11 OpenImageIO::OpenImageIO assimp::assimp OpenVDB::openvdb embree
          clusterlight_warnings)

file(GLOB CLUSTERLIGHT_SHADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag
  ${PROJECT_SOURCE_DIR}/shaders/*.comp ${PROJECT_SOURCE_DIR}/shaders/*/*.glsl
  ${PROJECT_SOURCE_DIR}/shaders/*/*.comp)
clusterlight_embed(TARGET clusterlight_node NAMESPACE cl FUNCTION embeddedShaders
  BASE ${PROJECT_SOURCE_DIR}/shaders FILES ${CLUSTERLIGHT_SHADERS})
clusterlight_embed(TARGET clusterlight_node NAMESPACE cl FUNCTION embeddedConfigs
  BASE ${PROJECT_SOURCE_DIR}/configs FILES ${PROJECT_SOURCE_DIR}/configs/default.toml)

# The git revision for the EXR metadata, refreshed at every build (cmake/revision.cmake).
set(CLUSTERLIGHT_GENERATED ${PROJECT_BINARY_DIR}/generated)
add_custom_target(clusterlight_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CLUSTERLIGHT_GENERATED}/clusterlight_revision.hpp -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CLUSTERLIGHT_GENERATED}/clusterlight_revision.hpp
  COMMENT "git revision")
add_dependencies(clusterlight_node clusterlight_revision)
target_include_directories(clusterlight_node PRIVATE ${CLUSTERLIGHT_GENERATED})

add_executable(clusterlight main.cpp)
target_link_libraries(clusterlight PRIVATE clusterlight_node clusterlight_warnings)
set_target_properties(clusterlight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
