# Each tools/NAME.cpp is one command-line program (dofbox, dofbox-sim, ...).
file(GLOB DOFBOX_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${DOFBOX_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dofbox::dofbox CLI11::CLI11 dofbox_warnings)
endforeach()
