// tests/test_accuracy.cpp — mode13 against an independent renderer: Mesa's fixed-function
// OpenGL through OSMesa (tests/mesa_reference.hpp), on meshes no one tuned for.
//
// First the harness itself is checked on an answer known in closed form (a square under
// the docs/design.md camera); then each mesh is drawn flat and Gouraud in several poses by both
// renderers and compared pixel by pixel:
//   coverage mismatch  pixels covered by exactly one of the two / pixels covered by either;
//   shade error        |mode13 shade - Mesa's continuous shade| over pixels both cover:
//                      mean, 99th percentile, maximum, and the fraction within 1 shade.
// Limits, for every case: mismatch <= 1 %, mean error <= 0.35, >= 99 % within 1 shade.
// mode13 rounds every shade to nearest, so a mean of about 0.25 is the floor. Flat is
// compared as it is. Gouraud is compared literally (one GL_POLYGON per polygon, Mesa's own
// interpolation) on the meshes of small polygons — the built-in torus and sphere, and the
// generated tests/data/goldberg.obj (pentagons and hexagons) and trefoil_knot.obj
// (non-convex) — and, on the meshes of a few large polygons, where Gouraud across a
// polygon is not unique, triangulated and against the envelope of GL's fans (see below).
// Build: cmake --build build --target test_accuracy; the figures are printed and recorded.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mesa_reference.hpp"
#include "mode13/frame.hpp"
#include "mode13/obj.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {
namespace {

constexpr double kMaxCoverageMismatch = 0.01;
constexpr double kMaxMeanShadeError = 0.35;
constexpr double kMinWithinOneShade = 0.99;

// ---------------------------------------------------------------------------------------
// The docs/design.md camera in double precision, for the harness's self-test.

struct Pose {
  double yaw = 0, pitch = 0, roll = 0;  // degrees
  double distance = 3;
};

constexpr double kRadiansPerDegree = M_PI / 180.0;

// R = Rx(pitch) Ry(yaw) Rz(roll), applied to v.
Vec3d rotate(const Pose& pose, const Vec3d& v) {
  const double cr = std::cos(pose.roll * kRadiansPerDegree);
  const double sr = std::sin(pose.roll * kRadiansPerDegree);
  const double cy = std::cos(pose.yaw * kRadiansPerDegree);
  const double sy = std::sin(pose.yaw * kRadiansPerDegree);
  const double cp = std::cos(pose.pitch * kRadiansPerDegree);
  const double sp = std::sin(pose.pitch * kRadiansPerDegree);
  const Vec3d a = {v[0] * cr - v[1] * sr, v[0] * sr + v[1] * cr, v[2]};
  const Vec3d b = {a[0] * cy + a[2] * sy, a[1], -a[0] * sy + a[2] * cy};
  return {b[0], b[1] * cp - b[2] * sp, b[1] * sp + b[2] * cp};
}

// Screen position (x right, y down, pixels) of an object-space point.
std::array<double, 2> project(const Pose& pose, const Vec3d& v) {
  const double fy = 100.0 / std::tan(30.0 * kRadiansPerDegree);
  const double fx = 1.2 * fy;
  Vec3d p = rotate(pose, v);
  p[2] -= pose.distance;
  return {160.0 + fx * p[0] / -p[2], 100.0 - fy * p[1] / -p[2]};
}


Vec3d unit(const Vec3d& v) {
  const double length = std::sqrt(dot(v, v));
  return {v[0] / length, v[1] / length, v[2] / length};
}

MeshData square(double x0, double y0, double x1, double y1, bool counter_clockwise) {
  MeshData mesh;
  mesh.source = "square";
  mesh.positions = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
  PolygonData polygon;
  polygon.corners = counter_clockwise ? std::vector<uint32_t>{0, 1, 2, 3}
                                      : std::vector<uint32_t>{3, 2, 1, 0};
  mesh.polygons.push_back(polygon);
  return mesh;
}

// Signed distance in pixels of point p from the directed edge a->b of a front face: > 0 on
// its inner side. Seen on the display a front face runs counter-clockwise, as in the object
// (the y flip of the screen rows changes the sign of the area formula, not what is seen),
// so in (x, y down) coordinates its inner side is where the cross product is negative.
double edge_distance(const std::array<double, 2>& a, const std::array<double, 2>& b,
                     double px, double py) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  return -(ex * (py - a[1]) - ey * (px - a[0])) / std::hypot(ex, ey);
}

