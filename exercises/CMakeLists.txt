# Each exercises/exNN_name.cpp is one exercise of the handout: a short main composing
# library pieces.
file(GLOB DOFBOX_EXERCISES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ex*.cpp)
foreach(src ${DOFBOX_EXERCISES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dofbox::dofbox CLI11::CLI11 dofbox_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND exercise_targets ${name})
endforeach()
set(DOFBOX_EXERCISE_TARGETS ${exercise_targets} PARENT_SCOPE)
