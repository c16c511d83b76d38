cmake_minimum_required(VERSION 3.25)
project(mode13 LANGUAGES CXX VERSION 0.1)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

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
  src/load/scene.cpp)
target_link_libraries(mode13_load PUBLIC mode13_core)

# Files out: PNG (libpng) and raw frames.
add_library(mode13_io STATIC src/io/image_io.cpp)
target_link_libraries(mode13_io PUBLIC mode13_load PNG::PNG)

add_executable(mode13 src/app/main.cpp src/app/render_command.cpp)
target_link_libraries(mode13 PRIVATE mode13_io CLI11::CLI11)

# Writes the built-in shapes and palette into assets/ (tools/make_assets).
add_executable(make_assets tools/make_assets.cpp)
target_link_libraries(make_assets PRIVATE mode13_io)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
