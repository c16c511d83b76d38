// The vertex stage. In: the mesh's positions (object space, Mesh::pos_bits), the rotation R
// (vec.cpp) and the object's origin in view space. Out: each position in view space
// (R p + origin, int32: pipeline.cpp's ranges), the clip planes it is outside of, and, for a
// position inside them all, its screen position (sub-pixel) and depth key (project,
// stages.hpp). Guarantees: only positions inside the guard band are projected, so every
// screen coordinate is below kMaxScreenCoord and every depth key is above 0.
#include <algorithm>
#include <cassert>

#include "stages.hpp"

namespace mode13 {
namespace {

using detail::Camera;

// The near plane's z with 30 fraction bits: round(0.05 2^30); every format is rounded from it.
constexpr int64_t kNearZFine = 53687091;
constexpr int kNearZFineBits = 30;
static_assert(shift_round(kNearZFine, kNearZFineBits - kPosBits) == kNearZ);

// The planes p is outside of: plane_distance < 0 for each, written out for the vertex
// stage, which asks it of every position.
uint8_t outside_planes(Vec3Pos p, const Camera& camera) {
  using namespace detail;
  const int64_t depth = -int64_t{p.z};
  const int64_t fx = kFocalX * p.x, fy = kFocalY * p.y, guard = kGuardScale * depth;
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

// The loop of transform_positions, with its two per-object choices made outside it. The
// Workspace's arrays are raw pointers of our own: a store through the uint8_t flags may
// alias anything, and would otherwise make every vector's data pointer be read again.
template <bool kAllInside, bool kShades>
void transform_loop(const Vec3Pos* in, size_t count, const Mat3& rotation, Vec3Pos origin,
                    Camera camera, const int32_t* shades, Vec3Pos* view, ScreenVertex* screen,
                    uint8_t* outside) {
  // A copy of our own: the stores to work (int32, as the entries are) could otherwise
  // alias the matrix, and its entries would be read again for every position.
  const Mat3 r = rotation;
  for (size_t i = 0; i < count; ++i) {
    Vec3Pos v = rotate(r, in[i]);
    v.x += origin.x;
    v.y += origin.y;
    v.z += origin.z;
    view[i] = v;
    uint8_t out = 0;
    if constexpr (kAllInside) {
      assert(outside_planes(v, camera) == 0);
    } else {
      out = outside_planes(v, camera);
      outside[i] = out;
    }
    // Only positions inside the guard band are projected: beyond it x_s would not fit
    // int32 near the camera, and those positions reach the fill through the clips only.
    if (out == 0) {
      ScreenVertex s = project(v, camera);
      if constexpr (kShades) s.shade = shades[i];
      screen[i] = s;
    }
  }
}

}  // namespace

void transform_positions(const Mesh& mesh, const Mat3& rotation, Vec3Pos origin, Camera camera,
                         bool all_inside, const int32_t* shades, Workspace& work) {
  const Mat3& r = rotation;
  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  const Vec3Pos* in = mesh.positions.data();
  Vec3Pos* view = work.view.data();
  ScreenVertex* screen = work.screen.data();
  uint8_t* outside = work.outside.data();
  if (all_inside) {
    std::fill(outside, outside + count, uint8_t{0});
    if (shades != nullptr) transform_loop<true, true>(in, count, r, origin, camera, shades, view, screen, outside);
    else transform_loop<true, false>(in, count, r, origin, camera, shades, view, screen, outside);
  } else {
    if (shades != nullptr) transform_loop<false, true>(in, count, r, origin, camera, shades, view, screen, outside);
    else transform_loop<false, false>(in, count, r, origin, camera, shades, view, screen, outside);
  }
}

}  // namespace detail
}  // namespace mode13
