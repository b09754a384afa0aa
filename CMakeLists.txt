cmake_minimum_required(VERSION 3.25)
project(clusterlight VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Sanitizer builds (scripts/sanitize, scripts/fuzz): undefined behaviour ends the process like an
# address error, so a test or a fuzzer cannot run past it.
option(CLUSTERLIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLUSTERLIGHT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang), with ASan and UBSan" OFF)
if(CLUSTERLIGHT_SANITIZE OR CLUSTERLIGHT_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CLUSTERLIGHT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CLUSTERLIGHT_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings for our own targets only (set per target through this interface library).
add_library(clusterlight_warnings INTERFACE)
target_compile_options(clusterlight_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# GCC 12 reports std::string's operator+ ("text" + str) as an overlapping memcpy at -O2 (GCC bug
# 105329, a false positive inside libstdc++); it would drown real warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(clusterlight_warnings INTERFACE -Wno-restrict)
endif()

# SimGrid's SMPI (scripts/simulate): the GL-free modules and the compositing benchmark, built by
# smpicc/smpicxx into a folder of their own and run by smpirun on simulated platforms
# (bench/platforms/). Nothing else is built: no GL, no tests.
option(CLUSTERLIGHT_SMPI "Build core, decomp, mpi, compositor and the compositing benchmarks for SMPI" OFF)
if(CLUSTERLIGHT_SMPI)
  find_package(glm REQUIRED)
  find_package(Imath REQUIRED)
  # smpicxx brings SMPI's <mpi.h> and library itself.
  add_library(MPI::MPI_C INTERFACE IMPORTED)
  add_compile_definitions(CLUSTERLIGHT_SMPI=1)
  add_subdirectory(core)
  add_subdirectory(decomp)
  add_subdirectory(mpi)
  add_subdirectory(compositor)
  foreach(bench composite_bench composite_scale)
    add_executable(${bench} bench/${bench}.cpp)
    target_link_libraries(${bench} PRIVATE clusterlight_compositor clusterlight_warnings)
    set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  endforeach()
  add_executable(sharing_probe bench/sharing_probe.cpp)
  target_link_libraries(sharing_probe PRIVATE clusterlight_mpi clusterlight_warnings)
  set_target_properties(sharing_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  return()
endif()

# Dependencies: Debian 12 packages only, found by CMake or pkg-config (scripts/deps installs them).
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(glm REQUIRED)
find_package(Imath REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO target lists /usr/include/opencv4 (OpenCV is optional and not installed);
# drop include folders that do not exist so that the target is usable without OpenCV.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing)
foreach(_dir IN LISTS _oiio_includes)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
# Debian ships OpenVDB's find module here (docs/design.md, building on Debian 12).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)

include(cmake/embed_files.cmake)

add_subdirectory(core)
add_subdirectory(decomp)
add_subdirectory(mpi)
add_subdirectory(compositor)
add_subdirectory(node)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
