#pragma once
// fuzz/targets.hpp — the bodies of the libFuzzer targets (fuzz_*.cpp), also replayed over
// the seed corpora and crash regressions by tests/test_fuzz_corpus.cpp in every build.
//
// Each takes any bytes and returns normally: bad input must end in the loader's LoadError
// (or std::invalid_argument for scene options) naming the file, good input must draw
// without a write outside the frame. A crash, a sanitizer report or abort() (an invariant
// broken: the message says which) is a bug.
#include <cstddef>
#include <cstdint>

namespace mode13::fuzz {

// parse_obj (and clean_polygons), fit_unit, prepare_mesh, then frames drawn flat and
// Gouraud, depth-tested or not, fitted and --no-fit when in range.
void obj(const uint8_t* data, size_t size);

// parse_mtl on the bytes, then parse_obj (and clean_polygons) of a small mesh whose
// `mtllib` names them (and a library that is not found), with `usemtl` of defined and
// undefined names: every polygon's material must index the materials read, or be none.
void mtl(const uint8_t* data, size_t size);

// parse_palette (.gpl and JASC-PAL); a palette read must write and read back unchanged.
void palette(const uint8_t* data, size_t size);

// parse_vec3 (--light/--sun X,Y,Z) and draw_params: the numbers as light, angles and
// distance within the command line's ranges, then a frame of the cube.
void vec3(const uint8_t* data, size_t size);

// parse_scene_file; a scene of built-in shapes only is loaded and its frame drawn.
void scene(const uint8_t* data, size_t size);

// parse_ramp_spec and build_palette; a spec read must write, read back and build the same
// palette.
void ramp_spec(const uint8_t* data, size_t size);

}  // namespace mode13::fuzz
