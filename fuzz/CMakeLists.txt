# libFuzzer harnesses (clang only): cmake -S . -B build-fuzz -DDOFBOX_BUILD_FUZZERS=ON
#   -DCMAKE_CXX_COMPILER=clang++ ; scripts/fuzz.sh does this and runs each harness.
# The library is compiled a second time here, instrumented for coverage and with
# AddressSanitizer + UndefinedBehaviorSanitizer, so the fuzzers see inside it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DOFBOX_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(DOFBOX_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
# Only what the harnesses reach (codecs, device, simulated modules, data files, robot
# and gait parsers), so that the instrumented build stays small.
set(DOFBOX_FUZZ_LIB_SOURCES)
foreach(n bus_errors clock data_file dc_motor firmware fixed_point_pid in_process_transport module_load
          module_parameters module_plant module_sensors module_variation reducer register_map
          robot_description robot_gait robot_mjcf robot_world simulated_bench simulated_module
          translator_codec translator_device transport wire_time)
  list(APPEND DOFBOX_FUZZ_LIB_SOURCES ${PROJECT_SOURCE_DIR}/libdofbox/src/${n}.cpp)
endforeach()
add_library(dofbox_fuzz_lib STATIC ${DOFBOX_FUZZ_LIB_SOURCES})
target_include_directories(dofbox_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/libdofbox/include ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(dofbox_fuzz_lib PUBLIC
  DOFBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DOFBOX_VERSION="${PROJECT_VERSION}")
target_compile_options(dofbox_fuzz_lib PUBLIC ${DOFBOX_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_options(dofbox_fuzz_lib PUBLIC -fsanitize=address,undefined)
target_link_libraries(dofbox_fuzz_lib
  PUBLIC Eigen3::Eigen Boost::system fmt::fmt tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json Threads::Threads PkgConfig::MATIO ${MUJOCO_LIBRARY} util)

# Each fuzz/fuzz_NAME.cpp is one harness: build/bin/fuzz_NAME.
file(GLOB DOFBOX_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DOFBOX_FUZZERS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE dofbox_fuzz_lib)
endforeach()
