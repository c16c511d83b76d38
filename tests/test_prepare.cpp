// test_prepare.cpp — fit_unit and prepare_mesh: rounding, limits, normals, closed_convex.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::newell;
using testing::TempDir;

double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }


Vec3d as_double(Vec3Q12 v) {
  return {v.x.raw() / 4096.0, v.y.raw() / 4096.0, v.z.raw() / 4096.0};
}

int64_t length2(Vec3Q12 v) { return dot_q24(v, v); }

// |v| within one unit of 4096: (4095)^2 <= |v|^2 <= (4097)^2.
void expect_unit(Vec3Q12 v) {
  EXPECT_GE(length2(v), int64_t{4095} * 4095);
  EXPECT_LE(length2(v), int64_t{4097} * 4097);
}

MeshData triangle(Vec3d a, Vec3d b, Vec3d c) {
  MeshData m;
  m.source = "tri";
  m.positions = {a, b, c};
  m.polygons = {{{0, 1, 2}, 1}};
  return m;
}

std::string error_of(const MeshData& m) {
  try {
    prepare_mesh(m);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

// ---- positions ----------------------------------------------------------------------

TEST(Prepare, PositionsRoundToNearestQ16) {
  const double lsb = 1.0 / kPosOne;
  MeshData m = triangle({0.5, -1.0 / 3, 1}, {2.5 * lsb, -2.5 * lsb, -2.6 * lsb},
                        {100.25, -16383.5, 0.4 * lsb});
  Mesh out = prepare_mesh(m);
  ASSERT_EQ(out.positions.size(), 3u);
  EXPECT_EQ(out.positions[0], (Vec3Pos{32768, -21845, 65536}));
  // Ties go toward +infinity (fixed.hpp's rule): 2.5 -> 3, -2.5 -> -2, -2.6 -> -3.
  EXPECT_EQ(out.positions[1], (Vec3Pos{3, -2, -3}));
  EXPECT_EQ(out.positions[2], (Vec3Pos{100 * 65536 + 16384, -16383 * 65536 - 32768, 0}));
}

TEST(Prepare, CoordinateBeyondTheLimitIsAnError) {
  for (double bad : {16384.0, -16384.0, 20000.0, 1e300}) {
    std::string e = error_of(triangle({0, 0, 0}, {1, 0, 0}, {0, bad, 0}));
    EXPECT_TRUE(e.starts_with("tri: coordinate ")) << e;
    EXPECT_TRUE(e.find("beyond the limit ±16384 of the fixed-point format") != std::string::npos)
        << e;
  }
  EXPECT_TRUE(error_of(triangle({0, 0, 0}, {1, 0, 0}, {0, 0, NAN})).starts_with("tri: coordinate"));
  EXPECT_EQ(error_of(triangle({0, 0, 0}, {16383.99, 0, 0}, {0, -16383.99, 0})), "");
  EXPECT_EQ(error_of(triangle({0, 0, 0}, {1, 0, 0}, {0, 20000, 0})),
            "tri: coordinate 20000 beyond the limit ±16384 of the fixed-point format");
}

TEST(Prepare, TooManyPositionsOrPolygonsIsAnError) {
  MeshData m = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.positions.resize(1'000'001, Vec3d{0, 0, 0});
  std::string e = error_of(m);
  EXPECT_TRUE(e.starts_with("tri: 1000001 vertices")) << e;
  m.positions.resize(3);
  m.polygons.resize(1'000'001, m.polygons[0]);
  EXPECT_TRUE(error_of(m).starts_with("tri: 3 vertices and 1000001 polygons"));
}

TEST(Prepare, RejectsPolygonsTheLoaderWouldHaveSplit) {
  MeshData m = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.polygons[0].corners = {0, 1};
  EXPECT_TRUE(error_of(m).starts_with("tri:1: polygon with 2 corners"));
  m.polygons[0].corners = {0, 1, 7};
  EXPECT_TRUE(error_of(m).starts_with("tri:1: corner index 7"));
}

TEST(Prepare, CornersAndPolygonsAreFlattenedInOrder) {
  MeshData cube = make_cube();
  Mesh m = prepare_mesh(cube);
  ASSERT_EQ(m.polygons.size(), 6u);
  ASSERT_EQ(m.corners.size(), 24u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(m.polygons[k].first, 4 * k);
    EXPECT_EQ(m.polygons[k].count, 4u);
    for (size_t i = 0; i < 4; ++i) EXPECT_EQ(m.corners[4 * k + i], cube.polygons[k].corners[i]);
  }
}

TEST(Prepare, RadiusBoundsTheFarthestPosition) {
  Mesh m = prepare_mesh(make_cube());
  // Each coordinate rounds to 37837 (65536 / sqrt 3 = 37837.23); sqrt(3) 37837 = 65535.6.
  EXPECT_EQ(m.positions[7], (Vec3Pos{37837, 37837, 37837}));
  EXPECT_EQ(m.radius, 65536);
  Mesh t = prepare_mesh(make_torus());
  EXPECT_EQ(t.radius, static_cast<int32_t>(std::ceil(1.4 * 65536)));
}

// ---- face normals -------------------------------------------------------------------

TEST(Prepare, FaceNormalIsTheSeedsCrossProductOfTheFirstThreeCorners) {
  // Counter-clockwise about +z in the xy-plane: the normal points at +z.
  Mesh a = prepare_mesh(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  EXPECT_EQ(a.polygons[0].normal,
            (Vec3Q12{Q12::from_raw(0), Q12::from_raw(0), Q12::from_raw(4096)}));
  // (1, 0, 0) x (0, 1, 1) = (0, -1, 1): 4096 / sqrt 2 = 2896.3 -> 2896.
  Mesh b = prepare_mesh(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 1}));
  EXPECT_EQ(b.polygons[0].normal,
            (Vec3Q12{Q12::from_raw(0), Q12::from_raw(-2896), Q12::from_raw(2896)}));
  // Clockwise: -z.
  Mesh c = prepare_mesh(triangle({0, 0, 0}, {0, 1, 0}, {1, 0, 0}));
  EXPECT_EQ(c.polygons[0].normal.z.raw(), -4096);
}

TEST(Prepare, FaceNormalAgreesWithTheNewellNormal) {
  // Random triangles: the seed's formula must point the way the Newell normal does.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    MeshData m = triangle({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)},
                          {u(rng), u(rng), u(rng)});
    Vec3d n = newell(m, m.polygons[0].corners);
    Mesh out = prepare_mesh(m);
    Vec3d q = as_double(out.polygons[0].normal);
    EXPECT_GT(dot(q, n), 0.999 * norm(n));
    expect_unit(out.polygons[0].normal);
  }
}

