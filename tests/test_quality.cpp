// tests/test_quality.cpp — the error metrics on frames with known answers, and each quality
// knob (quality.hpp) moving the error against the reference the way it should.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "mode13/error_metrics.hpp"
#include "mode13/measure.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {
namespace {

ShadeImage blank() {
  return {std::vector<double>(kFramePixels, 0.0), std::vector<uint8_t>(kFramePixels, 0), {}};
}

// A w x h block at (x0, y0) covered with `shade`.
void cover(ShadeImage& image, int x0, int y0, int w, int h, double shade) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      image.covered[y * kFrameWidth + x] = 1;
      image.shade[y * kFrameWidth + x] = shade;
    }
}

TEST(ErrorMetrics, IdenticalImagesHaveNoError) {
  ShadeImage a = blank();
  cover(a, 10, 10, 40, 30, 7.25);
  const FrameError e = compare_images(a, a);
  EXPECT_EQ(e.coverage_mismatch_percent, 0);
  EXPECT_EQ(e.covered_both, 1200);
  EXPECT_EQ(e.shade.mean, 0);
  EXPECT_EQ(e.shade.max, 0);
  EXPECT_EQ(e.box.count, 37 * 27);
  EXPECT_EQ(e.box.max, 0);
}

TEST(ErrorMetrics, ConstantOffsetIsTheErrorEverywhere) {
  ShadeImage a = blank(), b = blank();
  cover(a, 0, 0, 20, 20, 5.5);
  cover(b, 0, 0, 20, 20, 5.0);
  const FrameError e = compare_images(a, b);
  EXPECT_DOUBLE_EQ(e.shade.mean, 0.5);
  EXPECT_DOUBLE_EQ(e.shade.p99, 0.5);
  EXPECT_DOUBLE_EQ(e.shade.max, 0.5);
  EXPECT_NEAR(e.box.mean, 0.5, 1e-12);
  EXPECT_NEAR(e.box.max, 0.5, 1e-12);
}

// 100 pixels each covered by one, 100 by the other, 80 by both: 40 of 120 differ.
TEST(ErrorMetrics, CoverageMismatchIsAShareOfThePixelsEitherCovers) {
  ShadeImage a = blank(), b = blank();
  cover(a, 0, 0, 10, 10, 3);
  cover(b, 0, 2, 10, 10, 3);
  const FrameError e = compare_images(a, b);
  EXPECT_EQ(e.covered_either, 120);
  EXPECT_EQ(e.covered_both, 80);
  EXPECT_NEAR(e.coverage_mismatch_percent, 100.0 / 3, 1e-9);
}

// Errors 0, 0.01, ..., 0.99 on 100 pixels: mean 0.495, p99 the 99th smallest (0.98).
TEST(ErrorMetrics, PercentileAndMaximum) {
  ShadeImage a = blank(), b = blank();
  cover(a, 0, 0, 100, 1, 0);
  cover(b, 0, 0, 100, 1, 0);
  for (int x = 0; x < 100; ++x) a.shade[x] = x / 100.0;
  const FrameError e = compare_images(a, b);
  EXPECT_NEAR(e.shade.mean, 0.495, 1e-12);
  EXPECT_NEAR(e.shade.p99, 0.98, 1e-12);
  EXPECT_NEAR(e.shade.max, 0.99, 1e-12);
  EXPECT_EQ(e.box.count, 0);  // no 4x4 window inside a one-pixel row
}

// A checkerboard one shade above and below the reference: every pixel is one shade off,
// every 4x4 window exactly right (the point of dithering).
TEST(ErrorMetrics, BoxFilterAveragesACheckerboardAway) {
  ShadeImage a = blank(), b = blank();
  cover(a, 8, 8, 16, 16, 0);
  cover(b, 8, 8, 16, 16, 6);
  for (int y = 8; y < 24; ++y)
    for (int x = 8; x < 24; ++x) a.shade[y * kFrameWidth + x] = (x + y) % 2 ? 7 : 5;
  const FrameError e = compare_images(a, b);
  EXPECT_DOUBLE_EQ(e.shade.mean, 1);
  EXPECT_EQ(e.box.count, 13 * 13);
  EXPECT_NEAR(e.box.max, 0, 1e-12);
}

