// test_obj.cpp — the OBJ reader and writer, and clean_polygons.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <map>
#include <sstream>
#include <sys/stat.h>
#include <string>
#include <unistd.h>

#include "mode13/files.hpp"
#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::newell;
using testing::TempDir;

namespace fs = std::filesystem;


MeshData parse(const std::string& text, Warnings& warnings) {
  return parse_obj(text, "t.obj", warnings);
}

MeshData parse(const std::string& text) {
  Warnings w;
  return parse(text, w);
}

// The LoadError message parsing `text` throws, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

bool any_warning(const Warnings& w, const std::string& part) {
  for (const auto& s : w) {
    if (contains(s, part)) return true;
  }
  return false;
}


// For polygons in the xy-plane: the signed area, and whether every turn is left or straight.
double area_xy(const MeshData& m, const std::vector<uint32_t>& c) { return newell(m, c)[2] / 2; }

bool convex_xy(const MeshData& m, const std::vector<uint32_t>& c) {
  const size_t n = c.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3d& a = m.positions[c[(i + n - 1) % n]];
    const Vec3d& b = m.positions[c[i]];
    const Vec3d& d = m.positions[c[(i + 1) % n]];
    const double turn = (b[0] - a[0]) * (d[1] - b[1]) - (b[1] - a[1]) * (d[0] - b[0]);
    if (turn < -1e-12) return false;
  }
  return true;
}

const char* kSquare =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n";

// ---- reading ------------------------------------------------------------------------

TEST(Obj, ReadsVerticesAndATriangle) {
  Warnings w;
  MeshData m = parse("v 1 2 3\nv -1.5 2e-1 +4\nv 0 0 1\nf 1 2 3\n", w);
  EXPECT_EQ(m.source, "t.obj");
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[1], (Vec3d{-1.5, 0.2, 4}));
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(m.polygons[0].line, 4);
  EXPECT_TRUE(w.empty());
}

TEST(Obj, AcceptsEveryFaceForm) {
  // Each form on its own (overlapping faces in one mesh would be "repaired" as miswound).
  for (const char* face : {"f 1 3 4", "f 1/1 3/2 4/3", "f 1//1 3//2 4//3", "f 1/1/1 3/2/2 4/3/3",
                           "f 1/1/1 3//2 4/3", "f +1 3 4"}) {
    MeshData m = parse(std::string(kSquare) + "f 1 2 3\n" + face + "\n");
    ASSERT_EQ(m.polygons.size(), 2u) << face;
    EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{0, 1, 2})) << face;
    EXPECT_EQ(m.polygons[1].corners, (std::vector<uint32_t>{0, 2, 3})) << face;
    EXPECT_EQ(m.polygons[1].line, 6) << face;
  }
}

TEST(Obj, NegativeIndicesCountBackFromTheLatestVertex) {
  MeshData m = parse("v 5 5 5\n" + std::string(kSquare) + "f -4 -3 -2 -1\n");
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{1, 2, 3, 4}));
  // Relative to the latest `v` before the face, not the last in the file.
  m = parse("v 5 5 5\n" + std::string(kSquare) + "v 9 9 9\nf -5 -4 -3\nv 7 7 7\n");
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{1, 2, 3}));
  // Mixed with positive ones.
  m = parse(std::string(kSquare) + "f 1 -3 3\n");
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Obj, IgnoresOtherRecordsAndComments) {
  Warnings w;
  MeshData m = parse(
      "# a comment\n"
      "mtllib x.mtl\n"
      "o thing\n"
      "g group\n"
      "\n"
      "   \t \n"
      "v 0 0 0 # trailing comment\n"
      "vn 0 0 1\n"
      "vt 0.5 0.5\n"
      "vp 0.1\n"
      "v 1 0 0 1.0\n"
      "v 0 1 0\n"
      "s off\n"
      "usemtl red\n"
      "l 1 2\n"
      "p 1\n"
      "f 1/1/1 2/1/1 3/1/1 # face\n",
      w);
  EXPECT_EQ(m.positions.size(), 3u);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].line, 17);
  EXPECT_TRUE(w.empty());
}

TEST(Obj, AcceptsCrLfLineEndings) {
  MeshData m = parse("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0.25\r\n\r\nf 1 2 3\r\n");
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(m.positions[2][2], 0.25);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].line, 5);
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Obj, AcceptsALastLineWithoutNewline) {
  MeshData m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3");
  EXPECT_EQ(m.polygons.size(), 1u);
}

// Plain `v` and `f` lines take a fast path; a trailing comment sends the same line through
// the general one. Both must read the same values, bit for bit.
TEST(Obj, FastAndGeneralPathsReadTheSameValues) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> coordinate(-2000, 2000);
  const char* formats[] = {"%f", "%.9g", "%.3f", "%.15g", "%.17g", "%.0f", "%.12f"};
  std::string fast, general;
  for (int i = 0; i < 3000; ++i) {
    std::string line = "v";
    for (int k = 0; k < 3; ++k) {
      char number[64];
      const double x = coordinate(rng) * std::pow(10.0, static_cast<int>(rng() % 9) - 6);
      std::snprintf(number, sizeof number, formats[rng() % 7], x);
      line += (rng() % 4 ? " " : " \t ") + std::string(number);
    }
    fast += line + "\n";
    general += line + " # comment\n";
  }
  for (const char* face : {"f 1 2 3", "f 4/1 5/2 6/3", "f 7//1 8//2 9//3 10//4", "f 11/1/1 12/2/2 13/3/3"}) {
    fast += std::string(face) + "\n";
    general += std::string(face) + " # comment\n";
  }
  const MeshData a = parse(fast), b = parse(general);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(std::memcmp(&a.positions[i][k], &b.positions[i][k], sizeof(double)), 0)
          << "vertex " << i << ": " << a.positions[i][k] << " vs " << b.positions[i][k];
    }
  }
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (size_t i = 0; i < a.polygons.size(); ++i) EXPECT_EQ(a.polygons[i].corners, b.polygons[i].corners);
}

