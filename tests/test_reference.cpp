// tests/test_reference.cpp — the yardstick measured: the double-precision reference
// (reference.hpp) against Mesa's fixed-function output through OSMesa (mesa_reference.hpp).
// Both are floating point and both decide coverage at pixel centres, so the limits are
// tight: Mesa snaps corners to its sub-pixel grid and interpolates in float, nothing more.
//   flat      the mesh as it is.
//   Gouraud   the mesh cut into triangles, Mesa made screen-linear (MesaScene::screen_linear):
//             on a triangle every interpolation rule is the same plane, so docs/design.md's
//             edges-and-spans and GL's must agree.
// Printed figures: coverage mismatch and shade error mean / p99 / max over pixels both cover.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "mesa_reference.hpp"
#include "mode13/error_metrics.hpp"
#include "mode13/reference.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {
namespace {

struct Pose {
  double yaw, pitch, roll, distance;
  Vec3d sun;
  int ambient;
};

const Pose kPoses[] = {
    {30, 20, 10, 3, {-1, 1, 1}, 3},
    {200, -35, 75, 3, {0.3, -0.5, 1}, 0},
    {-110, 60, -40, 2.2, {1, 0.2, 0.4}, 2},
};

MeshData triangulated(const MeshData& mesh) {
  MeshData out = mesh;
  out.polygons.clear();
  for (const PolygonData& p : mesh.polygons)
    for (size_t k = 1; k + 1 < p.corners.size(); ++k) {
      PolygonData t;
      t.corners = {p.corners[0], p.corners[k], p.corners[k + 1]};
      out.polygons.push_back(t);
    }
  return out;
}

FrameError against_mesa(const MeshData& mesh, bool gouraud, const Pose& pose) {
  ReferenceScene r;
  r.mesh = &mesh;
  r.shading = gouraud ? Shading::Gouraud : Shading::Flat;
  r.yaw = pose.yaw;
  r.pitch = pose.pitch;
  r.roll = pose.roll;
  r.distance = pose.distance;
  r.light = pose.sun;
  r.ambient = pose.ambient;
  const ReferenceFrame ours = render_reference(r);

  MesaScene m;
  m.mesh = &mesh;
  m.gouraud = gouraud;
  m.yaw = pose.yaw;
  m.pitch = pose.pitch;
  m.roll = pose.roll;
  m.distance = pose.distance;
  m.sun = pose.sun;
  m.ambient = pose.ambient;
  m.screen_linear = gouraud;
  const MesaFrame mesa = render_with_mesa(m);
  ShadeImage theirs{std::vector<double>(mesa.shade.begin(), mesa.shade.end()), mesa.covered, {}};
  return compare_images(ours.image, theirs);
}

void check(const std::string& name, const MeshData& mesh) {
  for (const bool gouraud : {false, true}) {
    const MeshData drawn = gouraud ? triangulated(mesh) : mesh;
    for (const Pose& pose : kPoses) {
      const FrameError e = against_mesa(drawn, gouraud, pose);
      std::cout << name << (gouraud ? " gouraud (triangles)" : " flat") << " pose (" << pose.yaw
                << "," << pose.pitch << "," << pose.roll << "): px " << e.covered_either
                << ", coverage mismatch " << e.coverage_mismatch_percent << " %, shade mean "
                << e.shade.mean << " p99 " << e.shade.p99 << " max " << e.shade.max << "\n";
      SCOPED_TRACE(name + (gouraud ? " gouraud" : " flat"));
      EXPECT_GT(e.covered_both, 5000);
      EXPECT_LE(e.coverage_mismatch_percent, 0.05);
      EXPECT_LE(e.shade.mean, 0.001);
      EXPECT_LE(e.shade.p99, 1e-4);
    }
  }
}

TEST(ReferenceAgainstMesa, Torus) { check("torus", make_torus()); }
TEST(ReferenceAgainstMesa, Sphere) { check("sphere", make_sphere()); }

// The reference's own geometry: a vertex straight ahead lands on the screen centre, and
// one on the near plane's far side is flagged as not in front.
TEST(Reference, ProjectsTheDesignCamera) {
  MeshData mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 2.99}};
  mesh.polygons.push_back({{0, 1, 2}, 0});
  ReferenceScene r;
  r.mesh = &mesh;
  const ReferenceFrame f = render_reference(r);
  EXPECT_DOUBLE_EQ(f.screen[0][0], 160);
  EXPECT_DOUBLE_EQ(f.screen[0][1], 100);
  EXPECT_NEAR(f.screen[1][0], 160 + 1.2 * 100 / std::tan(3.14159265358979323846 / 6) / 3, 1e-9);
  EXPECT_FALSE(f.in_front[2]);
}

}  // namespace
}  // namespace mode13
