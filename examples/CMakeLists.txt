# The examples: one file, one idea each (raylib's examples). Built by mode13's own build and
# run by its test suite (tests/CMakeLists.txt); installed with mode13-dev in
# share/doc/mode13-dev/examples, where this file builds them against the installed package:
#   cmake -S /usr/share/doc/mode13-dev/examples -B build && cmake --build build
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(mode13_examples LANGUAGES CXX)
  find_package(mode13 0.1 REQUIRED)
endif()

function(mode13_example name)
  add_executable(${name} ${name}.cpp)
  if(COMMAND mode13_target_defaults)  # inside mode13's build: its warnings
    mode13_target_defaults(${name})
  endif()
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

mode13_example(hello_frame mode13::io)
mode13_example(ci_check mode13::io)
mode13_example(own_loop mode13::platform)
mode13_example(palette_effects mode13::platform)
mode13_example(timeline mode13::io)
mode13_example(demo_video mode13::video)