TEST(Prepare, CollinearFirstCornersFallBackToTheNewellNormal) {
  MeshData m;
  m.source = "c";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}};  // a triangle in xz, z up...
  m.polygons = {{{0, 1, 2, 3}, 1}};  // ... counter-clockwise about -y
  Mesh out = prepare_mesh(m);
  EXPECT_EQ(out.polygons[0].normal,
            (Vec3Q12{Q12::from_raw(0), Q12::from_raw(-4096), Q12::from_raw(0)}));
}

TEST(Prepare, ShapeNormalsAreUnitAndPointOutward) {
  for (const char* name : {"torus", "sphere", "cube"}) {
    MeshData d = builtin_shape(name);
    Mesh m = prepare_mesh(d);
    ASSERT_EQ(m.polygons.size(), d.polygons.size());
    for (size_t k = 0; k < d.polygons.size(); ++k) {
      expect_unit(m.polygons[k].normal);
      const Vec3d n = as_double(m.polygons[k].normal);
      // Outward: along the Newell normal, and (sphere, cube) away from the centre, (torus)
      // away from the tube's centre line.
      const Vec3d nw = newell(d, d.polygons[k].corners);
      EXPECT_GT(dot(n, nw), 0.999 * norm(nw)) << name << " " << k;
      Vec3d c = d.positions[d.polygons[k].corners[0]];
      if (std::string(name) == "torus") {
        const double r = std::hypot(c[0], c[1]);
        c = {c[0] - c[0] / r, c[1] - c[1] / r, c[2]};
      }
      EXPECT_GT(dot(n, c), 0) << name << " " << k;
    }
  }
}

