// clean.cpp — clean_polygons (obj.hpp): what the pipeline needs of every polygon (mesh.hpp:
// convex, planar, 3..kMaxPolygonCorners corners, wound like its neighbours), made so or
// dropped, with a warning naming file:line for each change. Double precision throughout.
//
// TOLERANCES (all relative to the polygon's size s, the diagonal of its bounding box, which
// is its diameter within a factor of sqrt 3, so that they do not depend on the mesh's units):
//   zero area   |Newell normal| (twice the area) < 1e-12 s^2.
//   planar      every corner within 1e-6 s of the plane through the centroid with the
//               Newell normal — well below what Q16 positions resolve for a unit mesh.
//   collinear   a corner whose turn (the cross product of its two edges, along the normal)
//               is within 1e-12 s^2 of zero is collinear: allowed in a convex polygon when
//               the path goes straight on, not when it doubles back.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "mode13/mesh.hpp"
#include "mode13/obj.hpp"

namespace mode13 {
namespace {

constexpr double kAreaTolerance = 1e-12;    // x s^2
constexpr double kPlaneTolerance = 1e-6;    // x s
constexpr double kTurnTolerance = 1e-12;    // x s^2
// Splitting a non-convex polygon is O(n^2) per ear; beyond this many corners it is refused
// rather than letting one record of a hostile file take minutes.
constexpr size_t kMaxSplitCorners = 4096;


struct Vec2d {
  double x, y;
};
double cross2(Vec2d a, Vec2d b) { return a.x * b.y - a.y * b.x; }
Vec2d sub2(Vec2d a, Vec2d b) { return {a.x - b.x, a.y - b.y}; }

std::string where(const MeshData& mesh, int line) {
  return mesh.source + ":" + std::to_string(line) + ": ";
}

// What one polygon is, measured in double.
struct Shape {
  Vec3d normal{};  // Newell normal (length = twice the area), unit when area_ok
  double size = 0;
  bool area_ok = false;
  bool planar = false;
  bool convex = false;
  std::vector<Vec2d> flat;  // corners projected onto the plane, counter-clockwise about normal
};

Shape measure(const MeshData& mesh, const std::vector<uint32_t>& corners) {
  Shape s;
  const size_t n = corners.size();
  Vec3d lo = mesh.positions[corners[0]], hi = lo, centroid{};
  for (uint32_t c : corners) {
    const Vec3d& p = mesh.positions[c];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
      centroid[k] += p[k] / static_cast<double>(n);
    }
  }
  s.size = length(sub(hi, lo));
  // Newell's method, about the centroid to keep the products small.
  for (size_t i = 0; i < n; ++i) {
    Vec3d a = sub(mesh.positions[corners[i]], centroid);
    Vec3d b = sub(mesh.positions[corners[(i + 1) % n]], centroid);
    Vec3d c = cross(a, b);
    for (int k = 0; k < 3; ++k) s.normal[k] += c[k];
  }
  const double len = length(s.normal);
  if (n < 3 || !(len >= kAreaTolerance * s.size * s.size) || s.size == 0) return s;
  s.area_ok = true;
  for (double& v : s.normal) v /= len;

  s.planar = true;
  for (uint32_t c : corners) {
    if (std::abs(dot(sub(mesh.positions[c], centroid), s.normal)) > kPlaneTolerance * s.size) {
      s.planar = false;
    }
  }
  // A right-handed basis (u, v, normal): counter-clockwise about the normal is
  // counter-clockwise in (u, v).
  const Vec3d& nn = s.normal;
  Vec3d axis = std::abs(nn[0]) < 0.6 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  Vec3d u = cross(axis, nn);
  const double ul = length(u);
  for (double& v : u) v /= ul;
  Vec3d v = cross(nn, u);
  s.flat.reserve(n);
  for (uint32_t c : corners) {
    Vec3d d = sub(mesh.positions[c], centroid);
    s.flat.push_back({dot(d, u), dot(d, v)});
  }
  // Convex: every turn left (or straight on), and the turns add up to one full turn — a
  // star polygon turns left everywhere too, but goes round twice.
  // Corners at one position (a seam's twin vertices) make an edge of no length and no
  // turn: they are passed over, so that the turn across them is still counted.
  const double turn_eps = kTurnTolerance * s.size * s.size;
  std::vector<Vec2d> path;
  for (size_t i = 0; i < n; ++i) {
    Vec2d d = path.empty() ? Vec2d{1, 1} : sub2(s.flat[i], path.back());
    if (std::abs(d.x) + std::abs(d.y) > kTurnTolerance * s.size) path.push_back(s.flat[i]);
  }
  while (path.size() > 1 && std::abs(path.back().x - path.front().x) +
                                    std::abs(path.back().y - path.front().y) <=
                                kTurnTolerance * s.size) {
    path.pop_back();
  }
  const size_t m = path.size();
  double total_turn = 0;
  s.convex = m >= 3;
  for (size_t i = 0; i < m; ++i) {
    Vec2d e1 = sub2(path[i], path[(i + m - 1) % m]);
    Vec2d e2 = sub2(path[(i + 1) % m], path[i]);
    const double turn = cross2(e1, e2);
    const double along = e1.x * e2.x + e1.y * e2.y;
    if (turn < -turn_eps || (std::abs(turn) <= turn_eps && along <= 0)) s.convex = false;
    total_turn += std::atan2(turn, along);
  }
  if (std::abs(total_turn - 2 * std::numbers::pi) > 1e-6) s.convex = false;
  return s;
}

bool segments_touch(Vec2d a, Vec2d b, Vec2d c, Vec2d d, double eps) {
  auto side = [eps](Vec2d p, Vec2d q, Vec2d r) {
    double t = cross2(sub2(q, p), sub2(r, p));
    return t > eps ? 1 : (t < -eps ? -1 : 0);
  };
  auto within = [](Vec2d p, Vec2d q, Vec2d r) {  // r on segment pq's bounding box
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) &&
           std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  int d1 = side(a, b, c), d2 = side(a, b, d), d3 = side(c, d, a), d4 = side(c, d, b);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && within(a, b, c)) || (d2 == 0 && within(a, b, d)) ||
         (d3 == 0 && within(c, d, a)) || (d4 == 0 && within(c, d, b));
}

