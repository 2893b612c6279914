# The library is eleven components, each a folder with its own include root
# (<component>/include/dofbox/<component>/...) and its own target dofbox::<component>.
# A component sees only the include roots of the components it links, so an include
# against the allowed direction (docs/architecture.md) fails to compile:
#
#   base -> module -> analysis, results -> bus -> robot -> sim -> sim_robot -> lab -> protocols -> dashboard
#   (and robot -> analysis: a robot's odometry; analysis -> sim_robot, privately)
#
# Third-party libraries are linked PRIVATE wherever no public header needs them, so
# that a component's users (and the fuzzers) do not inherit MuJoCo, matio or Boost.

# dofbox_component(NAME SOURCES ... [PUBLIC ...] [PRIVATE ...])
function(dofbox_component name)
  cmake_parse_arguments(arg "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/)
  add_library(dofbox_${name} STATIC ${arg_SOURCES})
  add_library(dofbox::${name} ALIAS dofbox_${name})
  set_target_properties(dofbox_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME dofbox_${name})
  target_include_directories(dofbox_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Warnings only while building here: the exported package does not carry them.
  target_link_libraries(dofbox_${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} $<BUILD_INTERFACE:dofbox_warnings>)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY DOFBOX_COMPONENTS dofbox_${name})
endfunction()

dofbox_component(base
  SOURCES atomic_file.cpp clock.cpp data_file.cpp install_paths.cpp interrupt.cpp linear_fit.cpp real_time_pacer.cpp
          sample_statistics.cpp strict_number.cpp
  PUBLIC fmt::fmt tomlplusplus::tomlplusplus Threads::Threads)
configure_file(base/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dofbox/base/version.hpp @ONLY)
target_include_directories(dofbox_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/dofbox/base/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dofbox/base)
target_compile_definitions(dofbox_base PRIVATE
  DOFBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DOFBOX_BINARY_DIR="${PROJECT_BINARY_DIR}"
  DOFBOX_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/dofbox")

dofbox_component(module
  SOURCES dc_motor.cpp firmware.cpp fixed_point_pid.cpp module_load.cpp module_parameters.cpp
          module_plant.cpp module_sensors.cpp module_variation.cpp reducer.cpp register_map.cpp torque_rating.cpp
  PUBLIC dofbox::base)


dofbox_component(results
  SOURCES csv_log.cpp mat_file.cpp plausibility.cpp result_folder.cpp result_writer.cpp summary_json.cpp
          upstream_result.cpp
  PUBLIC dofbox::base nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::MATIO)

dofbox_component(bus
  SOURCES bus_errors.cpp devantech_adapter.cpp i2c_address.cpp i2c_dev_transport.cpp module_bus.cpp module_commands.cpp
          dialect_description.cpp dialect_identification.cpp port_holders.cpp serial_transport.cpp translator_client.cpp
          translator_codec.cpp transport.cpp wire_time.cpp
  PUBLIC dofbox::module
  PRIVATE Boost::system)

dofbox_component(robot
  SOURCES robot_description.cpp robot_gait.cpp robot_kinematics.cpp
  PUBLIC dofbox::module Eigen3::Eigen)

# robot: the robot's own odometry (robot_odometry.hpp) poses the robot description.
dofbox_component(analysis
  SOURCES backlash_analysis.cpp chain_odometry.cpp contact_odometry.cpp efficiency_analysis.cpp module_linear_model.cpp pd_design.cpp
          plant_identification.cpp position_loop_design.cpp resolution_analysis.cpp robot_odometry.cpp gait_stride.cpp step_metrics.cpp
          support_polygon.cpp transfer_function.cpp
  PUBLIC dofbox::module dofbox::robot
  PRIVATE Eigen3::Eigen)

dofbox_component(sim
  SOURCES devantech_emulation.cpp in_process_transport.cpp pseudo_terminal.cpp pty_device_host.cpp simulated_bench.cpp
          simulated_module.cpp simulated_step_check.cpp translator_device.cpp
  PUBLIC dofbox::bus
  PRIVATE util)

# The only component that links MuJoCo; its headers forward-declare mjModel/mjData.
# Pictures and videos (robot_renderer.hpp): MuJoCo's renderer on a headless EGL context.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PNG REQUIRED)
# The live view (robot_view_window.hpp): a GLFW window, on a thread of its own.
find_package(glfw3 REQUIRED)
dofbox_component(sim_robot
  SOURCES gait_playback.cpp robot_bench.cpp robot_dynamics.cpp robot_geometry.cpp robot_mjcf.cpp
          robot_module_drive.cpp robot_world.cpp robot_look.cpp robot_renderer.cpp robot_video.cpp robot_view_window.cpp robot_floor_rest.cpp
          overlay_lines.cpp encoder_posed_robot.cpp gl_libraries_kept_loaded.cpp film_strip.cpp
  PUBLIC dofbox::sim dofbox::robot
  PRIVATE dofbox::analysis dofbox::mujoco OpenGL::EGL PNG::PNG glfw)

# The bench side of a program: opening the bench, operators, the exercise lifecycle.
# Its public headers name no simulation header (checked by dofbox_bench_side_headers
# below); the simulated bench it can open is linked privately.
dofbox_component(lab
  SOURCES bench_connection.cpp bench_operator.cpp bus_trace.cpp exercise.cpp gait_run_log.cpp gait_run_record.cpp
          gait_streaming.cpp position_moves.cpp
          protocol_context.cpp simulated_operator.cpp exercise_video.cpp exercise_view.cpp robot_wait_clock.cpp
          upstream_input.cpp keep_alive.cpp register_values.cpp module_limits.cpp
  PUBLIC dofbox::bus dofbox::results dofbox::robot CLI11::CLI11
  PRIVATE dofbox::sim_robot)

dofbox_component(protocols
  SOURCES backlash_exercise.cpp efficiency_exercise.cpp efficiency_experiment.cpp pd_design_exercise.cpp
          gait_control.cpp joint_trajectory_check.cpp max_mass_sweep.cpp
          resolution_exercise.cpp robot_design_report.cpp robot_speed_run.cpp step_response_exercise.cpp transfer_function_exercise.cpp
  PUBLIC dofbox::lab dofbox::analysis dofbox::sim dofbox::sim_robot)

# The dashboard (`dofbox dashboard`): the page's HTTP + WebSocket server (Boost.Beast,
# header-only, on Asio: only in its sources) and the bus side it drives.
dofbox_component(dashboard
  SOURCES dashboard_bench.cpp dashboard_messages.cpp dashboard_server.cpp step_model.cpp
  PUBLIC dofbox::protocols
  PRIVATE Boost::system)

# The umbrella: everything, for the exercises, tools and tests.
add_library(dofbox INTERFACE)
add_library(dofbox::dofbox ALIAS dofbox)
set_target_properties(dofbox PROPERTIES EXPORT_NAME dofbox)
target_link_libraries(dofbox INTERFACE dofbox::protocols dofbox::dashboard dofbox::sim_robot dofbox::mujoco)
set_property(GLOBAL APPEND PROPERTY DOFBOX_COMPONENTS dofbox)

# Enforcement of the bench side: every public header of bus and lab (except the
# simulated operator, which is simulation by name) compiles on its own with only the
# include roots a real-bench program has. A header that includes sim/ or sim_robot/
# fails here.
file(GLOB dofbox_bench_headers CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/bus/include/dofbox/bus/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lab/include/dofbox/lab/*.hpp)
list(FILTER dofbox_bench_headers EXCLUDE REGEX "simulated_operator\\.hpp$")
set(dofbox_bench_tus)
foreach(header ${dofbox_bench_headers})
  get_filename_component(stem ${header} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/bench_side/${stem}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${header}\"\n")
  list(APPEND dofbox_bench_tus ${tu})
endforeach()
add_library(dofbox_bench_side_headers OBJECT ${dofbox_bench_tus})
target_include_directories(dofbox_bench_side_headers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lab/include)
target_link_libraries(dofbox_bench_side_headers PRIVATE dofbox::bus dofbox::results dofbox::robot CLI11::CLI11)

# Installation (`cmake --install build --prefix P`): every component's static library
# and the umbrella in one export set, dofboxTargets.cmake, read by
# P/lib/cmake/dofbox/dofboxConfig.cmake (cmake/dofboxConfig.cmake.in, written by the
# top-level CMakeLists.txt) as dofbox::<component> and dofbox::dofbox. dofbox_mujoco is
# exported as an empty dofbox::mujoco that the package config fills with the MuJoCo
# found on the user's machine.
get_property(dofbox_exported_targets GLOBAL PROPERTY DOFBOX_COMPONENTS)
install(TARGETS ${dofbox_exported_targets} dofbox_mujoco
        EXPORT dofboxTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT dofboxTargets
        NAMESPACE dofbox::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dofbox)
