// Numerical stress (issue 6): the pipeline under random meshes and poses, at the limits of
// its ranges, with the camera inside the object, at grazing angles to the near plane, on
// slivers and sub-pixel triangles, on nearly collinear first corners, and over 10^6 frames
// of spin. Every frame is drawn into a buffer fenced by guard bytes, and every pixel is
// checked: its ramp, its shade range, and that it lies on a front face.
//
// Seeded (std::mt19937 with fixed seeds) and bounded: the whole suite runs in seconds,
// also under AddressSanitizer + UndefinedBehaviorSanitizer (MODE13_SANITIZE).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "mode13/obj.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

using namespace mode13;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kFy = 100.0 / std::tan(kPi / 6);
const double kFx = 1.2 * kFy;

// ---- Guarded targets -----------------------------------------------------------------

constexpr uint8_t kCanary = 0xA5;
constexpr int32_t kDepthCanary = 0x5A5A5A5A;
constexpr size_t kFence = 4096;

// The frame and depth buffer with fences before and after: the pipeline writes only through
// row(y), so any write outside the 320x200 area lands in a fence.
struct Guarded {
  std::array<uint8_t, kFence> before;
  Frame frame;
  std::array<uint8_t, kFence> after;
  std::array<int32_t, kFence> depth_before;
  DepthBuffer depth;
  std::array<int32_t, kFence> depth_after;
  Workspace work;

  Guarded() {
    before.fill(kCanary);
    after.fill(kCanary);
    depth_before.fill(kDepthCanary);
    depth_after.fill(kDepthCanary);
  }
  bool fences_intact() const {
    auto all = [](const auto& a, auto v) { return std::all_of(a.begin(), a.end(), [v](auto x) { return x == v; }); };
    return all(before, kCanary) && all(after, kCanary) && all(depth_before, kDepthCanary) &&
           all(depth_after, kDepthCanary);
  }
  DrawStats draw(const Mesh& mesh, const DrawParams& p) {
    return render_frame(mesh, p, 0, frame, depth, work);
  }
  int covered() const {
    return static_cast<int>(std::count_if(frame.pixels.begin(), frame.pixels.end(), [](uint8_t v) { return v != 0; }));
  }
};

static_assert(offsetof(Guarded, frame) == kFence);
static_assert(offsetof(Guarded, after) == kFence + sizeof(Frame));

// Every pixel is the background (0) or the ramp's shade ambient..15: Gouraud shades stay
// between their corners' (each ambient..15), flat shades are ambient + 15 max(0, n.l).
::testing::AssertionResult shades_in_range(const Frame& f, const DrawParams& p) {
  for (int i = 0; i < kFramePixels; ++i) {
    const int v = f.pixels[i];
    if (v == 0) continue;
    if (v / kShadesPerRamp != p.ramp || v % kShadesPerRamp < p.ambient)
      return ::testing::AssertionFailure() << "pixel " << i % kFrameWidth << "," << i / kFrameWidth
                                           << " holds " << v << " (ramp " << p.ramp << ", ambient "
                                           << p.ambient << ")";
  }
  return ::testing::AssertionSuccess();
}

// ---- A double-precision model of where each polygon lands ------------------------------

using V3 = std::array<double, 3>;
struct V2 { double x, y; };

// The pipeline's own rotation matrix, in double, and the view-space position of p.
V3 to_view(const Mat3& r, double distance, const V3& p) {
  V3 v{};
  for (int i = 0; i < 3; ++i)
    v[i] = (r.m[i][0].raw() * p[0] + r.m[i][1].raw() * p[1] + r.m[i][2].raw() * p[2]) / kQ12One;
  v[2] -= distance;
  return v;
}

// The polygon clipped to z <= -0.05 and projected: screen corners in pixels (y down).
std::vector<V2> screen_polygon(const std::vector<V3>& view) {
  constexpr double kNear = -0.05;
  std::vector<V3> clipped;
  for (size_t i = 0; i < view.size(); ++i) {
    const V3& a = view[i];
    const V3& b = view[(i + 1) % view.size()];
    const bool ia = a[2] <= kNear, ib = b[2] <= kNear;
    if (ia) clipped.push_back(a);
    if (ia != ib) {
      const double t = (kNear - a[2]) / (b[2] - a[2]);
      clipped.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), kNear});
    }
  }
  std::vector<V2> s;
  for (const V3& v : clipped) s.push_back({160 + kFx * v[0] / -v[2], 100 - kFy * v[1] / -v[2]});
  return s;
}