// ---- errors -------------------------------------------------------------------------

TEST(ObjErrors, MalformedNumber) {
  std::string e = error_of("v 0 0 0\nv 1 x 0\n");
  EXPECT_TRUE(contains(e, "t.obj:2:")) << e;
  EXPECT_TRUE(contains(e, "malformed number `x`")) << e;
  EXPECT_TRUE(contains(e, "expected")) << e;
  EXPECT_TRUE(contains(error_of("v 1.2.3 0 0\n"), "t.obj:1: malformed number"));
  EXPECT_TRUE(contains(error_of("v 1 0 0z\n"), "malformed number `0z`"));
  EXPECT_TRUE(contains(error_of("v 1 0 --1\n"), "malformed number"));
}

TEST(ObjErrors, NonFiniteCoordinate) {
  for (const char* bad : {"nan", "inf", "-inf", "NaN", "infinity"}) {
    std::string e = error_of("v 0 0 0\nv 0 0 0\nv 1 " + std::string(bad) + " 0\nf 1 2 3\n");
    EXPECT_TRUE(contains(e, "t.obj:3:")) << e;
    EXPECT_TRUE(contains(e, "not finite")) << e;
  }
  // Beyond the range of a double: not a usable number either.
  EXPECT_TRUE(contains(error_of("v 1e999 0 0\n"), "t.obj:1: coordinate `1e999` is not finite"));
  // Below the smallest double: as good as zero.
  MeshData m = parse("v 1e-400 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(m.positions[0][0], 0.0);
}

TEST(ObjErrors, WrongNumberOfCoordinates) {
  std::string e = error_of("v 1 2\n");
  EXPECT_TRUE(contains(e, "t.obj:1:")) << e;
  EXPECT_TRUE(contains(e, "expected `v x y z [w]`")) << e;
  EXPECT_TRUE(contains(error_of("v 1 2 3 4 5\n"), "expected `v x y z [w]`"));
}

TEST(ObjErrors, IndexZero) {
  std::string e = error_of(std::string(kSquare) + "f 1 0 2\n");
  EXPECT_TRUE(contains(e, "t.obj:5:")) << e;
  EXPECT_TRUE(contains(e, "index 0")) << e;
  EXPECT_TRUE(contains(e, "1..4 or -4..-1")) << e;
}

TEST(ObjErrors, IndexOutOfRangeNamesTheValidRange) {
  std::string e = error_of(std::string(kSquare) + "f 1 2 3\nf 1 2 5\n");
  EXPECT_TRUE(contains(e, "t.obj:6:")) << e;
  EXPECT_TRUE(contains(e, "index 5 out of range")) << e;
  EXPECT_TRUE(contains(e, "expected 1..4 or -4..-1")) << e;
  e = error_of(std::string(kSquare) + "f -1 -2 -5\n");
  EXPECT_TRUE(contains(e, "t.obj:5:")) << e;
  EXPECT_TRUE(contains(e, "index -5 out of range")) << e;
  // A later vertex does not count for an earlier face.
  e = error_of("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
  EXPECT_TRUE(contains(e, "t.obj:3:")) << e;
  EXPECT_TRUE(contains(e, "expected 1..2")) << e;
}

TEST(ObjErrors, FaceWithFewerThanThreeVertices) {
  std::string e = error_of(std::string(kSquare) + "f 1 2\n");
  EXPECT_TRUE(contains(e, "t.obj:5:")) << e;
  EXPECT_TRUE(contains(e, "expected at least 3")) << e;
  EXPECT_TRUE(contains(error_of(std::string(kSquare) + "f\n"), "t.obj:5:"));
}

TEST(ObjErrors, FaceBeforeAnyVertex) {
  std::string e = error_of("# header\nf 1 2 3\nv 0 0 0\n");
  EXPECT_TRUE(contains(e, "t.obj:2:")) << e;
  EXPECT_TRUE(contains(e, "before any `v`")) << e;
}

TEST(ObjErrors, MalformedFaceCorner) {
  for (const char* bad : {"f 1 2/x 3", "f 1 2 3/4/5/6", "f 1 a 3", "f 1 2.5 3", "f 1 /2 3"}) {
    std::string e = error_of(std::string(kSquare) + bad + "\n");
    EXPECT_TRUE(contains(e, "t.obj:5: malformed face corner")) << bad << ": " << e;
    EXPECT_TRUE(contains(e, "expected v, v/vt, v//vn or v/vt/vn")) << e;
  }
}

TEST(ObjErrors, BinaryData) {
  std::string text = std::string(kSquare) + "f 1 2 3\n";
  text[10] = '\0';  // on line 2
  std::string e = error_of(text);
  EXPECT_TRUE(contains(e, "t.obj:2:")) << e;
  EXPECT_TRUE(contains(e, "binary")) << e;
  EXPECT_TRUE(contains(e, "NUL")) << e;
  std::string garbage = "\x89PNG\r\n\x1a\n\x01\x02\x03";
  e = error_of(garbage);
  EXPECT_TRUE(contains(e, "t.obj:")) << e;
  EXPECT_TRUE(contains(e, "binary")) << e;
}

TEST(ObjErrors, NoPolygons) {
  const std::string expected = "t.obj: no polygons (expected at least one `f` record)";
  EXPECT_EQ(error_of(""), expected);
  EXPECT_EQ(error_of("\n\n# nothing\n"), expected);
  EXPECT_EQ(error_of(kSquare), expected);
}

TEST(ObjErrors, NoPolygonsLeftAfterCleaning) {
  std::string e = error_of("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_TRUE(contains(e, "t.obj: no polygons left")) << e;
}

TEST(ObjErrors, UnreadableFiles) {
  TempDir dir;
  Warnings w;
  const std::string missing = dir.file("missing.obj");
  try {
    load_obj(missing, w);
    FAIL() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot read: No such file or directory");
  }
  const std::string folder = dir.file("folder.obj");
  fs::create_directory(folder);
  try {
    load_obj(folder, w);
    FAIL() << "no error";
  } catch (const LoadError& e) {
    EXPECT_TRUE(contains(e.what(), folder + ": cannot read:")) << e.what();
    EXPECT_TRUE(contains(e.what(), "directory")) << e.what();
  }
}

TEST(ObjErrors, LoadObjNamesThePathAndLine) {
  TempDir dir;
  const std::string path = dir.write("bad.obj", std::string(kSquare) + "f 1 2 7\n");
  Warnings w;
  try {
    load_obj(path, w);
    FAIL() << "no error";
  } catch (const LoadError& e) {
    EXPECT_TRUE(contains(e.what(), path + ":5: vertex index 7 out of range")) << e.what();
  }
}

// ---- cleaning -----------------------------------------------------------------------

TEST(ObjClean, RepeatedVertexInARowIsDropped) {
  Warnings w;
  MeshData m = parse(std::string(kSquare) + "f 1 2 2 3 3 4 1\n", w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].corners, (std::vector<uint32_t>{0, 1, 2, 3}));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "t.obj:5:")) << w[0];
  EXPECT_TRUE(contains(w[0], "repeat")) << w[0];
}