TEST(ErrorMetrics, EngineFramesAsShades) {
  Frame frame;
  frame.clear(0);
  frame.pixels[5] = palette_index(1, 9);
  frame.pixels[6] = palette_index(3, 0);
  const ShadeImage s = shade_image(frame);
  EXPECT_EQ(s.covered[4], 0);
  EXPECT_EQ(s.covered[5], 1);
  EXPECT_EQ(s.shade[5], 9);
  EXPECT_EQ(s.covered[6], 1);
  EXPECT_EQ(s.shade[6], 0);
}

TEST(ErrorMetrics, Angles) {
  EXPECT_NEAR(angle_degrees({1, 0, 0}, {0, 2, 0}), 90, 1e-12);
  EXPECT_NEAR(angle_degrees({1, 0, 0}, {-1, 0, 0}), 180, 1e-12);
  EXPECT_NEAR(angle_degrees({1, 0, 0}, {1, 1e-7, 0}), 1e-7 * 180 / M_PI, 1e-15);
}

// ---------------------------------------------------------------------------------------
// The knobs, on a test set of the bench's scenes (4 poses each).

struct Knobs : ::testing::Test {
  static std::vector<std::unique_ptr<Yardstick>>& set() {
    static std::vector<std::unique_ptr<Yardstick>> yards = [] {
      std::vector<std::unique_ptr<Yardstick>> out;
      for (MeasureScene& s : standard_scenes(std::string(MODE13_SOURCE_DIR) + "/assets", 4))
        if (s.name != "heavy_torus") out.push_back(std::make_unique<Yardstick>(std::move(s)));
      return out;
    }();
    return yards;
  }
  static Yardstick& scene(const std::string& name) {
    for (auto& y : set())
      if (y->scene().name == name) return *y;
    throw std::runtime_error("no scene " + name);
  }
  // The mean over the test set of one measure.
  template <typename F>
  static double over_set(const Setting& setting, F measure) {
    double sum = 0;
    for (auto& y : set()) sum += measure(y->measure(setting));
    return sum / set().size();
  }
  static Setting with(auto change, int pos_bits = kPosBits) {
    Setting s;
    change(s.quality);
    s.pos_bits = pos_bits;
    return s;
  }
};

TEST_F(Knobs, DefaultsAreTheEngineFormats) {
  const Quality q;
  EXPECT_EQ(q.subpixel_bits, kSubpixelBits);
  EXPECT_EQ(q.shade_bits, kShadeBits);
  EXPECT_EQ(q.sine_bits, kSineTableBits);
  EXPECT_EQ(q.light_mode, LightMode::Auto);
  EXPECT_EQ(q.normal_mode, NormalMode::LightInObjectSpace);
  EXPECT_FALSE(q.dither);
  EXPECT_EQ(Mesh{}.pos_bits, kPosBits);
  EXPECT_EQ(near_plane_z(kPosBits), kNearZ);
}

// Fewer sub-pixel bits move the corners further: coverage error and position error never
// fall. (From 6 bits up the corners are within 1/64 px and what is left is ties at pixel
// centres: a hundredth of a percent is allowed there.)
TEST_F(Knobs, FewerSubpixelBitsNeverLowerCoverageError) {
  double previous_cover = 1e9, previous_position = 1e9;
  for (int bits : {2, 3, 4, 6, 8}) {
    const Setting s = with([bits](Quality& q) { q.subpixel_bits = bits; });
    const double cover = over_set(s, [](const SettingError& e) { return e.coverage_percent; });
    const double position = over_set(s, [](const SettingError& e) { return e.position_mean_px; });
    SCOPED_TRACE(bits);
    EXPECT_LE(cover, previous_cover + (bits > 6 ? 0.01 : 0.0));
    EXPECT_LT(position, previous_position);
    previous_cover = cover;
    previous_position = position;
  }
}