// ---- vertex normals -----------------------------------------------------------------

TEST(Prepare, VertexNormalsAreTheMeanOfTheFaceNormals) {
  Mesh m = prepare_mesh(make_cube());
  ASSERT_EQ(m.vertex_normals.size(), 8u);
  // Three faces meet at each corner: (+-1, +-1, +-1) / sqrt 3, 4096 / sqrt 3 = 2364.8.
  for (size_t i = 0; i < 8; ++i) {
    const Vec3Q12 n = m.vertex_normals[i];
    EXPECT_EQ(n.x.raw(), (i & 1) ? 2365 : -2365);
    EXPECT_EQ(n.y.raw(), (i & 2) ? 2365 : -2365);
    EXPECT_EQ(n.z.raw(), (i & 4) ? 2365 : -2365);
  }
  Mesh s = prepare_mesh(make_sphere());
  MeshData sd = make_sphere();
  ASSERT_EQ(s.vertex_normals.size(), sd.positions.size());
  for (size_t i = 0; i < sd.positions.size(); ++i) {
    expect_unit(s.vertex_normals[i]);
    // On a sphere the mean normal is close to the position itself.
    EXPECT_GT(dot(as_double(s.vertex_normals[i]), sd.positions[i]), 0.99);
  }
}

TEST(Prepare, VertexNormalsAbsentWhenNotAskedFor) {
  Mesh m = prepare_mesh(make_sphere(), PrepareOptions{.vertex_normals = false});
  EXPECT_TRUE(m.vertex_normals.empty());
  EXPECT_EQ(m.polygons.size(), 512u);
}

TEST(Prepare, UnusedVertexGetsAUnitNormal) {
  MeshData m = triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.positions.push_back({5, 5, 5});
  Mesh out = prepare_mesh(m);
  ASSERT_EQ(out.vertex_normals.size(), 4u);
  EXPECT_EQ(out.vertex_normals[3],
            (Vec3Q12{Q12::from_raw(0), Q12::from_raw(0), Q12::from_raw(4096)}));
}

// ---- closed_convex ------------------------------------------------------------------

TEST(Prepare, ClosedConvexShapes) {
  EXPECT_TRUE(prepare_mesh(make_cube()).closed_convex);
  EXPECT_TRUE(prepare_mesh(make_sphere()).closed_convex);
  EXPECT_TRUE(prepare_mesh(make_sphere(7, 3)).closed_convex);
  EXPECT_FALSE(prepare_mesh(make_torus()).closed_convex);  // closed, not convex
}

TEST(Prepare, CubeMissingAFaceIsNotClosed) {
  MeshData c = make_cube();
  c.polygons.pop_back();
  EXPECT_FALSE(prepare_mesh(c).closed_convex);
}

TEST(Prepare, InsideOutCubeIsNotClosedConvex) {
  MeshData c = make_cube();
  for (auto& p : c.polygons) std::reverse(p.corners.begin(), p.corners.end());
  EXPECT_FALSE(prepare_mesh(c).closed_convex);
}

TEST(Prepare, ConcaveClosedMeshIsNotClosedConvex) {
  // A cube whose +z face is a pyramid pushed inward to a point at the centre.
  MeshData c = make_cube();
  c.positions.push_back({0, 0, 0.2});
  const uint32_t apex = 8;
  const auto face = c.polygons[4].corners;  // +z: 4 5 7 6
  c.polygons.erase(c.polygons.begin() + 4);
  for (size_t i = 0; i < 4; ++i) c.polygons.push_back({{face[i], face[(i + 1) % 4], apex}, 0});
  Mesh m = prepare_mesh(c);
  EXPECT_FALSE(m.closed_convex);
  // The same pyramid pushed outward is convex again.
  c.positions[8] = {0, 0, 0.9};
  EXPECT_TRUE(prepare_mesh(c).closed_convex);
}