// Twice the signed area, > 0 for a front face (clockwise with y down).
double area2(const std::vector<V2>& s) {
  double a = 0;
  for (size_t i = 0, j = s.size() - 1; i < s.size(); j = i++) a += s[i].x * s[j].y - s[j].x * s[i].y;
  return a;
}

// The pixel centre (cx, cy) lies within `margin` pixels of the convex front-facing polygon.
bool near_front_polygon(const std::vector<V2>& s, double cx, double cy, double margin) {
  for (size_t i = 0, j = s.size() - 1; i < s.size(); j = i++) {
    const double ex = s[i].x - s[j].x, ey = s[i].y - s[j].y;
    const double len = std::hypot(ex, ey);
    if (len < 1e-12) continue;
    // area2 > 0 is clockwise in the x-right, y-down frame, which is counter-clockwise
    // read as an ordinary y-up plane: there the inside lies right of each edge, cross <= 0.
    const double cross = ex * (cy - s[j].y) - ey * (cx - s[j].x);
    if (cross / len > margin) return false;
  }
  return true;
}

// Checks that every covered pixel of `g` lies on (within a pixel of) a polygon that faces
// the camera in the double model, and returns how many pixels were covered.
int check_front_faces(const Guarded& g, const MeshData& data, const DrawParams& p) {
  const Mat3 r = rotation(p.pitch, p.yaw, p.roll);
  const double distance = static_cast<double>(p.distance) / kPosOne;
  std::vector<V3> view(data.positions.size());
  for (size_t i = 0; i < view.size(); ++i) view[i] = to_view(r, distance, data.positions[i]);
  std::vector<std::vector<V2>> fronts;
  for (const PolygonData& poly : data.polygons) {
    std::vector<V3> corners;
    for (uint32_t c : poly.corners) corners.push_back(view[c]);
    std::vector<V2> s = screen_polygon(corners);
    if (s.size() < 3) continue;
    double perimeter = 0;
    for (size_t i = 0, j = s.size() - 1; i < s.size(); j = i++) perimeter += std::hypot(s[i].x - s[j].x, s[i].y - s[j].y);
    // Corners are rounded to 1/16 pixel: an area within that of zero may go either way.
    if (area2(s) > -perimeter / 4) fronts.push_back(std::move(s));
  }
  int covered = 0;
  for (int j = 0; j < kFrameHeight; ++j)
    for (int i = 0; i < kFrameWidth; ++i) {
      if (g.frame.at(i, j) == 0) continue;
      ++covered;
      const bool ok = std::any_of(fronts.begin(), fronts.end(), [&](const std::vector<V2>& s) {
        return near_front_polygon(s, i + 0.5, j + 0.5, 1.0);
      });
      EXPECT_TRUE(ok) << "pixel " << i << "," << j << " is on no front face";
      if (!ok) return covered;
    }
  return covered;
}

// ---- Random scenes -------------------------------------------------------------------

Angle random_angle(std::mt19937& rng) { return Angle{static_cast<uint32_t>(rng())}; }

// A convex polygon of n corners on an ellipse in a random plane through a random point.
void add_random_polygon(std::mt19937& rng, MeshData& data, double extent) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> corners(3, 8);
  const int n = corners(rng);
  const V3 centre{u(rng) * extent, u(rng) * extent, u(rng) * extent};
  V3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
  const double size = extent * (0.05 + 0.5 * (u(rng) + 1) / 2);
  std::vector<double> angles(n);
  for (double& t : angles) t = (u(rng) + 1) * kPi;
  std::sort(angles.begin(), angles.end());
  PolygonData poly;
  for (double t : angles) {
    poly.corners.push_back(static_cast<uint32_t>(data.positions.size()));
    data.positions.push_back({centre[0] + size * (std::cos(t) * a[0] + std::sin(t) * b[0]),
                              centre[1] + size * (std::cos(t) * a[1] + std::sin(t) * b[1]),
                              centre[2] + size * (std::cos(t) * a[2] + std::sin(t) * b[2])});
  }
  data.polygons.push_back(std::move(poly));
}

