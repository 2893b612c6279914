# A program of one's own against the installed dofbox package (handout exercise 9):
#
#   cmake --install build --prefix ~/dofbox           # once, in the toolkit's checkout
#   cmake -S examples/student_gait -B build-gait -DCMAKE_PREFIX_PATH=~/dofbox
#   cmake --build build-gait && build-gait/student_gait --plan forward:2,stop:1,backward:2
cmake_minimum_required(VERSION 3.20)
project(student_gait LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Built inside the toolkit's own build too (its tests run it): there dofbox::dofbox is
# already a target.
if(NOT TARGET dofbox::dofbox)
  find_package(dofbox 0.1 REQUIRED)
endif()

add_executable(student_gait main.cpp keyboard.cpp simulated_truth.cpp)
target_link_libraries(student_gait PRIVATE dofbox::dofbox)
target_compile_options(student_gait PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion>)
