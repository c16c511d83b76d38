cmake_minimum_required(VERSION 3.25)
project(mode13 LANGUAGES CXX VERSION 0.1.0
        DESCRIPTION "An integer-only, DOS-style 3D demo engine (320x200, 256 colours)")

# As the top-level project mode13 builds everything; as a subproject (add_subdirectory,
# FetchContent) only its libraries and the executable, and it installs nothing unless asked
# (fmt's FMT_MASTER_PROJECT). Nothing here sets a flag, a build type or a standard for the
# parent: warnings and the C++ standard are properties of mode13's own targets.
option(MODE13_BUILD_TESTS "Build the tests (ctest)" ${PROJECT_IS_TOP_LEVEL})
option(MODE13_BUILD_EXAMPLES "Build examples/" ${PROJECT_IS_TOP_LEVEL})
option(MODE13_BUILD_BENCHMARKS "Build benchmarks/ (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(MODE13_BUILD_TOOLS "Build the asset generator in tools/" ${PROJECT_IS_TOP_LEVEL})
option(MODE13_INSTALL "Generate the install rules and the CPack package" ${PROJECT_IS_TOP_LEVEL})
option(MODE13_BUILD_PLATFORM
       "Build the platform layer (GLFW window, OSMesa offscreen, GIF, the mode13 executable)" ON)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
include(cmake/checks.cmake)  # MODE13_SANITIZE, MODE13_FUZZ
include(cmake/sources.cmake)  # the libraries' source lists

# Every mode13 target: C++20 (public: the headers need it) and, inside mode13 only, warnings.
function(mode13_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# A library target mode13_NAME, exported as mode13::NAME (an alias makes the same name work
# in a parent project's build).
function(mode13_library name)
  add_library(mode13_${name} STATIC ${ARGN})
  add_library(mode13::${name} ALIAS mode13_${name})
  set_target_properties(mode13_${name} PROPERTIES EXPORT_NAME ${name})
  mode13_target_defaults(mode13_${name})
endfunction()

find_package(PNG REQUIRED)
find_package(tomlplusplus 3 CONFIG REQUIRED)

# <mode13/version.hpp>, from the project version (generated into the build tree).
set(MODE13_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${MODE13_GENERATED_INCLUDE}/mode13/version.hpp @ONLY)

# The per-frame pipeline: integer arithmetic only (tests/check_no_float.sh proves it), and no
# platform header (tests/check_core_headers.sh).
mode13_library(core ${mode13_core_sources})
target_include_directories(mode13_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${MODE13_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
include(src/core/kernels/kernels.cmake)  # each instruction set's kernels with its own flags

# Loading: OBJ files, built-in shapes, fitting, normals, palettes, scene options.
# Floating point is allowed here.
mode13_library(load ${mode13_load_sources})
target_link_libraries(mode13_load PUBLIC mode13_core)
# Ramp specs are TOML (toml++). The built-in palette is assets/palettes/default.toml,
# embedded at configure time as a string literal in a generated header (CMake re-runs when
# the file changes).
target_link_libraries(mode13_load PRIVATE tomlplusplus::tomlplusplus)
# data_dir() (data.hpp) of a program built in this build tree: the build's copy of the
# run-time files. The installed package sets the installed folder instead
# (cmake/mode13Config.cmake.in).
target_compile_definitions(mode13_load INTERFACE
  $<BUILD_INTERFACE:MODE13_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/share/mode13">)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS assets/palettes/default.toml)
file(READ assets/palettes/default.toml MODE13_DEFAULT_PALETTE_SPEC)
configure_file(cmake/default_palette_spec.hpp.in
               generated/mode13_generated/default_palette_spec.hpp @ONLY)
target_include_directories(mode13_load PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# What is computed here in double (fitting, normals, shapes, degrees to angles) is rounded
# into the pipeline's fixed point, so it must round alike on every machine (docs/accuracy.md,
# "The same frame everywhere"): no fused multiply-add (GCC contracts a*b+c by default in GNU
# mode, and AArch64 has FMA), and on 32-bit x86 SSE2 doubles, not the x87's 80-bit registers.
target_compile_options(mode13_load PRIVATE -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(i.86|x86)$")
  target_compile_options(mode13_load PRIVATE -msse2 -mfpmath=sse)
endif()

# Files out: PNG (libpng) and raw frames.
mode13_library(io src/io/image_io.cpp ${mode13_frame_file_sources})
target_link_libraries(mode13_io PUBLIC mode13_load PNG::PNG)

# The double-precision reference renderer and the error metrics: the yardstick of
# `mode13 bench` and of the tests. Floating point is allowed here.
mode13_library(reference ${mode13_reference_sources})
target_link_libraries(mode13_reference PUBLIC mode13_load)

set(mode13_exported core load io reference)

# Platform: the presenter (OpenGL, shared), its two targets (GLFW window, OSMesa offscreen),
# GIF output, the overlay font, and the subcommands built on them. It links neither libGL nor
# libOSMesa: GLFW dlopens libGL, offscreen_osmesa.cpp dlopens libOSMesa, and the presenter
# takes GL through their get-proc-address, so the two sets of gl* symbols never meet
# (include/mode13/present.hpp).
if(MODE13_BUILD_PLATFORM)
  find_package(glfw3 3.3 CONFIG REQUIRED)
  find_package(GIF REQUIRED)
  mode13_library(platform ${mode13_presenter_sources}
    src/platform/offscreen_osmesa.cpp
    src/platform/llvmpipe_timer.cpp
    src/platform/gif.cpp
    src/platform/loop.cpp)
  target_link_libraries(mode13_platform PUBLIC mode13_io glfw GIF::GIF ${CMAKE_DL_LIBS})
  list(APPEND mode13_exported platform)

  # A demo's music: tracker modules played by libopenmpt (music.hpp), for the window's sound
  # and video capture. Built with the platform layer, which is what plays or captures it.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(libopenmpt REQUIRED IMPORTED_TARGET libopenmpt)
  mode13_library(music src/music/music.cpp src/music/clock.cpp)
  target_link_libraries(mode13_music PUBLIC mode13_load PkgConfig::libopenmpt)
  list(APPEND mode13_exported music)

  # The window's sound: a Music through the default device, over SDL2's audio subsystem
  # alone (platform/audio.hpp; src/platform/audio_sdl.cpp says why SDL2).
  # SDL2's headers only: the library is opened by the first device (audio_sdl.cpp says why).
  find_package(SDL2 CONFIG REQUIRED)
  target_sources(mode13_platform PRIVATE src/platform/audio_sdl.cpp)
  target_include_directories(mode13_platform PRIVATE $<TARGET_PROPERTY:SDL2::SDL2,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(mode13_platform PUBLIC mode13_music)

  # Video files with their sound (video.hpp): ffmpeg's libraries encode and mux, for
  # `capture --demo --out FILE.mp4|.webm|.mkv`. Their headers only: the libraries are opened
  # at the first video (src/video/ffmpeg.hpp), not linked, since loading them costs every
  # program that links mode13::video some 45 ms at start.
  pkg_check_modules(libav REQUIRED libavformat libavcodec libavutil libswscale)
  mode13_library(video src/video/video.cpp src/video/ffmpeg.cpp)
  target_include_directories(mode13_video PRIVATE ${libav_INCLUDE_DIRS})
  target_link_libraries(mode13_video PUBLIC mode13_music ${CMAKE_DL_LIBS})
  list(APPEND mode13_exported video)
endif()

# The executable. Without the platform layer it is `mode13 render` alone (the other
# subcommands say they are not in this build, exit 2): what cross-compiles (tools/cross,
# cmake/toolchain-*.cmake).
find_package(CLI11 CONFIG REQUIRED)
add_executable(mode13 src/app/main.cpp src/app/render_command.cpp src/app/report.cpp
  src/app/data_dir.cpp src/app/demo_file.cpp)
mode13_target_defaults(mode13)
if(MODE13_BUILD_PLATFORM)
  target_sources(mode13 PRIVATE src/app/capture_command.cpp src/app/demo_command.cpp src/app/demo_overlay.cpp src/app/demo_play.cpp
    src/app/bench_command.cpp src/app/bench_plot.cpp src/app/palette_command.cpp src/app/music_command.cpp)
  target_link_libraries(mode13 PRIVATE mode13_platform mode13_music mode13_video)
  target_compile_definitions(mode13 PRIVATE MODE13_PLATFORM=1)
endif()
# mode13_reference: the bench's yardstick, and its quality settings for render --quality.
target_link_libraries(mode13 PRIVATE mode13_io mode13_reference CLI11::CLI11)
# render --lanes and bench --lanes force a kernel set (src/core/kernels/choice.hpp).
target_include_directories(mode13 PRIVATE ${MODE13_CORE_INTERNAL_INCLUDE})
# Run-time files (`mode13 bench`'s l_prism.obj) are found relative to the executable:
# installed, DATADIR/mode13 as seen from BINDIR; in the build tree, share/mode13 next to it
# (copied there from assets/ below). Never a path of the machine that built it.
file(RELATIVE_PATH mode13_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/mode13)
target_compile_definitions(mode13 PRIVATE MODE13_DATA_FROM_BIN="${mode13_data_from_bin}")

# The run-time files: the OBJ meshes and their materials, palettes, scene files, the example
# demos and their music of assets/ (not the font's source art, which is compiled in). Copied
# into the build tree's share/mode13 at build time and installed to DATADIR/mode13, in the
# same folders, so that a demo's relative paths hold.
file(GLOB mode13_data RELATIVE ${PROJECT_SOURCE_DIR}/assets CONFIGURE_DEPENDS
     assets/*.obj assets/*.mtl assets/palettes/* assets/scenes/* assets/demos/* assets/music/*)
set(mode13_data_copies)
foreach(f IN LISTS mode13_data)
  set(to ${CMAKE_CURRENT_BINARY_DIR}/share/mode13/${f})
  add_custom_command(OUTPUT ${to}
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/assets/${f} ${to}
    DEPENDS ${PROJECT_SOURCE_DIR}/assets/${f} VERBATIM)
  list(APPEND mode13_data_copies ${to})
endforeach()
add_custom_target(mode13_data ALL DEPENDS ${mode13_data_copies})
if(TARGET mode13)
  add_dependencies(mode13 mode13_data)
endif()

if(MODE13_BUILD_TOOLS)
  # Writes the built-in shapes and palette into assets/ (tools/make_assets).
  add_executable(make_assets tools/make_assets.cpp)
  mode13_target_defaults(make_assets)
  target_link_libraries(make_assets PRIVATE mode13_io)
  # Writes the example music, assets/music/intro.mod (tools/make_module).
  add_executable(make_module tools/make_module.cpp)
  mode13_target_defaults(make_module)
  target_link_libraries(make_module PRIVATE mode13_load)
endif()

# Stage micro-benchmarks (Google Benchmark), run by hand: build-dir/benchmarks/mode13_stages.
if(MODE13_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  endif()
endif()

# Before the tests, which run them.
if(MODE13_BUILD_EXAMPLES AND MODE13_BUILD_PLATFORM)
  add_subdirectory(examples)
endif()

# The suite drives the mode13 executable, which needs the platform layer (for now).
if(MODE13_BUILD_TESTS AND MODE13_BUILD_PLATFORM)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
if(MODE13_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MODE13_INSTALL)
  include(cmake/install.cmake)
endif()
