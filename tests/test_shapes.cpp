// test_shapes.cpp — the built-in shapes: sizes, counts, winding, closedness.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>

#include "mode13/obj.hpp"
#include "mode13/shapes.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

Vec3d newell_normal(const MeshData& m, const PolygonData& p) { return testing::newell(m, p.corners); }

Vec3d centroid(const MeshData& m, const PolygonData& p) {
  Vec3d c{0, 0, 0};
  for (uint32_t i : p.corners) {
    for (int k = 0; k < 3; ++k) c[k] += m.positions[i][k] / static_cast<double>(p.corners.size());
  }
  return c;
}

double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }

// Every directed edge once, and its reverse once: closed and consistently wound.
bool closed(const MeshData& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& p : m.polygons) {
    for (size_t i = 0; i < p.corners.size(); ++i) {
      ++edges[{p.corners[i], p.corners[(i + 1) % p.corners.size()]}];
    }
  }
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    auto twin = edges.find({e.second, e.first});
    if (twin == edges.end() || twin->second != 1) return false;
  }
  return true;
}

// Every polygon's Newell normal points away from `inside(polygon centroid)`.
template <class Inside>
void expect_outward(const MeshData& m, Inside inside) {
  for (size_t k = 0; k < m.polygons.size(); ++k) {
    const Vec3d c = centroid(m, m.polygons[k]);
    const Vec3d in = inside(c);
    const Vec3d out{c[0] - in[0], c[1] - in[1], c[2] - in[2]};
    const Vec3d n = newell_normal(m, m.polygons[k]);
    EXPECT_GT(dot(n, out), 0.9 * norm(n) * norm(out)) << m.source << " polygon " << k;
  }
}

TEST(Shapes, TorusMatchesItsDefinition) {
  MeshData t = make_torus();
  EXPECT_EQ(t.source, "torus");
  ASSERT_EQ(t.positions.size(), 32u * 16u);
  ASSERT_EQ(t.polygons.size(), 32u * 16u);
  EXPECT_EQ(t.positions[0], (Vec3d{1.4, 0, 0}));
  // Vertex (i, j) for i = 8 (p = pi/2), j = 4 (t = pi/2): (0, 1, 0.4).
  const Vec3d& v = t.positions[8 * 16 + 4];
  EXPECT_NEAR(v[0], 0, 1e-15);
  EXPECT_NEAR(v[1], 1, 1e-15);
  EXPECT_NEAR(v[2], 0.4, 1e-15);
  for (const auto& p : t.positions) {
    const double ring = std::hypot(p[0], p[1]) - 1;
    EXPECT_NEAR(std::hypot(ring, p[2]), 0.4, 1e-12);
  }
  for (const auto& p : t.polygons) {
    EXPECT_EQ(p.corners.size(), 4u);
    EXPECT_EQ(p.line, 0);
  }
  // Outward: away from the nearest point of the tube's centre line (the unit circle).
  expect_outward(t, [](const Vec3d& c) {
    const double r = std::hypot(c[0], c[1]);
    return Vec3d{c[0] / r, c[1] / r, 0};
  });
  EXPECT_TRUE(closed(t));
}

TEST(Shapes, TorusTakesItsParameters) {
  MeshData t = make_torus(8, 6, 2.0, 0.5);
  EXPECT_EQ(t.positions.size(), 48u);
  EXPECT_EQ(t.polygons.size(), 48u);
  EXPECT_EQ(t.positions[0], (Vec3d{2.5, 0, 0}));
  EXPECT_THROW(make_torus(2, 6), std::invalid_argument);
  EXPECT_THROW(make_torus(8, 6, 0.5, 1.0), std::invalid_argument);
}

TEST(Shapes, SphereIsAClosedUnitUvSphere) {
  MeshData s = make_sphere();
  EXPECT_EQ(s.source, "sphere");
  ASSERT_EQ(s.positions.size(), 2u + 15u * 32u);  // one vertex per pole
  ASSERT_EQ(s.polygons.size(), 32u * 16u);
  int triangles = 0, quads = 0;
  for (const auto& p : s.polygons) {
    triangles += p.corners.size() == 3;
    quads += p.corners.size() == 4;
    EXPECT_EQ(p.line, 0);
  }
  EXPECT_EQ(triangles, 64);
  EXPECT_EQ(quads, 14 * 32);
  for (const auto& p : s.positions) EXPECT_NEAR(norm(p), 1.0, 1e-15);
  // About the y axis: the poles are on it.
  EXPECT_EQ(s.positions.front(), (Vec3d{0, 1, 0}));
  EXPECT_EQ(s.positions.back(), (Vec3d{0, -1, 0}));
  expect_outward(s, [](const Vec3d&) { return Vec3d{0, 0, 0}; });
  EXPECT_TRUE(closed(s));
}

TEST(Shapes, CubeCornersAreAtDistanceOne) {
  MeshData c = make_cube();
  EXPECT_EQ(c.source, "cube");
  ASSERT_EQ(c.positions.size(), 8u);
  ASSERT_EQ(c.polygons.size(), 6u);
  for (const auto& p : c.positions) {
    EXPECT_NEAR(norm(p), 1.0, 1e-15);
    for (double v : p) EXPECT_NEAR(std::abs(v), 1 / std::sqrt(3.0), 1e-16);
  }
  expect_outward(c, [](const Vec3d&) { return Vec3d{0, 0, 0}; });
  EXPECT_TRUE(closed(c));
}

TEST(Shapes, BuiltinShapeByName) {
  EXPECT_EQ(builtin_shape("torus").positions, make_torus().positions);
  EXPECT_EQ(builtin_shape("sphere").positions, make_sphere().positions);
  EXPECT_EQ(builtin_shape("cube").positions, make_cube().positions);
  EXPECT_THROW(builtin_shape("teapot"), std::invalid_argument);
  EXPECT_THROW(builtin_shape(""), std::invalid_argument);
}

TEST(Shapes, NeedNoCleaning) {
  for (const char* name : {"torus", "sphere", "cube"}) {
    MeshData m = builtin_shape(name);
    const MeshData before = m;
    Warnings w;
    clean_polygons(m, w);
    EXPECT_TRUE(w.empty()) << name << ": " << w[0];
    ASSERT_EQ(m.polygons.size(), before.polygons.size()) << name;
    for (size_t k = 0; k < m.polygons.size(); ++k) {
      EXPECT_EQ(m.polygons[k].corners, before.polygons[k].corners) << name;
    }
  }
}

}  // namespace
}  // namespace mode13