DrawParams random_params(std::mt19937& rng, double distance) {
  DrawParams p;
  p.pitch = random_angle(rng);
  p.yaw = random_angle(rng);
  p.roll = random_angle(rng);
  p.distance = pos_from_units(distance);
  p.shading = rng() % 2 ? Shading::Flat : Shading::Gouraud;
  p.ambient = static_cast<int>(rng() % 16);
  p.ramp = 1 + static_cast<int>(rng() % 15);
  std::uniform_real_distribution<double> u(-1, 1);
  const double x = u(rng), y = u(rng), z = u(rng);
  const double n = std::max(std::sqrt(x * x + y * y + z * z), 1e-3);
  p.light.direction = {Q12::from_raw(static_cast<int32_t>(std::lround(x / n * kQ12One))),
                       Q12::from_raw(static_cast<int32_t>(std::lround(y / n * kQ12One))),
                       Q12::from_raw(static_cast<int32_t>(std::lround(z / n * kQ12One) + 1))};
  p.light.position = {pos_from_units(5 * u(rng)), pos_from_units(5 * u(rng)), pos_from_units(5 * u(rng) + 1)};
  p.light.kind = rng() % 2 ? LightKind::Sun : LightKind::Point;
  return p;
}

MeshData cleaned(MeshData data) {
  Warnings ignored;
  clean_polygons(data, ignored);
  return data;
}

MeshData scaled(MeshData data, double s) {
  for (Vec3d& p : data.positions)
    for (double& c : p) c *= s;
  return data;
}

// ---- Random meshes under random rotations --------------------------------------------