TEST(MesaHarness, RendererIsOsmesa) {
  const std::string renderer = mesa_renderer();
  std::cout << "Mesa renderer: " << renderer << "\n";
  RecordProperty("mesa_renderer", renderer);
  EXPECT_FALSE(renderer.empty());
}

// A square facing the camera (and then turned): the covered pixels are those whose centre
// lies inside the projection of docs/design.md (exactly, but for centres within 1/50 px of an
// edge, where Mesa's sub-pixel snapping decides), its covered rectangle is that of the
// formulas to +-1 px, and the shade is ambient + 15 (R n).l.
TEST(MesaHarness, SquareMatchesTheDesignCamera) {
  const MeshData mesh = square(-0.2, 0.1, 0.9, 0.7, true);
  struct Case {
    Pose pose;
    Vec3d sun;
    int ambient;
  };
  const Case cases[] = {
      {{0, 0, 0, 3}, {0.3, -0.5, 1}, 2},
      {{30, 0, 0, 3}, {1, 0, 1}, 0},     // yaw turns +z towards +x
      {{0, 30, 0, 3}, {0, -1, 1}, 0},    // pitch turns +z towards -y
      {{0, 0, 40, 2.5}, {0, 0, 1}, 5},   // roll: the square's corners turn counter-clockwise
      {{25, -20, 60, 4}, {-1, 1, 1}, 3},  // all three, in the order of docs/design.md
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "yaw " << c.pose.yaw << " pitch " << c.pose.pitch
                                      << " roll " << c.pose.roll);
    MesaScene scene;
    scene.mesh = &mesh;
    scene.yaw = c.pose.yaw;
    scene.pitch = c.pose.pitch;
    scene.roll = c.pose.roll;
    scene.distance = c.pose.distance;
    scene.sun = c.sun;
    scene.ambient = c.ambient;
    const MesaFrame frame = render_with_mesa(scene);

    // Projected corners, in screen order (the square is counter-clockwise in object
    // space, so clockwise on a y-down screen).
    std::array<std::array<double, 2>, 4> corner;
    double left = 1e9, right = -1e9, top = 1e9, bottom = -1e9;
    for (int k = 0; k < 4; ++k) {
      corner[k] = project(c.pose, mesh.positions[k]);
      left = std::min(left, corner[k][0]);
      right = std::max(right, corner[k][0]);
      top = std::min(top, corner[k][1]);
      bottom = std::max(bottom, corner[k][1]);
    }
    int wrong = 0, covered = 0;  // `wrong`: decided against the formulas, > 1/50 px from an edge
    int min_x = kFrameWidth, max_x = -1, min_y = kFrameHeight, max_y = -1;
    for (int y = 0; y < kFrameHeight; ++y) {
      for (int x = 0; x < kFrameWidth; ++x) {
        double inside = 1e9;  // distance of the pixel centre inside the nearest edge
        for (int k = 0; k < 4; ++k)
          inside = std::min(inside, edge_distance(corner[k], corner[(k + 1) % 4], x + 0.5,
                                                  y + 0.5));
        const bool is_covered = frame.covered[y * kFrameWidth + x] != 0;
        if (is_covered) {
          ++covered;
          min_x = std::min(min_x, x);
          max_x = std::max(max_x, x);
          min_y = std::min(min_y, y);
          max_y = std::max(max_y, y);
        }
        if (is_covered != (inside > 0) && std::abs(inside) >= 0.02) ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0);
    ASSERT_GT(covered, 100);
    // Pixel (i, j) is centred at (i + 1/2, j + 1/2): the first covered column is the first
    // whose centre is right of `left`, and so on.
    EXPECT_NEAR(min_x, std::ceil(left - 0.5), 1.0);
    EXPECT_NEAR(max_x, std::floor(right - 0.5), 1.0);
    EXPECT_NEAR(min_y, std::ceil(top - 0.5), 1.0);
    EXPECT_NEAR(max_y, std::floor(bottom - 0.5), 1.0);

    const double n_dot_l = dot(rotate(c.pose, {0, 0, 1}), unit(c.sun));
    const double expected = std::min(15.0, c.ambient + 15.0 * std::max(0.0, n_dot_l));
    for (int i = 0; i < kFramePixels; ++i) {
      if (!frame.covered[i]) continue;
      ASSERT_NEAR(frame.shade[i], expected, 0.1) << "pixel " << i;
    }
  }
}

