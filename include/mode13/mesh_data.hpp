#pragma once
// mode13/mesh_data.hpp — a mesh as loaded, in double precision (load time and tools only).
//
// CONVENTIONS
//   Object space as in the OBJ file: right-handed, y up; each polygon's corners run
//   counter-clockwise seen from its front. Corner indices are 0-based into positions.
//   PolygonData.line is the 1-based source line of its `f` record (0 for built-in shapes),
//   so that every later complaint about the polygon can name file:line.
//   PolygonData.material indexes MeshData::materials (the `usemtl` in force), or is
//   kNoMaterial; PolygonData.ramp is the ramp its material maps to (materials.hpp), or
//   kObjectRamp: the object's own ramp.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "mode13/mesh.hpp"  // kObjectRamp

namespace mode13 {

using Vec3d = std::array<double, 3>;

// Plain double vector arithmetic for load-time code and tools.
inline Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double length(const Vec3d& a) { return std::sqrt(dot(a, a)); }

// The mesh limits (prepare_mesh refuses more): far more than any mesh this engine draws at
// 320x200, and small enough that corner indices, counts and per-frame buffers stay
// comfortably inside 32 bits and memory. files.hpp derives its file size limits from them.
inline constexpr size_t kMaxPositions = 1'000'000;
inline constexpr size_t kMaxPolygons = 1'000'000;
// What a file may hold besides, checked as it is read so that no file within its size limit
// takes more memory or time than these allow (docs/limits.md): the corners of all polygons
// together; the corners of one face (more are dropped with a warning: splitting a non-convex
// face is quadratic in its corners); the materials of all libraries and the libraries.
inline constexpr size_t kMaxCorners = 16 * kMaxPolygons;
inline constexpr size_t kMaxFaceCorners = 4096;
inline constexpr size_t kMaxMaterials = 16384;
inline constexpr size_t kMaxMaterialLibraries = 64;

inline constexpr int32_t kNoMaterial = -1;

struct PolygonData {
  std::vector<uint32_t> corners;
  int line = 0;
  int32_t material = kNoMaterial;
  uint8_t ramp = kObjectRamp;
};

// A material of the OBJ's `.mtl` files: `newmtl NAME` and its diffuse colour `Kd` (linear
// RGB 0..1; grey 0.8 when the file gives none, as the format's default).
struct MaterialData {
  std::string name;
  Vec3d kd = {0.8, 0.8, 0.8};
  std::string file;  // the .mtl it came from, and the line of its `newmtl`, for messages
  int line = 0;
};

struct MeshData {
  std::string source;  // file name for messages, or "torus" etc. for built-in shapes
  std::vector<Vec3d> positions;
  std::vector<PolygonData> polygons;
  std::vector<MaterialData> materials;
};

// Bad input: the message reads "file:line: what was wrong, and what was expected"
// (or "file: ..." when no line applies). The command line prints it and exits 1.
struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What loading repaired or could not use, one line each ("file:line: what"), in order.
using Warnings = std::vector<std::string>;

// The warnings as a user is shown them: of each kind in each file (the same text but for
// its line, numbers and `quoted` names) the first kShownWarnings, then one line saying how
// many more there are and on which lines. Each warning as it is where its kind has no more.
inline constexpr size_t kShownWarnings = 2;
Warnings grouped_warnings(const Warnings& warnings);

}  // namespace mode13
