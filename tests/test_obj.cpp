// test_obj.cpp — the OBJ reader and writer, and clean_polygons.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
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
  // 1e-4 is outside it.
  m = parse("v 0 0 0\nv 1 0 0\nv 1 1 1e-4\nv 0 1 0\nf 1 2 3 4\n", w);
  EXPECT_EQ(m.polygons.size(), 2u);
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