TEST_F(Knobs, FewerShadeBitsRaiseGouraudError) {
  Yardstick& torus = scene("torus");
  double previous = -1;
  for (int bits : {16, 12, 8, 4}) {
    const double e = torus.measure(with([bits](Quality& q) { q.shade_bits = bits; })).shade.mean;
    EXPECT_GE(e, previous - 1e-4) << bits;
    previous = e;
  }
  const double e4 = torus.measure(with([](Quality& q) { q.shade_bits = 4; })).shade.mean;
  const double e16 = torus.measure(with([](Quality&) {})).shade.mean;
  EXPECT_GT(e4, e16 + 0.05);
}

TEST_F(Knobs, CoarserSineTableRaisesGeometryError) {
  double previous_normal = -1, previous_position = -1;
  for (int bits : {12, 8, 6, 4}) {
    const Setting s = with([bits](Quality& q) { q.sine_bits = bits; });
    const double normal = over_set(s, [](const SettingError& e) { return e.normal_mean_deg; });
    const double position = over_set(s, [](const SettingError& e) { return e.position_mean_px; });
    SCOPED_TRACE(bits);
    // At 8+ bits the table's own error is below the Q12 rounding: equal within noise.
    EXPECT_GE(normal, previous_normal - 0.002);
    EXPECT_GE(position, previous_position - 0.002);
    previous_normal = normal;
    previous_position = position;
  }
  EXPECT_GT(previous_normal, 0.1);  // 16 entries a turn: far off
}

TEST_F(Knobs, FewerPositionBitsRaisePositionError) {
  double previous = -1;
  for (int bits : {16, 12, 10, 8}) {
    const double e = over_set(with([](Quality&) {}, bits),
                              [](const SettingError& s) { return s.position_mean_px; });
    EXPECT_GT(e, previous) << bits;
    previous = e;
  }
}

// A point light taken closer to where it shines gets closer to the reference; a sun does
// not care. The default (LightMode::Auto) takes these near lights per vertex.
TEST_F(Knobs, PointLightPerVertexBeatsPerPolygonBeatsPerObject) {
  for (const char* name : {"sphere", "l_prism"}) {
    Yardstick& y = scene(name);
    const double object = y.measure(with([](Quality& q) { q.light_mode = LightMode::PerObject; })).shade.mean;
    const double polygon = y.measure(with([](Quality& q) { q.light_mode = LightMode::PerPolygon; })).shade.mean;
    const double vertex = y.measure(with([](Quality& q) { q.light_mode = LightMode::PerVertex; })).shade.mean;
    EXPECT_LT(polygon, object) << name;
    EXPECT_LT(vertex, polygon) << name;
    EXPECT_EQ(y.measure(with([](Quality&) {})).shade.mean, vertex) << name;
  }
  Yardstick& torus = scene("torus");  // a sun
  const SettingError a = torus.measure(with([](Quality&) {}));
  const SettingError b = torus.measure(with([](Quality& q) { q.light_mode = LightMode::PerVertex; }));
  EXPECT_EQ(a.shade.mean, b.shade.mean);
}

// The golden frame sphere_point_light (tests/golden/scenes.txt: --shape sphere --light 2,1,1
// --ambient 2 --pitch 30) changed when LightMode::Auto became the default: its light is
// 4.6 units from a sphere of radius 1, far inside Auto's bound, so it is now lit per vertex.
// Against the reference the new frame is the accurate one (shade mean 1.6 -> 0.2).
TEST(GoldenScenes, SpherePointLightIsMoreAccurateUnderAuto) {
  MeasureScene scene;
  scene.name = "sphere_point_light";
  scene.mesh = make_sphere();
  scene.light_kind = LightKind::Point;
  scene.light = {2, 1, 1};
  scene.ambient = 2;
  scene.poses = {{0, 30, 0}};
  Yardstick y(std::move(scene));
  Setting per_object, automatic;
  per_object.quality.light_mode = LightMode::PerObject;
  const SettingError before = y.measure(per_object), after = y.measure(automatic);
  RecordProperty("shade_mean_per_object", std::to_string(before.shade.mean));
  RecordProperty("shade_mean_auto", std::to_string(after.shade.mean));
  RecordProperty("shade_p99_per_object", std::to_string(before.shade.p99));
  RecordProperty("shade_p99_auto", std::to_string(after.shade.p99));
  EXPECT_GT(before.shade.mean, 1.0);
  EXPECT_LT(after.shade.mean, 0.3);
  EXPECT_LT(after.shade.p99, 0.51);
  EXPECT_EQ(after.coverage_percent, before.coverage_percent);
}

