#pragma once
// tests/mesa_reference.hpp — an independent reference: the same scene drawn by Mesa's
// fixed-function OpenGL through OSMesa (offscreen, no window, no libGL).
//
// CONVENTIONS (docs/design.md, "Coordinates and camera" and "Lighting")
//   Camera      glTranslated(0, 0, -distance); glRotated(pitch, 1,0,0);
//               glRotated(yaw, 0,1,0); glRotated(roll, 0,0,1) — degrees; projection
//               gluPerspective(60, 4/3, 0.05, 100) into a 320x200 viewport, built by hand.
//   Winding     GL_CCW front faces in object space, back faces culled, depth test GL_LESS.
//   Lighting    one directional light towards `sun` (view space); colour =
//               ambient/15 + max(0, n.l), clamped at 1 by GL; flat faces take the seed's
//               normal of their first three corners, Gouraud corners the renormalised mean
//               of the unit face normals around each position.
//   MesaFrame   row 0 at the TOP (GL's row 0 is the bottom: flipped on read-back);
//               shade = 15 * colour, continuous 0..15; covered = 1 where a polygon was
//               drawn (alpha of the lit colour is 1, of the clear colour 0).
#include <cstdint>
#include <string>
#include <vector>

#include "mode13/mesh_data.hpp"

namespace mode13 {

struct MesaScene {
  const MeshData* mesh = nullptr;  // used as is (already fitted or not)
  bool gouraud = false;
  double yaw = 0, pitch = 0, roll = 0;  // degrees
  double distance = 3;                  // units
  Vec3d sun = {-1, 1, 1};               // towards the light, view space, any length > 0
  int ambient = 3;                      // 0..15
  // GL draws a GL_POLYGON as a fan from its first corner, so Gouraud across a polygon of
  // more than three corners depends on which corner that is: each polygon's corner list is
  // rotated by this many (>= 0) places before drawing (flat faces keep the seed's normal of the
  // unrotated first three corners).
  int fan_start = 0;
  // GL interpolates the Gouraud colour perspective-correctly; docs/design.md's Gouraud runs
  // linearly along the edges and spans on the screen. With screen_linear the harness reads
  // back GL's own modelview and projection matrices, applies them and the perspective
  // division itself, and hands GL each corner as (x/w, y/w, z/w, 1) with its normal turned
  // by the modelview, under identity matrices: the same positions, normals and lighting,
  // but interpolated linearly in screen space. Throws when a corner is behind z = -0.05.
  bool screen_linear = false;
  // With ramps, each polygon's ramp (PolygonData::ramp, object_ramp for kObjectRamp) rides
  // in the blue channel as its emission, ramp / 15, with the lit material red and green
  // only: the shade (red) is lit exactly as without, and MesaFrame::ramp reads it back.
  bool ramps = false;
  int object_ramp = 1;
};

struct MesaFrame {
  std::vector<float> shade;       // 320 * 200, 0..15, row 0 at the top
  std::vector<uint8_t> covered;   // 320 * 200, 1 where drawn
  std::vector<uint8_t> ramp;      // 320 * 200 where covered, with MesaScene::ramps
};

// Renders the scene with Mesa. Throws std::runtime_error when no OSMesa context can be made.
MesaFrame render_with_mesa(const MesaScene& scene);

// GL_RENDERER of the OSMesa context ("llvmpipe (LLVM ...)" or "softpipe"), for the record.
std::string mesa_renderer();

// The seed's face normal of a polygon's first three corners, normalised (zero if degenerate).
Vec3d seed_face_normal(const MeshData& mesh, const PolygonData& polygon);

}  // namespace mode13