// True when two edges that are not neighbours meet (the projected polygon is not simple).
bool self_intersects(const std::vector<Vec2d>& p, double eps) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the wrap
      if (segments_touch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], eps)) return true;
    }
  }
  return false;
}

// Ear clipping of a simple polygon, counter-clockwise in `flat`; triangles keep the
// polygon's winding. Returns false when no ear is left before the rest is used up.
bool ear_clip(const std::vector<Vec2d>& flat, const std::vector<uint32_t>& corners, double eps,
              std::vector<std::vector<uint32_t>>& triangles) {
  std::vector<size_t> left(flat.size());
  for (size_t i = 0; i < left.size(); ++i) left[i] = i;
  auto inside = [eps](Vec2d p, Vec2d a, Vec2d b, Vec2d c) {  // closed triangle
    return cross2(sub2(b, a), sub2(p, a)) >= -eps && cross2(sub2(c, b), sub2(p, b)) >= -eps &&
           cross2(sub2(a, c), sub2(p, c)) >= -eps;
  };
  auto same = [](Vec2d p, Vec2d q) { return p.x == q.x && p.y == q.y; };
  size_t i = 0;
  size_t misses = 0;
  while (left.size() > 3) {
    const size_t m = left.size();
    const size_t ia = left[(i + m - 1) % m], ib = left[i % m], ic = left[(i + 1) % m];
    const Vec2d a = flat[ia], b = flat[ib], c = flat[ic];
    bool ear = cross2(sub2(b, a), sub2(c, b)) > eps;
    for (size_t k = 0; ear && k < m; ++k) {
      const size_t j = left[k];
      if (j == ia || j == ib || j == ic) continue;
      const Vec2d p = flat[j];
      if (same(p, a) || same(p, b) || same(p, c)) continue;
      if (inside(p, a, b, c)) ear = false;
    }
    if (ear) {
      triangles.push_back({corners[ia], corners[ib], corners[ic]});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i % m));
      misses = 0;
      if (i >= left.size()) i = 0;
      continue;
    }
    i = (i + 1) % m;
    if (++misses > m) {
      // No ear: either what is left has no area (corners on one line) or the polygon is not
      // simple after all.
      double area2 = 0;
      for (size_t k = 0; k < m; ++k) area2 += cross2(flat[left[k]], flat[left[(k + 1) % m]]);
      return std::abs(area2) <= eps * static_cast<double>(m);
    }
  }
  const Vec2d a = flat[left[0]], b = flat[left[1]], c = flat[left[2]];
  if (cross2(sub2(b, a), sub2(c, b)) > eps) {
    triangles.push_back({corners[left[0]], corners[left[1]], corners[left[2]]});
  }
  return true;
}

