# Each tools/NAME.cpp is one command-line program (dofbox, dofbox-sim, ...). Targets are
# named tool_NAME (the library already owns the target name "dofbox"); the executable
# keeps NAME.
file(GLOB DOFBOX_TOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${DOFBOX_TOOLS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(tool_${name} ${src})
  set_target_properties(tool_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(tool_${name} PRIVATE dofbox::dofbox CLI11::CLI11 dofbox_warnings)
  install(TARGETS tool_${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND tool_targets tool_${name})
endforeach()
set(DOFBOX_TOOL_TARGETS ${tool_targets} PARENT_SCOPE)
