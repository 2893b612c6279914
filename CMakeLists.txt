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

# Sanitizers on every project target, compile and link: -DDOFBOX_SANITIZE=address,undefined
# (scripts/check.sh --sanitize builds so into build-sanitize/). UBSan reports are fatal.
# The fuzz build defaults to address,undefined and adds the fuzzer's coverage
# instrumentation, so the harnesses link the same component targets as everything else.
set(DOFBOX_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every project target (empty: none)")
if(DOFBOX_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DOFBOX_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT DOFBOX_SANITIZE)
    set(DOFBOX_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(DOFBOX_SANITIZE)
  # GCC's -Wmaybe-uninitialized gives false alarms under ASan (std::regex, std::function);
  # the plain build keeps the warning.
  add_compile_options(-fsanitize=${DOFBOX_SANITIZE} -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=${DOFBOX_SANITIZE})
endif()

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
# MuJoCo as one target: linked privately by the robot simulation (dofbox::sim_robot),
# publicly only by the umbrella, for programs that call mj_* themselves.
add_library(dofbox_mujoco INTERFACE)
add_library(dofbox::mujoco ALIAS dofbox_mujoco)
set_target_properties(dofbox_mujoco PROPERTIES EXPORT_NAME mujoco)
# The paths are this machine's: the installed package's config finds MuJoCo again.
target_link_libraries(dofbox_mujoco INTERFACE $<BUILD_INTERFACE:${MUJOCO_LIBRARY}>)
target_include_directories(dofbox_mujoco SYSTEM INTERFACE $<BUILD_INTERFACE:${MUJOCO_INCLUDE_DIR}>)

# Warnings live on an interface target linked privately, so users of the library
# do not inherit them.
add_library(dofbox_warnings INTERFACE)
target_compile_options(dofbox_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

include(GNUInstallDirs)
add_subdirectory(libdofbox)
add_subdirectory(tools)
add_subdirectory(exercises)
# The exercise-9 template students copy (docs/writing-your-own-program.md), built here so
# that the tests run it as a student's program (build/bin/student_gait); its own
# CMakeLists.txt builds it against the installed package.
option(DOFBOX_BUILD_EXAMPLES "Build examples/student_gait into build/bin" ${PROJECT_IS_TOP_LEVEL})
if(DOFBOX_BUILD_EXAMPLES)
  add_subdirectory(examples/student_gait)
endif()
# What scripts/lab.sh runs, and nothing else (scripts/build.sh --for lab).
add_custom_target(lab_programs DEPENDS ${DOFBOX_EXERCISE_TARGETS} ${DOFBOX_TOOL_TARGETS})

# The installable package (docs/writing-your-own-program.md): headers, static
# libraries and exercises/tools come from their folders' install rules; here the data
# and P/lib/cmake/dofbox/dofboxConfig.cmake + dofboxConfigVersion.cmake.
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dofbox)
include(CMakePackageConfigHelpers)
set(DOFBOX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dofbox)
set(DOFBOX_INSTALL_PACKAGE_DATADIR ${CMAKE_INSTALL_DATADIR}/dofbox)
configure_package_config_file(cmake/dofboxConfig.cmake.in ${PROJECT_BINARY_DIR}/cmake/dofboxConfig.cmake
  INSTALL_DESTINATION ${DOFBOX_INSTALL_CMAKEDIR}
  PATH_VARS DOFBOX_INSTALL_PACKAGE_DATADIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/dofboxConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/dofboxConfig.cmake ${PROJECT_BINARY_DIR}/cmake/dofboxConfigVersion.cmake
              cmake/dofbox_package_data.cpp.in
        DESTINATION ${DOFBOX_INSTALL_CMAKEDIR})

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
