// The front end: projection against docs/design.md's formulas, culling, the shade formula and
// its clamps, near-plane and guard-band clipping against ray casting, and the depth test
// being unnecessary for closed convex meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/raster.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"
#include "kernel_sets.hpp"

using namespace mode13;

namespace {

const double kFy = 100.0 / std::tan(3.14159265358979323846 / 6);
const double kFx = 1.2 * kFy;

struct Target {
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();
  Workspace work;
  DrawStats draw(const Mesh& mesh, const DrawParams& p) { return render_frame(mesh, p, 0, *frame, *depth, work); }
};

// A one-polygon mesh with the given corners (units), face normal from the first three.
Mesh polygon_mesh(const std::vector<Vec3d>& corners) {
  MeshData data;
  data.source = "test";
  data.positions = corners;
  PolygonData p;
  for (uint32_t i = 0; i < corners.size(); ++i) p.corners.push_back(i);
  data.polygons.push_back(p);
  return prepare_mesh(data);
}

Vec3Q12 unit(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  return {Q12::from_raw(static_cast<int32_t>(std::lround(x / n * kQ12One))),
          Q12::from_raw(static_cast<int32_t>(std::lround(y / n * kQ12One))),
          Q12::from_raw(static_cast<int32_t>(std::lround(z / n * kQ12One)))};
}

DrawParams facing(double distance, int ambient = 3) {
  DrawParams p;
  p.distance = pos_from_units(distance);
  p.shading = Shading::Flat;
  p.light.kind = LightKind::Sun;
  p.light.direction = unit(0, 0, 1);
  p.ambient = ambient;
  p.ramp = 1;
  return p;
}

int covered(const Frame& f) {
  int n = 0;
  for (uint8_t p : f.pixels) n += p != 0;
  return n;
}

}  // namespace

TEST(Pipeline, ProjectionIsDesignsFormula) {
  // A square of half-size h facing the camera at distance d covers the pixels whose centres
  // lie inside x_s = 160 +- f_x h / d, y_s = 100 -+ f_y h / d.
  for (double h : {0.5, 0.37, 0.81}) {
    for (double d : {2.0, 3.0, 7.3}) {
      const Mesh mesh = polygon_mesh({{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}});
      Target t;
      const DrawStats s = t.draw(mesh, facing(d));
      EXPECT_EQ(s.drawn, 1);
      const double x0 = 160 - kFx * h / d, x1 = 160 + kFx * h / d;
      const double y0 = 100 - kFy * h / d, y1 = 100 + kFy * h / d;
      for (int j = 0; j < kFrameHeight; ++j)
        for (int i = 0; i < kFrameWidth; ++i) {
          const double cx = i + 0.5, cy = j + 0.5;
          // within a sub-pixel of an edge the rounding of the corners may decide either way
          const double margin = std::min({std::abs(cx - x0), std::abs(cx - x1), std::abs(cy - y0), std::abs(cy - y1)});
          if (margin < 1.0 / kSubpixelOne) continue;
          const bool inside = cx >= x0 && cx < x1 && cy >= y0 && cy < y1;
          ASSERT_EQ(t.frame->at(i, j) != 0, inside) << "h " << h << " d " << d << " pixel " << i << "," << j;
        }
    }
  }
}

TEST(Pipeline, BackFacesAreCulled) {
  const Mesh front = polygon_mesh({{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}});
  const Mesh back = polygon_mesh({{-0.5, 0.5, 0}, {0.5, 0.5, 0}, {0.5, -0.5, 0}, {-0.5, -0.5, 0}});
  Target t;
  DrawStats s = t.draw(back, facing(3));
  EXPECT_EQ(s.drawn, 0);
  EXPECT_EQ(s.culled, 1);
  EXPECT_EQ(covered(*t.frame), 0);
  DrawParams turned = facing(3);
  turned.yaw = angle_from_degrees(180);  // the front face now looks away
  s = t.draw(front, turned);
  EXPECT_EQ(s.culled, 1);
  turned.yaw = angle_from_degrees(89);  // nearly edge-on, still towards the camera... at x > 0
  s = t.draw(front, turned);
  EXPECT_EQ(s.drawn + s.culled, 1);
  s = t.draw(back, turned);  // and the reversed polygon is culled in the very same pose
  EXPECT_EQ(s.drawn, 0);
}

