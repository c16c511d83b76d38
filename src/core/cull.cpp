// The cull stage, per object. In: the mesh's bounding sphere (its centre in view space,
// Mesh::radius widened for the rotation's rounding). Out: Bounds: wholly inside the near
// plane and the guard band (no position can need a clip test), wholly behind the near plane
// or a pixel beyond a screen edge (nothing of it can be drawn), or across (drawn as usual).
// Guarantees: exact integer tests (128 bits), so a skip never changes the frame. Back faces
// are culled per polygon in pipeline.cpp, by the sign of signed_area2 (raster.hpp).
#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)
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

}  // namespace mode13
