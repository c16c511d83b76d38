// The public API as a library user meets it (issue 13): a default DrawParams draws what
// `mode13 render` draws by default; every misuse listed in pipeline.hpp's preconditions is a
// std::invalid_argument, not a crash; default-constructed frames, depth buffers, workspaces
// and meshes work; the palette effects of palette_effects.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "mode13/mode13.hpp"

using namespace mode13;

namespace {

struct Target {
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();
  Workspace work;
  DrawStats draw(const Mesh& mesh, const DrawParams& p) {
    return render_frame(mesh, p, 0, *frame, *depth, work);
  }
};

const Mesh& torus() {
  static const Mesh mesh = prepare_mesh(make_torus());
  return mesh;
}

TEST(DefaultDrawParams, AreTheDefaultsOfModeRender) {
  const DrawParams d;
  const DrawParams cli = draw_params(SceneOptions{}, 0);
  EXPECT_EQ(d.light.kind, cli.light.kind);
  EXPECT_EQ(d.light.direction, cli.light.direction);
  EXPECT_EQ(d.light.direction, kDefaultSunDirection);
  EXPECT_EQ(d.ambient, cli.ambient);
  EXPECT_EQ(d.ramp, cli.ramp);
  EXPECT_EQ(d.distance, cli.distance);
  EXPECT_EQ(d.shading, cli.shading);
  EXPECT_EQ(d.quality, cli.quality);
  EXPECT_EQ(d.yaw, cli.yaw);
  EXPECT_EQ(d.pitch, cli.pitch);
  EXPECT_EQ(d.roll, cli.roll);
}

TEST(DefaultDrawParams, DrawTheDefaultFrame) {
  Target a, b;
  const DrawStats s = a.draw(torus(), DrawParams{});
  b.draw(torus(), draw_params(SceneOptions{}, 0));
  EXPECT_GT(s.drawn, 100);
  EXPECT_EQ(a.frame->pixels, b.frame->pixels);
  // Lit: some pixel of the torus is brighter than the ambient shade.
  const bool lit = std::any_of(a.frame->pixels.begin(), a.frame->pixels.end(),
                               [](uint8_t i) { return i > palette_index(1, 3); });
  EXPECT_TRUE(lit);
}

TEST(DefaultObjects, FrameDepthWorkspaceAndMeshAreReady) {
  const Frame frame;
  EXPECT_TRUE(std::all_of(frame.pixels.begin(), frame.pixels.end(), [](uint8_t i) { return i == 0; }));
  // An empty mesh draws nothing, flat and Gouraud, with or without a depth test.
  for (const Shading shading : {Shading::Flat, Shading::Gouraud}) {
    for (const DepthTest test : {DepthTest::On, DepthTest::Off}) {
      Target t;
      DrawParams p;
      p.shading = shading;
      p.depth_test = test;
      const DrawStats s = render_frame(Mesh{}, p, 7, *t.frame, *t.depth, t.work);
      EXPECT_EQ(s.drawn + s.culled + s.clipped_away, 0);
      EXPECT_TRUE(std::all_of(t.frame->pixels.begin(), t.frame->pixels.end(),
                              [](uint8_t i) { return i == 7; }));
    }
  }
  check_mesh(Mesh{});
  check_mesh(torus());
  // A workspace reused draws the same frame again.
  Target t;
  t.draw(torus(), DrawParams{});
  const Frame first = *t.frame;
  t.draw(torus(), DrawParams{});
  EXPECT_EQ(first.pixels, t.frame->pixels);
  // An empty scene clears to the background.
  EXPECT_EQ(render_scene({}, 5, *t.frame, *t.depth, t.work).drawn, 0);
  EXPECT_EQ(t.frame->at(160, 100), 5);
}

// Every entry point that takes DrawParams throws for `p`, whose `what` names `needle`.
void expect_rejected(const Mesh& mesh, const DrawParams& p, const char* needle) {
  Target t;
  try {
    t.draw(mesh, p);
    ADD_FAILURE() << "render_frame accepted it (" << needle << ")";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  EXPECT_THROW(draw_mesh(mesh, p, *t.frame, *t.depth, t.work), std::invalid_argument);
  const SceneItem items[] = {{&mesh, p}};
  EXPECT_THROW(render_scene(items, 0, *t.frame, *t.depth, t.work), std::invalid_argument);
  EXPECT_THROW(object_bounds(mesh, p), std::invalid_argument);
  EXPECT_THROW(light_per_object(mesh, p), std::invalid_argument);
}

TEST(Misuse, UnusableLightsThrow) {
  DrawParams p;
  p.light.direction = {};  // was SIGFPE in normalize_q12
  expect_rejected(torus(), p, "unit vector");
  EXPECT_THROW(gouraud_vertex_shades(torus(), p), std::invalid_argument);
  p.light.direction = {Q12::from_raw(1), Q12::from_raw(0), Q12::from_raw(0)};
  expect_rejected(torus(), p, "unit vector");
  p.light.direction = {Q12::from_raw(2 * kQ12One), Q12::from_raw(0), Q12::from_raw(0)};
  expect_rejected(torus(), p, "unit vector");
  // The rounding of a unit vector passes.
  p.light.direction = {Q12::from_raw(kQ12One - 8), Q12::from_raw(0), Q12::from_raw(0)};
  Target t;
  EXPECT_GT(t.draw(torus(), p).drawn, 0);

  DrawParams point;
  point.light.kind = LightKind::Point;
  point.light.position = object_position(point);
  expect_rejected(torus(), point, "centre");
  point.quality.light_mode = LightMode::PerObject;
  expect_rejected(torus(), point, "centre");
  point.light.position.y += kPosOne;  // one unit above the centre: inside the torus's hole
  EXPECT_GT(t.draw(torus(), point).drawn, 0);
}

TEST(Misuse, GouraudWithoutVertexNormalsThrows) {
  const Mesh flat_only = prepare_mesh(make_torus(), {.vertex_normals = false});
  DrawParams p;
  expect_rejected(flat_only, p, "vertex normal");
  p.shading = Shading::Flat;
  Target t;
  EXPECT_GT(t.draw(flat_only, p).drawn, 0);
}

TEST(Misuse, OutOfRangeValuesThrow) {
  for (const int bad : {-1, 16, 1000}) {
    DrawParams p;
    p.ambient = bad;
    expect_rejected(torus(), p, "ambient");
    p = {};
    p.ramp = bad;
    expect_rejected(torus(), p, "ramp");
  }
  DrawParams p;
  p.quality.sine_bits = kSineTableBits + 1;
  expect_rejected(torus(), p, "Quality");
  p = {};
  p.quality.subpixel_bits = 0;
  expect_rejected(torus(), p, "Quality");
  p = {};
  p.quality.shade_bits = kMaxShadeBits + 1;
  expect_rejected(torus(), p, "Quality");
  p = {};
  p.distance = 20000 * kPosOne;
  expect_rejected(torus(), p, "range");
  Mesh odd = torus();
  odd.pos_bits = 20;
  expect_rejected(odd, DrawParams{}, "pos_bits");
}

TEST(Misuse, BrokenMeshesAndScenesThrow) {
  Target t;
  const SceneItem no_mesh[] = {{nullptr, DrawParams{}}};
  EXPECT_THROW(render_scene(no_mesh, 0, *t.frame, *t.depth, t.work), std::invalid_argument);

  Mesh m = torus();
  m.corners[5] = static_cast<uint32_t>(m.positions.size());
  EXPECT_THROW(check_mesh(m), std::invalid_argument);
  m = torus();
  m.polygons[0].count = 2;
  EXPECT_THROW(check_mesh(m), std::invalid_argument);
  m = torus();
  m.polygons.back().count = 5;  // runs past the corners
  EXPECT_THROW(check_mesh(m), std::invalid_argument);
  m = torus();
  m.polygons[3].ramp = 16;
  EXPECT_THROW(check_mesh(m), std::invalid_argument);
  m.polygons[3].ramp = 15;
  check_mesh(m);
  m = torus();
  m.vertex_normals.pop_back();
  EXPECT_THROW(check_mesh(m), std::invalid_argument);
}

Palette two_colour(Rgb a) {
  Palette p;
  p.colors.fill(a);
  p.ramp_names[0] = "grey";
  return p;
}

TEST(PaletteEffects, BlendEndpointsAndRounding) {
  const Palette black = two_colour({0, 0, 0});
  const Palette white = two_colour({255, 255, 255});
  const Palette base = default_palette();
  EXPECT_EQ(blend_palettes(base, white, 0), base);
  EXPECT_EQ(blend_palettes(base, white, kBlendOne).colors, white.colors);
  EXPECT_EQ(blend_palettes(base, white, kBlendOne).ramp_names, base.ramp_names);
  // 255 * 128 / 256 = 127.5: halves round up.
  EXPECT_EQ(blend_palettes(black, white, kBlendOne / 2).colors[0], (Rgb{128, 128, 128}));
  // 255 * 64 / 256 = 63.75 -> 64; 255 * 192 / 256 = 191.25 -> 191.
  EXPECT_EQ(blend_palettes(black, white, 64).colors[9].r, 64);
  EXPECT_EQ(blend_palettes(black, white, 192).colors[9].g, 191);
  EXPECT_EQ(fade_palette(base, {255, 255, 255}, kBlendOne).colors, white.colors);
  EXPECT_EQ(fade_palette(base, {0, 0, 0}, kBlendOne).colors, black.colors);
  EXPECT_EQ(fade_palette(base, {0, 0, 0}, 0), base);
  EXPECT_THROW(blend_palettes(base, white, -1), std::invalid_argument);
  EXPECT_THROW(fade_palette(base, {}, kBlendOne + 1), std::invalid_argument);
}

TEST(PaletteEffects, CycleRamp) {
  const Palette base = default_palette();
  const Palette one = cycle_ramp(base, 2, 1);
  EXPECT_EQ(one.colors[palette_index(2, 1)], base.colors[palette_index(2, 0)]);
  EXPECT_EQ(one.colors[palette_index(2, 0)], base.colors[palette_index(2, 15)]);
  for (int r = 0; r < kRamps; ++r) {
    if (r == 2) continue;
    for (int s = 0; s < kShadesPerRamp; ++s)
      EXPECT_EQ(one.colors[palette_index(r, s)], base.colors[palette_index(r, s)]);
  }
  EXPECT_EQ(cycle_ramp(base, 2, 16), base);
  EXPECT_EQ(cycle_ramp(cycle_ramp(base, 2, 5), 2, -5), base);
  EXPECT_EQ(cycle_ramp(base, 2, 3), cycle_ramp(base, 2, 3 + 16 * 7));
  // first = 1: shade 0 stays, shades 1..15 turn among themselves (15 steps a turn).
  const Palette kept = cycle_ramp(base, 4, 1, 1);
  EXPECT_EQ(kept.colors[palette_index(4, 0)], base.colors[palette_index(4, 0)]);
  EXPECT_EQ(kept.colors[palette_index(4, 1)], base.colors[palette_index(4, 15)]);
  EXPECT_EQ(kept.colors[palette_index(4, 2)], base.colors[palette_index(4, 1)]);
  EXPECT_EQ(cycle_ramp(base, 4, 15, 1), base);
  EXPECT_THROW(cycle_ramp(base, 16, 1), std::invalid_argument);
  EXPECT_THROW(cycle_ramp(base, 0, 1, 16), std::invalid_argument);
}

}  // namespace
