find_package(GTest REQUIRED)
include(GoogleTest)

# What every test program shares (support.hpp), built once.
add_library(mode13_test_support STATIC support.cpp)
target_link_libraries(mode13_test_support PUBLIC mode13_load)
target_compile_definitions(mode13_test_support PRIVATE
  MODE13_EXE="$<TARGET_FILE:mode13>"
  MODE13_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test program per layer, so that each links only what it tests.
function(mode13_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mode13_io mode13_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MODE13_EXE="$<TARGET_FILE:mode13>"
    MODE13_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mode13_test(test_core test_fixed.cpp test_angle.cpp test_vec.cpp test_raster.cpp
            test_pipeline.cpp)
mode13_test(test_load test_obj.cpp test_prepare.cpp test_shapes.cpp)
mode13_test(test_palette_io test_palette.cpp test_image_io.cpp)
# Issue 6: numerical stress (guarded frames, limits, grazing, slivers, 10^6 frames), and
# the fuzzers' corpora and crash regressions replayed through the fuzz targets' bodies.
mode13_test(test_stress test_stress.cpp test_fuzz_corpus.cpp ${PROJECT_SOURCE_DIR}/fuzz/targets.cpp)
target_include_directories(test_stress PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
mode13_test(test_cli test_cli.cpp test_cli_hostile.cpp test_golden.cpp)
add_dependencies(test_cli mode13)

# Accuracy against Mesa's fixed-function renderer through OSMesa. Links OSMesa only, never
# libGL (nor GLU, which pulls libGL in): libOSMesa exports the gl* entry points itself.
mode13_test(test_accuracy mesa_reference.cpp test_accuracy.cpp)
target_link_libraries(test_accuracy PRIVATE PkgConfig::OSMESA)

add_test(NAME core_has_no_floating_point
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_float.sh $<TARGET_FILE:mode13_core>)

# The presenter (OSMesa target), the overlay font and GIF output, in process; capture and
# the demo through the executable. test_demo starts its own Xvfb.
mode13_test(test_present test_present.cpp)
target_link_libraries(test_present PRIVATE mode13_platform)
mode13_test(test_capture test_capture.cpp)
target_link_libraries(test_capture PRIVATE GIF::GIF)
add_dependencies(test_capture mode13)
mode13_test(test_demo test_demo.cpp)
add_dependencies(test_demo mode13)

# Issue 5: the error metrics and the quality knobs against the double-precision reference;
# the reference against Mesa (OSMesa, as test_accuracy); `mode13 bench --quick` end to end
# (a few seconds, bounded well under a minute).
mode13_test(test_quality test_quality.cpp)
target_link_libraries(test_quality PRIVATE mode13_reference)
mode13_test(test_reference mesa_reference.cpp test_reference.cpp)
target_link_libraries(test_reference PRIVATE mode13_reference PkgConfig::OSMESA)
mode13_test(test_bench test_bench.cpp)
add_dependencies(test_bench mode13)
add_test(NAME platform_keeps_gl_and_osmesa_apart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_gl_apart.sh $<TARGET_FILE:mode13_platform>
                 $<TARGET_FILE:mode13>)

# Issue 4: ramp specs (hand-worked values, round trips, bad files), the swatch, the demo's
# live palette and ramp editor without a window, and `mode13 palette` end to end.
mode13_test(test_ramp_spec test_ramp_spec.cpp test_live_palette.cpp test_palette_cli.cpp)
target_link_libraries(test_ramp_spec PRIVATE mode13_platform)
add_dependencies(test_ramp_spec mode13)

# Issue 7: scene files (parsing, messages), frames of several objects sharing one depth
# buffer, and `mode13 render --scene` end to end against `mode13 render`; the light skips
# (LightMode::Auto's bound, SceneSkips::relight).
mode13_test(test_scene test_scene_file.cpp test_light_skips.cpp)
add_dependencies(test_scene mode13)

# Issue 12: colour per polygon — materials to ramps, palettes from a model's materials, and
# the pipeline and the reference drawing each polygon in its ramp.
mode13_test(test_materials test_materials.cpp)
target_link_libraries(test_materials PRIVATE mode13_reference)
