# Benchmarks print figures; they are not tests. Each links only the layers it uses, so that the
# GPU check carries small closures (composite_bench: the compositor and MPI alone).
add_executable(frame_bench frame_bench.cpp)
target_link_libraries(frame_bench PRIVATE clusterlight_frame clusterlight_config clusterlight_warnings)

add_executable(composite_bench composite_bench.cpp)
target_link_libraries(composite_bench PRIVATE clusterlight_compositor clusterlight_warnings)

add_executable(composite_scale composite_scale.cpp)
target_link_libraries(composite_scale PRIVATE clusterlight_compositor clusterlight_warnings)

add_executable(sharing_probe sharing_probe.cpp)
target_link_libraries(sharing_probe PRIVATE clusterlight_mpi clusterlight_warnings)

add_executable(ao_quality ao_quality.cpp)
target_link_libraries(ao_quality PRIVATE clusterlight_app OpenImageIO::OpenImageIO
                                         clusterlight_warnings)
target_compile_definitions(ao_quality PRIVATE CLUSTERLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(post post.cpp)
target_link_libraries(post PRIVATE clusterlight_render clusterlight_reference clusterlight_config clusterlight_mpi
                                   clusterlight_warnings)

add_executable(freepath freepath.cpp)
target_link_libraries(freepath PRIVATE clusterlight_render clusterlight_config clusterlight_mpi
                                       clusterlight_warnings)
