#pragma once
// mode13/mesh.hpp — a mesh as the per-frame pipeline takes it (built by prepare.hpp).
//
// CONVENTIONS
//   Object space is the OBJ file's own: right-handed, y up. A polygon's corners run
//   counter-clockwise seen from its front (OBJ terms), so on the screen, row 0 at the top,
//   a front face runs clockwise. Every polygon is convex and planar (the loader splits any
//   that are not) with 3..kMaxPolygonCorners corners.
//   positions       Vec3Pos, pos_bits fraction bits (kPosBits unless prepared otherwise).
//   Polygon.normal  unit face normal (Q12): the cross product of the first three corners,
//                   normalised — the seed's formula.
//   vertex_normals  one per position: the mean of the unit normals of the polygons that use
//                   the position, renormalised. Empty when nothing is Gouraud-shaded.
//   Polygon.ramp    the ramp its colour comes from (docs/design.md: colour belongs to the polygon),
//                   or kObjectRamp for the object's own; shades are the vertex's whatever
//                   the ramp, so a vertex shared by polygons of two ramps keeps one shade.
//   closed_convex   every edge is shared by exactly two polygons in opposite directions and
//                   every position lies behind or on every face plane: back-face culling
//                   alone is then exact, and no depth test is needed.
//   checked         what check_mesh last found valid in this mesh (prepare_mesh checks what
//                   it makes): the sizes of its arrays, its radius and pos_bits. Every draw
//                   compares it with the mesh (a few integers) and checks the whole mesh again
//                   when they differ, so a mesh built or resized by hand is never drawn
//                   unchecked — only slower, until check_mesh(mesh) records it. Contents
//                   edited in place at the same sizes are not noticed: check_mesh again.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mode13/vec.hpp"

namespace mode13 {

inline constexpr int kMaxPolygonCorners = 64;
inline constexpr uint8_t kObjectRamp = 0xFF;  // Polygon::ramp: the object's own (DrawParams::ramp)

struct Polygon {
  uint32_t first = 0;  // index into Mesh::corners
  uint32_t count = 0;  // 3..kMaxPolygonCorners
  Vec3Q12 normal;
  uint8_t ramp = kObjectRamp;  // 0..15: its material's ramp (materials.hpp), or the object's
};

struct MeshSeal {
  size_t positions = 0, vertex_normals = 0, corners = 0, polygons = 0;
  int32_t radius = -1;  // -1: never checked
  int pos_bits = 0;
  friend bool operator==(const MeshSeal&, const MeshSeal&) = default;
};

struct Mesh {
  std::vector<Vec3Pos> positions;
  std::vector<Vec3Q12> vertex_normals;
  std::vector<uint32_t> corners;  // position indices, polygon after polygon
  std::vector<Polygon> polygons;
  int32_t radius = 0;  // farthest position from the object origin, pos_bits
  int pos_bits = kPosBits;  // fraction bits of positions and radius (quality.hpp: 8..16)
  bool closed_convex = false;
  MeshSeal checked;
};

// The seal check_mesh records for `mesh` as it is now.
inline MeshSeal seal_of(const Mesh& mesh) {
  return {mesh.positions.size(), mesh.vertex_normals.size(), mesh.corners.size(),
          mesh.polygons.size(),  mesh.radius,                mesh.pos_bits};
}

}  // namespace mode13
