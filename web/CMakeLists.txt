# The browser build (issue 17): the demo, its loop, the core and loading compiled by
# Emscripten into mode13.js + mode13.wasm beside web/index.html. Its own project, configured
# by tools/web through emcmake, so the native build's options and packages are untouched.
# The libraries' source lists are the native build's (cmake/sources.cmake); the web build
# leaves out what the browser has no use for (OSMesa, GIF, capture and the native bench).
cmake_minimum_required(VERSION 3.25)
project(mode13_web LANGUAGES CXX)
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with Emscripten: run tools/web")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(root ${CMAKE_CURRENT_SOURCE_DIR}/..)
include(${root}/cmake/sources.cmake)
foreach(list mode13_core_sources mode13_load_sources mode13_frame_file_sources mode13_reference_sources
             mode13_presenter_sources)
  list(TRANSFORM ${list} PREPEND ${root}/)
endforeach()

# The span loop's lanes: plain code (scalar wasm), or WebAssembly SIMD (-msimd128), with
# -msse2 too so that the SSE2 kernels (src/core/kernels/sse2.cpp) compile to the same wasm SIMD instructions.
set(MODE13_WEB_SIMD "sse2" CACHE STRING "span lanes in wasm: none, simd128 or sse2 (simd128 + SSE2 intrinsics)")
set(simd_flags)
if(MODE13_WEB_SIMD STREQUAL "simd128")
  set(simd_flags -msimd128)
elseif(MODE13_WEB_SIMD STREQUAL "sse2")
  set(simd_flags -msimd128 -msse2)
elseif(NOT MODE13_WEB_SIMD STREQUAL "none")
  message(FATAL_ERROR "MODE13_WEB_SIMD is none, simd128 or sse2, not ${MODE13_WEB_SIMD}")
endif()

# C++ exceptions as WebAssembly exceptions (the loaders and CLI11 throw): smaller and faster
# than Emscripten's JavaScript emulation; Chromium and Node 20 run them.
add_compile_options(-Wall -Wextra -fwasm-exceptions ${simd_flags})
add_link_options(-fwasm-exceptions)

# Header-only copies of the two header libraries: Debian's own, seen through a folder that
# holds only them (the rest of /usr/include is for the host, not for wasm).
set(headers ${CMAKE_CURRENT_BINARY_DIR}/host_headers)
file(MAKE_DIRECTORY ${headers})
foreach(lib toml++ CLI)
  if(NOT EXISTS /usr/include/${lib})
    message(FATAL_ERROR "/usr/include/${lib} is missing: tools/setup installs it")
  endif()
  file(CREATE_LINK /usr/include/${lib} ${headers}/${lib} SYMBOLIC)
endforeach()

file(READ ${root}/assets/palettes/default.toml MODE13_DEFAULT_PALETTE_SPEC)
configure_file(${root}/cmake/default_palette_spec.hpp.in
               generated/mode13_generated/default_palette_spec.hpp @ONLY)

add_library(mode13_core STATIC ${mode13_core_sources})
# src/core: the core's own headers, and kernels/choice.hpp for render --lanes and the bench.
target_include_directories(mode13_core PUBLIC ${root}/include ${root}/src/core)

add_library(mode13_load STATIC ${mode13_load_sources} ${mode13_frame_file_sources}
  ${root}/src/web/image_io_web.cpp)
target_link_libraries(mode13_load PUBLIC mode13_core)
target_include_directories(mode13_load PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(mode13_load SYSTEM PUBLIC ${headers})

# The presenter in its GLES 3.0 dialect (WebGL 2), the window through Emscripten's GLFW.
add_library(mode13_platform STATIC ${mode13_presenter_sources})
target_compile_definitions(mode13_platform PRIVATE MODE13_GLES=1)
target_link_libraries(mode13_platform PUBLIC mode13_load)

set(webgl -sUSE_GLFW=3 -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2)
add_executable(mode13 ${root}/src/web/main.cpp ${root}/src/app/demo_command.cpp
  ${root}/src/app/render_command.cpp ${root}/src/app/report.cpp ${root}/src/app/demo_file.cpp
  ${root}/src/app/demo_overlay.cpp ${root}/src/app/demo_play.cpp ${root}/src/web/audio_web.cpp ${root}/src/music/clock.cpp)
target_link_libraries(mode13 PRIVATE mode13_platform)
# The built-in assets go into the page's file system at /assets (OBJ files, palettes, scenes):
# ?mesh=assets/l_prism.obj works as --mesh does on the desktop.
target_link_options(mode13 PRIVATE ${webgl} -sALLOW_MEMORY_GROWTH=1
  -sEXPORTED_RUNTIME_METHODS=FS,callMain -sINVOKE_RUN=0
  "SHELL:--embed-file ${root}/assets@/assets" "SHELL:--exclude-file *.gpl"
  "SHELL:--exclude-file *font8x8.txt")
file(GLOB_RECURSE embedded CONFIGURE_DEPENDS ${root}/assets/*)
set_property(TARGET mode13 APPEND PROPERTY LINK_DEPENDS ${embedded})  # relink when they change

# render_frame timed on the bench's scenes, run by Node: tools/web --bench.
add_library(mode13_reference STATIC ${mode13_reference_sources})
target_link_libraries(mode13_reference PUBLIC mode13_load)
# render --quality names the bench's settings (measure.hpp).
target_link_libraries(mode13 PRIVATE mode13_reference)
add_executable(mode13_bench ${root}/src/web/bench.cpp)
target_link_libraries(mode13_bench PRIVATE mode13_reference)
target_link_options(mode13_bench PRIVATE -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=node
  -sWASM_ASYNC_COMPILATION=0 -sNODERAWFS=1)

# The page beside the script.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/index.html index.html COPYONLY)
