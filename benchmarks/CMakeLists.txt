# Stage micro-benchmarks (Google Benchmark). Run by hand, never by ctest:
#   cmake --build build --target mode13_stages && build/benchmarks/mode13_stages
add_executable(mode13_stages stages.cpp)
target_link_libraries(mode13_stages PRIVATE mode13_load benchmark::benchmark)
