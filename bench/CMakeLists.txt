# Each bench/bench_NAME.cpp prints its own figures (real-time factors, rates, ratios).
file(GLOB DOFBOX_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${DOFBOX_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dofbox::dofbox CLI11::CLI11 dofbox_warnings)
endforeach()
