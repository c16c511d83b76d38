// clean.cpp — clean_polygons (obj.hpp): what the pipeline needs of every polygon (mesh.hpp:
// convex, planar, 3..kMaxPolygonCorners corners, wound like its neighbours), made so or
// dropped, with a warning naming file:line for each change. Double precision throughout.
//
// TOLERANCES (all relative to the polygon's size s, the diagonal of its bounding box, which
// is its diameter within a factor of sqrt 3, so that they do not depend on the mesh's units):
//   zero area   |Newell normal| (twice the area) < 1e-12 s^2.
//   planar      every corner within t of the plane through the centroid with the Newell
//               normal, t = max(1e-6 s, min(3 h, 1e-3 s)): 1e-6 s is well below what Q16
//               positions resolve for a unit mesh; h is how far the file's digits let a
//               coordinate of the polygon be off (WrittenPrecision, at least a double's
//               rounding), and 3 h covers a corner moved by h along each axis (sqrt 3 h off any
//               plane) and the tilt that gives the fitted plane — so that a planar mesh
//               written with %f loads quietly — but never more than 1e-3 of the size.
//   collinear   a corner whose turn (the cross product of its two edges, along the normal)
//               is within 1e-12 s^2 of zero is collinear: allowed in a convex polygon when
//               the path goes straight on, not when it doubles back.
// A triangle with area is always planar and convex: no tolerance is asked of it.
//
// Non-convex polygons are split by ear clipping, which copes with corners visited twice (a
// "keyhole": an outline and a hole joined by a bridge edge there and back) and collinear
// runs; the triangles must cover the polygon's area, else it is dropped with a warning.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "edge_counts.hpp"
#include "mode13/mesh.hpp"
#include "mode13/obj.hpp"

namespace mode13 {
namespace {

constexpr double kAreaTolerance = 1e-12;    // x s^2
constexpr double kPlaneTolerance = 1e-6;    // x s
constexpr double kDigitsPlaneFactor = 3;    // x h
constexpr double kMaxPlaneTolerance = 1e-3; // x s
constexpr double kTurnTolerance = 1e-12;    // x s^2
// A double's own rounding, relative: no coordinate is finer than that.
constexpr double kDoubleRounding = std::numeric_limits<double>::epsilon() / 2;
// Splitting non-convex polygons: the corner and edge tests of a whole mesh's splits together
// (about n^2 for a polygon of n corners wound as a spiral: a 4096-corner spiral takes 2^24),
// so that no file takes more than a few seconds; a polygon that would go beyond is dropped.
constexpr size_t kMaxSplitTests = size_t{1} << 30;


struct Vec2d {
  double x, y;
};
double cross2(Vec2d a, Vec2d b) { return a.x * b.y - a.y * b.x; }
Vec2d sub2(Vec2d a, Vec2d b) { return {a.x - b.x, a.y - b.y}; }

std::string where(const MeshData& mesh, int line) {
  return mesh.source + ":" + std::to_string(line) + ": ";
}

// Buffers reused from polygon to polygon, so that measuring one allocates nothing.
struct Scratch {
  std::vector<Vec2d> flat;  // corners projected onto the plane, counter-clockwise about normal
  std::vector<Vec2d> path;
  size_t split_tests = kMaxSplitTests;  // what is left of the mesh's budget
};

// What one polygon is, measured in double.
struct Shape {
  Vec3d normal{};  // Newell normal (length = twice the area), unit when area_ok
  double size = 0;
  bool area_ok = false;
  bool planar = false;
  bool convex = false;
};

// A planar quad whose edges are all clearly longer than the tolerances: its turns, taken in
// 3D about the unit normal, are the projected ones (a x b . n drops the components along n),
// so that a convex one needs no projection. False also when unsure (a short edge).
bool convex_quad(const MeshData& mesh, const std::vector<uint32_t>& c, const Vec3d& normal,
                 double size, double plane_eps) {
  const double turn_eps = kTurnTolerance * size * size;
  const double min_edge = 4 * plane_eps + 2 * kTurnTolerance * size;
  Vec3d e[4];
  for (int i = 0; i < 4; ++i) {
    e[i] = sub(mesh.positions[c[(i + 1) & 3]], mesh.positions[c[i]]);
    if (!(dot(e[i], e[i]) > min_edge * min_edge)) return false;
  }
  for (int i = 0; i < 4; ++i) {
    const Vec3d& e1 = e[(i + 3) & 3];
    const Vec3d& e2 = e[i];
    const double turn = dot(cross(e1, e2), normal);
    const double along = dot(e1, e2) - dot(e1, normal) * dot(e2, normal);
    if (turn < -turn_eps || (std::abs(turn) <= turn_eps && along <= 0)) return false;
  }
  return true;
}

// Measures the polygon; for any but a triangle with area or a convex quad, also leaves its
// corners projected onto its plane in scratch.flat (always when it is not convex).
Shape measure(const MeshData& mesh, const std::vector<uint32_t>& corners,
              WrittenPrecision written, Scratch& scratch) {
  Shape s;
  const size_t n = corners.size();
  Vec3d lo = mesh.positions[corners[0]], hi = lo, centroid{};
  double largest = 0;  // the largest coordinate, for the written precision
  for (uint32_t c : corners) {
    const Vec3d& p = mesh.positions[c];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
      centroid[k] += p[k];
      largest = std::max(largest, std::abs(p[k]));
    }
  }
  for (double& v : centroid) v /= static_cast<double>(n);
  s.size = length(sub(hi, lo));
  // Newell's method, about the centroid to keep the products small.
  for (size_t i = 0; i < n; ++i) {
    Vec3d a = sub(mesh.positions[corners[i]], centroid);
    Vec3d b = sub(mesh.positions[corners[i + 1 < n ? i + 1 : 0]], centroid);
    Vec3d c = cross(a, b);
    for (int k = 0; k < 3; ++k) s.normal[k] += c[k];
  }
  const double len = length(s.normal);
  if (n < 3 || !(len >= kAreaTolerance * s.size * s.size) || s.size == 0) return s;
  s.area_ok = true;
  for (double& v : s.normal) v /= len;
  if (n == 3) {  // three points with area lie in one plane and turn one way
    s.planar = s.convex = true;
    return s;
  }

