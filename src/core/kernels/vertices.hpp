#pragma once
// src/core/kernels/vertices.hpp — the vertex stage's loop and the one-vector shades, scalar
// and written once; each kernel file compiles them with its own instruction set, the AVX2
// copy over its own rotation (avx2.cpp).
//
// Internal linkage (an unnamed namespace): see lanes.hpp.
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "kernels/kernels.hpp"
#include "stages.hpp"

namespace mode13::kernels {
namespace {

using detail::Camera;
using detail::project;
using detail::kClipBottom;
using detail::kClipLeft;
using detail::kClipNear;
using detail::kClipRight;
using detail::kClipTop;
using detail::kGuardScale;

// The planes a view-space position (x, y, z) is outside of: plane_distance < 0 for each,
// written out for the vertex stage, which asks it of every position.
uint8_t outside_planes(int64_t x, int64_t y, int64_t z, const Camera& camera) {
  const int64_t depth = -z;
  const int64_t fx = kFocalX * x, fy = kFocalY * y, guard = kGuardScale * depth;
  return static_cast<uint8_t>((depth - camera.near_z < 0 ? kClipNear : 0) |
                              (fx + guard < 0 ? kClipLeft : 0) | (guard - fx < 0 ? kClipRight : 0) |
                              (guard - fy < 0 ? kClipTop : 0) | (fy + guard < 0 ? kClipBottom : 0));
}

// R p + origin as rotate rounds it, row by row in 64 bits: the origin, a whole number of
// Q16 units, added before the shift (as origin 2^12) moves the floor by exactly the origin.
int64_t rotation_bias(int32_t o) {
  return (int64_t{o} << kQ12Bits) + (int64_t{1} << (kQ12Bits - 1));
}

struct PlainRotation {
  PlainRotation(const Mat3& r, Vec3Pos origin)
      : r(r), bias{rotation_bias(origin.x), rotation_bias(origin.y), rotation_bias(origin.z)} {}
  void operator()(const Vec3Pos& p, int64_t& x, int64_t& y, int64_t& z) const {
    x = (row_times(r, 0, p.x, p.y, p.z) + bias[0]) >> kQ12Bits;
    y = (row_times(r, 1, p.x, p.y, p.z) + bias[1]) >> kQ12Bits;
    z = (row_times(r, 2, p.x, p.y, p.z) + bias[2]) >> kQ12Bits;
  }
  // A copy of our own: the stores to work (int32, as the entries are) could otherwise
  // alias the matrix, and its entries would be read again for every position.
  Mat3 r;
  int64_t bias[3];
};

// The loop of transform_positions, with its per-object choices made outside it. The
// Workspace's arrays are raw pointers of our own: a store through the uint8_t flags may
// alias anything, and would otherwise make every vector's data pointer be read again.
// kSub, when not 0, is camera.subpixel_bits made a constant (the default's shifts and
// screen centre as immediates).
template <bool kAllInside, bool kView, bool kShades, int kSub, class Rotation>
inline void transform_loop(const Vec3Pos* in, size_t count, const Rotation& rotate, Camera camera,
                           const int32_t* shades, Vec3Pos* view, ScreenVertex* screen,
                           uint8_t* outside) {
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  for (size_t i = 0; i < count; ++i) {
    int64_t x, y, z;
    rotate(in[i], x, y, z);
    if constexpr (kView) {
      view[i].x = static_cast<int32_t>(x);
      view[i].y = static_cast<int32_t>(y);
      view[i].z = static_cast<int32_t>(z);
    }
    uint8_t out = 0;
    if constexpr (kAllInside) {
      assert(outside_planes(x, y, z, camera) == 0);
    } else {
      out = outside_planes(x, y, z, camera);
      outside[i] = out;
    }
    // Only positions inside the guard band are projected: beyond it x_s would not fit
    // int32 near the camera, and those positions reach the fill through the clips only.
    if (out == 0) {
      const ScreenVertex s = project(x, y, z, camera);
      ScreenVertex& to = screen[i];
      to.x = s.x;
      to.y = s.y;
      to.shade = kShades ? shades[i] : 0;
      to.depth = s.depth;
    }
  }
}


// f.template operator()<kAllInside, kView, kShades, kSub>() for the job's choices: every
// copy of the vertex loop is a template over them. kSub is camera.subpixel_bits made a
// constant for the default (its shifts and the screen centre as immediates), else 0.
template <class F>
[[gnu::always_inline]] inline void for_vertex_job(const VertexJob& job, F&& f) {
  assert(job.keep_view || job.all_inside);  // the clips start from the view-space corners
  auto with_sub = [&]<bool kAllInside, bool kView, bool kShades>() {
    if (job.camera.subpixel_bits == kSubpixelBits)
      f.template operator()<kAllInside, kView, kShades, kSubpixelBits>();
    else
      f.template operator()<kAllInside, kView, kShades, 0>();
  };
  auto with_shades = [&]<bool kAllInside, bool kView>() {
    if (job.shades != nullptr) with_sub.template operator()<kAllInside, kView, true>();
    else with_sub.template operator()<kAllInside, kView, false>();
  };
  if (!job.all_inside) with_shades.template operator()<false, true>();
  else if (job.keep_view) with_shades.template operator()<true, true>();
  else with_shades.template operator()<true, false>();
}

// The vertex stage with the plain rotation.
[[gnu::flatten]] inline void transform_plain(const VertexJob& job) {
  for_vertex_job(job, [&]<bool kAllInside, bool kView, bool kShades, int kSub>() {
    const PlainRotation rotate(job.r, job.origin);
    transform_loop<kAllInside, kView, kShades, kSub>(job.in, job.count, rotate, job.camera, job.shades,
                                                     job.view, job.screen, job.outside);
  });
}

// out[i] = gouraud_shade(rule, n . l), one position at a time from `from` on.
inline void shade_normals_from(size_t from, const Vec3Q12* normals, size_t count, Vec3Q12 l,
                               const detail::ShadeRule& rule, int32_t* out) {
  const detail::ShadeRule gouraud = rule;  // (a copy the stores to out[] cannot alias)
  for (size_t i = from; i < count; ++i) out[i] = detail::gouraud_shade(gouraud, dot_q24(normals[i], l));
}

}  // namespace
}  // namespace mode13::kernels