TEST(Prepare, TwoCubesAreNotClosedConvex) {
  MeshData a = make_cube();
  MeshData b = make_cube();
  const auto n = static_cast<uint32_t>(a.positions.size());
  for (auto p : b.positions) a.positions.push_back({p[0] + 3, p[1], p[2]});
  for (auto p : b.polygons) {
    for (auto& i : p.corners) i += n;
    a.polygons.push_back(p);
  }
  EXPECT_FALSE(prepare_mesh(a).closed_convex);
}

// ---- fitting ------------------------------------------------------------------------

TEST(Fit, CentresOnTheBoundingBoxAndScalesToRadiusOne) {
  MeshData m = triangle({1, 2, 3}, {5, 2, 3}, {1, 4, 7});
  m.positions.push_back({2, 3, 3});
  fit_unit(m);
  // Bounding box (1..5, 2..4, 3..7), centre (3, 3, 5); the farthest corner is at distance 3
  // (e.g. (1, 4, 7) - (3, 3, 5) = (-2, 1, 2)).
  EXPECT_NEAR(m.positions[0][0], -2.0 / 3, 1e-15);
  EXPECT_NEAR(m.positions[0][1], -1.0 / 3, 1e-15);
  EXPECT_NEAR(m.positions[0][2], -2.0 / 3, 1e-15);
  EXPECT_NEAR(m.positions[3][0], -1.0 / 3, 1e-15);
  EXPECT_NEAR(m.positions[3][1], 0, 1e-15);
  double radius = 0;
  Vec3d lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const auto& p : m.positions) {
    radius = std::max(radius, norm(p));
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  EXPECT_NEAR(radius, 1.0, 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(lo[k] + hi[k], 0, 1e-15);
}

TEST(Fit, FittedMeshIsLeftBitForBit) {
  for (MeshData m : {make_sphere(), make_cube()}) {
    const MeshData before = m;
    fit_unit(m);
    ASSERT_EQ(m.positions.size(), before.positions.size());
    EXPECT_EQ(std::memcmp(m.positions.data(), before.positions.data(),
                          m.positions.size() * sizeof(Vec3d)),
              0)
        << m.source;
  }
  // And a fitted mesh fits to itself.
  MeshData t = make_torus();
  fit_unit(t);
  const MeshData once = t;
  fit_unit(t);
  EXPECT_EQ(std::memcmp(t.positions.data(), once.positions.data(),
                        t.positions.size() * sizeof(Vec3d)),
            0);
  EXPECT_NEAR(t.positions[0][0], 1.0, 1e-15);  // 1.4 scaled by 1 / 1.4
}

TEST(Fit, TorusIsScaledByItsFarthestVertex) {
  MeshData t = make_torus();
  fit_unit(t);
  for (const auto& p : t.positions) EXPECT_LE(norm(p), 1.0 + 1e-15);
  EXPECT_NEAR(t.positions[0][0], 1.0, 1e-15);
}

// ---- files --------------------------------------------------------------------------

TEST(Prepare, WrittenSphereLoadsBackToTheSameMesh) {
  namespace fs = std::filesystem;
  const std::string path = (fs::temp_directory_path() /
                            ("mode13_test_prepare_" + std::to_string(::getpid()) + ".obj"))
                               .string();
  write_obj(make_sphere(), path);
  Warnings w;
  MeshData loaded = load_obj(path, w);
  fs::remove(path);
  EXPECT_TRUE(w.empty());
  fit_unit(loaded);  // already fitted within 1e-9: unchanged
  Mesh a = prepare_mesh(make_sphere());
  Mesh b = prepare_mesh(loaded);
  EXPECT_TRUE(b.closed_convex);
  EXPECT_EQ(a.corners, b.corners);
  // %.9g moves coordinates by < 5e-10, far below half a Q16 step: the fixed-point meshes
  // are the same (`--mesh assets/sphere.obj` draws what `--shape sphere` does).
  EXPECT_EQ(a.positions, b.positions);
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (size_t k = 0; k < a.polygons.size(); ++k) {
    EXPECT_EQ(a.polygons[k].normal, b.polygons[k].normal) << k;
  }
  EXPECT_EQ(a.vertex_normals, b.vertex_normals);
}

}  // namespace
}  // namespace mode13