  const double h = std::max(written.absolute, std::max(written.relative, kDoubleRounding) * largest);
  const double plane_eps = std::max(kPlaneTolerance * s.size,
                                    std::min(kDigitsPlaneFactor * h, kMaxPlaneTolerance * s.size));
  s.planar = true;
  for (uint32_t c : corners) {
    if (std::abs(dot(sub(mesh.positions[c], centroid), s.normal)) > plane_eps) s.planar = false;
  }
  if (n == 4 && s.planar && convex_quad(mesh, corners, s.normal, s.size, plane_eps)) {
    s.convex = true;
    return s;
  }
  // A right-handed basis (u, v, normal): counter-clockwise about the normal is
  // counter-clockwise in (u, v).
  const Vec3d& nn = s.normal;
  Vec3d axis = std::abs(nn[0]) < 0.6 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  Vec3d u = cross(axis, nn);
  const double ul = length(u);
  for (double& v : u) v /= ul;
  Vec3d v = cross(nn, u);
  std::vector<Vec2d>& flat = scratch.flat;
  flat.clear();
  for (uint32_t c : corners) {
    Vec3d d = sub(mesh.positions[c], centroid);
    flat.push_back({dot(d, u), dot(d, v)});
  }
  // Convex: every turn left (or straight on), and the turns add up to one full turn — a
  // star polygon turns left everywhere too, but goes round twice (which takes five corners
  // or more: each turn is less than half a turn).
  // Corners at one position (a seam's twin vertices) make an edge of no length and no
  // turn: they are passed over, so that the turn across them is still counted.
  const double turn_eps = kTurnTolerance * s.size * s.size;
  std::vector<Vec2d>& path = scratch.path;
  path.clear();
  for (size_t i = 0; i < n; ++i) {
    Vec2d d = path.empty() ? Vec2d{1, 1} : sub2(flat[i], path.back());
    if (std::abs(d.x) + std::abs(d.y) > kTurnTolerance * s.size) path.push_back(flat[i]);
  }
  while (path.size() > 1 && std::abs(path.back().x - path.front().x) +
                                    std::abs(path.back().y - path.front().y) <=
                                kTurnTolerance * s.size) {
    path.pop_back();
  }
  const size_t m = path.size();
  double total_turn = 0;
  s.convex = m >= 3;
  for (size_t i = 0; i < m && s.convex; ++i) {
    Vec2d e1 = sub2(path[i], path[i == 0 ? m - 1 : i - 1]);
    Vec2d e2 = sub2(path[i + 1 < m ? i + 1 : 0], path[i]);
    const double turn = cross2(e1, e2);
    const double along = e1.x * e2.x + e1.y * e2.y;
    if (turn < -turn_eps || (std::abs(turn) <= turn_eps && along <= 0)) s.convex = false;
    if (m >= 5) total_turn += std::atan2(turn, along);
  }
  if (s.convex && m >= 5 && std::abs(total_turn - 2 * std::numbers::pi) > 1e-6) s.convex = false;
  return s;
}

// True when edges ab and cd cross properly: each has the other's ends strictly on either
// side. Edges that only touch — at a shared corner, a corner visited twice, or a bridge edge
// run there and back — do not.
bool segments_cross(Vec2d a, Vec2d b, Vec2d c, Vec2d d, double eps) {
  auto side = [eps](Vec2d p, Vec2d q, Vec2d r) {
    double t = cross2(sub2(q, p), sub2(r, p));
    return t > eps ? 1 : (t < -eps ? -1 : 0);
  };
  return side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0;
}

// True when two edges that are not neighbours cross (the projected polygon is not even
// weakly simple). Edges whose boxes do not overlap cannot cross (a crossing needs each end
// strictly beyond eps on either side), so only the pairs a sweep along x finds overlapping
// are tested: the same answer as testing every pair, in about n log n for a spiral's edges.
// Each pair tested takes one of `tests`; none left: true, as if crossed.
bool self_intersects(const std::vector<Vec2d>& p, double eps, size_t& tests) {
  const size_t n = p.size();
  struct Edge {
    double lo_x, hi_x, lo_y, hi_y;
    size_t i;  // from corner i to corner i + 1
  };
  std::vector<Edge> edges(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2d a = p[i], b = p[(i + 1) % n];
    edges[i] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y), i};
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& e, const Edge& f) { return e.lo_x < f.lo_x; });
  for (size_t s = 0; s < n; ++s) {
    const Edge& e = edges[s];
    for (size_t t = s + 1; t < n && edges[t].lo_x <= e.hi_x; ++t) {
      const Edge& f = edges[t];
      if (f.lo_y > e.hi_y || f.hi_y < e.lo_y) continue;
      const size_t i = std::min(e.i, f.i), j = std::max(e.i, f.i);
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours, through the wrap too
      if (tests == 0) return true;
      --tests;
      if (segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], eps)) return true;
    }
  }
  return false;
}

