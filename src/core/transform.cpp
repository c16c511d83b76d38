// The vertex stage. In: the mesh's positions (object space, Mesh::pos_bits), the rotation R
// (vec.cpp) and the object's origin in view space. Out: each position in view space
// (R p + origin, int32: pipeline.cpp's ranges) where anything reads it, the clip planes it
// is outside of, and, for a position inside them all, its screen position (sub-pixel),
// depth key (project, stages.hpp) and Gouraud shade when given. Guarantees: only positions
// inside the guard band are projected, so every screen coordinate is below kMaxScreenCoord
// and every depth key is above 0. The loop is the kernels' (kernels/vertices.hpp and its
// AVX2 and AVX-512 copies), every copy with the same sums.
#include <algorithm>
#include <cassert>

#include "kernels/kernels.hpp"
#include "stages.hpp"

namespace mode13 {
namespace {

// The near plane's z with 30 fraction bits: round(0.05 2^30); every format is rounded from it.
constexpr int64_t kNearZFine = 53687091;
constexpr int kNearZFineBits = 30;
static_assert(shift_round(kNearZFine, kNearZFineBits - kPosBits) == kNearZ);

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

void transform_positions(const Mesh& mesh, const Mat3& rotation, Vec3Pos origin, Camera camera,
                         bool all_inside, bool keep_view, const int32_t* shades,
                         Workspace& work) {
  assert(keep_view || all_inside);  // the clips start from the view-space corners
  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  if (all_inside) std::fill(work.outside.begin(), work.outside.end(), uint8_t{0});
  kernels::VertexJob job{mesh.positions.data(), count, rotation, origin, camera, all_inside, keep_view, shades,
                         work.view.data(), work.screen.data(), work.outside.data()};
  kernels::kernels().transform(job);
}

}  // namespace detail
}  // namespace mode13
