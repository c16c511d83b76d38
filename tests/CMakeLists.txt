find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per layer, so that each links only what it tests.
function(mode13_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mode13_io GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MODE13_EXE="$<TARGET_FILE:mode13>"
    MODE13_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

mode13_test(test_core test_fixed.cpp test_angle.cpp test_vec.cpp test_raster.cpp
            test_pipeline.cpp)
mode13_test(test_load test_obj.cpp test_prepare.cpp test_shapes.cpp)
mode13_test(test_palette_io test_palette.cpp test_image_io.cpp)
mode13_test(test_cli cli_runner.cpp test_cli.cpp test_golden.cpp)
add_dependencies(test_cli mode13)

# Accuracy against Mesa's fixed-function renderer through OSMesa. Links OSMesa only, never
# libGL (nor GLU, which pulls libGL in): libOSMesa exports the gl* entry points itself.
mode13_test(test_accuracy mesa_reference.cpp test_accuracy.cpp)
target_link_libraries(test_accuracy PRIVATE PkgConfig::OSMESA)

add_test(NAME core_has_no_floating_point
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_float.sh $<TARGET_FILE:mode13_core>)
