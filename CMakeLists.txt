cmake_minimum_required(VERSION 3.22)
project(ala VERSION 0.1 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Deterministic floating point: no -ffast-math, no FMA contraction differences between
# translation units; one thread and many threads must give the same bytes.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter -ffp-contract=off)

# --- Dependencies: all from Debian 12 packages (see .ci/setup.sh) ---------------------------
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenImageIO's CMake config names /usr/include/opencv4 (absent without OpenCV) and then
# refuses to generate; its pkg-config file works.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# FLANN is used header-only (its kd-trees); flann.pc requires hdf5, which we do not need.
# Its serialisation headers include lz4.
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
add_library(flann_headers INTERFACE)
target_include_directories(flann_headers SYSTEM INTERFACE ${FLANN_INCLUDE_DIR})
target_link_libraries(flann_headers INTERFACE PkgConfig::LZ4)

add_subdirectory(framework)
add_subdirectory(lighting)

add_subdirectory(tests/bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
