# The examples: one file, one idea each (raylib's examples). Built by the default build, run
# by the test suite (tests/CMakeLists.txt). A program of your own links the same targets
# from an installed mode13: find_package(mode13) and mode13::io, mode13::platform, ...
function(mode13_example name)
  add_executable(${name} ${name}.cpp)
  mode13_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

mode13_example(hello_frame mode13::io)
mode13_example(ci_check mode13::io)
mode13_example(own_loop mode13::platform)
mode13_example(palette_effects mode13::platform)
mode13_example(timeline mode13::io)
