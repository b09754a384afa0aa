# The config: TOML read and validated into the settings, --set overrides, the embedded default.
add_library(clusterlight_config STATIC
  config.cpp
  config_reader.cpp)
target_link_libraries(clusterlight_config
  PUBLIC clusterlight_settings tomlplusplus::tomlplusplus
  PRIVATE clusterlight_scene clusterlight_warnings)
clusterlight_embed(TARGET clusterlight_config NAMESPACE cl FUNCTION embeddedConfigs
  BASE ${PROJECT_SOURCE_DIR}/configs FILES ${PROJECT_SOURCE_DIR}/configs/default.toml)
