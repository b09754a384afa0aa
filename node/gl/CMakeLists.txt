# OpenGL 4.5 on a headless EGL context: the context and its limits, RAII objects, programs from the
# embedded shaders, read-back, error checks.
add_library(clusterlight_gl STATIC
  check.cpp
  egl_context.cpp
  limits.cpp
  loop_budget.cpp
  program.cpp
  readback.cpp
  shader_source.cpp)
target_link_libraries(clusterlight_gl
  PUBLIC clusterlight_core PkgConfig::EPOXY PkgConfig::EGL glm::glm
  PRIVATE spdlog::spdlog clusterlight_warnings)
file(GLOB CLUSTERLIGHT_SHADERS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag
  ${PROJECT_SOURCE_DIR}/shaders/*.comp ${PROJECT_SOURCE_DIR}/shaders/*/*.glsl
  ${PROJECT_SOURCE_DIR}/shaders/*/*.comp)
clusterlight_embed(TARGET clusterlight_gl NAMESPACE cl FUNCTION embeddedShaders
  BASE ${PROJECT_SOURCE_DIR}/shaders FILES ${CLUSTERLIGHT_SHADERS})
