# libFuzzer targets (clang, -DCLUSTERLIGHT_FUZZ=ON; scripts/fuzz builds and runs them). The whole
# build is instrumented with ASan and UBSan; only these executables link libFuzzer's main.
add_executable(config_fuzz config_fuzz.cpp)
target_link_libraries(config_fuzz PRIVATE clusterlight_app clusterlight_warnings)
add_executable(run_length_fuzz run_length_fuzz.cpp)
target_link_libraries(run_length_fuzz PRIVATE clusterlight_compositor clusterlight_warnings)
foreach(target config_fuzz run_length_fuzz)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# The fixed findings, replayed (ctest in build-fuzz/): each must now run clean.
add_test(NAME fuzz.regressions.run_length
         COMMAND run_length_fuzz -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/run_length_fuzz)
add_test(NAME fuzz.regressions.config
         COMMAND config_fuzz -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regressions/config_fuzz)