double area2_of(const std::vector<Vec2d>& flat, const std::vector<size_t>& ring) {
  double area2 = 0;
  for (size_t k = 0; k < ring.size(); ++k) area2 += cross2(flat[ring[k]], flat[ring[(k + 1) % ring.size()]]);
  return area2;
}

// Ear clipping of a weakly simple polygon, counter-clockwise in `flat`; triangles keep the
// polygon's winding. An ear is a left turn whose triangle holds no other corner — corners
// at the position of one of its own (a keyhole's twice-visited ones) excepted. Returns false
// when no ear is left before the rest is used up, when the triangles do not cover the
// polygon's area (it was not weakly simple after all), or when `tests` (one a corner tested
// against a triangle) run out.
//
// Speed: a corner found not to be an ear remembers the corner inside its triangle. Until its
// neighbours change or that corner is clipped, it is still no ear, and is passed over without
// testing the others again — the same ears in the same order as testing every corner each
// time, in O(n^2) for the spirals that took that O(n^3).
bool ear_clip(const std::vector<Vec2d>& flat, const std::vector<uint32_t>& corners, double eps,
              std::vector<std::vector<uint32_t>>& triangles, size_t& tests) {
  const size_t n = flat.size();
  std::vector<size_t> left(n);
  for (size_t i = 0; i < n; ++i) left[i] = i;
  const double polygon_area2 = area2_of(flat, left);
  double triangles_area2 = 0;
  auto inside = [eps](Vec2d p, Vec2d a, Vec2d b, Vec2d c) {  // closed triangle
    return cross2(sub2(b, a), sub2(p, a)) >= -eps && cross2(sub2(c, b), sub2(p, b)) >= -eps &&
           cross2(sub2(a, c), sub2(p, c)) >= -eps;
  };
  auto same = [](Vec2d p, Vec2d q) { return p.x == q.x && p.y == q.y; };
  auto take = [&](size_t ia, size_t ib, size_t ic) {
    triangles.push_back({corners[ia], corners[ib], corners[ic]});
    triangles_area2 += cross2(sub2(flat[ib], flat[ia]), sub2(flat[ic], flat[ia]));
  };
  constexpr size_t kNone = SIZE_MAX;
  struct NotAnEar {
    size_t before = kNone, after = kNone;  // the neighbours it was tested with
    size_t inside = kNone;                 // a corner inside that triangle
  };
  std::vector<NotAnEar> known(n);
  std::vector<bool> clipped(n, false);
  auto clip = [&](size_t at) {
    clipped[left[at]] = true;
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(at));
  };
  size_t i = 0;
  size_t misses = 0;
  while (left.size() > 3) {
    const size_t m = left.size();
    const size_t ia = left[(i + m - 1) % m], ib = left[i % m], ic = left[(i + 1) % m];
    const Vec2d a = flat[ia], b = flat[ib], c = flat[ic];
    const double turn = cross2(sub2(b, a), sub2(c, b));
    if (std::abs(turn) <= eps && (same(a, c) || (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) <= 0)) {
      // A spike of no area (there and back along one line, as an unused bridge leaves):
      // its tip goes without a triangle.
      clip(i % m);
      misses = 0;
      if (i >= left.size()) i = 0;
      continue;
    }
    bool ear = turn > eps;
    NotAnEar& k = known[ib];
    if (ear && k.before == ia && k.after == ic && !clipped[k.inside]) ear = false;
    for (size_t q = 0; ear && q < m; ++q) {
      const size_t j = left[q];
      if (j == ia || j == ib || j == ic) continue;
      const Vec2d p = flat[j];
      if (same(p, a) || same(p, b) || same(p, c)) continue;
      if (tests == 0) return false;
      --tests;
      if (inside(p, a, b, c)) {
        ear = false;
        k = {ia, ic, j};
      }
    }
    if (ear) {
      take(ia, ib, ic);
      clip(i % m);
      misses = 0;
      if (i >= left.size()) i = 0;
      continue;
    }
    i = (i + 1) % m;
    if (++misses > m) {
      // No ear: either what is left has no area (corners on one line) or the polygon is not
      // simple after all.
      return std::abs(area2_of(flat, left)) <= eps * static_cast<double>(m) &&
             std::abs(triangles_area2 - polygon_area2) <= eps * static_cast<double>(n);
    }
  }
  const Vec2d a = flat[left[0]], b = flat[left[1]], c = flat[left[2]];
  if (cross2(sub2(b, a), sub2(c, b)) > eps) take(left[0], left[1], left[2]);
  return std::abs(triangles_area2 - polygon_area2) <= eps * static_cast<double>(n);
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