// Turning the normals instead of the light changes the arithmetic, not the answer: the
// shade error moves by less than a hundredth of a shade, and renormalised normals have
// length 4096 within rounding.
TEST_F(Knobs, TurnedNormalsLightAlike) {
  const Setting object = with([](Quality&) {});
  const Setting rotate = with([](Quality& q) { q.normal_mode = NormalMode::RotateNormals; });
  const Setting renorm = with([](Quality& q) { q.normal_mode = NormalMode::RotateAndRenormalize; });
  auto shade = [](const SettingError& e) { return e.shade.mean; };
  EXPECT_NEAR(over_set(rotate, shade), over_set(object, shade), 0.01);
  EXPECT_NEAR(over_set(renorm, shade), over_set(object, shade), 0.01);
  const Mat3 r = rotation(angle_from_degrees(33), angle_from_degrees(71), angle_from_degrees(-20));
  const Mesh sphere = prepare_mesh(make_sphere());
  double worst_rotated = 0, worst_renormalised = 0;
  for (const Vec3Q12& n : sphere.vertex_normals) {
    auto length = [](Vec3Q12 v) { return std::sqrt(double(dot_q24(v, v))); };
    worst_rotated = std::max(worst_rotated, std::abs(length(lighting_normal(r, n, NormalMode::RotateNormals)) - kQ12One));
    worst_renormalised = std::max(worst_renormalised, std::abs(length(lighting_normal(r, n, NormalMode::RotateAndRenormalize)) - kQ12One));
  }
  EXPECT_LE(worst_renormalised, 1.0);
  EXPECT_LE(worst_renormalised, worst_rotated + 1e-9);
}

// Dithering trades per-pixel error for area-averaged error.
TEST_F(Knobs, DitherRaisesPixelErrorAndLowersBoxError) {
  for (const char* name : {"torus", "cube"}) {
    Yardstick& y = scene(name);
    const SettingError plain = y.measure(with([](Quality&) {}));
    const SettingError dithered = y.measure(with([](Quality& q) { q.dither = true; }));
    EXPECT_GT(dithered.shade.mean, plain.shade.mean) << name;
    EXPECT_LT(dithered.box.mean, plain.box.mean * 0.8) << name;
    EXPECT_EQ(dithered.coverage_percent, plain.coverage_percent) << name;
  }
}

// A flat shade of 7.5 dithers to 7 and 8 in equal numbers in every 4x4 block; 7.0 does not
// dither at all.
TEST(Dither, FlatHalfShadeSplitsEveryBlockInHalf) {
  auto frame = std::make_unique<Frame>();
  auto px = [](int x, int y) { return ScreenVertex{x * kSubpixelOne, y * kSubpixelOne, 0, 0}; };
  const ScreenVertex quad[4] = {px(0, 0), px(16, 0), px(16, 16), px(0, 16)};
  for (const int32_t value : {7 * kShadeOne + kShadeOne / 2, 7 * kShadeOne}) {
    frame->clear(0);
    FillStyle style{Shading::Flat, 16, 7};
    style.dither = true;
    style.flat_value = value;
    // Clockwise on the screen in the y-down frame reads: down the left first.
    const ScreenVertex front[4] = {quad[0], quad[3], quad[2], quad[1]};
    fill_convex(front, 4, style, *frame, nullptr);
    for (int by = 0; by < 16; by += 4)
      for (int bx = 0; bx < 16; bx += 4) {
        int eights = 0;
        for (int y = by; y < by + 4; ++y)
          for (int x = bx; x < bx + 4; ++x) eights += frame->at(x, y) == palette_index(1, 8);
        EXPECT_EQ(eights, value == 7 * kShadeOne ? 0 : 8);
      }
  }
}

}  // namespace
}  // namespace mode13
