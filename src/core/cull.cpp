// The cull stage, per object. In: the mesh's bounding sphere (its centre in view space,
// Mesh::radius widened for the rotation's rounding). Out: Bounds: wholly inside the near
// plane and the guard band (no position can need a clip test), wholly behind the near plane
// or a pixel beyond a screen edge (nothing of it can be drawn), or across (drawn as usual).
// Guarantees: exact integer tests (128 bits), so a skip never changes the frame.
// Back faces, per polygon, by front_face (raster/planes.hpp): in the polygon loop
// (pipeline.cpp), or, where the light stage must know which positions front faces use,
// before it (cull_back_faces, stages.hpp).
#include <span>
#include <vector>

#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)
#include "raster/planes.hpp"
#include "stages.hpp"

namespace mode13 {
namespace {

using detail::kGuardScale;

// Whether the ball (centre c, radius r) lies wholly on the positive side of the plane
// a x + b y + c z > 0 through the camera: d(c) > 0 and d(c)^2 > r^2 |n|^2. d is below 2^62
// and |n|^2 below 2^63 (a, b, c below 2^31), r below 2^32: every square fits 128 bits.
bool ball_beyond(int64_t a, int64_t b, int64_t c, Vec3Pos centre, int64_t r) {
  const Int128 d = Int128{a} * centre.x + Int128{b} * centre.y + Int128{c} * centre.z;
  if (d <= 0) return false;
  const Int128 n2 = Int128{a} * a + Int128{b} * b + Int128{c} * c;
  return d * d > Int128{r} * r * n2;
}

}  // namespace

Bounds object_bounds(const Mesh& mesh, const DrawParams& params) {
  check_draw_params(mesh, params);
  const Vec3Pos c = detail::mesh_origin(mesh, params);
  // Every drawn corner lies within r of the centre: a rotated position within radius
  // (1 + 3.7e-4) + 1 (the matrix entries within 0.51/4096 of exact, then rounding), a clip
  // crossing on an edge between two of them within rounding (+1).
  const int64_t r = int64_t{mesh.radius} + mesh.radius / 1024 + 4;
  const int64_t depth = -int64_t{c.z};
  const int64_t near_z = near_plane_z(mesh.pos_bits);
  if (depth + r < near_z) return Bounds::Outside;  // wholly behind the near plane
  // Beyond a screen edge by a pixel: x_s < -1, x_s > 321, y_s < -1, y_s > 201. These planes
  // pass through the camera; depth = -z.
  constexpr int64_t kEdgeX = int64_t{kFrameWidth / 2 + 1} << kFocalBits;
  constexpr int64_t kEdgeY = int64_t{kFrameHeight / 2 + 1} << kFocalBits;
  if (ball_beyond(-kFocalX, 0, kEdgeX, c, r) || ball_beyond(kFocalX, 0, kEdgeX, c, r) ||
      ball_beyond(0, kFocalY, kEdgeY, c, r) || ball_beyond(0, -kFocalY, kEdgeY, c, r))
    return Bounds::Outside;
  // Inside the near plane and the guard band's four planes (plane_distance >= 0).
  if (depth - r >= near_z && ball_beyond(kFocalX, 0, -kGuardScale, c, r) &&
      ball_beyond(-kFocalX, 0, -kGuardScale, c, r) && ball_beyond(0, -kFocalY, -kGuardScale, c, r) &&
      ball_beyond(0, kFocalY, -kGuardScale, c, r))
    return Bounds::Inside;
  return Bounds::Crossing;
}

namespace detail {
namespace {

// cull_back_faces' loop, into front[] (room for every polygon); returns the end of the list.
template <bool kAllInside>
uint32_t* cull_loop(const Mesh& mesh, const ScreenVertex* screen, const uint8_t* outside, uint8_t* used,
                    uint32_t* front, DrawStats& stats) {
  const uint32_t* const corners = mesh.corners.data();
  const Polygon* const polygons = mesh.polygons.data();
  const uint32_t count = static_cast<uint32_t>(mesh.polygons.size());
  int culled = 0, clipped_away = 0;
  for (uint32_t p = 0; p < count; ++p) {
    const uint32_t* index = corners + polygons[p].first;
    const int n = static_cast<int>(polygons[p].count);
    uint8_t any_out = 0;
    if constexpr (!kAllInside) {
      const PolygonOutside o = polygon_outside(outside, index, n);
      if (o.all != 0) {  // wholly outside one plane
        ++clipped_away;
        continue;
      }
      any_out = o.any;
    }
    if (any_out == 0 && !raster::front_face(screen, index, n)) {
      ++culled;
      continue;
    }
    *front++ = p;
    if (n == 4) {  // unrolled for the common quad
      used[index[0]] = 1, used[index[1]] = 1, used[index[2]] = 1, used[index[3]] = 1;
    } else {
      for (int k = 0; k < n; ++k) used[index[k]] = 1;
    }
  }
  stats.culled += culled;
  stats.clipped_away += clipped_away;
  return front;
}

}  // namespace

std::span<const uint32_t> cull_back_faces(const Mesh& mesh, bool all_inside, Workspace& work, DrawStats& stats) {
  work.used.assign(mesh.positions.size(), 0);
  if (work.front.size() < mesh.polygons.size()) work.front.resize(mesh.polygons.size());
  // Raw pointers of our own: the byte stores to used[] may alias anything.
  const ScreenVertex* screen = work.screen.data();
  const uint8_t* outside = work.outside.data();
  uint32_t* const front = work.front.data();
  uint32_t* const end = all_inside ? cull_loop<true>(mesh, screen, outside, work.used.data(), front, stats)
                                   : cull_loop<false>(mesh, screen, outside, work.used.data(), front, stats);
  return {front, end};
}

}  // namespace detail
}  // namespace mode13