TEST(MesaHarness, ClockwiseSquareIsCulled) {
  const MeshData mesh = square(-0.5, -0.5, 0.5, 0.5, false);
  MesaScene scene;
  scene.mesh = &mesh;
  const MesaFrame frame = render_with_mesa(scene);
  EXPECT_EQ(std::count(frame.covered.begin(), frame.covered.end(), 1), 0);
}

// Gouraud in the harness: a cube's corner normals are the corner directions, so the shade at
// the projection of a corner is that of the corner direction.
TEST(MesaHarness, GouraudUsesMeanFaceNormals) {
  const MeshData mesh = builtin_shape("cube");
  MesaScene scene;
  scene.mesh = &mesh;
  scene.gouraud = true;
  scene.yaw = 30;
  scene.pitch = 25;
  scene.sun = {0.2, 0.3, 1};
  scene.ambient = 1;
  const MesaFrame frame = render_with_mesa(scene);
  const Pose pose{30, 25, 0, 3};
  int checked = 0;
  for (const Vec3d& p : mesh.positions) {
    const Vec3d n = rotate(pose, unit(p));
    if (n[2] < 0.3) continue;  // a corner seen from behind or too nearly edge-on
    const auto s = project(pose, p);
    // The pixel centre nearest the corner, pulled one pixel towards the screen centre so
    // that it lies inside the silhouette.
    const int x = static_cast<int>(std::floor(s[0] + (s[0] < 160 ? 1 : -1)));
    const int y = static_cast<int>(std::floor(s[1] + (s[1] < 100 ? 1 : -1)));
    ASSERT_TRUE(frame.covered[y * kFrameWidth + x]);
    const double expected = std::min(
        15.0, scene.ambient + 15.0 * std::max(0.0, dot(n, unit(scene.sun))));
    EXPECT_NEAR(frame.shade[y * kFrameWidth + x], expected, 0.6);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// screen_linear moves only the perspective division out of GL: coverage is the same, flat
// shades are the same, and Gouraud differs from GL's perspective-correct colour only by a
// fraction of the corner-to-corner difference.
TEST(MesaHarness, ScreenLinearKeepsCoverageAndLighting) {
  const MeshData mesh = builtin_shape("torus");
  for (const bool gouraud : {false, true}) {
    MesaScene scene;
    scene.mesh = &mesh;
    scene.gouraud = gouraud;
    scene.yaw = 30;
    scene.pitch = 20;
    scene.roll = 10;
    const MesaFrame gl = render_with_mesa(scene);
    scene.screen_linear = true;
    const MesaFrame linear = render_with_mesa(scene);
    int differ = 0, covered = 0;
    double largest = 0;
    for (int i = 0; i < kFramePixels; ++i) {
      covered += gl.covered[i];
      if (gl.covered[i] != linear.covered[i]) ++differ;
      if (gl.covered[i] && linear.covered[i])
        largest = std::max(largest, double(std::abs(gl.shade[i] - linear.shade[i])));
    }
    EXPECT_GT(covered, 10000);
    EXPECT_LE(differ, covered / 1000) << (gouraud ? "gouraud" : "flat");
    if (!gouraud) {
      EXPECT_LT(largest, 1e-3);
    }
  }
}

// ---------------------------------------------------------------------------------------
// mode13 against Mesa.
//
// Flat shading is defined per polygon, so both renderers must agree pixel for pixel (but
// for rounding), and are compared as they are. Gouraud across a polygon of more than three
// corners is not unique: mode13 interpolates along the edges and across each span
// (docs/design.md), GL fans the polygon from its first corner and interpolates each triangle
// perspective-correctly, and on a large polygon whose corners differ by several shades the
// two part by more than a shade (a quad with corner shades 15, 5, 0, 5 is 6.25 at its
// centre by spans, 7.5 or 5 by either diagonal). Which Gouraud check applies where:
//   literal       meshes of small polygons, as real models have (torus, sphere, goldberg,
//                 trefoil_knot): the mesh as it is, one GL_POLYGON per polygon, GL_SMOOTH,
//                 Mesa's own perspective-correct interpolation — asserted against the
//                 limits, since across a small polygon every interpolation agrees to well
//                 under a shade;
//   triangulated  meshes of large polygons (cube, l_prism, dodecahedron, hex_prism), where
//   + envelope    the literal figures differ by design and are printed "(info)" only: both
//                 renderers draw the mesh cut into fans of triangles, on which Gouraud is
//                 unique, GL made screen-linear (MesaScene::screen_linear); and the mesh as
//                 it is, the error being the distance from mode13's shade to the range of
//                 GL's shades over every choice of fan corner.
// Near-plane scenes (the camera 0.02 off the surface, so that the near plane z = -0.05
// cuts polygons in view; both renderers clip in 3D) assert flat only. Their literal
// Gouraud is printed "(info)": a polygon a few hundredths from the camera spans a large
// range of depth, across which mode13's screen-linear Gouraud (docs/design.md) and Mesa's
// perspective-correct one part by design, and the triangulated and envelope checks cannot
// run there (screen_linear needs every corner in front of the near plane).

struct Scene {
  Pose pose;
  Vec3d sun;
  int ambient;
};

const Scene kScenes[] = {
    {{30, 20, 10, 3}, {-1, 1, 1}, 3},
    {{200, -35, 75, 3}, {0.3, -0.5, 1}, 0},
    {{0, 0, 0, 3}, {-1, 1, 1}, 0},
    {{30, 20, 10, 2.2}, {0.3, -0.5, 1}, 3},
    {{200, -35, 75, 6}, {-1, 1, 1}, 3},
    {{-110, 60, -40, 3}, {1, 0.2, 0.4}, 0},
};

// Mesa's answer at each pixel: covered, and the range of shades it may take.
struct Reference {
  std::vector<uint8_t> covered;
  std::vector<float> low, high;
};

Reference reference_of(const MesaFrame& frame) {
  return {frame.covered, frame.shade, frame.shade};
}

// The union of the frames drawn with every fan corner up to the mesh's largest polygon.
Reference envelope(MesaScene scene) {
  size_t most = 3;
  for (const PolygonData& polygon : scene.mesh->polygons)
    most = std::max(most, polygon.corners.size());
  scene.fan_start = 0;
  Reference out = reference_of(render_with_mesa(scene));
  for (size_t start = 1; start < most; ++start) {
    scene.fan_start = static_cast<int>(start);
    const MesaFrame frame = render_with_mesa(scene);
    for (int i = 0; i < kFramePixels; ++i) {
      out.covered[i] = out.covered[i] || frame.covered[i];
      if (!frame.covered[i]) continue;
      out.low[i] = std::min(out.low[i], frame.shade[i]);
      out.high[i] = std::max(out.high[i], frame.shade[i]);
    }
  }
  return out;
}

struct Comparison {
  double coverage_mismatch = 0;  // fraction of the pixels covered by either
  double mean = 0, p99 = 0, max = 0;
  double within_one = 0;         // fraction of the pixels both cover
  int both = 0, either = 0;
};

Comparison compare(const Frame& frame, const Reference& mesa) {
  Comparison out;
  std::vector<double> errors;
  errors.reserve(kFramePixels);
  for (int i = 0; i < kFramePixels; ++i) {
    const bool ours = frame.pixels[i] >= kShadesPerRamp;
    const bool theirs = mesa.covered[i] != 0;
    if (ours || theirs) ++out.either;
    if (!(ours && theirs)) continue;
    const double shade = frame.pixels[i] & kMaxShade;
    errors.push_back(std::max({0.0, mesa.low[i] - shade, shade - mesa.high[i]}));
  }
  out.both = static_cast<int>(errors.size());
  out.coverage_mismatch =
      out.either == 0 ? 0.0 : double(out.either - out.both) / double(out.either);
  if (errors.empty()) return out;
  double sum = 0;
  int within = 0;
  for (double e : errors) {
    sum += e;
    if (e <= 1.0) ++within;
  }
  out.mean = sum / errors.size();
  out.within_one = double(within) / errors.size();
  std::sort(errors.begin(), errors.end());
  out.max = errors.back();
  out.p99 = errors[std::min(errors.size() - 1, size_t(std::ceil(0.99 * errors.size())) - 1)];
  return out;
}

void report(const std::string& label, const Scene& s, const Comparison& c) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << std::left << std::setw(36) << label
       << std::right << " pose (" << std::setprecision(0) << s.pose.yaw << ","
       << s.pose.pitch << "," << s.pose.roll << ") D " << std::setprecision(1)
       << s.pose.distance << std::setprecision(3) << "  px " << std::setw(5) << c.either
       << "  cover mismatch " << 100 * c.coverage_mismatch << " %  shade err mean "
       << c.mean << " p99 " << c.p99 << " max " << c.max << "  within 1: "
       << 100 * c.within_one << " %";
  std::cout << line.str() << "\n";
  ::testing::Test::RecordProperty(label, line.str());
}

void expect_within_limits(const Comparison& c) {
  EXPECT_GT(c.both, 100);
  EXPECT_LE(c.coverage_mismatch, kMaxCoverageMismatch);
  EXPECT_LE(c.mean, kMaxMeanShadeError);
  EXPECT_GE(c.within_one, kMinWithinOneShade);
}

// Each polygon cut into a fan of triangles from its first corner.
MeshData triangulated(const MeshData& mesh) {
  MeshData out;
  out.source = mesh.source + " (triangulated)";
  out.positions = mesh.positions;
  for (const PolygonData& polygon : mesh.polygons) {
    for (size_t k = 1; k + 1 < polygon.corners.size(); ++k) {
      PolygonData triangle;
      triangle.corners = {polygon.corners[0], polygon.corners[k], polygon.corners[k + 1]};
      triangle.line = polygon.line;
      out.polygons.push_back(triangle);
    }
  }
  return out;
}

struct Mode13 {
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();
  Workspace work;

  const Frame& render(const Mesh& mesh, bool gouraud, const Scene& s) {
    SceneOptions options;
    options.shading = gouraud ? Shading::Gouraud : Shading::Flat;
    options.yaw = s.pose.yaw;
    options.pitch = s.pose.pitch;
    options.roll = s.pose.roll;
    options.distance = s.pose.distance;
    options.light_kind = LightKind::Sun;
    options.light = s.sun;
    options.ambient = s.ambient;
    options.ramp = 1;  // covered pixels are 16..31, the background 0
    render_frame(mesh, draw_params(options, 0), 0, *frame, *depth, work);
    return *frame;
  }
};

// Mesa's scene: screen_linear for the triangulated and envelope checks, not for the
// literal one (Mesa's own pipeline, GL_POLYGON as it is).
MesaScene mesa_scene(const MeshData& mesh, bool gouraud, const Scene& s, bool screen_linear) {
  MesaScene scene;
  scene.mesh = &mesh;
  scene.gouraud = gouraud;
  scene.yaw = s.pose.yaw;
  scene.pitch = s.pose.pitch;
  scene.roll = s.pose.roll;
  scene.distance = s.pose.distance;
  scene.sun = s.sun;
  scene.ambient = s.ambient;
  scene.screen_linear = screen_linear;
  return scene;
}

// The pose that puts the camera at the object-space point `eye`, looking at the object's
// origin (which the transform of docs/design.md always puts on the view axis), after turning the
// object by `roll`: distance |eye|, and yaw and pitch that carry eye (rolled) onto +z.
Pose camera_at(const Vec3d& eye, double roll) {
  Pose pose;
  pose.roll = roll;
  const Vec3d e = rotate(pose, eye);  // Rz(roll) only
  pose.distance = std::sqrt(dot(e, e));
  pose.yaw = std::atan2(-e[0], e[2]) / kRadiansPerDegree;  // x after the yaw: 0
  const double z = std::hypot(e[0], e[2]);                  // z after the yaw
  pose.pitch = std::atan2(e[1], z) / kRadiansPerDegree;     // y after the pitch: 0
  const Vec3d check = rotate(pose, eye);
  EXPECT_NEAR(check[0], 0, 1e-9);
  EXPECT_NEAR(check[1], 0, 1e-9);
  EXPECT_NEAR(check[2], pose.distance, 1e-9);
  return pose;
}

// How many polygons the near plane z = -0.05 cuts within the frame: > 0 when the scene's
// near-plane cut is in view (not only beside or behind the camera). The cut of a convex
// polygon is the segment between the two points where its edges cross the plane; it lies
// in the plane, so its projection is the segment between their projections, here clipped
// to the frame (Liang-Barsky).
int near_plane_cuts_in_view(const MeshData& mesh, const Pose& pose) {
  constexpr double kNear = -0.05;
  const double fy = 100.0 / std::tan(30.0 * kRadiansPerDegree), fx = 1.2 * fy;
  int cuts = 0;
  for (const PolygonData& polygon : mesh.polygons) {
    const size_t n = polygon.corners.size();
    std::vector<std::array<double, 2>> crossing;
    for (size_t k = 0; k < n; ++k) {
      Vec3d a = rotate(pose, mesh.positions[polygon.corners[k]]);
      Vec3d b = rotate(pose, mesh.positions[polygon.corners[(k + 1) % n]]);
      a[2] -= pose.distance;
      b[2] -= pose.distance;
      if ((a[2] <= kNear) == (b[2] <= kNear)) continue;
      const double t = (kNear - a[2]) / (b[2] - a[2]);
      crossing.push_back({160.0 + fx * (a[0] + t * (b[0] - a[0])) / -kNear,
                          100.0 - fy * (a[1] + t * (b[1] - a[1])) / -kNear});
    }
    if (crossing.size() != 2) continue;
    const double dx = crossing[1][0] - crossing[0][0], dy = crossing[1][1] - crossing[0][1];
    double enter = 0, leave = 1;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {crossing[0][0], kFrameWidth - crossing[0][0], crossing[0][1],
                         kFrameHeight - crossing[0][1]};
    for (int i = 0; i < 4 && enter <= leave; ++i) {
      if (p[i] == 0) {
        if (q[i] < 0) leave = -1;
      } else if (p[i] < 0) {
        enter = std::max(enter, q[i] / p[i]);
      } else {
        leave = std::min(leave, q[i] / p[i]);
      }
    }
    if (enter <= leave) ++cuts;
  }
  return cuts;
}

enum class Faces {
  Small,  // Gouraud compared literally
  Large,  // Gouraud compared triangulated and against the fan envelope; literal for the record
};

void compare_mesh(const std::string& name, const MeshData& data, Faces faces,
                  const std::vector<Scene>& near_scenes = {}) {
  const MeshData triangles = triangulated(data);
  const bool has_ngons = triangles.polygons.size() != data.polygons.size();
  const Mesh flat_mesh = prepare_mesh(data, {.vertex_normals = false});
  const Mesh gouraud_mesh = prepare_mesh(data, {.vertex_normals = true});
  const Mesh gouraud_triangles = prepare_mesh(triangles, {.vertex_normals = true});
  Mode13 mode13;

  auto flat = [&](const std::string& label, const Scene& s) {
    SCOPED_TRACE(label);
    const Comparison c = compare(mode13.render(flat_mesh, false, s),
                                 reference_of(render_with_mesa(mesa_scene(data, false, s, false))));
    report(label, s, c);
    expect_within_limits(c);
  };
  auto literal_gouraud = [&](const std::string& label, const Scene& s, bool asserted) {
    const std::string shown = label + (asserted ? "" : " (info)");
    SCOPED_TRACE(shown);
    const Comparison c = compare(mode13.render(gouraud_mesh, true, s),
                                 reference_of(render_with_mesa(mesa_scene(data, true, s, false))));
    report(shown, s, c);
    if (asserted) expect_within_limits(c);
  };

  for (int index = 0; index < static_cast<int>(std::size(kScenes)); ++index) {
    const Scene& s = kScenes[index];
    const std::string tag = " #" + std::to_string(index);
    flat(name + " flat" + tag, s);
    if (faces == Faces::Small || has_ngons)
      literal_gouraud(name + " gouraud, GL_POLYGON" + tag, s, faces == Faces::Small);
    if (faces == Faces::Small) continue;
    {
      const std::string label = name + " gouraud, triangulated" + tag;
      SCOPED_TRACE(label);
      const Comparison c =
          compare(mode13.render(gouraud_triangles, true, s),
                  reference_of(render_with_mesa(mesa_scene(triangles, true, s, true))));
      report(label, s, c);
      expect_within_limits(c);
    }
    {
      const std::string label = name + " gouraud, fan envelope" + tag;
      SCOPED_TRACE(label);
      const Comparison c = compare(mode13.render(gouraud_mesh, true, s),
                                   envelope(mesa_scene(data, true, s, true)));
      report(label, s, c);
      expect_within_limits(c);
    }
  }
  for (int index = 0; index < static_cast<int>(near_scenes.size()); ++index) {
    const Scene& s = near_scenes[index];
    const std::string tag = " near #" + std::to_string(index);
    // The near plane must cut the mesh in view, or the scene tests nothing new.
    const int cuts = near_plane_cuts_in_view(data, s.pose);
    std::cout << name << tag << ": " << cuts << " polygons cut by the near plane in view\n";
    EXPECT_GT(cuts, 0) << name << tag;
    flat(name + " flat" + tag, s);
    literal_gouraud(name + " gouraud, GL_POLYGON" + tag, s, false);
  }
}

// A mesh of many ramps against Mesa, the ramp riding in Mesa's blue channel: wherever both
// draw, each pixel's ramp is its polygon's, and the shades are within the limits as for one
// ramp. Pixels may differ in ramp only on the edges between polygons, where the two
// renderers' rounding may give the pixel to either neighbour.
TEST(AccuracyAgainstMesa, EachPixelInItsPolygonsRamp) {
  for (const char* shape : {"sphere", "torus", "cube"}) {
    MeshData data = builtin_shape(shape);
    for (size_t k = 0; k < data.polygons.size(); ++k)
      data.polygons[k].ramp = k % 4 == 0 ? kObjectRamp : static_cast<uint8_t>(1 + (k * 7) % 15);
    for (const bool gouraud : {false, true}) {
      const Mesh mesh = prepare_mesh(data, {.vertex_normals = gouraud});
      Mode13 mode13;
      for (int index = 0; index < static_cast<int>(std::size(kScenes)); ++index) {
        const Scene& s = kScenes[index];
        const std::string label = std::string(shape) + (gouraud ? " gouraud" : " flat") + " in ramps #" +
                                  std::to_string(index);
        SCOPED_TRACE(label);
        MesaScene scene = mesa_scene(data, gouraud, s, false);
        scene.ramps = true;
        const MesaFrame mesa = render_with_mesa(scene);
        const Frame& frame = mode13.render(mesh, gouraud, s);
        int both = 0, other_ramp = 0;
        for (int i = 0; i < kFramePixels; ++i) {
          if (frame.pixels[i] < kShadesPerRamp || !mesa.covered[i]) continue;
          ++both;
          other_ramp += frame.pixels[i] / kShadesPerRamp != mesa.ramp[i];
        }
        const Comparison c = compare(frame, reference_of(mesa));
        report(label, s, c);
        std::cout << label << ": " << other_ramp << " of " << both << " pixels in another ramp\n";
        if (std::string(shape) == "cube" && gouraud) continue;  // large quads: the fan envelope's case
        expect_within_limits(c);
        EXPECT_LE(other_ramp, both / 50) << other_ramp << " of " << both << " pixels in another ramp";
      }
    }
  }
}

// The first thing to go wrong when the winding convention is turned round: at pose 0 the
// camera sees the cube's near +z face, shade round(15 n.l) = 14 under the sun (0.3, 0.2, 1),
// never its far -z face nor its side faces from inside (shade 0 for both probes).
TEST(AccuracyAgainstMesa, CubeShowsItsNearFace) {
  const Mesh mesh = prepare_mesh(builtin_shape("cube"), {.vertex_normals = false});
  Mode13 mode13;
  const Frame& frame = mode13.render(mesh, false, {{0, 0, 0, 3}, {0.3, 0.2, 1}, 0});
  EXPECT_EQ(frame.at(160, 100), palette_index(1, 14))
      << "the centre should show the near +z face; shade " << (frame.at(160, 100) & 15)
      << " suggests that front faces are culled and back faces drawn";
  EXPECT_EQ(frame.at(115, 100), palette_index(1, 14))
      << "near the left edge: shade " << (frame.at(115, 100) & 15)
      << " suggests the -x face seen from inside";
}

MeshData fitted_obj(const std::string& file) {
  Warnings warnings;
  MeshData data = load_obj(std::string(MODE13_SOURCE_DIR) + "/tests/data/" + file, warnings);
  EXPECT_TRUE(warnings.empty()) << file << ": " << (warnings.empty() ? "" : warnings[0]);
  fit_unit(data);
  return data;
}

// Near-plane scenes put the camera 0.02 off the surface (less than the near distance 0.05),
// looking at the mesh's centre at a grazing angle, so that the near plane cuts the surface
// in view. A closed convex mesh has no such view: the camera would look through its near
// face, clipped away, at its inside, culled.
TEST(AccuracyAgainstMesa, Torus) {
  // Above the top of the tube (z = 0.4 at radius 1), twice, and under its inner slope.
  const MeshData torus = builtin_shape("torus");
  compare_mesh("torus", torus, Faces::Small,
               {{camera_at({1.0, 0.0, 0.42}, 0), {-1, 1, 1}, 3},
                {camera_at({0.9, 0.5, 0.42}, 30), {0.3, -0.5, 1}, 0},
                {camera_at({0.0, -0.8, -0.37}, -50), {1, 0.2, 0.4}, 2}});
}
TEST(AccuracyAgainstMesa, Sphere) {
  compare_mesh("sphere", builtin_shape("sphere"), Faces::Small);
}
TEST(AccuracyAgainstMesa, GoldbergPentagonsAndHexagons) {
  compare_mesh("goldberg", fitted_obj("goldberg.obj"), Faces::Small);
}
TEST(AccuracyAgainstMesa, NonConvexTrefoilKnot) {
  // 0.02 (fitted units) off the tube at t = 0.3 (above it), 1.9 (outside) and 4.0 (below),
  // computed with tools/make_test_meshes.py's curve.
  const MeshData knot = fitted_obj("trefoil_knot.obj");
  compare_mesh("trefoil_knot", knot, Faces::Small,
               {{camera_at({0.4294, -0.0389, -0.0794}, 0), {-1, 1, 1}, 3},
                {camera_at({-0.1562, 0.5726, 0.1136}, 75), {0.3, -0.5, 1}, 0},
                {camera_at({0.3442, -0.0342, 0.0191}, -40), {1, 0.2, 0.4}, 2}});
}
TEST(AccuracyAgainstMesa, Cube) { compare_mesh("cube", builtin_shape("cube"), Faces::Large); }
TEST(AccuracyAgainstMesa, NonConvexLPrism) {
  // In the notch, above its floor, off the floor's centre towards its first corner.
  compare_mesh("l_prism", fitted_obj("l_prism.obj"), Faces::Large,
               {{camera_at({0.4667, 0.0200, -0.1333}, 75), {0.3, -0.5, 1}, 0}});
}
TEST(AccuracyAgainstMesa, Dodecahedron) {
  compare_mesh("dodecahedron", fitted_obj("dodecahedron.obj"), Faces::Large);
}
TEST(AccuracyAgainstMesa, HexagonalPrism) {
  compare_mesh("hex_prism", fitted_obj("hex_prism.obj"), Faces::Large);
}

}  // namespace
}  // namespace mode13