// A piece of `whole`: its corners, and the line, material and ramp of the polygon it was cut from.
PolygonData piece_of(const PolygonData& whole, std::vector<uint32_t> corners) {
  PolygonData piece = whole;
  piece.corners = std::move(corners);
  return piece;
}

// Makes the polygon fit for the pipeline: true when it is (perhaps changed in place), false
// when it is to be replaced by `out`'s pieces (none when it is dropped).
bool clean_one(const MeshData& mesh, PolygonData& poly, WrittenPrecision written,
               Scratch& scratch, Warnings& warnings, std::vector<PolygonData>& out) {
  const auto at = [&] { return where(mesh, poly.line); };
  for (uint32_t c : poly.corners) {
    if (c >= mesh.positions.size()) {
      throw LoadError(at() + "corner index " + std::to_string(c) + " out of range (expected 0.." +
                      std::to_string(mesh.positions.size()) + " exclusive)");
    }
  }
  // The same vertex twice in a row (also last then first) is an edge of no length.
  auto& c = poly.corners;
  bool repeated = c.size() > 1 && c.back() == c.front();
  for (size_t i = 1; i < c.size() && !repeated; ++i) repeated = c[i] == c[i - 1];
  if (repeated) {
    std::vector<uint32_t> kept;
    kept.reserve(c.size());
    for (uint32_t k : c) {
      if (kept.empty() || kept.back() != k) kept.push_back(k);
    }
    while (kept.size() > 1 && kept.back() == kept.front()) kept.pop_back();
    warnings.push_back(at() + "vertex repeated in a row, repeat dropped");
    c = std::move(kept);
  }
  if (c.size() < 3) {
    warnings.push_back(at() + "zero-area polygon dropped (fewer than 3 distinct corners)");
    return false;
  }
  Shape s = measure(mesh, c, written, scratch);
  if (!s.area_ok) {
    warnings.push_back(at() + "zero-area polygon dropped");
    return false;
  }
  if (s.planar && s.convex) {
    if (c.size() <= static_cast<size_t>(kMaxPolygonCorners)) return true;
    auto pieces = fan_pieces(c);
    size_t kept_pieces = 0;
    for (auto& piece : pieces) {
      // A piece whose corners all lie on one edge of the polygon has no area.
      if (!measure(mesh, piece, written, scratch).area_ok) continue;
      out.push_back(piece_of(poly, std::move(piece)));
      ++kept_pieces;
    }
    warnings.push_back(at() + "polygon with " + std::to_string(c.size()) +
                       " corners (limit " + std::to_string(kMaxPolygonCorners) +
                       ") split into " + std::to_string(kept_pieces) + " convex pieces");
    return false;
  }
  const char* what = s.planar ? "non-convex" : "non-planar";
  const double eps = kTurnTolerance * s.size * s.size;
  if (c.size() > kMaxFaceCorners) {
    warnings.push_back(at() + what + " polygon with " + std::to_string(c.size()) +
                       " corners dropped (expected at most " +
                       std::to_string(kMaxFaceCorners) + " corners to split it)");
    return false;
  }
  std::vector<std::vector<uint32_t>> triangles;
  if (self_intersects(scratch.flat, eps, scratch.split_tests) ||
      !ear_clip(scratch.flat, c, eps, triangles, scratch.split_tests)) {
    warnings.push_back(at() + what + (scratch.split_tests == 0
                                          ? " polygon dropped: splitting the file's polygons takes more than " +
                                                std::to_string(kMaxSplitTests) + " corner tests (expected fewer corners)"
                                          : " polygon is self-intersecting and cannot be split, dropped"));
    return false;
  }
  for (auto& t : triangles) out.push_back(piece_of(poly, std::move(t)));
  warnings.push_back(at() + what + " polygon split into " + std::to_string(triangles.size()) +
                     " triangles");
  return false;
}

