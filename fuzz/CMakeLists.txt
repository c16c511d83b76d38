# libFuzzer targets (MODE13_FUZZ=ON, clang): one per parser. tools/fuzz builds and runs them.
add_library(mode13_fuzz_targets STATIC targets.cpp)
target_link_libraries(mode13_fuzz_targets PUBLIC mode13_load)
foreach(target obj mtl palette vec3 scene ramp_spec)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE mode13_fuzz_targets)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