// A convex polygon of more than kMaxPolygonCorners corners as a fan of convex pieces about
// its first corner, each of at most kMaxPolygonCorners.
std::vector<std::vector<uint32_t>> fan_pieces(const std::vector<uint32_t>& c) {
  std::vector<std::vector<uint32_t>> pieces;
  const size_t n = c.size();
  size_t a = 1;
  while (a < n - 1) {
    const size_t b = std::min(a + kMaxPolygonCorners - 2, n - 1);
    std::vector<uint32_t> piece{c[0]};
    piece.insert(piece.end(), c.begin() + static_cast<std::ptrdiff_t>(a),
                 c.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    pieces.push_back(std::move(piece));
    a = b;
  }
  return pieces;
}

// Appends to `out` the polygon, made fit for the pipeline, or nothing.
void clean_one(const MeshData& mesh, PolygonData poly, Warnings& warnings,
               std::vector<PolygonData>& out) {
  const std::string at = where(mesh, poly.line);
  for (uint32_t c : poly.corners) {
    if (c >= mesh.positions.size()) {
      throw LoadError(at + "corner index " + std::to_string(c) + " out of range (expected 0.." +
                      std::to_string(mesh.positions.size()) + " exclusive)");
    }
  }
  // The same vertex twice in a row (also last then first) is an edge of no length.
  std::vector<uint32_t> kept;
  kept.reserve(poly.corners.size());
  for (uint32_t c : poly.corners) {
    if (kept.empty() || kept.back() != c) kept.push_back(c);
  }
  while (kept.size() > 1 && kept.back() == kept.front()) kept.pop_back();
  if (kept.size() != poly.corners.size()) {
    warnings.push_back(at + "vertex repeated in a row, repeat dropped");
    poly.corners = kept;
  }
  if (poly.corners.size() < 3) {
    warnings.push_back(at + "zero-area polygon dropped (fewer than 3 distinct corners)");
    return;
  }
  Shape s = measure(mesh, poly.corners);
  if (!s.area_ok) {
    warnings.push_back(at + "zero-area polygon dropped");
    return;
  }
  if (s.planar && s.convex) {
    if (poly.corners.size() <= static_cast<size_t>(kMaxPolygonCorners)) {
      out.push_back(std::move(poly));
      return;
    }
    auto pieces = fan_pieces(poly.corners);
    size_t kept_pieces = 0;
    for (auto& piece : pieces) {
      // A piece whose corners all lie on one edge of the polygon has no area.
      if (!measure(mesh, piece).area_ok) continue;
      out.push_back({std::move(piece), poly.line, poly.material, poly.ramp});
      ++kept_pieces;
    }
    warnings.push_back(at + "polygon with " + std::to_string(poly.corners.size()) +
                       " corners (limit " + std::to_string(kMaxPolygonCorners) +
                       ") split into " + std::to_string(kept_pieces) + " convex pieces");
    return;
  }
  const char* what = s.planar ? "non-convex" : "non-planar";
  const double eps = kTurnTolerance * s.size * s.size;
  if (poly.corners.size() > kMaxSplitCorners) {
    warnings.push_back(at + what + " polygon with " + std::to_string(poly.corners.size()) +
                       " corners dropped (expected at most " +
                       std::to_string(kMaxSplitCorners) + " corners to split it)");
    return;
  }
  std::vector<std::vector<uint32_t>> triangles;
  if (self_intersects(s.flat, eps) || !ear_clip(s.flat, poly.corners, eps, triangles)) {
    warnings.push_back(at + what + " polygon is self-intersecting and cannot be split, dropped");
    return;
  }
  for (auto& t : triangles) out.push_back({std::move(t), poly.line, poly.material, poly.ramp});
  warnings.push_back(at + what + " polygon split into " + std::to_string(triangles.size()) +
                     " triangles");
}

uint64_t edge_key(uint32_t a, uint32_t b) { return (uint64_t{a} << 32) | b; }

// Reverses each polygon whose shared edges run more often the same way as a neighbour's
// (inconsistent) than the opposite way (consistent). One pass, every polygon judged against
// its neighbours' original winding.
void repair_winding(MeshData& mesh, Warnings& warnings) {
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(mesh.polygons.size() * 4);
  for (const PolygonData& p : mesh.polygons) {
    const size_t n = p.corners.size();
    for (size_t i = 0; i < n; ++i) ++directed[edge_key(p.corners[i], p.corners[(i + 1) % n])];
  }
  std::vector<size_t> flip;
  for (size_t k = 0; k < mesh.polygons.size(); ++k) {
    const auto& c = mesh.polygons[k].corners;
    const size_t n = c.size();
    int same = 0, opposite = 0;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t a = c[i], b = c[(i + 1) % n];
      same += directed[edge_key(a, b)] - 1;  // minus this polygon's own edge
      if (auto it = directed.find(edge_key(b, a)); it != directed.end()) opposite += it->second;
    }
    if (same > opposite) flip.push_back(k);
  }
  for (size_t k : flip) {
    PolygonData& p = mesh.polygons[k];
    std::reverse(p.corners.begin() + 1, p.corners.end());  // keeps the first corner first
    warnings.push_back(where(mesh, p.line) + "polygon wound against its neighbours, reversed");
  }
}

}  // namespace

void clean_polygons(MeshData& mesh, Warnings& warnings) {
  std::vector<PolygonData> out;
  out.reserve(mesh.polygons.size());
  for (PolygonData& poly : mesh.polygons) clean_one(mesh, std::move(poly), warnings, out);
  mesh.polygons = std::move(out);
  repair_winding(mesh, warnings);
}

}  // namespace mode13