// Reverses each polygon whose shared edges run more often the same way as a neighbour's
// (inconsistent) than the opposite way (consistent). One pass, every polygon judged against
// its neighbours' original winding.
void repair_winding(MeshData& mesh, Warnings& warnings) {
  const EdgeCounts directed(mesh.polygons, mesh.positions.size());
  std::vector<size_t> flip;
  for (size_t k = 0; k < mesh.polygons.size(); ++k) {
    const auto& c = mesh.polygons[k].corners;
    const size_t n = c.size();
    int64_t same = 0, opposite = 0;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t a = c[i], b = c[i + 1 < n ? i + 1 : 0];
      same += directed.count(a, b) - 1;  // minus this polygon's own edge
      opposite += directed.count(b, a);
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

void clean_polygons(MeshData& mesh, Warnings& warnings, WrittenPrecision written) {
  // Polygons stay where they are until the first one split or dropped; from there on they
  // are moved to `out`, pieces in place of the polygon they were cut from.
  std::vector<PolygonData> out, pieces;
  bool moving = false;
  Scratch scratch;
  auto& polygons = mesh.polygons;
  size_t kept = 0;
  for (size_t k = 0; k < polygons.size(); ++k) {
    pieces.clear();
    const bool whole = clean_one(mesh, polygons[k], written, scratch, warnings, pieces);
    kept += whole ? 1 : pieces.size();
    if (kept > kMaxPolygons) {
      throw LoadError(where(mesh, polygons[k].line) + "more than " + std::to_string(kMaxPolygons) +
                      " polygons once split (expected at most " + std::to_string(kMaxPolygons) + ")");
    }
    if (whole && !moving) continue;
    if (!moving) {
      out.reserve(polygons.size() + pieces.size());
      out.insert(out.end(), std::make_move_iterator(polygons.begin()),
                 std::make_move_iterator(polygons.begin() + static_cast<std::ptrdiff_t>(k)));
      moving = true;
    }
    if (whole) {
      out.push_back(std::move(polygons[k]));
    } else {
      for (PolygonData& p : pieces) out.push_back(std::move(p));
    }
  }
  if (moving) polygons = std::move(out);
  repair_winding(mesh, warnings);
}

}  // namespace mode13
