#pragma once
// src/core/kernels/kernels.hpp — the kernel table: the core's loops over many pixels or
// positions, one copy per instruction set, chosen once.
//
// CONVENTIONS
//   Copies      every kernel computes exactly what its portable copy does, lane for lane
//               (the tests hold each copy to it, and the fill's to raster/reference.cpp):
//               which copy runs never changes a frame.
//                 portable.cpp  four lanes in vector extensions alone (any target)
//                 sse2.cpp      the same sources, four lanes through SSE2 (x86-64, wasm)
//                 avx2.cpp      the same sources at eight lanes, compiled -mavx2, and the
//                               vertex stage's rotation and projection in AVX2
//                 avx512.cpp    the vertex stage and a point light's shades eight
//                               positions at a time, compiled for AVX-512 (F VL DQ CD BW)
//                               (a set may leave an entry null: shade_points)
//   Choice      dispatch.cpp fills the table once, at start, from the processor's
//               features (DOOM's colfunc = R_DrawColumn): the widest set it runs. Callers
//               read kernels() and never know which runs; choice.hpp forces a set, for the
//               tests and the bench, every stage at once.
//   Contracts   each entry states its own below; the stages' rules the kernels apply are
//               in stages.hpp (project, gouraud_lanes) and raster/ (the fill's set-up).
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mode13/frame.hpp"
#include "mode13/raster.hpp"
#include "mode13/vec.hpp"
#include "stages.hpp"

namespace mode13::kernels {

// The vertex stage's loop (transform_positions, stages.hpp): for i in [0, count), view[i] =
// R in[i] + origin when keep_view, outside[i] its clip planes (not written when all_inside:
// every position is inside), and, for a position inside them all, screen[i] = project(...)
// with shade shades[i] (0 when shades is null).
struct VertexJob {
  const Vec3Pos* in;
  size_t count;
  Mat3 r;
  Vec3Pos origin;
  detail::Camera camera;
  bool all_inside, keep_view;
  const int32_t* shades;
  Vec3Pos* view;
  ScreenVertex* screen;
  uint8_t* outside;
};

// A point light's Gouraud shades (light.cpp's shade_positions), in object space: out[i] =
// shader(i) for every position, or, with `used`, for every i with used[i] != 0 and out[i]
// == kShadeUnknown; any other out[i] is left as it was or set to shader(i).
struct PointShadeJob {
  const Vec3Pos* positions;
  const Vec3Q12* normals;
  size_t count;
  const detail::PositionShader* shader;
  const uint8_t* used;  // null: every position
  int32_t* out;
};

// fill_convex's signature (raster.hpp).
using FillFunction = bool (*)(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                              DepthBuffer* depth);

struct Kernels {
  const char* name;  // "portable", "sse2", "avx2", "avx512"
  int lanes;         // of the fill's pixel loops

  // The edge walker's rows [row_begin, row_end) of a convex polygon whose top and bottom
  // corners are v[top], v[bottom]: false when a chain ran out of edges first (fill.cpp).
  // Indexed [gouraud][depth test][dither].
  bool (*walk[2][2][2])(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                        DepthBuffer* depth, int top, int bottom, int row_begin, int row_end);
  // A triangle or quad by the box or tiny path, which never covers the frame (false); one
  // that takes neither (too large, not convex and clockwise, planes too steep) is handed to
  // `otherwise` (fill.cpp's walker), whose report it returns. (A tail call, not a result to
  // test: a tiny polygon costs some 20 ns, and a call and return around the kernel 1.5.)
  // Indexed [gouraud][depth test].
  bool (*box[2][2])(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth,
                    FillFunction otherwise);
  // The least and greatest x, y, shade and depth over v[0..count), count >= 1.
  void (*corners_box)(const ScreenVertex* v, size_t count, int32_t low[4], int32_t high[4]);

  // The vertex stage (VertexJob).
  void (*transform)(const VertexJob& job);

  // out[i] = gouraud_shade(rule, normals[i] . l) for i in [0, count).
  void (*shade_normals)(const Vec3Q12* normals, size_t count, Vec3Q12 l, const detail::ShadeRule& rule,
                        int32_t* out);
  // A point light's shades (PointShadeJob), or null where this set has no copy faster than
  // light.cpp's loop, one position at a time.
  void (*shade_points)(const PointShadeJob& job);
};

// The sets compiled into this build (dispatch.cpp; null where not compiled).
extern const Kernels kPortable;
extern const Kernels* const kSse2;
extern const Kernels* const kAvx2;
extern const Kernels* const kAvx512;

// The chosen set: the portable one until dispatch.cpp's start-up choice (constant-
// initialised, so that nothing ever reads it unset), then the widest the processor runs.
// Atomic (relaxed: a plain load) so that choice.hpp's knob is no data race.
extern std::atomic<const Kernels*> g_chosen;
inline const Kernels& kernels() { return *g_chosen.load(std::memory_order_relaxed); }

}  // namespace mode13::kernels