TEST(Stress, RandomMeshesUnderRandomRotations) {
  std::mt19937 rng(20240601);
  int frames = 0, pixels = 0;
  for (int mesh_no = 0; mesh_no < 12; ++mesh_no) {
    MeshData data;
    data.source = "random";
    const int polygons = 5 + static_cast<int>(rng() % 40);
    for (int k = 0; k < polygons; ++k) add_random_polygon(rng, data, 1.0);
    data = cleaned(std::move(data));
    ASSERT_FALSE(data.polygons.empty());
    const Mesh mesh = prepare_mesh(data);
    auto g = std::make_unique<Guarded>();
    for (int pose = 0; pose < 12; ++pose) {
      // Distances from inside the mesh (0.1) to far away (40).
      const double distance = pose % 4 == 0 ? 0.1 + 0.2 * pose / 4 : 1.5 + 38.5 * (rng() % 1000) / 1000.0;
      const DrawParams p = random_params(rng, distance);
      g->draw(mesh, p);
      ASSERT_TRUE(g->fences_intact()) << "mesh " << mesh_no << " pose " << pose;
      ASSERT_TRUE(shades_in_range(g->frame, p)) << "mesh " << mesh_no << " pose " << pose;
      pixels += check_front_faces(*g, data, p);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 144);
  EXPECT_GT(pixels, 10000);  // the check saw real pictures
}

// ---- Scale: 1e-4 and 1e4 with --no-fit -----------------------------------------------

TEST(Stress, MeshScaledByTenThousandDrawsLikeTheSameSceneAtATenthOfTheScale) {
  // --no-fit coordinates near 1e4: a cube of half-size 2000 centred at (0, 0, 1e4), radius
  // 13464, seen from 2900 (radius + distance = 16364, just inside the range), against the
  // same scene scaled by 1/10: the same picture, but for the corners' rounding. And the
  // camera up against the face of a cube of radius 1e4, whose face then fills the frame.
  MeshData big = scaled(make_cube(), 2000 * std::sqrt(3.0));
  for (Vec3d& p : big.positions) p[2] += 1e4;
  const Mesh big_mesh = prepare_mesh(big), small_mesh = prepare_mesh(scaled(big, 0.1));
  auto g_big = std::make_unique<Guarded>(), g_small = std::make_unique<Guarded>();
  for (double yaw : {180.0, 170.0, 195.0}) {
    SceneOptions o;
    o.yaw = yaw;
    o.pitch = (yaw - 180) / 2;
    o.roll = yaw - 150;
    o.shading = Shading::Flat;
    o.distance = 2900;
    ASSERT_TRUE(scene_in_range(big_mesh, draw_params(o, 0)));
    g_big->draw(big_mesh, draw_params(o, 0));
    o.distance = 290;
    g_small->draw(small_mesh, draw_params(o, 0));
    ASSERT_TRUE(g_big->fences_intact());
    int differ = 0;
    for (int i = 0; i < kFramePixels; ++i) differ += g_big->frame.pixels[i] != g_small->frame.pixels[i];
    EXPECT_GT(g_big->covered(), 2000) << "yaw " << yaw;
    EXPECT_LT(differ, 40) << "yaw " << yaw;
  }
  SceneOptions o;
  o.shading = Shading::Flat;
  o.distance = 6000;  // the front face is at z = -(6000 - 5773.5)
  const Mesh huge = prepare_mesh(scaled(make_cube(), 1e4));
  g_big->draw(huge, draw_params(o, 0));
  ASSERT_TRUE(g_big->fences_intact());
  EXPECT_EQ(g_big->covered(), kFramePixels);
  EXPECT_TRUE(std::all_of(g_big->frame.pixels.begin(), g_big->frame.pixels.end(),
                          [&](uint8_t v) { return v == g_big->frame.pixels[0]; }));
}

TEST(Stress, MeshScaledByATenThousandthIsSubPixelButWellDefined) {
  const MeshData tiny = scaled(make_sphere(), 1e-4);
  const Mesh mesh = prepare_mesh(tiny);
  // Positions round to a few Q16 units (1e-4 = 6.55 units), but the normals come from the
  // double positions: they are the unit sphere's own.
  const Mesh unit = prepare_mesh(make_sphere());
  ASSERT_EQ(mesh.polygons.size(), unit.polygons.size());
  for (size_t k = 0; k < mesh.polygons.size(); ++k) EXPECT_EQ(mesh.polygons[k].normal, unit.polygons[k].normal);
  EXPECT_EQ(mesh.vertex_normals, unit.vertex_normals);
  std::mt19937 rng(7);
  auto g = std::make_unique<Guarded>();
  for (double distance : {0.0, 0.0501, 0.06, 0.2, 3.0}) {
    for (int pose = 0; pose < 20; ++pose) {
      const DrawParams p = random_params(rng, distance);
      g->draw(mesh, p);
      ASSERT_TRUE(g->fences_intact());
      ASSERT_TRUE(shades_in_range(g->frame, p));
      // 1e-4 at 0.05 is 0.42 pixels across: at most a 2 x 2 block of pixel centres.
      EXPECT_LE(g->covered(), 4) << "distance " << distance;
    }
  }
}

// ---- Coordinates at the limits -------------------------------------------------------

// An octahedron with its corners at `radius` units from its centre.
MeshData octahedron(double radius) {
  MeshData d;
  d.source = "octahedron";
  d.positions = {{radius, 0, 0}, {-radius, 0, 0}, {0, radius, 0}, {0, -radius, 0}, {0, 0, radius}, {0, 0, -radius}};
  const uint32_t faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& f : faces) d.polygons.push_back({{f[0], f[1], f[2]}, 0});
  return d;
}