TEST(ObjClean, PentagonAndHexagonStayWhole) {
  std::string text;
  for (int n : {5, 6}) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " " +
              std::to_string(n) + "\n";
    }
  }
  text += "f 1 2 3 4 5\nf 6 7 8 9 10 11\n";
  Warnings w;
  MeshData m = parse(text, w);
  ASSERT_EQ(m.polygons.size(), 2u);
  EXPECT_EQ(m.polygons[0].corners.size(), 5u);
  EXPECT_EQ(m.polygons[1].corners.size(), 6u);
  EXPECT_TRUE(w.empty()) << w[0];
}

TEST(ObjClean, CollinearCornersAreAllowedInAConvexPolygon) {
  Warnings w;
  MeshData m = parse("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nf 1 2 3 4 5\n", w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].corners.size(), 5u);
  EXPECT_TRUE(w.empty());
}

TEST(ObjClean, NonConvexLShapeIsSplitIntoConvexPieces) {
  // An L of area 3: the corner at (1, 1) is reflex.
  Warnings w;
  MeshData m = parse(
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
      "f 1 2 3 4 5 6\n",
      w);
  ASSERT_GE(m.polygons.size(), 2u);
  double area = 0;
  for (const auto& p : m.polygons) {
    EXPECT_TRUE(convex_xy(m, p.corners));
    EXPECT_GT(area_xy(m, p.corners), 0);  // the polygon's winding kept
    EXPECT_EQ(p.line, 7);
    area += area_xy(m, p.corners);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "t.obj:7: non-convex polygon split into " +
                                 std::to_string(m.polygons.size()) + " triangles"))
      << w[0];
}

TEST(ObjClean, ClockwiseNonConvexIsSplitWithItsOwnWinding) {
  // The L of the test above, wound the other way: its pieces face -z.
  Warnings w;
  MeshData m = parse(
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
      "f 6 5 4 3 2 1\n",
      w);
  double area = 0;
  for (const auto& p : m.polygons) {
    EXPECT_LT(area_xy(m, p.corners), 0);
    area += area_xy(m, p.corners);
  }
  EXPECT_NEAR(area, -3.0, 1e-12);
}

TEST(ObjClean, NonConvexWithCollinearCornersKeepsItsArea) {
  // A U shape with extra corners along its bottom edge: 4 x 2 less a 2 x 1 notch, area 6.
  Warnings w;
  MeshData m = parse(
      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nv 4 0 0\nv 4 2 0\nv 3 2 0\nv 3 1 0\nv 1 1 0\n"
      "v 1 2 0\nv 0 2 0\n"
      "f 1 2 3 4 5 6 7 8 9 10 11\n",
      w);
  double area = 0;
  for (const auto& p : m.polygons) {
    EXPECT_TRUE(convex_xy(m, p.corners));
    EXPECT_GT(area_xy(m, p.corners), 0);
    area += area_xy(m, p.corners);
  }
  EXPECT_NEAR(area, 6.0, 1e-12);
  EXPECT_TRUE(any_warning(w, "t.obj:12: non-convex polygon split"));
}

