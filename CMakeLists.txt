cmake_minimum_required(VERSION 3.20)
project(dofbox VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DOFBOX_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(DOFBOX_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(DOFBOX_BUILD_FUZZERS "Build libFuzzer harnesses (needs clang)" OFF)

# Every executable (exercises, tools, benchmarks, tests) lands in build/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# MuJoCo 2.2.2 ships no pkg-config file and its CMake config needs libqhull-dev;
# the plain library and header are enough (see shared/notes/facts.md).
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)

# Warnings live on an interface target linked privately, so users of the library
# do not inherit them.
add_library(dofbox_warnings INTERFACE)
target_compile_options(dofbox_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

add_subdirectory(libdofbox)
add_subdirectory(tools)
add_subdirectory(exercises)

if(DOFBOX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOFBOX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DOFBOX_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