TEST(Stress, CoordinatesAtTheLimits) {
  // radius + distance exactly kMaxCoord, the largest scene the pipeline takes; and the
  // corners of a box at the per-coordinate limit, seen from inside.
  std::mt19937 rng(99);
  auto g = std::make_unique<Guarded>();
  const double limit = static_cast<double>(kMaxCoord) / kPosOne;  // 16384
  for (double distance : {0.0, 1.0, 300.0, 8192.0, 16000.0}) {
    const Mesh mesh = prepare_mesh(octahedron(limit - distance - 1.0 / kPosOne));
    DrawParams p = random_params(rng, distance);
    p.distance = static_cast<int32_t>(kMaxCoord - mesh.radius);
    ASSERT_TRUE(scene_in_range(mesh, p));
    for (int pose = 0; pose < 40; ++pose) {
      p.pitch = random_angle(rng);
      p.yaw = random_angle(rng);
      p.roll = random_angle(rng);
      p.depth_test = pose % 2 ? DepthTest::On : DepthTest::Off;
      // A point light at the far corner of the range.
      p.light.kind = pose % 3 ? LightKind::Point : LightKind::Sun;
      p.light.position = {kMaxCoord - 1, -(kMaxCoord - 1), kMaxCoord - 1};
      g->draw(mesh, p);
      ASSERT_TRUE(g->fences_intact()) << "distance " << distance;
      ASSERT_TRUE(shades_in_range(g->frame, p));
    }
  }
  // One Q16 unit more is refused at the scene boundary, with a clear message.
  const Mesh mesh = prepare_mesh(octahedron(10000));
  DrawParams p;
  p.distance = static_cast<int32_t>(kMaxCoord - mesh.radius);
  EXPECT_TRUE(scene_in_range(mesh, p));
  ++p.distance;
  EXPECT_FALSE(scene_in_range(mesh, p));
  p.distance = -p.distance;
  EXPECT_FALSE(scene_in_range(mesh, p));
}

TEST(Stress, TheSceneBoundaryRefusesAMeshBeyondTheRange) {
  const std::string path = ::testing::TempDir() + "/mode13_big_cube.obj";
  write_obj(scaled(make_cube(), 1e4), path);
  SceneOptions o;
  o.mesh_path = path;
  o.fit = false;
  o.distance = 6000;  // 1e4 + 6000 < 16384
  Warnings w;
  EXPECT_NO_THROW(load_scene_mesh(o, w));
  o.distance = 7000;  // 1e4 + 7000 > 16384
  try {
    load_scene_mesh(o, w);
    FAIL() << "no error";
  } catch (const LoadError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + ": mesh radius 10000 at distance 7000", 0), 0u) << m;
    EXPECT_NE(m.find("at most 16384"), std::string::npos) << m;
  }
  o.fit = true;  // fitted, the same file draws
  EXPECT_NO_THROW(load_scene_mesh(o, w));
  std::remove(path.c_str());
}

// ---- The camera inside the object ----------------------------------------------------

TEST(Stress, CameraInsideAClosedMesh) {
  // Inside a closed convex mesh every face looks away: nothing is drawn. Inside the same
  // mesh turned inside out (a room), every face looks in: every pixel is drawn, no gaps.
  MeshData room = make_cube();
  for (PolygonData& poly : room.polygons) std::reverse(poly.corners.begin(), poly.corners.end());
  const Mesh cube = prepare_mesh(make_cube());
  const Mesh inside_out = prepare_mesh(room);
  std::mt19937 rng(5);
  auto g = std::make_unique<Guarded>();
  for (int pose = 0; pose < 60; ++pose) {
    const double distance = (pose % 6) * 0.08;  // 0 .. 0.4: inside (the faces are at 0.577)
    const DrawParams p = random_params(rng, distance);
    const DrawStats s = g->draw(cube, p);
    ASSERT_TRUE(g->fences_intact());
    EXPECT_EQ(g->covered(), 0) << "pose " << pose;
    EXPECT_EQ(s.drawn, 0);
    g->draw(inside_out, p);
    ASSERT_TRUE(g->fences_intact());
    ASSERT_TRUE(shades_in_range(g->frame, p));
    EXPECT_EQ(g->covered(), kFramePixels) << "pose " << pose;
  }
}

// ---- Polygons crossing the near plane at grazing angles ------------------------------