TEST(ObjClean, NonPlanarQuadIsSplitIntoTriangles) {
  Warnings w;
  MeshData m = parse("v 0 0 0\nv 1 0 0\nv 1 1 0.3\nv 0 1 0\nf 1 2 3 4\n", w);
  ASSERT_EQ(m.polygons.size(), 2u);
  for (const auto& p : m.polygons) {
    EXPECT_EQ(p.corners.size(), 3u);
    EXPECT_GT(newell(m, p.corners)[2], 0);
  }
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "t.obj:5: non-planar polygon split into 2 triangles")) << w[0];
}

TEST(ObjClean, SlightlyNonPlanarWithinToleranceStaysWhole) {
  // 1e-8 out of a polygon of size ~1.4: inside the 1e-6 x size tolerance.
  Warnings w;
  MeshData m = parse("v 0 0 0\nv 1 0 0\nv 1 1 1e-8\nv 0 1 0\nf 1 2 3 4\n", w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_TRUE(w.empty());
  // 1e-4 is outside it in a file whose numbers have nine decimals (what its digits can
  // hold is 5e-10); written as `1e-4` among one-digit numbers it is not.
  m = parse("v 0.000000000 0.000000000 0.000000000\nv 1.000000000 0.000000000 0.000000000\n"
            "v 1.000000000 1.000000000 0.000100000\nv 0.000000000 1.000000000 0.000000000\n"
            "f 1 2 3 4\n", w);
  EXPECT_EQ(m.polygons.size(), 2u);
}

// A torus written with six decimals (%f, as std::to_string does): its quads are planar to
// within what six decimals hold (5e-7), far more than 1e-6 of a small quad's size.
TEST(ObjClean, PlanarToTheFilesDigitsLoadsQuietly) {
  for (int segments : {32, 256}) {
    const MeshData torus = make_torus(segments, segments / 2);
    std::string text;
    for (const Vec3d& p : torus.positions) {
      text += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
    for (const PolygonData& p : torus.polygons) {
      text += "f";
      for (uint32_t c : p.corners) text += " " + std::to_string(c + 1);
      text += "\n";
    }
    Warnings w;
    const MeshData m = parse(text, w);
    EXPECT_EQ(m.polygons.size(), torus.polygons.size()) << segments;
    EXPECT_TRUE(w.empty()) << segments << ": " << w.size() << " warnings, the first " << w[0];
  }
  // Six decimals do not excuse a quad 1e-4 out of its plane.
  Warnings w;
  const MeshData m = parse("v 0.000000 0.000000 0.000000\nv 0.010000 0.000000 0.000000\n"
                           "v 0.010000 0.010000 0.000100\nv 0.000000 0.010000 0.000000\nf 1 2 3 4\n", w);
  EXPECT_EQ(m.polygons.size(), 2u);
  EXPECT_TRUE(any_warning(w, "t.obj:5: non-planar polygon split into 2 triangles"));
}

// Far from the origin a double holds fewer fractional digits; a triangle is convex and
// planar whatever its coordinates, and a quad's tolerance scales with them.
TEST(ObjClean, TrianglesAndQuadsFarFromTheOriginLoadQuietly) {
  for (double far : {1e12, -1e12, 3.7e11}) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "v %.17g %.17g 0\nv %.17g %.17g 0\nv %.17g %.17g 0.5\nf 1 2 3\n"
                  "v %.17g 0 0\nv %.17g 1 0\nv %.17g 1 1\nv %.17g 0 1\nf 4 5 6 7\n"
                  "v 1e12 1e12 1e12\nv -1e12 1e12 1e12\nv 0 -1e12 -1e12\nf 8 9 10\n",
                  far, far, far + 1, far, far, far + 1, far, far, far, far);
    Warnings w;
    const MeshData m = parse(text, w);
    EXPECT_EQ(m.polygons.size(), 3u) << far;
    EXPECT_TRUE(w.empty()) << far << ": " << w[0];
  }
}

TEST(ObjClean, ZeroAreaPolygonIsDroppedWithAWarning) {
  Warnings w;
  MeshData m = parse(std::string(kSquare) + "v 2 0 0\nf 1 2 3\nf 1 2 5\nf 1 2 1\n", w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].line, 6);
  EXPECT_TRUE(any_warning(w, "t.obj:7: zero-area polygon dropped"));
  EXPECT_TRUE(any_warning(w, "t.obj:8: zero-area polygon dropped"));
}

TEST(ObjClean, SelfIntersectingPolygonIsDropped) {
  Warnings w;
  // A crossed quadrilateral whose two lobes differ in area, and a pentagram.
  std::string text = "v 0 0 0\nv 3 0 0\nv 0 1 0\nv 1 2 0\n";
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * i / 5;
    text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 1\n";
  }
  text += "f 1 2 3 4\nf 5 7 9 6 8\nf 1 2 4\n";
  MeshData m = parse(text, w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].line, 12);
  EXPECT_TRUE(any_warning(w, "t.obj:10: non-convex polygon is self-intersecting")) << w[0];
  EXPECT_TRUE(any_warning(w, "t.obj:11: non-convex polygon is self-intersecting"));
}

