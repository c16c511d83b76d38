# The libraries' sources, relative to the repository's root: one list for the native build
# (CMakeLists.txt) and the browser build (web/CMakeLists.txt), so that a new file is added once.
set(mode13_core_sources
  src/core/angle.cpp
  src/core/vec.cpp
  src/core/transform.cpp
  src/core/light.cpp
  src/core/clip.cpp
  src/core/cull.cpp
  src/core/raster/fill.cpp
  src/core/raster/reference.cpp
  src/core/pipeline.cpp
  src/core/checks.cpp
  src/core/scene.cpp
  src/core/track.cpp
  src/core/kernels/portable.cpp
  src/core/kernels/sse2.cpp
  src/core/kernels/dispatch.cpp)
# The kernels that need their own instruction set's flags (src/core/kernels/kernels.cmake):
# x86-64 only.
set(mode13_core_avx2_sources src/core/kernels/avx2.cpp)
set(mode13_core_avx512_sources src/core/kernels/avx512.cpp)
set(mode13_load_sources
  src/load/units.cpp
  src/load/demo.cpp
  src/load/data_dir.cpp
  src/load/files.cpp
  src/load/obj.cpp
  src/load/clean.cpp
  src/load/shapes.cpp
  src/load/prepare.cpp
  src/load/palette.cpp
  src/load/palette_effects.cpp
  src/load/ramp_spec.cpp
  src/load/live_palette.cpp
  src/load/scene.cpp
  src/load/scene_file.cpp
  src/load/timeline.cpp
  src/load/rocket.cpp
  src/load/toml_support.cpp
  src/load/warnings.cpp
  src/load/materials.cpp)
# A frame to PNG and raw indices, over each build's own write_png_rgb.
set(mode13_frame_file_sources src/io/frame_files.cpp)
set(mode13_reference_sources
  src/reference/reference.cpp
  src/reference/error_metrics.cpp
  src/reference/measure.cpp)
# The platform layer's window and presenter (the browser has them too); the native build adds
# OSMesa, the llvmpipe timer and GIF.
set(mode13_presenter_sources
  src/platform/presenter_gl.cpp
  src/platform/window_glfw.cpp
  src/platform/overlay.cpp
  src/platform/swatch.cpp)