TEST(Stress, PolygonsCrossingTheNearPlaneAtGrazingAngles) {
  // A long quad that crosses z = -0.05, tilted 10^-1 .. 10^-7 rad off the line of sight,
  // drawn one way and the other round: one of the two is a back face, so no pixel may be
  // drawn by both, and neither may write outside the frame.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  auto a = std::make_unique<Guarded>(), b = std::make_unique<Guarded>();
  int drawn = 0;
  for (int t = 0; t < 400; ++t) {
    const double tilt = std::pow(10.0, -1 - 6 * (t % 50) / 49.0);
    const double offset = 0.2 * u(rng);  // the plane's distance from the eye, at z = 0
    const double x0 = 3 * u(rng), x1 = x0 + 0.5 + 3 * (u(rng) + 1);
    // In view space (the pose is the identity at distance 0): the plane y = offset + tilt z
    // runs from z = +1 (behind) to z = -20 (ahead), across the near plane.
    auto at = [&](double x, double z) { return Vec3d{x, offset + tilt * z, z}; };
    MeshData d;
    d.source = "grazing";
    d.positions = {at(x0, 1), at(x1, 1), at(x1, -20), at(x0, -20)};
    d.polygons = {{{0, 1, 2, 3}, 0}};
    MeshData r = d;
    std::reverse(r.polygons[0].corners.begin(), r.polygons[0].corners.end());
    DrawParams p = random_params(rng, 0);
    p.pitch = p.yaw = p.roll = Angle{0};
    p.depth_test = DepthTest::Off;
    a->draw(prepare_mesh(d), p);
    b->draw(prepare_mesh(r), p);
    ASSERT_TRUE(a->fences_intact() && b->fences_intact()) << "tilt " << tilt;
    ASSERT_TRUE(shades_in_range(a->frame, p));
    ASSERT_TRUE(shades_in_range(b->frame, p));
    for (int i = 0; i < kFramePixels; ++i)
      ASSERT_FALSE(a->frame.pixels[i] != 0 && b->frame.pixels[i] != 0) << "tilt " << tilt << " pixel " << i;
    drawn += a->covered() + b->covered();
  }
  EXPECT_GT(drawn, 100000);
}

// ---- Slivers and sub-pixel triangles -------------------------------------------------

TEST(Stress, SliversAndSubPixelTrianglesCoverNoMoreThanTheyMay) {
  // A convex region of area A and perimeter P holds at most A + P/2 + 1 pixel centres
  // (Nosarzewska); the corners move by up to 1/32 pixel in rounding, which adds P/32 to the
  // area. A triangle inside one pixel's extent holds at most one centre.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  auto g = std::make_unique<Guarded>();
  constexpr double kDepth = 2;
  int checked = 0;
  for (int t = 0; t < 3000; ++t) {
    // Screen-space corners (pixels), lifted to view space at depth kDepth.
    const double cx = 160 + 200 * u(rng), cy = 100 + 120 * u(rng);
    std::array<V2, 3> s;
    if (t % 2 == 0) {  // sub-pixel: all three within a 0.9 x 0.9 pixel box
      for (V2& c : s) c = {cx + 0.45 * u(rng), cy + 0.45 * u(rng)};
    } else {  // sliver: 50..400 pixels long, 1e-4..1e-1 pixels thick
      const double angle = kPi * u(rng), length = 50 + 175 * (u(rng) + 1);
      const double thick = std::pow(10.0, -4 + 3 * (u(rng) + 1) / 2);
      const double dx = std::cos(angle), dy = std::sin(angle);
      s = {V2{cx, cy}, V2{cx + length * dx, cy + length * dy},
           V2{cx + 0.5 * length * dx - thick * dy, cy + 0.5 * length * dy + thick * dx}};
    }
    if (area2({s.begin(), s.end()}) < 0) std::swap(s[1], s[2]);
    MeshData d;
    d.source = "sliver";
    for (const V2& c : s) d.positions.push_back({(c.x - 160) * kDepth / kFx, -(c.y - 100) * kDepth / kFy, 0});
    d.polygons = {{{0, 1, 2}, 0}};
    Mesh mesh;
    try {
      mesh = prepare_mesh(d);
    } catch (const LoadError&) {
      continue;  // too thin for double to give it a normal: the loader drops those
    }
    DrawParams p = random_params(rng, kDepth);
    p.pitch = p.yaw = p.roll = Angle{0};
    g->draw(mesh, p);
    ASSERT_TRUE(g->fences_intact());
    ASSERT_TRUE(shades_in_range(g->frame, p));
    double perimeter = 0;
    for (int i = 0, j = 2; i < 3; j = i++) perimeter += std::hypot(s[i].x - s[j].x, s[i].y - s[j].y);
    const double bound = t % 2 == 0 ? 1 : std::abs(area2({s.begin(), s.end()})) / 2 + perimeter * (0.5 + 1.0 / 32) + 1;
    ASSERT_LE(g->covered(), bound) << "triangle " << t;
    ++checked;
  }
  EXPECT_GT(checked, 2900);
}