TEST(ObjClean, PolygonBeyondTheCornerLimitIsSplitIntoConvexPieces) {
  const int n = 150;
  std::string text;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  text += "\n";
  Warnings w;
  MeshData m = parse(text, w);
  ASSERT_GE(m.polygons.size(), 3u);
  double area = 0;
  for (const auto& p : m.polygons) {
    EXPECT_LE(p.corners.size(), static_cast<size_t>(kMaxPolygonCorners));
    EXPECT_GE(p.corners.size(), 3u);
    EXPECT_TRUE(convex_xy(m, p.corners));
    area += area_xy(m, p.corners);
  }
  // The area of the whole 150-gon, as one fan.
  double expected = 0;
  for (int i = 0; i < n; ++i) {
    const auto& a = m.positions[i];
    const auto& b = m.positions[(i + 1) % n];
    expected += (a[0] * b[1] - a[1] * b[0]) / 2;
  }
  EXPECT_NEAR(area, expected, 1e-9);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "t.obj:151: polygon with 150 corners")) << w[0];
  EXPECT_TRUE(contains(w[0], "convex pieces")) << w[0];
}

// A LightWave-style "keyhole": a 32-corner outline (radius 2, counter-clockwise) and a
// 32-corner hole (radius 1, clockwise) joined by a bridge edge run there and back, as one
// 66-corner face that visits the bridge's two ends twice. Optionally tilted out of the
// xy-plane and written with six decimals.
std::string keyhole_text(bool tilted) {
  std::string text = "# keyhole\n";
  const int n = 32;
  auto vertex = [&](double x, double y) {
    const double z = tilted ? 0.3 * x - 0.2 * y : 0;
    text += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
  };
  for (int i = 0; i < n; ++i) vertex(2 * std::cos(2 * M_PI * i / n), 2 * std::sin(2 * M_PI * i / n));
  for (int i = 0; i < n; ++i) vertex(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  // Outline 1..32, back to 1, across to the hole's 33, round it clockwise, back to 33.
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  text += " 1 33";
  for (int i = n - 1; i >= 1; --i) text += " " + std::to_string(n + 1 + i);
  text += " 33\n";
  return text;
}

TEST(ObjClean, KeyholePolygonIsSplitIntoTrianglesCoveringTheRing) {
  for (bool tilted : {false, true}) {
    Warnings w;
    const MeshData m = parse(keyhole_text(tilted), w);
    SCOPED_TRACE(tilted ? "tilted" : "flat");
    // Ear clipping a weakly simple polygon of 66 corners leaves 64 triangles.
    ASSERT_EQ(m.polygons.size(), 64u);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0], "t.obj:66: non-convex polygon split into 64 triangles");
    double area = 0;
    for (const PolygonData& p : m.polygons) {
      ASSERT_EQ(p.corners.size(), 3u);
      EXPECT_EQ(p.line, 66);
      const Vec3d n = newell(m, p.corners);
      EXPECT_GT(n[2], 0);  // counter-clockwise, as the outline
      area += length(n) / 2;
      // Each triangle lies in the ring: its centroid outside the hole, inside the outline.
      Vec3d c{};
      for (uint32_t k : p.corners) {
        for (int i = 0; i < 3; ++i) c[i] += m.positions[k][i] / 3;
      }
      const double r = std::hypot(c[0], c[1]);
      EXPECT_GT(r, std::cos(M_PI / 32) - 1e-9);
      EXPECT_LT(r, 2);
    }
    // The outline's area less the hole's (regular 32-gons), tilted by the plane's slope.
    const double ring = 0.5 * 32 * std::sin(2 * M_PI / 32) * (4 - 1);
    const double slope = tilted ? std::sqrt(1 + 0.3 * 0.3 + 0.2 * 0.2) : 1;
    EXPECT_NEAR(area, ring * slope, 1e-4);
  }
}

// A face whose edges cross (a bowtie drawn through a keyhole's bridge) is still refused.
TEST(ObjClean, KeyholeWithCrossingEdgesIsDropped) {
  Warnings w;
  const std::string text =
      "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 1 1 0\nv 3 3 0\nv 1 3 0\nv 3 1 0\n"
      "f 1 2 3 4 1 5 6 7 8 5\nf 1 2 3\n";
  const MeshData m = parse(text, w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_TRUE(any_warning(w, "t.obj:9: non-convex polygon is self-intersecting and cannot be split, dropped"));
}

// When nothing is left the error says why, since the warnings may not be shown.
TEST(ObjErrors, NoPolygonsLeftNamesTheFirstDropped) {
  const std::string e = error_of("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  EXPECT_EQ(e, "t.obj: no polygons left after dropping degenerate ones (expected at least one "
               "polygon with area; t.obj:4: zero-area polygon dropped)");
}

// A cube as OBJ text with face `flipped` (0..5) wound the wrong way, or none for -1.
std::string cube_text(int flipped, int skipped = -1) {
  MeshData cube = make_cube();
  std::string text;
  for (const auto& p : cube.positions) {
    text += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
            std::to_string(p[2]) + "\n";
  }
  for (int f = 0; f < 6; ++f) {
    if (f == skipped) continue;
    auto c = cube.polygons[f].corners;
    if (f == flipped) std::reverse(c.begin(), c.end());
    text += "f";
    for (uint32_t i : c) text += " " + std::to_string(i + 1);
    text += "\n";
  }
  return text;
}

TEST(ObjClean, PolygonWoundAgainstItsNeighboursIsReversed) {
  Warnings w;
  MeshData m = parse(cube_text(3), w);  // face 3 (-y) on line 8 + 4 = 12
  ASSERT_EQ(m.polygons.size(), 6u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "t.obj:12: polygon wound against its neighbours, reversed");
  // Every face now points outward, and the mesh is closed and convex.
  for (const auto& p : m.polygons) {
    const Vec3d n = newell(m, p.corners);
    const Vec3d& c = m.positions[p.corners[0]];
    EXPECT_GT(n[0] * c[0] + n[1] * c[1] + n[2] * c[2], 0) << "line " << p.line;
  }
  EXPECT_TRUE(prepare_mesh(m).closed_convex);
}

TEST(ObjClean, ConsistentMeshIsLeftAlone) {
  Warnings w;
  MeshData m = parse(cube_text(-1), w);
  EXPECT_TRUE(w.empty());
  MeshData cube = make_cube();
  for (size_t f = 0; f < 6; ++f) EXPECT_EQ(m.polygons[f].corners, cube.polygons[f].corners);
}

TEST(ObjClean, CleanPolygonsOnHandBuiltData) {
  MeshData m;
  m.source = "hand";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 2, 0}};
  m.polygons = {{{0, 1, 2}, 3}, {{0, 2, 3}, 4}};  // the second has no area
  Warnings w;
  clean_polygons(m, w);
  ASSERT_EQ(m.polygons.size(), 1u);
  EXPECT_EQ(m.polygons[0].line, 3);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "hand:4: zero-area polygon dropped");
}

