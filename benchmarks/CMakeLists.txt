# Stage micro-benchmarks (Google Benchmark). Run by hand, never by ctest:
#   cmake --build build --target mode13_stages && build/benchmarks/mode13_stages
add_executable(mode13_stages stages.cpp)
target_link_libraries(mode13_stages PRIVATE mode13_load mode13_reference benchmark::benchmark)
target_include_directories(mode13_stages PRIVATE ${MODE13_CORE_INTERNAL_INCLUDE})  # kernels/choice.hpp
target_compile_definitions(mode13_stages PRIVATE MODE13_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# Loading an OBJ file (parse, clean, read, prepare):
#   cmake --build build --target mode13_load_benchmarks && build/benchmarks/mode13_load_benchmarks
add_executable(mode13_load_benchmarks load.cpp)
target_link_libraries(mode13_load_benchmarks PRIVATE mode13_load benchmark::benchmark)