// ---- Nearly collinear first corners ----------------------------------------------------

TEST(Stress, FlatShadingIsRightWhenTheFirstThreeCornersAreNearlyCollinear) {
  // A convex polygon in a tilted plane whose first three corners turn by only sin = 1e-3 ..
  // 0: the seed's cross product of them is ill-conditioned (and meaningless at 0). The
  // coordinates go through an OBJ file (%.9g), as they would from a modeller, which moves
  // them by 1e-9 relative: enough to tilt a cross product of a 1e-5 turn by 1e-4 rad. The
  // face normal must still be the plane's within a Q12 unit, and the flat shade that of the
  // same polygon listed from a well-conditioned corner.
  const V3 e1{0.8, 0.36, -0.48}, e2{-0.6, 0.48, -0.64};  // orthonormal, the plane's axes
  const V3 normal{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  for (double turn : {1e-3, 1e-4, 1e-5, 4e-6, 3e-6, 2.5e-6, 2e-6, 1e-6, 1e-7, 1e-9, 0.0}) {
    // In plane coordinates: (0,0), (0.5,0), (1, 0.5 turn) almost straight on, then round.
    // The third corner also sits 3e-7 off the plane (a quarter of what clean_polygons lets
    // pass as planar): the first three corners' plane then tilts by 3e-7 / (turn / 4) rad.
    const std::vector<V2> flat = {{-0.5, -0.2}, {0, -0.2}, {0.5, -0.2 + 0.5 * turn}, {0.6, 0.3}, {-0.4, 0.5}};
    std::string obj;
    char line[160];
    for (size_t k = 0; k < flat.size(); ++k) {
      const V2& c = flat[k];
      const double lift = k == 2 ? 3e-7 : 0;
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", c.x * e1[0] + c.y * e2[0] + lift * normal[0],
                    c.x * e1[1] + c.y * e2[1] + lift * normal[1], c.x * e1[2] + c.y * e2[2] + lift * normal[2]);
      obj += line;
    }
    Warnings w;
    const Mesh a = prepare_mesh(parse_obj(obj + "f 1 2 3 4 5\n", "nearly", w));
    const Mesh b = prepare_mesh(parse_obj(obj + "f 3 4 5 1 2\n", "rotated", w));
    ASSERT_EQ(a.polygons.size(), 1u) << "turn " << turn;
    ASSERT_EQ(b.polygons.size(), 1u);
    const Vec3Q12 n = a.polygons[0].normal;
    EXPECT_NEAR(n.x.raw(), normal[0] * kQ12One, 0.55) << "turn " << turn;
    EXPECT_NEAR(n.y.raw(), normal[1] * kQ12One, 0.55) << "turn " << turn;
    EXPECT_NEAR(n.z.raw(), normal[2] * kQ12One, 0.55) << "turn " << turn;
    EXPECT_EQ(n, b.polygons[0].normal) << "turn " << turn;
    // Flat-shaded under lights from many directions: the same frames, and the right shade.
    std::mt19937 rng(17);
    auto ga = std::make_unique<Guarded>(), gb = std::make_unique<Guarded>();
    for (int pose = 0; pose < 30; ++pose) {
      DrawParams p = random_params(rng, 2.5);
      p.shading = Shading::Flat;
      p.light.kind = LightKind::Sun;
      p.depth_test = DepthTest::Off;
      ga->draw(a, p);
      gb->draw(b, p);
      ASSERT_EQ(ga->frame.pixels, gb->frame.pixels) << "turn " << turn << " pose " << pose;
      const Mat3 r = rotation(p.pitch, p.yaw, p.roll);
      V3 turned{};
      for (int i = 0; i < 3; ++i)
        turned[i] = (r.m[i][0].raw() * normal[0] + r.m[i][1].raw() * normal[1] + r.m[i][2].raw() * normal[2]) / kQ12One;
      const double n_dot_l = (turned[0] * p.light.direction.x.raw() + turned[1] * p.light.direction.y.raw() +
                              turned[2] * p.light.direction.z.raw()) / kQ12One;
      const double exact = p.ambient + 15 * std::max(0.0, n_dot_l);
      if (std::abs(exact - std::floor(exact) - 0.5) < 0.02) continue;  // a tie: either way
      const int shade = std::min(15, static_cast<int>(std::floor(exact + 0.5)));
      for (uint8_t v : ga->frame.pixels) {
        if (v != 0) {
          ASSERT_EQ(v, palette_index(p.ramp, shade)) << "turn " << turn << " pose " << pose;
        }
      }
    }
  }
}

