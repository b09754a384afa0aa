# The words every module speaks: the error lanes and checks, Region and Bounds, enum tables, host
# memory. Depends on no other module (glm for vectors).
add_library(clusterlight_core STATIC
  bounds.cpp
  check.cpp
  errors.cpp
  host_memory.cpp)
target_include_directories(clusterlight_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clusterlight_core PUBLIC glm::glm PRIVATE clusterlight_warnings)
