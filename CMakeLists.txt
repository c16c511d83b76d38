cmake_minimum_required(VERSION 3.25)
project(mode13 LANGUAGES CXX VERSION 0.1)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
include(cmake/checks.cmake)  # MODE13_SANITIZE, MODE13_FUZZ
# OFF leaves out the platform layer (window, OSMesa, GIF, GL timing) and what needs it (the
# tests, capture, demo, bench, palette): core, loading, PNG/raw output and `mode13 render`
# remain, which is what cross-compiles (tools/cross, cmake/toolchain-*.cmake).
option(MODE13_BUILD_PLATFORM "Build the platform layer and the subcommands that need it" ON)

find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# The per-frame pipeline: integer arithmetic only (tests/check_no_float.sh proves it).
add_library(mode13_core STATIC
  src/core/angle.cpp
  src/core/vec.cpp
  src/core/raster.cpp
  src/core/pipeline.cpp)
target_include_directories(mode13_core PUBLIC include)

# Loading: OBJ files, built-in shapes, fitting, normals, palettes, scene options.
# Floating point is allowed here.
add_library(mode13_load STATIC
  src/load/files.cpp
  src/load/obj.cpp
  src/load/clean.cpp
  src/load/shapes.cpp
  src/load/prepare.cpp
  src/load/palette.cpp
  src/load/ramp_spec.cpp
  src/load/live_palette.cpp
  src/load/scene.cpp
  src/load/scene_file.cpp
  src/load/materials.cpp)
target_link_libraries(mode13_load PUBLIC mode13_core)
# What is computed here in double (fitting, normals, shapes, degrees to angles) is rounded
# into the pipeline's fixed point, so it must round alike on every machine (README, "The
# same frame everywhere"): no fused multiply-add (GCC contracts a*b+c by default in GNU
# mode, and AArch64 has FMA), and on 32-bit x86 SSE2 doubles, not the x87's 80-bit registers.
target_compile_options(mode13_load PRIVATE -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(i.86|x86)$")
  target_compile_options(mode13_load PRIVATE -msse2 -mfpmath=sse)
endif()
# Ramp specs are TOML (toml++). The built-in palette is assets/palettes/default.toml,
# embedded at configure time as a string literal in a generated header (CMake re-runs when
# the file changes).
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
target_link_libraries(mode13_load PRIVATE PkgConfig::TOMLPLUSPLUS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS assets/palettes/default.toml)
file(READ assets/palettes/default.toml MODE13_DEFAULT_PALETTE_SPEC)
configure_file(cmake/default_palette_spec.hpp.in
               generated/mode13_generated/default_palette_spec.hpp @ONLY)
target_include_directories(mode13_load PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Files out: PNG (libpng) and raw frames.
add_library(mode13_io STATIC src/io/image_io.cpp)
target_link_libraries(mode13_io PUBLIC mode13_load PNG::PNG)

# Platform: the presenter (OpenGL, shared), its two targets (GLFW window, OSMesa offscreen),
# GIF output, the overlay font. It links neither libGL nor libOSMesa: GLFW dlopens libGL,
# offscreen_osmesa.cpp dlopens libOSMesa, and the presenter takes GL through their
# get-proc-address, so the two sets of gl* symbols never meet (include/mode13/present.hpp).
if(MODE13_BUILD_PLATFORM)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  find_package(glfw3 3.3 CONFIG REQUIRED)
  find_package(GIF REQUIRED)
  add_library(mode13_platform STATIC
    src/platform/presenter_gl.cpp
    src/platform/offscreen_osmesa.cpp
    src/platform/llvmpipe_timer.cpp
    src/platform/window_glfw.cpp
    src/platform/gif.cpp
    src/platform/overlay.cpp
    src/platform/swatch.cpp)
  target_link_libraries(mode13_platform PUBLIC mode13_io glfw GIF::GIF ${CMAKE_DL_LIBS})
endif()

# The double-precision reference renderer and the error metrics: the yardstick of
# `mode13 bench` and of the tests. Floating point is allowed here.
add_library(mode13_reference STATIC
  src/reference/reference.cpp
  src/reference/error_metrics.cpp
  src/reference/measure.cpp)
target_link_libraries(mode13_reference PUBLIC mode13_load)

add_executable(mode13 src/app/main.cpp src/app/render_command.cpp src/app/report.cpp)
if(MODE13_BUILD_PLATFORM)
  target_sources(mode13 PRIVATE src/app/capture_command.cpp src/app/demo_command.cpp
    src/app/bench_command.cpp src/app/palette_command.cpp)
  target_link_libraries(mode13 PRIVATE mode13_platform)
  target_compile_definitions(mode13 PRIVATE MODE13_PLATFORM=1)
endif()
# mode13_reference: the bench's yardstick, and its quality settings for render --quality.
target_link_libraries(mode13 PRIVATE mode13_io mode13_reference CLI11::CLI11)
# `mode13 bench` finds assets/l_prism.obj here unless given --assets.
target_compile_definitions(mode13 PRIVATE MODE13_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# Writes the built-in shapes and palette into assets/ (tools/make_assets).
add_executable(make_assets tools/make_assets.cpp)
target_link_libraries(make_assets PRIVATE mode13_io)

# Stage micro-benchmarks (Google Benchmark), run by hand: build-dir/benchmarks/mode13_stages.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(benchmarks)
endif()

include(CTest)
# The tests use the platform layer (OSMesa for accuracy, the presenter, capture, the demo);
# a build without it is checked by tools/cross instead.
if(BUILD_TESTING AND MODE13_BUILD_PLATFORM)
  add_subdirectory(tests)
endif()
if(MODE13_FUZZ)
  add_subdirectory(fuzz)
endif()