TEST(ObjClean, LoadObjCleans) {
  TempDir dir;
  const std::string path = dir.write("l.obj", std::string(kSquare) + "v 2 0 0\nf 1 2 3 4\nf 1 2 5\n");
  Warnings w;
  MeshData m = load_obj(path, w);
  EXPECT_EQ(m.source, path);
  EXPECT_EQ(m.polygons.size(), 1u);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], path + ":7: zero-area polygon dropped");
}

// ---- materials ----------------------------------------------------------------------

// A reader of in-memory libraries; a name not in `files` is not found.
MtlReader reader_of(std::map<std::string, std::string> files, std::vector<std::string>* asked = nullptr) {
  return [files, asked](const std::string& library) {
    if (asked) asked->push_back(library);
    const auto it = files.find(library);
    if (it == files.end()) return MtlText{false, library + ": No such file or directory", {}};
    return MtlText{true, "dir/" + library, it->second};
  };
}

MeshData parse_with(const std::string& text, const MtlReader& reader, Warnings& w) {
  return parse_obj(text, "t.obj", w, reader);
}

// kSquare's two triangles and a third, with `usemtl` lines between them.
const char* kThreeFaces =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n";  // lines 1-5

TEST(Materials, MtllibAndUsemtlGiveEachPolygonItsMaterial) {
  std::vector<std::string> asked;
  const MtlReader reader = reader_of(
      {{"a.mtl", "# a\nnewmtl Red\nKa 0 0 0\nKd 1 0 0.25\nKs 0.5 0.5 0.5\nNs 10\nd 1\nillum 2\n"
                 "map_Kd red.png\n\nnewmtl Grey\nKd 0.5\n"},
       {"b.mtl", "newmtl Blue Paint\r\nKd 0 0 1\r\nnewmtl Plain\n"},
       {"c.mtl", "newmtl Unused\nKd 0 1 0\n"}},
      &asked);
  Warnings w;
  const MeshData m = parse_with(std::string(kThreeFaces) +
                                    "mtllib a.mtl b.mtl\n"   // 6
                                    "f 1 2 3\n"              // 7: before any usemtl
                                    "usemtl Blue Paint\n"    // 8
                                    "f 1 3 4\n"              // 9
                                    "mtllib c.mtl a.mtl\n"   // 10: a.mtl again, read once
                                    "usemtl Red\n"           // 11
                                    "f 2 5 3\n",             // 12
                                reader, w);
  EXPECT_TRUE(w.empty()) << w[0];
  EXPECT_EQ(asked, (std::vector<std::string>{"a.mtl", "b.mtl", "c.mtl"}));
  ASSERT_EQ(m.materials.size(), 5u);
  const char* names[] = {"Red", "Grey", "Blue Paint", "Plain", "Unused"};
  for (size_t k = 0; k < 5; ++k) EXPECT_EQ(m.materials[k].name, names[k]);
  EXPECT_EQ(m.materials[0].kd, (Vec3d{1, 0, 0.25}));
  EXPECT_EQ(m.materials[1].kd, (Vec3d{0.5, 0.5, 0.5}));  // one number: a grey
  EXPECT_EQ(m.materials[3].kd, (Vec3d{0.8, 0.8, 0.8}));  // no Kd: the format's default
  EXPECT_EQ(m.materials[0].file, "dir/a.mtl");
  EXPECT_EQ(m.materials[0].line, 2);
  EXPECT_EQ(m.materials[1].line, 11);
  EXPECT_EQ(m.materials[2].file, "dir/b.mtl");
  ASSERT_EQ(m.polygons.size(), 3u);
  EXPECT_EQ(m.polygons[0].material, kNoMaterial);
  EXPECT_EQ(m.polygons[1].material, 2);
  EXPECT_EQ(m.polygons[2].material, 0);
  for (const PolygonData& p : m.polygons) EXPECT_EQ(p.ramp, kObjectRamp);
}

