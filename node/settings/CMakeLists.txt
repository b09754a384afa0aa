# The settings structs with their defaults, ranges and enum tables: what a config can say.
add_library(clusterlight_settings INTERFACE)
target_link_libraries(clusterlight_settings INTERFACE clusterlight_core clusterlight_compositor glm::glm
                                                      nlohmann_json::nlohmann_json)
