// The vertex stage. In: the mesh's positions (object space, Mesh::pos_bits), the rotation R
// (vec.cpp) and the object's origin in view space. Out: each position in view space
// (R p + origin, int32: pipeline.cpp's ranges) where anything reads it, the clip planes it
// is outside of, and, for a position inside them all, its screen position (sub-pixel),
// depth key (project, stages.hpp) and Gouraud shade when given. Guarantees: only positions
// inside the guard band are projected, so every screen coordinate is below kMaxScreenCoord
// and every depth key is above 0.
#include <algorithm>
#include <cassert>
#include <type_traits>

#include "stages.hpp"

namespace mode13 {
namespace {

using detail::Camera;

// The near plane's z with 30 fraction bits: round(0.05 2^30); every format is rounded from it.
constexpr int64_t kNearZFine = 53687091;
constexpr int kNearZFineBits = 30;
static_assert(shift_round(kNearZFine, kNearZFineBits - kPosBits) == kNearZ);

// The planes a view-space position (x, y, z) is outside of: plane_distance < 0 for each,
// written out for the vertex stage, which asks it of every position.
uint8_t outside_planes(int64_t x, int64_t y, int64_t z, const Camera& camera) {
  using namespace detail;
  const int64_t depth = -z;
  const int64_t fx = kFocalX * x, fy = kFocalY * y, guard = kGuardScale * depth;
  return static_cast<uint8_t>((depth - camera.near_z < 0 ? kClipNear : 0) |
                              (fx + guard < 0 ? kClipLeft : 0) | (guard - fx < 0 ? kClipRight : 0) |
                              (guard - fy < 0 ? kClipTop : 0) | (fy + guard < 0 ? kClipBottom : 0));
}

}  // namespace

Vec3Pos object_position(const DrawParams& params) {
  return params.position ? *params.position : Vec3Pos{0, 0, -params.distance};
}

int32_t near_plane_z(int pos_bits) {
  return static_cast<int32_t>(shift_round(kNearZFine, kNearZFineBits - pos_bits));
}

namespace detail {

Vec3Pos mesh_origin(const Mesh& mesh, const DrawParams& params) {
  const Vec3Pos position = object_position(params);  // kPosBits
  auto origin_of = [&](int32_t c) { return static_cast<int32_t>(-to_pos_bits(-int64_t{c}, mesh.pos_bits)); };
  return {origin_of(position.x), origin_of(position.y), origin_of(position.z)};
}

int64_t plane_distance(int plane, Vec3Pos p, const Camera& camera) {
  const int64_t depth = -int64_t{p.z};  // > 0 in front of the camera
  switch (plane) {
    case kClipNear: return depth - camera.near_z;
    case kClipLeft: return kFocalX * p.x + kGuardScale * depth;
    case kClipRight: return kGuardScale * depth - kFocalX * p.x;
    case kClipTop: return kGuardScale * depth - kFocalY * p.y;
    default: return kFocalY * p.y + kGuardScale * depth;  // kClipBottom
  }
}

namespace {

// The loop of transform_positions, with its per-object choices made outside it. The
// Workspace's arrays are raw pointers of our own: a store through the uint8_t flags may
// alias anything, and would otherwise make every vector's data pointer be read again.
// kSub, when not 0, is camera.subpixel_bits made a constant (the default's shifts and
// screen centre as immediates).
template <bool kAllInside, bool kView, bool kShades, int kSub>
void transform_loop(const Vec3Pos* in, size_t count, const Mat3& rotation, Vec3Pos origin,
                    Camera camera, const int32_t* shades, Vec3Pos* view, ScreenVertex* screen,
                    uint8_t* outside) {
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  // A copy of our own: the stores to work (int32, as the entries are) could otherwise
  // alias the matrix, and its entries would be read again for every position.
  const Mat3 r = rotation;
  // R p + origin as rotate rounds it: the origin, a whole number of Q16 units, added before
  // the shift (as origin 2^12) moves the floor by exactly the origin.
  auto bias = [](int32_t o) { return (int64_t{o} << kQ12Bits) + (int64_t{1} << (kQ12Bits - 1)); };
  const int64_t bias_x = bias(origin.x), bias_y = bias(origin.y), bias_z = bias(origin.z);
  auto row = [&](int k, Vec3Pos p, int64_t b) {
    return (int64_t{r.m[k][0].raw()} * p.x + int64_t{r.m[k][1].raw()} * p.y +
            int64_t{r.m[k][2].raw()} * p.z + b) >> kQ12Bits;
  };
  for (size_t i = 0; i < count; ++i) {
    const Vec3Pos p = in[i];
    const int64_t x = row(0, p, bias_x), y = row(1, p, bias_y), z = row(2, p, bias_z);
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

}  // namespace

void transform_positions(const Mesh& mesh, const Mat3& rotation, Vec3Pos origin, Camera camera,
                         bool all_inside, bool keep_view, const int32_t* shades,
                         Workspace& work) {
  assert(keep_view || all_inside);  // the clips start from the view-space corners
  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  const Vec3Pos* in = mesh.positions.data();
  Vec3Pos* view = work.view.data();
  ScreenVertex* screen = work.screen.data();
  uint8_t* outside = work.outside.data();
  if (all_inside) std::fill(outside, outside + count, uint8_t{0});
  auto run = [&](auto all_inside_c, auto view_c, auto shades_c) {
    constexpr bool kAllInside = decltype(all_inside_c)::value, kView = decltype(view_c)::value,
                   kShades = decltype(shades_c)::value;
    if (camera.subpixel_bits == kSubpixelBits)
      transform_loop<kAllInside, kView, kShades, kSubpixelBits>(in, count, rotation, origin, camera,
                                                                shades, view, screen, outside);
    else
      transform_loop<kAllInside, kView, kShades, 0>(in, count, rotation, origin, camera, shades,
                                                    view, screen, outside);
  };
  auto run_shades = [&](auto all_inside_c, auto view_c) {
    if (shades != nullptr) run(all_inside_c, view_c, std::true_type{});
    else run(all_inside_c, view_c, std::false_type{});
  };
  if (!all_inside) run_shades(std::false_type{}, std::true_type{});
  else if (keep_view) run_shades(std::true_type{}, std::true_type{});
  else run_shades(std::true_type{}, std::false_type{});
}

}  // namespace detail
}  // namespace mode13