TEST(Materials, UsemtlAloneEndsTheMaterialAndWithoutAReaderNothingIsRead) {
  const std::string text = std::string(kThreeFaces) +
                           "mtllib a.mtl\nusemtl M\nf 1 2 3\nusemtl\nf 1 3 4\n";
  Warnings w;
  MeshData m = parse_with(text, reader_of({{"a.mtl", "newmtl M\n"}}), w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(m.polygons[0].material, 0);
  EXPECT_EQ(m.polygons[1].material, kNoMaterial);
  m = parse(text, w);
  EXPECT_TRUE(m.materials.empty());
  for (const PolygonData& p : m.polygons) EXPECT_EQ(p.material, kNoMaterial);
  EXPECT_TRUE(w.empty());
}

TEST(Materials, AMissingLibraryWarnsNamingTheObjLine) {
  Warnings w;
  const MeshData m = parse_with(std::string(kThreeFaces) +
                                    "mtllib gone.mtl here.mtl\nusemtl A\nf 1 2 3\nusemtl B\nf 1 3 4\n",
                                reader_of({{"here.mtl", "newmtl B\n"}}), w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "t.obj:6: material library `gone.mtl` not found (gone.mtl: No such file or "
                  "directory); its materials' polygons take the object's ramp");
  EXPECT_TRUE(contains(w[1], "t.obj:7: usemtl `A`: no such material")) << w[1];
  EXPECT_EQ(m.polygons[0].material, kNoMaterial);
  EXPECT_EQ(m.polygons[1].material, 0);
}

TEST(Materials, UndefinedUsemtlWarnsOnceWithItsLine) {
  Warnings w;
  const MeshData m = parse_with(std::string(kThreeFaces) +
                                    "mtllib a.mtl\nusemtl Nope\nf 1 2 3\nusemtl Nope\nf 1 3 4\n",
                                reader_of({{"a.mtl", "newmtl Yes\n"}}), w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "t.obj:7: usemtl `Nope`: no such material in the file's material libraries "
                  "(1 named); its polygons take the object's ramp");
  for (const PolygonData& p : m.polygons) EXPECT_EQ(p.material, kNoMaterial);
}

TEST(Materials, ADuplicateMaterialKeepsTheFirst) {
  Warnings w;
  const MeshData m = parse_with(std::string(kThreeFaces) + "mtllib a.mtl b.mtl\nusemtl M\nf 1 2 3\n",
                                reader_of({{"a.mtl", "newmtl M\nKd 1 0 0\nnewmtl M\nKd 0 1 0\n"},
                                           {"b.mtl", "newmtl M\nKd 0 0 1\n"}}),
                                w);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].kd, (Vec3d{1, 0, 0}));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "dir/a.mtl:3: material `M` defined again (first at line 1), the first kept");
  EXPECT_EQ(w[1], "dir/b.mtl:1: material `M` defined again (first at dir/a.mtl:1), the first kept");
}

TEST(Materials, SplitPolygonsKeepTheirMaterial) {
  Warnings w;
  const MeshData m = parse_with("mtllib a.mtl\nusemtl L\n"
                                "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n",
                                reader_of({{"a.mtl", "newmtl L\n"}}), w);
  ASSERT_GE(m.polygons.size(), 4u);
  for (const PolygonData& p : m.polygons) {
    EXPECT_EQ(p.material, 0);
    EXPECT_EQ(p.line, 9);
  }
}

// The LoadError message parsing `mtl` as a library throws, or "".
std::string mtl_error_of(const std::string& mtl) {
  Warnings w;
  try {
    parse_mtl(mtl, "m.mtl", w);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

TEST(Materials, MalformedLibrariesNameFileLineAndWhatWasExpected) {
  const std::string expected = "(expected `Kd r g b`, each a number from 0 to 1)";
  EXPECT_EQ(mtl_error_of("newmtl A\nKd 1 x 0\n"), "m.mtl:2: malformed number `x` in `Kd` " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\nKd 1 0.5 1.5\n"), "m.mtl:2: `Kd` value `1.5` outside 0..1 " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\n\nKd -0.1 0 0\n"), "m.mtl:3: `Kd` value `-0.1` outside 0..1 " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\nKd nan 0 0\n"), "m.mtl:2: `Kd` value `nan` not finite " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\nKd 1e999 0 0\n"), "m.mtl:2: `Kd` value `1e999` not finite " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\nKd 1 0\n"), "m.mtl:2: `Kd` with 2 numbers " + expected);
  EXPECT_EQ(mtl_error_of("newmtl A\nKd\n"), "m.mtl:2: `Kd` with 0 numbers " + expected);
  EXPECT_EQ(mtl_error_of("Kd 1 1 1\n"), "m.mtl:1: `Kd` before any `newmtl` (expected `newmtl NAME` first)");
  const char binary[] = "newmtl A\nKd 1 1 1\nNs 1\0\n";  // a NUL on line 3
  EXPECT_EQ(mtl_error_of(std::string(binary, sizeof binary - 1)),
            "m.mtl:3: binary data (a NUL byte) (expected a text MTL file)");
  EXPECT_TRUE(contains(mtl_error_of("\x89PNG\r\n\x1a\n"), "m.mtl:2: binary data (control character 26)"));
  // Not errors: comments, other keys, numbers at the ends of the range.
  EXPECT_EQ(mtl_error_of("# c\nnewmtl A # comment\nKd 0 1 +1\nTf 1 1 1\nbump x.png\n"), "");
  // Through parse_obj, the error is the library's.
  Warnings w;
  try {
    parse_with(std::string(kThreeFaces) + "mtllib m.mtl\nf 1 2 3\n",
               reader_of({{"m.mtl", "newmtl A\nKd 2 0 0\n"}}), w);
    FAIL() << "no error";
  } catch (const LoadError& e) {
    EXPECT_TRUE(contains(e.what(), "dir/m.mtl:2: `Kd` value `2` outside 0..1")) << e.what();
  }
}

TEST(Materials, SpectralKdWarnsAndKeepsTheDefault) {
  Warnings w;
  const auto materials = parse_mtl("newmtl A\nKd spectral x.rfl 1.0\n", "m.mtl", w);
  ASSERT_EQ(materials.size(), 1u);
  EXPECT_EQ(materials[0].kd, (Vec3d{0.8, 0.8, 0.8}));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "m.mtl:2: `Kd spectral` is not supported, the material keeps grey 0.8");
}