TEST(Pipeline, ShadeIsAmbientPlusFifteenCosineRoundedAndClamped) {
  const Mesh square = polygon_mesh({{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}});
  int checked = 0;
  for (int ambient : {0, 3, 7, 15}) {
    for (double degrees = 0; degrees <= 180; degrees += 2.5) {
      const double c = std::cos(degrees * 3.14159265358979323846 / 180);
      const double exact = ambient + 15 * std::max(0.0, c);
      if (std::abs(exact - std::floor(exact) - 0.5) < 0.01) continue;  // a tie: either way
      const int expected = std::min(15, static_cast<int>(std::floor(exact + 0.5)));
      for (Shading shading : {Shading::Flat, Shading::Gouraud}) {
        DrawParams p = facing(3, ambient);
        p.shading = shading;
        const double r = degrees * 3.14159265358979323846 / 180;
        p.light.direction = unit(std::sin(r), 0, std::cos(r));
        Target t;
        t.draw(square, p);
        ASSERT_EQ(t.frame->at(160, 100), palette_index(1, expected))
            << "ambient " << ambient << " angle " << degrees << (shading == Shading::Flat ? " flat" : " gouraud");
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(Pipeline, APointLightUsesTheDirectionToTheObject) {
  const Mesh square = polygon_mesh({{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}});
  DrawParams p = facing(3, 0);
  p.light.kind = LightKind::Point;
  p.quality.light_mode = LightMode::PerObject;  // the seed's rule (the default, Auto, takes a
                                                // light this near per position)
  // From the object's centre (0, 0, -3) the light at (3, 0, -3 + 3) is 45 degrees off:
  // 15 cos 45 = 10.6 -> 11.
  p.light.position = {3 * kPosOne, 0, 0};
  Target t;
  t.draw(square, p);
  EXPECT_EQ(t.frame->at(160, 100), palette_index(1, 11));
  p.light.position = {0, 0, -6 * kPosOne};  // behind the square: ambient only
  t.draw(square, p);
  EXPECT_EQ(t.frame->at(160, 100), palette_index(1, 0));
}

namespace {
// Ray casting for a polygon in view space that lies in the plane y = plane_y (or z =
// plane_z): which pixel centres see it in front of the near plane.
template <typename Inside>
std::vector<bool> ray_cast_plane(double plane_y, Inside inside) {
  std::vector<bool> seen(kFramePixels);
  for (int j = 0; j < kFrameHeight; ++j)
    for (int i = 0; i < kFrameWidth; ++i) {
      const double dx = (i + 0.5 - 160) / kFx, dy = -(j + 0.5 - 100) / kFy, dz = -1;
      if (dy * plane_y <= 0) continue;
      const double t = plane_y / dy;
      seen[j * kFrameWidth + i] = t * -dz >= 0.05 && inside(t * dx, t * dz);
    }
  return seen;
}
}  // namespace

TEST(Pipeline, PolygonsCrossingTheNearPlaneAreClippedIn3D) {
  // A floor under the camera running from behind it (z = 5) far ahead (z = -20).
  const Mesh floor = polygon_mesh({{-3, -0.5, 5}, {3, -0.5, 5}, {3, -0.5, -20}, {-3, -0.5, -20}});
  for (double yaw : {0.0, 17.0, -31.0}) {
    DrawParams p = facing(0);
    p.yaw = angle_from_degrees(yaw);
    Target t;
    const DrawStats s = t.draw(floor, p);
    ASSERT_EQ(s.drawn, 1);
    const double r = yaw * 3.14159265358979323846 / 180, c = std::cos(r), sn = std::sin(r);
    // The view-space point (x, z) is the object-space point turned back by the yaw.
    const auto seen = ray_cast_plane(-0.5, [&](double x, double z) {
      const double ox = c * x - sn * z, oz = sn * x + c * z;
      return ox >= -3 && ox <= 3 && oz >= -20 && oz <= 5;
    });
    int both = 0, differ = 0;
    for (int k = 0; k < kFramePixels; ++k) {
      const bool drawn = t.frame->pixels[k] != 0;
      both += drawn && seen[k];
      differ += drawn != seen[k];
    }
    EXPECT_GT(both, 10000) << yaw;
    EXPECT_LE(differ, both / 200) << yaw;  // only along the far edges' sub-pixel rounding
  }
}

TEST(Pipeline, HugePolygonsAreClippedToTheGuardBand) {
  // A wall 0.1 in front of the camera, 100 units wide: its corners would project hundreds of
  // thousands of pixels away. It must cover the whole frame, and half a wall half the frame.
  const Mesh wall = polygon_mesh({{-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}});
  Target t;
  DrawStats s = t.draw(wall, facing(0.1));
  EXPECT_EQ(s.drawn, 1);
  EXPECT_EQ(covered(*t.frame), kFramePixels);
  const Mesh half = polygon_mesh({{-50, -50, 0}, {0, -50, 0}, {0, 50, 0}, {-50, 50, 0}});
  s = t.draw(half, facing(0.1));
  EXPECT_EQ(s.drawn, 1);
  for (int j = 0; j < kFrameHeight; j += 7)
    for (int i = 0; i < kFrameWidth; ++i) ASSERT_EQ(t.frame->at(i, j) != 0, i < 160) << i << "," << j;
}

TEST(Pipeline, PolygonsWhollyBehindTheCameraAreDroppedWhole) {
  const Mesh square = polygon_mesh({{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}});
  Target t;
  const DrawStats s = t.draw(square, facing(-1));
  EXPECT_EQ(s.clipped_away, 1);
  EXPECT_EQ(covered(*t.frame), 0);
}

TEST(Pipeline, ClosedConvexMeshesNeedNoDepthTest) {
  for (const char* name : {"cube", "sphere"}) {
    const MeshData data = builtin_shape(name);
    for (bool gouraud : {false, true}) {
      const Mesh mesh = prepare_mesh(data, {.vertex_normals = gouraud});
      ASSERT_TRUE(mesh.closed_convex) << name;
      for (int pose = 0; pose < 40; ++pose) {
        DrawParams p = facing(2 + pose * 0.2);
        p.shading = gouraud ? Shading::Gouraud : Shading::Flat;
        p.yaw = angle_from_degrees(pose * 37.1);
        p.pitch = angle_from_degrees(pose * 23.3 - 40);
        p.roll = angle_from_degrees(pose * 11.9);
        p.light.direction = unit(-1, 1, 1);
        Target with, without;
        p.depth_test = DepthTest::On;
        with.draw(mesh, p);
        p.depth_test = DepthTest::Off;
        without.draw(mesh, p);
        ASSERT_EQ(with.frame->pixels, without.frame->pixels) << name << " pose " << pose;
        ASSERT_GT(covered(*with.frame), 400);
      }
    }
  }
  EXPECT_FALSE(prepare_mesh(builtin_shape("torus")).closed_convex);
}

TEST(Pipeline, EveryPolygonIsCountedOnce) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  DrawParams p = facing(3);
  p.shading = Shading::Gouraud;
  p.yaw = angle_from_degrees(30);
  p.pitch = angle_from_degrees(20);
  Target t;
  const DrawStats s = t.draw(torus, p);
  EXPECT_EQ(s.drawn + s.culled + s.clipped_away, 512);
  EXPECT_GT(s.drawn, 150);
  EXPECT_GT(s.culled, 150);
}

// Whole frames through every kernel set (src/core/kernels): the standard torus, a sphere and
// a cube turning through many poses, flat and Gouraud, with and without dither, lit by the
// sun and by a near point light (per position: the AVX-512 set's shades).
TEST(Pipeline, EveryKernelSetDrawsTheSameFrames) {
  for (const char* shape : {"torus", "sphere", "cube"}) {
    const Mesh mesh = prepare_mesh(builtin_shape(shape));
    for (int i = 0; i < 48; ++i) {
      DrawParams p = facing(2.5 + (i % 5) * 0.5);
      p.shading = i % 2 == 0 ? Shading::Gouraud : Shading::Flat;
      p.quality.dither = i % 3 == 0;
      p.yaw = angle_from_degrees(7.5 * i);
      p.pitch = angle_from_degrees(11.0 * i);
      p.roll = angle_from_degrees(3.0 * i);
      if (i % 4 == 1) {
        p.light.kind = LightKind::Point;
        p.light.position = Vec3Pos{pos_from_units(1.5), pos_from_units(1.5), pos_from_units(-1)};
      }
      Target widest;
      widest.draw(mesh, p);
      ASSERT_GT(covered(*widest.frame), 1000) << shape << " pose " << i;
      for (const kernels::KernelSet set : test::available_kernel_sets()) {
        const test::WithKernelSet with(set);
        Target target;
        target.draw(mesh, p);
        ASSERT_TRUE(target.frame->pixels == widest.frame->pixels) << kernels::name(set) << ", " << shape << " pose " << i;
      }
    }
  }
}

// On meshes, the fan rule (the small-polygon path, the default) and the seed's edge-and-span
// rule (every polygon by the edge walker) draw the same pixels, their shades on small quads
// within a level but for a few pixels in a thousand: the two paths round the depth keys differently, so
// where two surfaces of the torus meet within that rounding the other one may win.
TEST(Pipeline, TheFanRuleDrawsTheSamePixelsAsEdgeAndSpan) {
  for (const char* shape : {"torus", "sphere", "cube"}) {
    const Mesh mesh = prepare_mesh(builtin_shape(shape));
    for (int i = 0; i < 24; ++i) {
      DrawParams p = facing(1.8 + (i % 5) * 0.8);
      p.shading = i % 4 == 3 ? Shading::Flat : Shading::Gouraud;
      p.yaw = angle_from_degrees(13.5 * i);
      p.pitch = angle_from_degrees(7.0 * i);
      Target fan, edge_span;
      fan.draw(mesh, p);
      p.quality.gouraud_rule = GouraudRule::EdgeAndSpan;
      edge_span.draw(mesh, p);
      int differ = 0, far = 0, drawn = 0;
      for (int k = 0; k < kFramePixels; ++k) {
        ASSERT_EQ(fan.frame->pixels[k] != 0, edge_span.frame->pixels[k] != 0) << shape << " pose " << i;
        drawn += fan.frame->pixels[k] != 0;
        far += std::abs(fan.frame->pixels[k] - edge_span.frame->pixels[k]) > 1;
        differ += fan.frame->pixels[k] != edge_span.frame->pixels[k];
      }
      // (The cube's faces are single large quads whose corner shades are far from a plane:
      // there the two rules differ by more than a level, as docs/design.md allows.)
      if (std::string(shape) != "cube") {
        EXPECT_LE(far * 1000, drawn * 3) << shape << " pose " << i;
      }
      if (p.shading == Shading::Flat) {
        EXPECT_EQ(differ, 0) << shape << " pose " << i;
      }
    }
  }
}
