# The command line and what it writes: render and reference commands, config files on every rank,
# resources checked up front, EXR/PNG output, stats JSON, progress and logs.
add_library(clusterlight_app STATIC
  background_writer.cpp
  cli.cpp
  config_file.cpp
  logging.cpp
  output.cpp
  partial_files.cpp
  progress.cpp
  reference_command.cpp
  render_command.cpp
  resources.cpp
  stats.cpp)
target_link_libraries(clusterlight_app
  PUBLIC clusterlight_frame clusterlight_reference clusterlight_config spdlog::spdlog
         nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 OpenImageIO::OpenImageIO clusterlight_warnings)

# The git revision for the EXR metadata, refreshed at every build (cmake/revision.cmake).
set(CLUSTERLIGHT_GENERATED ${PROJECT_BINARY_DIR}/generated)
add_custom_target(clusterlight_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CLUSTERLIGHT_GENERATED}/clusterlight_revision.hpp -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CLUSTERLIGHT_GENERATED}/clusterlight_revision.hpp
  COMMENT "git revision")
add_dependencies(clusterlight_app clusterlight_revision)
target_include_directories(clusterlight_app PRIVATE ${CLUSTERLIGHT_GENERATED})

add_executable(clusterlight main.cpp)
target_link_libraries(clusterlight PRIVATE clusterlight_app clusterlight_warnings)
set_target_properties(clusterlight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS clusterlight RUNTIME DESTINATION bin)