// ---- 10^6 frames of spin -------------------------------------------------------------

// The exact binary angle of `numerator / denominator` turns (mod 1), rounded to nearest.
uint32_t exact_angle(uint64_t numerator, uint64_t denominator) {
  __extension__ typedef unsigned __int128 U128;
  const U128 scaled = (static_cast<U128>(numerator % denominator) << 32) + denominator / 2;
  return static_cast<uint32_t>(static_cast<uint64_t>(scaled / denominator));
}

TEST(Stress, AMillionFramesOfSpinDoNotDrift) {
  // Each frame's angles are computed afresh from its index (yaw + 0.7 i, pitch + 0.45 i
  // degrees), never accumulated, so frame 10^6 is as exact as frame 1: its binary angles
  // are within one unit (2^-32 turn) of the exact 7 i / 3600 and 9 i / 7200 turns, its
  // rotation matrix is orthonormal to the table's accuracy, and the light vector carried
  // into object space keeps unit length.
  SceneOptions o;
  auto diff = [](uint32_t a, uint32_t b) { return std::min(a - b, b - a); };
  uint32_t worst_angle = 0;
  int64_t worst_length = 0, worst_dot = 0, worst_light = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const DrawParams p = draw_params(o, i);
    worst_angle = std::max({worst_angle, diff(p.yaw.raw, exact_angle(7ull * i, 3600)),
                            diff(p.pitch.raw, exact_angle(9ull * i, 7200))});
    const Mat3 r = rotation(p.pitch, p.yaw, p.roll);
    for (int a = 0; a < 3; ++a) {
      int64_t len2 = 0;
      for (int k = 0; k < 3; ++k) len2 += int64_t{r.m[a][k].raw()} * r.m[a][k].raw();
      worst_length = std::max<int64_t>(worst_length, std::llabs(len2 - int64_t{kQ12One} * kQ12One));
      const int b = (a + 1) % 3;
      int64_t dot = 0;
      for (int k = 0; k < 3; ++k) dot += int64_t{r.m[a][k].raw()} * r.m[b][k].raw();
      worst_dot = std::max<int64_t>(worst_dot, std::llabs(dot));
    }
    const Vec3Q12 turned = rotate_inverse(r, p.light.direction);
    const Vec3Q12 l = normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
    worst_light = std::max<int64_t>(worst_light, std::llabs(dot_q24(l, l) - int64_t{kQ12One} * kQ12One));
  }
  EXPECT_LE(worst_angle, 1u);
  // |len - 4096| <= 2 units and |cos| <= 2/4096 between rows: 2 * 4096 * 2 in Q24.
  EXPECT_LE(worst_length, 2 * 4096 * 2);
  EXPECT_LE(worst_dot, 2 * 4096 * 2);
  EXPECT_LE(worst_light, 2 * 4096 * 2);

  // The spin repeats every 7200 frames (0.7 x 7200 and 0.45 x 7200 are whole turns): frame
  // 10^6 and its like are the frames 10^6 mod 7200 earlier, byte for byte, and drawing a
  // million frames' worth of other poses into the same workspace changes nothing.
  Warnings w;
  const Mesh torus = load_scene_mesh(o, w);
  auto late = std::make_unique<Guarded>(), early = std::make_unique<Guarded>();
  for (int i : {1'000'000, 999'999, 7200 * 100 + 13, 7200 * 137}) {
    late->draw(torus, draw_params(o, i));
    early->draw(torus, draw_params(o, i % 7200));
    EXPECT_EQ(late->frame.pixels, early->frame.pixels) << "frame " << i;
  }
}

}  // namespace
