#pragma once
// mode13/reference.hpp — the yardstick: docs/design.md's renderer in double precision (library
// mode13_reference, outside the integer core; floating point throughout).
//
// CONVENTIONS (docs/design.md, made exact)
//   Transform   v_view = T(0, 0, -distance) Rx(pitch) Ry(yaw) Rz(roll) v, in double, from
//               the double mesh (no fixed-point positions, no sine table).
//   Projection  x_s = 160 + f_x x / -z, y_s = 100 - f_y y / -z, f_y = 100 / tan 30 deg,
//               f_x = 1.2 f_y; the near plane z = -0.05 clipped in 3D (Sutherland-Hodgman,
//               the shade interpolated along the clipped edge); no guard band is needed.
//   Normals     face: the seed's cross product of the first three corners (Newell's normal
//               when those are nearly collinear, as prepare_mesh does); vertex: the mean of
//               the unit face normals around the position, renormalised; both turned by the
//               exact R.
//   Light       a sun: the one unit direction. A point light: the exact vector from each
//               position (Gouraud) or from each polygon's centroid (flat) — the best the
//               shading model can do, against which Quality::light_mode is measured.
//   Shade       ambient + 15 max(0, n.l), clamped to 15, kept continuous (never rounded);
//               Gouraud: at each corner, then interpolated along the edges to the row's pixel
//               centre and across the span (docs/design.md; not GL's perspective-correct fan).
//   Coverage    a pixel is covered when its centre (i + 1/2, j + 1/2) is inside the projected
//               polygon by exact edge functions; a centre exactly on an edge belongs to a
//               left edge (running down the screen in corner order) or a top edge (running
//               left), the engine's top-left rule. Back faces (signed area <= 0) are culled.
//   Colour      each pixel takes the ramp of the polygon drawn there (PolygonData::ramp, or
//               the scene's ramp for kObjectRamp).
//   Depth       every mesh is depth-tested, with the exact distance along each pixel's ray
//               to the polygon's plane; a later polygon wins only when strictly nearer (as the
//               engine's z-buffer). On a closed convex mesh that changes nothing.
#include <array>
#include <cstdint>
#include <vector>

#include "mode13/mesh_data.hpp"
#include "mode13/raster.hpp"

namespace mode13 {

enum class ReferenceLight { Sun, Point };

struct ReferenceScene {
  const MeshData* mesh = nullptr;
  Shading shading = Shading::Gouraud;
  double yaw = 0, pitch = 0, roll = 0;  // degrees
  double distance = 3;
  ReferenceLight light_kind = ReferenceLight::Sun;
  Vec3d light = {-1, 1, 1};  // Sun: towards the light (any length > 0); Point: position
  int ambient = 3;
  int ramp = 1;  // the ramp of polygons whose PolygonData::ramp is kObjectRamp
  // Gouraud on more than three corners (quality.hpp's GouraudRule): the seed's edge-and-span
  // rule, or GL's fan from the first corner (each triangle's shade its plane).
  bool fan = false;
};

// A frame as continuous shades: 320 x 200, row 0 at the top.
struct ShadeImage {
  std::vector<double> shade;     // 0..15 where covered
  std::vector<uint8_t> covered;  // 1 where a polygon was drawn
  std::vector<uint8_t> ramp;     // where covered: the ramp of the polygon drawn there
};

struct ReferenceFrame {
  ShadeImage image;
  // Per mesh position: the exact screen position (pixels, y down) when in front of the
  // near plane, the view-space vertex normal, and the object-space one.
  std::vector<std::array<double, 2>> screen;
  std::vector<uint8_t> in_front;
  std::vector<Vec3d> vertex_normals, vertex_normals_view;
  // Per polygon: the unit face normal in object and in view space.
  std::vector<Vec3d> face_normals, face_normals_view;
};

// Draws the scene. Throws std::invalid_argument for a missing mesh or a zero sun.
ReferenceFrame render_reference(const ReferenceScene& scene);

// The reference's rotation R = Rx(pitch) Ry(yaw) Rz(roll) (degrees) applied to v.
Vec3d reference_rotate(double yaw, double pitch, double roll, const Vec3d& v);

}  // namespace mode13