TEST(Materials, LoadObjReadsLibrariesBesideTheObjFile) {
  TempDir dir;
  fs::create_directories(dir / "models/mtl");
  dir.write("models/mtl/paint.mtl", "newmtl Paint\nKd 0.2 0.4 0.6\n");
  const std::string obj = dir.write(
      "models/car.obj", std::string(kThreeFaces) + "mtllib mtl/paint.mtl missing.mtl\nusemtl Paint\nf 1 2 3\n");
  Warnings w;
  const MeshData m = load_obj(obj, w);  // run from elsewhere: the test's own folder
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].file, dir / "models/mtl/paint.mtl");
  EXPECT_EQ(m.materials[0].kd, (Vec3d{0.2, 0.4, 0.6}));
  EXPECT_EQ(m.polygons[0].material, 0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], obj + ":6: material library `missing.mtl` not found (" + dir / "models/missing.mtl" +
                      ": No such file or directory); its materials' polygons take the object's ramp");
}

TEST(Materials, ALibraryThatIsNoRegularFileIsAnError) {
  TempDir dir;
  fs::create_directories(dir / "folder.mtl");
  ASSERT_EQ(::mkfifo((dir / "fifo.mtl").c_str(), 0600), 0);
  for (const std::string library : {"/dev/zero", "folder.mtl", "fifo.mtl"}) {
    const std::string obj = dir.write("m.obj", std::string(kThreeFaces) + "mtllib " + library + "\nf 1 2 3\n");
    Warnings w;
    try {
      load_obj(obj, w);
      ADD_FAILURE() << library << ": no error";
    } catch (const LoadError& e) {
      const std::string path = library[0] == '/' ? library : dir / library;
      EXPECT_TRUE(contains(e.what(), path + ": cannot read: ")) << e.what();
    }
  }
}

// ---- bounded reads --------------------------------------------------------------------

TEST(ReadFile, RefusesDevicesFifosAndFilesBeyondTheLimit) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"/dev/zero", "/dev/zero: cannot read: a character device, not a regular file"},
      {"/dev/urandom", "/dev/urandom: cannot read: a character device, not a regular file"},
      {dir / "fifo", dir / "fifo: cannot read: a FIFO, not a regular file"},
  };
  for (const auto& [path, message] : cases) {
    try {
      read_file(path, kMaxObjFileBytes);
      ADD_FAILURE() << path << ": no error";
    } catch (const LoadError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
  const std::string ten = dir.write("ten", "0123456789");
  EXPECT_EQ(read_file(ten, 10), "0123456789");
  try {
    read_file(ten, 9);
    ADD_FAILURE() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              ten + ": cannot read: 10 bytes, larger than the limit of 9 bytes for this kind of file");
  }
}

// ---- writing ------------------------------------------------------------------------

TEST(ObjWrite, RoundTripsAndSaysSoInItsFirstLine) {
  TempDir dir;
  const std::string path = dir.file("sphere.obj");
  MeshData sphere = make_sphere();
  write_obj(sphere, path, "generated by a test");
  EXPECT_EQ(dir.entries().size(), 1u);  // no temporary file left behind
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# generated by a test");
  Warnings w;
  MeshData back = load_obj(path, w);
  EXPECT_TRUE(w.empty());
  ASSERT_EQ(back.positions.size(), sphere.positions.size());
  for (size_t i = 0; i < sphere.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back.positions[i][k], sphere.positions[i][k], 1e-9);
  }
  ASSERT_EQ(back.polygons.size(), sphere.polygons.size());
  for (size_t i = 0; i < sphere.polygons.size(); ++i) {
    EXPECT_EQ(back.polygons[i].corners, sphere.polygons[i].corners);
  }
}

TEST(ObjWrite, ReplacesAnExistingFile) {
  TempDir dir;
  const std::string path = dir.write("cube.obj", "old contents\n");
  write_obj(make_cube(), path);
  Warnings w;
  EXPECT_EQ(load_obj(path, w).polygons.size(), 6u);
  EXPECT_EQ(dir.entries().size(), 1u);
}

TEST(ObjWrite, FailureNamesThePathAndLeavesNoTemporaryFile) {
  TempDir dir;
  const std::string missing_dir = dir.file("no/such/dir/cube.obj");
  try {
    write_obj(make_cube(), missing_dir);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_TRUE(contains(e.what(), missing_dir + ": cannot write")) << e.what();
  }
  // A directory in the way: the rename fails after the temporary file was written.
  const std::string folder = dir.file("folder.obj");
  fs::create_directories(folder + "/inside");
  try {
    write_obj(make_cube(), folder);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_TRUE(contains(e.what(), folder + ": cannot write")) << e.what();
  }
  EXPECT_EQ(dir.entries().size(), 1u);  // only folder.obj itself
}

}  // namespace
}  // namespace mode13
