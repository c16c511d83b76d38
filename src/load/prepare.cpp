// prepare.cpp — fit_unit and prepare_mesh (prepare.hpp): from double to the pipeline's
// fixed point, once, at load time.
//
// Rounding: fixed.hpp's one rule, to nearest with ties toward +infinity (floor(x + 1/2)),
// for positions (kPosBits) and normals (Q12) alike.
#include "mode13/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <stdexcept>

#include "edge_counts.hpp"
#include "mode13/fixed.hpp"
#include "mode13/pipeline.hpp"  // check_mesh
#include "mode13/quality.hpp"

namespace mode13 {
namespace {

// The closed-convex test allows a position up to this far (x the mesh radius) in front of
// a face plane. Not 1e-9: an OBJ file written with %.9g (write_obj, assets/sphere.obj)
// moves each coordinate by up to 5e-10, which the lever of a thin face magnifies to 1.1e-9
// for the built-in sphere. 1e-6 of the radius is 1/15 of a Q16 step for a fitted mesh, so a
// dent that shallow cannot show; culling alone still draws it right.
constexpr double kConvexTolerance = 1e-6;

// The seed's normal (the first three corners' cross product) is kept when it lies within
// this angle (rad) of the Newell normal, which weighs every corner. Within it, a flat shade
// moves by 15 x 1e-4 = 0.0015 at most. Beyond it the first three corners are ill-conditioned
// — nearly collinear, so that an offset of one of them from the plane, which clean_polygons
// allows up to 1e-6 of the polygon's size, tilts their plane by offset / (their turn): 3e-7
// on a turn of 1e-5 is 0.12 rad, two shades (tests/test_stress.cpp) — and Newell is taken.
constexpr double kNormalAgreement = 1e-4;


// x rounded to nearest, ties toward +infinity (fixed.hpp), exact for every double.
double round_half_up(double x) {
  double r = std::floor(x);
  return x - r >= 0.5 ? r + 1 : r;
}

Vec3Q12 to_q12(const Vec3d& unit) {
  auto q = [](double v) {
    return Q12::from_raw(static_cast<int32_t>(round_half_up(v * kQ12One)));
  };
  return {q(unit[0]), q(unit[1]), q(unit[2])};
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The unit face normal: the seed's formula, n = (p1 - p2) x (p1 - p3) = (p2 - p1) x (p3 - p1),
// which for corners counter-clockwise about the front (right-handed) points out of the
// front. When the first three corners are (nearly) collinear it fixes no direction — a
// convex polygon may start with a straight-on corner — or an ill-conditioned one, and the
// Newell normal, which uses every corner and is what clean_polygons judged the polygon by,
// is taken instead: whenever the two differ by more than kNormalAgreement. (For a triangle
// the two are the same vector.)
Vec3d face_normal(const MeshData& data, const PolygonData& poly) {
  const auto& c = poly.corners;
  const Vec3d& p1 = data.positions[c[0]];
  const Vec3d e1 = sub(data.positions[c[1]], p1);
  const Vec3d e2 = sub(data.positions[c[2]], p1);
  Vec3d n = cross(e1, e2);
  Vec3d newell{};
  for (size_t i = 0; i < c.size(); ++i) {
    const Vec3d a = sub(data.positions[c[i]], p1);
    const Vec3d b = sub(data.positions[c[(i + 1) % c.size()]], p1);
    const Vec3d x = cross(a, b);
    for (int k = 0; k < 3; ++k) newell[k] += x[k];
  }
  double len = length(n);
  const double newell_len = length(newell);
  if (!(len > 0) || dot(n, newell) <= 0 ||
      length(cross(n, newell)) > kNormalAgreement * len * newell_len) {
    n = newell;
    len = newell_len;
  }
  if (!(len > 0)) {
    throw LoadError(data.source + ":" + std::to_string(poly.line) +
                    ": polygon of no area in the mesh as scaled (expected corners farther apart "
                    "against the mesh's size: a double cannot tell them apart)");
  }
  return {n[0] / len, n[1] / len, n[2] / len};
}

// Every edge shared by exactly two polygons in opposite directions, and every position on
// or behind every face plane (within kConvexTolerance x radius).
bool is_closed_convex(const MeshData& data, const std::vector<Vec3d>& normals) {
  const EdgeCounts directed(data.polygons, data.positions.size());
  bool closed = true;
  directed.for_each([&](uint32_t a, uint32_t b, int count) {
    if (count != 1 || directed.count(b, a) != 1) closed = false;
  });
  if (!closed) return false;
  // The plane test costs positions x polygons. Beyond kMaxConvexTests the mesh is reported
  // as not closed-convex: the pipeline then uses its depth test, which is exact for any
  // mesh, only slower.
  constexpr double kMaxConvexTests = 1e9;
  if (static_cast<double>(data.positions.size()) * static_cast<double>(data.polygons.size()) >
      kMaxConvexTests) {
    return false;
  }
  double radius = 0;
  for (const Vec3d& p : data.positions) radius = std::max(radius, length(p));
  const double tolerance = kConvexTolerance * radius;
  for (size_t k = 0; k < data.polygons.size(); ++k) {
    const Vec3d& origin = data.positions[data.polygons[k].corners[0]];
    for (const Vec3d& p : data.positions) {
      if (dot(sub(p, origin), normals[k]) > tolerance) return false;
    }
  }
  return true;
}

}  // namespace

void fit_unit(MeshData& mesh) {
  if (mesh.positions.empty()) return;
  Vec3d lo = mesh.positions[0], hi = lo;
  for (const Vec3d& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  const Vec3d centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  double radius = 0;
  for (const Vec3d& p : mesh.positions) radius = std::max(radius, length(sub(p, centre)));
  if (length(centre) <= 1e-9 && std::abs(radius - 1) <= 1e-9) return;  // already fitted
  // A mesh of one point cannot be scaled to radius 1; it is only centred.
  const double scale = radius > 0 ? 1 / radius : 1;
  for (Vec3d& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) p[k] = (p[k] - centre[k]) * scale;
  }
}

Mesh prepare_mesh(const MeshData& data, PrepareOptions options) {
  if (data.positions.size() > kMaxPositions || data.polygons.size() > kMaxPolygons) {
    throw LoadError(data.source + ": " + std::to_string(data.positions.size()) +
                    " vertices and " + std::to_string(data.polygons.size()) +
                    " polygons (expected at most " + std::to_string(kMaxPositions) +
                    " of each)");
  }
  if (options.pos_bits < kMinPosBits || options.pos_bits > kMaxPosBits)
    throw std::invalid_argument("prepare_mesh: pos_bits out of range");
  Mesh mesh;
  mesh.pos_bits = options.pos_bits;
  mesh.positions.reserve(data.positions.size());
  const double pos_one = std::ldexp(1.0, options.pos_bits);
  const double kLimit = static_cast<double>(kMaxCoord) / kPosOne;  // 16384 units
  uint64_t farthest2 = 0;
  for (const Vec3d& p : data.positions) {
    int32_t q[3];
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(p[k]) < kLimit)) {
        throw LoadError(data.source + ": coordinate " + format_number(p[k]) +
                        " beyond the limit ±16384 of the fixed-point format");
      }
      q[k] = static_cast<int32_t>(round_half_up(p[k] * pos_one));
    }
    mesh.positions.push_back({q[0], q[1], q[2]});
    // |q| <= 2^30 each, so the sum of squares is below 2^62.
    const uint64_t d2 = static_cast<uint64_t>(int64_t{q[0]} * q[0]) +
                        static_cast<uint64_t>(int64_t{q[1]} * q[1]) +
                        static_cast<uint64_t>(int64_t{q[2]} * q[2]);
    farthest2 = std::max(farthest2, d2);
  }
  // Rounded up, so that the radius bounds every position.
  uint64_t r = isqrt(farthest2);
  if (r * r < farthest2) ++r;
  mesh.radius = static_cast<int32_t>(r);  // <= sqrt(3) 2^30 < 2^31

  std::vector<Vec3d> normals;
  normals.reserve(data.polygons.size());
  mesh.polygons.reserve(data.polygons.size());
  for (const PolygonData& poly : data.polygons) {
    const std::string at = data.source + ":" + std::to_string(poly.line) + ": ";
    if (poly.corners.size() < 3 || poly.corners.size() > static_cast<size_t>(kMaxPolygonCorners)) {
      throw LoadError(at + "polygon with " + std::to_string(poly.corners.size()) +
                      " corners (expected 3.." + std::to_string(kMaxPolygonCorners) +
                      "; clean_polygons splits larger ones)");
    }
    for (uint32_t c : poly.corners) {
      if (c >= data.positions.size()) {
        throw LoadError(at + "corner index " + std::to_string(c) + " out of range (expected below " +
                        std::to_string(data.positions.size()) + ")");
      }
    }
    normals.push_back(face_normal(data, poly));
    Polygon out;
    out.first = static_cast<uint32_t>(mesh.corners.size());
    out.count = static_cast<uint32_t>(poly.corners.size());
    out.normal = to_q12(normals.back());
    out.ramp = poly.ramp;
    mesh.corners.insert(mesh.corners.end(), poly.corners.begin(), poly.corners.end());
    mesh.polygons.push_back(out);
  }

  if (options.vertex_normals) {
    std::vector<Vec3d> sum(data.positions.size(), Vec3d{0, 0, 0});
    for (size_t k = 0; k < data.polygons.size(); ++k) {
      for (uint32_t c : data.polygons[k].corners) {
        for (int i = 0; i < 3; ++i) sum[c][i] += normals[k][i];
      }
    }
    mesh.vertex_normals.reserve(sum.size());
    for (const Vec3d& s : sum) {
      const double len = length(s);
      // A position no polygon uses is never drawn, and normals that cancel (faces meeting
      // back to back) have no mean direction: either gets +z, any unit vector would do.
      if (len < 1e-9) {
        mesh.vertex_normals.push_back(to_q12({0, 0, 1}));
      } else {
        mesh.vertex_normals.push_back(to_q12({s[0] / len, s[1] / len, s[2] / len}));
      }
    }
  }
  mesh.closed_convex = !data.polygons.empty() && is_closed_convex(data, normals);
  check_mesh(mesh);  // records it as checked: draws then take it at once (Mesh::checked)
  return mesh;
}

}  // namespace mode13
