find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
include(GoogleTest)

# What every test program shares (support.hpp; xvfb.hpp for the window tests), built once.
add_library(mode13_test_support STATIC support.cpp xvfb.cpp)
target_link_libraries(mode13_test_support PUBLIC mode13_load PRIVATE PNG::PNG)
target_compile_definitions(mode13_test_support PRIVATE
  MODE13_EXE="$<TARGET_FILE:mode13>"
  MODE13_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test program per layer, so that each links only what it tests.
function(mode13_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mode13_io mode13_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${MODE13_CORE_INTERNAL_INCLUDE})  # kernels/choice.hpp
  target_compile_definitions(${name} PRIVATE
    MODE13_EXE="$<TARGET_FILE:mode13>"
    MODE13_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mode13_test(test_core test_fixed.cpp test_angle.cpp test_vec.cpp test_raster.cpp
            test_pipeline.cpp test_library.cpp)
mode13_test(test_load test_obj.cpp test_prepare.cpp test_shapes.cpp test_hostile_load.cpp)
target_include_directories(test_load PRIVATE ${PROJECT_SOURCE_DIR}/src/load)  # toml_support.hpp
mode13_test(test_palette_io test_palette.cpp test_image_io.cpp test_files.cpp)
# Issue 6: numerical stress (guarded frames, limits, grazing, slivers, 10^6 frames), and
# the fuzzers' corpora and crash regressions replayed through the fuzz targets' bodies.
mode13_test(test_stress test_stress.cpp test_fuzz_corpus.cpp ${PROJECT_SOURCE_DIR}/fuzz/targets.cpp)
target_include_directories(test_stress PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
mode13_test(test_cli test_cli.cpp test_cli_hostile.cpp test_cli_hostile_load.cpp test_golden.cpp)
add_dependencies(test_cli mode13)

# Accuracy against Mesa's fixed-function renderer through OSMesa. Links OSMesa only, never
# libGL (nor GLU, which pulls libGL in): libOSMesa exports the gl* entry points itself.
mode13_test(test_accuracy mesa_reference.cpp test_accuracy.cpp)
target_link_libraries(test_accuracy PRIVATE PkgConfig::OSMESA)

# ffmpeg's libraries and SDL2 are opened when used, not loaded at every start.
add_test(NAME mode13_opens_ffmpeg_and_sdl_when_used
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lazy_libraries.sh $<TARGET_FILE:mode13>)
add_test(NAME core_has_no_floating_point
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_float.sh $<TARGET_FILE:mode13_core>)
# The core includes no header of a platform or file-format library, nor of mode13's other
# layers (issue 13, item 9).
add_test(NAME core_includes_no_platform_header
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_core_headers.sh ${CMAKE_CXX_COMPILER}
                 ${PROJECT_SOURCE_DIR} ${MODE13_GENERATED_INCLUDE})

# Each instruction set in src/core/kernels/ alone, and its objects without weak symbols
# (issue 24).
add_test(NAME core_kernels_stay_in_their_folder
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_kernels_folder.sh ${PROJECT_SOURCE_DIR}
                 "$<TARGET_OBJECTS:mode13_core>"
         COMMAND_EXPAND_LISTS)

# The presenter (OSMesa target), the overlay font and GIF output, in process; capture and
# the demo through the executable. test_demo starts its own Xvfb.
mode13_test(test_present test_present.cpp)
target_link_libraries(test_present PRIVATE mode13_platform)
mode13_test(test_capture test_capture.cpp)
target_link_libraries(test_capture PRIVATE GIF::GIF)
add_dependencies(test_capture mode13)
mode13_test(test_demo test_demo.cpp)
add_dependencies(test_demo mode13)
# Issue 27: the demo window's sound through SDL's disk driver, held to Music's samples, and
# its frames following that sound.
mode13_test(test_demo_audio test_demo_audio.cpp)
target_link_libraries(test_demo_audio PRIVATE mode13_music)
add_dependencies(test_demo_audio mode13)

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
mode13_test(test_scene test_scene_file.cpp test_light_skips.cpp test_timeline.cpp)
add_dependencies(test_scene mode13)

# Issue 12: colour per polygon — materials to ramps, palettes from a model's materials, and
# the pipeline and the reference drawing each polygon in its ramp.
mode13_test(test_materials test_materials.cpp)
target_link_libraries(test_materials PRIVATE mode13_reference)

# Issue 26: every misuse of the library a demo maker met, an exception naming the problem
# (or a defined result): unchecked meshes, a Workspace shared by threads, the presenter
# and its context, offscreen, GIF and PNG sizes, text far off the frame.
mode13_test(test_misuse test_misuse.cpp)
target_link_libraries(test_misuse PRIVATE mode13_platform GIF::GIF)
find_program(MODE13_XVFB_RUN xvfb-run)
if(MODE13_XVFB_RUN)
  add_test(NAME window_presenter_lifetime
           COMMAND ${MODE13_XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:test_misuse>
                   --gtest_filter=WindowContext.*)
  set_tests_properties(window_presenter_lifetime PROPERTIES FAIL_REGULAR_EXPRESSION "SKIPPED")
endif()
# The library in units: strong types, scenes in units drawing the command line's frames,
# models with their materials, misuse named, the data folder.
# A demo's music (libopenmpt).
mode13_test(test_music test_music.cpp)
target_link_libraries(test_music PRIVATE mode13_music)
# Issue 27: video capture (video.hpp): the lossless MKV decoded again by ffmpeg's CLI, frame
# for frame and sample for sample; the MP4 and WebM in headless Chromium; the failures.
mode13_test(test_video test_video.cpp chromium.cpp)
target_link_libraries(test_video PRIVATE mode13_video)
add_dependencies(test_video mode13)
mode13_test(test_units test_units.cpp)
add_dependencies(test_units mode13 mode13_data)

# Issue 27: the example music (tools/make_module), read by libopenmpt itself and by Music:
# its channels, title, samples, the demo's length and parts, sound in each; and the
# committed file the generator's output, byte for byte.
mode13_test(test_music_asset test_music_asset.cpp)
target_link_libraries(test_music_asset PRIVATE mode13_music PkgConfig::libopenmpt)
if(TARGET make_module)
  add_test(NAME music_asset_is_generated
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_music_asset.sh $<TARGET_FILE:make_module>
                   ${PROJECT_SOURCE_DIR}/assets/music/intro.mod)
endif()

# Issue 13: the library as others use it. The consumer project (tests/consumer/) built
# against a scratch install with find_package and with pkg-config; the Debian package built,
# inspected, unpacked and run. Each configures and builds outside this build tree.
add_test(NAME consumer_find_package_and_pkg_config
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer-work ${MODE13_SANITIZE})
set_tests_properties(consumer_find_package_and_pkg_config PROPERTIES RUN_SERIAL ON)
if(NOT MODE13_SANITIZE)  # a package of a sanitizer build is no package
  add_test(NAME debian_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/package-work ${PROJECT_VERSION})
  set_tests_properties(debian_package PROPERTIES RUN_SERIAL ON)
endif()

# The examples, run as a user runs them (tests/check_examples.sh); palette_effects' GIF is
# decoded by test_capture.
if(TARGET hello_frame)
  add_test(NAME example_hello_frame
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.sh hello_frame
                   $<TARGET_FILE:hello_frame> $<TARGET_FILE:mode13> ${CMAKE_CURRENT_BINARY_DIR}/example-hello)
  add_test(NAME example_ci_check
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.sh ci_check
                   $<TARGET_FILE:ci_check> $<TARGET_FILE:mode13> ${CMAKE_CURRENT_BINARY_DIR}/example-ci
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/ci_check_sphere.raw)
  add_test(NAME example_timeline
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.sh timeline
                   $<TARGET_FILE:timeline> $<TARGET_FILE:mode13> ${CMAKE_CURRENT_BINARY_DIR}/example-timeline
                   ${PROJECT_SOURCE_DIR}/assets/demos/intro.toml)
  add_test(NAME example_demo_video
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.sh demo_video
                   $<TARGET_FILE:demo_video> $<TARGET_FILE:mode13> ${CMAKE_CURRENT_BINARY_DIR}/example-demo-video
                   ${PROJECT_SOURCE_DIR}/assets/demos/intro.toml)
  add_test(NAME example_own_loop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_examples.sh own_loop
                   $<TARGET_FILE:own_loop> ${PROJECT_SOURCE_DIR}/assets/l_prism.obj)
  add_dependencies(test_capture palette_effects)
  target_compile_definitions(test_capture PRIVATE
    MODE13_PALETTE_EFFECTS_EXE="$<TARGET_FILE:palette_effects>")
endif()
# mode13 taken in by add_subdirectory: nothing but its libraries and flags of its own (configure only).
add_test(NAME subproject_leaks_nothing
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_subproject.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/subproject-work)

# Issue 17: the browser build (tools/web, into build-web/) against `mode13 capture`, pixel
# for pixel, in headless Chromium; pages with bad parameters show an error. Skipped, with
# the reason, when Chromium or the web build is missing.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME web_page_matches_capture
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_web.py
                   $<TARGET_FILE:mode13> ${PROJECT_SOURCE_DIR}/build-web)
  set_tests_properties(web_page_matches_capture PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Issue 16: docs that stay true. Every `mode13 ...` line shown in README.md and docs/*.md
# runs (in a scratch folder) and exits as shown; synopses name only options --help lists;
# every relative link and #anchor resolves.
if(Python3_FOUND)
  add_test(NAME docs_commands_and_links
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
                   $<TARGET_FILE:mode13> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_commands_and_links PROPERTIES LABELS docs TIMEOUT 300)
endif()
