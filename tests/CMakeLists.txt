find_package(GTest REQUIRED)
include(GoogleTest)
# One test file per library header: tests/test_NAME.cpp.
file(GLOB DOFBOX_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dofbox_tests ${DOFBOX_TEST_SOURCES})
target_link_libraries(dofbox_tests PRIVATE dofbox::dofbox GTest::gtest GTest::gtest_main GTest::gmock dofbox_warnings)
target_compile_definitions(dofbox_tests PRIVATE DOFBOX_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  DOFBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dofbox_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# Command-line checks (scripts/tests/*.sh): each runs built programs end to end.
file(GLOB DOFBOX_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${DOFBOX_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  # A check that cannot run here exits 77 (tests/cli/skips.bash): skipped, not passed.
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77)
  # The bench fault suite: programs stopped at their prompts against dofbox-sim
  # (ctest -L bench-faults).
  if(name MATCHES "^bench_faults_")
    set_tests_properties(cli.${name} PROPERTIES LABELS bench-faults)
  endif()
endforeach()

# The shell blocks of README.md and docs/*.md marked runnable (<!-- runnable -->) run and
# print what the docs say they print.
add_test(NAME docs.runnable_blocks
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_runner.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})

# The components' direction is enforced by the build (docs/architecture.md): this
# translation unit of "bus" includes a header of "sim" and must fail to compile for
# want of the header.
add_library(architecture_bus_includes_sim OBJECT EXCLUDE_FROM_ALL architecture/bus_includes_sim.cpp)
target_link_libraries(architecture_bus_includes_sim PRIVATE dofbox::bus)
add_test(NAME architecture.bus_including_sim_does_not_compile
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target architecture_bus_includes_sim)
set_tests_properties(architecture.bus_including_sim_does_not_compile PROPERTIES
  PASS_REGULAR_EXPRESSION "dofbox/sim/simulated_bench\\.hpp: No such file or directory")
# Third-party headers live in /usr/include, where every target finds them, so the bench
# side's freedom from MuJoCo and matio is checked on what the compiler actually read:
# the dependency files of dofbox_bench_side_headers (every public bus/lab header).
add_test(NAME architecture.bench_side_headers_read_no_simulation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/bench_side_includes.sh
                 ${CMAKE_BINARY_DIR}/libdofbox/CMakeFiles/dofbox_bench_side_headers.dir ${CMAKE_BINARY_DIR})

# A sanitized build also runs a program with planted bugs (tests/sanitizers/canary.cpp):
# each test passes only when its sanitizer names the bug, so a sanitized run that has
# silently lost its instrumentation fails. The canary reports on its own stderr (its
# ASAN_OPTIONS replace check.sh's log_path, which would fail the run on purpose).
if(DOFBOX_SANITIZE)
  add_executable(sanitizer_canary sanitizers/canary.cpp)
  # -O0 keeps the planted bugs as written: no folding of the overflow, no hoisting.
  target_compile_options(sanitizer_canary PRIVATE -O0)
  foreach(case "heap-overflow;AddressSanitizer: heap-buffer-overflow"
               "signed-overflow;runtime error: signed integer overflow"
               "leak;LeakSanitizer: detected memory leaks")
    list(GET case 0 mode)
    list(GET case 1 expected)
    string(REPLACE "-" "_" test_name "${mode}")
    add_test(NAME sanitizers.catches_${test_name} COMMAND sanitizer_canary ${mode})
    set_tests_properties(sanitizers.catches_${test_name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${expected}"
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1;LSAN_OPTIONS=")
  endforeach()
endif()
