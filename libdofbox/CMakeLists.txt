# One concept per file: every .cpp under src/ is part of the library.
file(GLOB DOFBOX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(dofbox STATIC ${DOFBOX_SOURCES})
add_library(dofbox::dofbox ALIAS dofbox)
target_include_directories(dofbox PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(dofbox PUBLIC
  DOFBOX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DOFBOX_VERSION="${PROJECT_VERSION}")
target_link_libraries(dofbox
  PUBLIC Eigen3::Eigen Boost::system fmt::fmt tomlplusplus::tomlplusplus
         nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads PkgConfig::MATIO ${MUJOCO_LIBRARY} util
  PRIVATE dofbox_warnings)
