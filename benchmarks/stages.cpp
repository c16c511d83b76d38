// benchmarks/stages.cpp — the pipeline's stages one at a time, with Google Benchmark, on
// the standard torus (docs/design.md) at yaw 30, pitch 20: transform, cull, light, polygon setup,
// flat fill, Gouraud fill, clear, present (the frame expanded through the palette to RGB,
// as a presenter or PNG writer does). Whole frames are `mode13 bench`'s job.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "mode13/measure.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/raster.hpp"
#include "mode13/scene.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/shapes.hpp"
#include "kernels/choice.hpp"

namespace mode13 {
namespace {

struct Torus {
  Mesh mesh = prepare_mesh(make_torus());
  DrawParams params;
  Mat3 r;
  Workspace work;
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();

  Torus() {
    SceneOptions options;
    options.yaw = 30;
    options.pitch = 20;
    params = draw_params(options, 0);
    r = rotation(params.pitch, params.yaw, params.roll);
    render_frame(mesh, params, 0, *frame, *depth, work);  // fills work.screen
  }
};

Torus& torus() {
  static Torus t;
  return t;
}

ScreenVertex corner(double x, double y, int shade) {
  return {static_cast<int32_t>(x * kSubpixelOne), static_cast<int32_t>(y * kSubpixelOne),
          shade * kShadeOne, 0};
}

void BM_Transform(benchmark::State& state) {
  Torus& t = torus();
  std::vector<Vec3Pos> out(t.mesh.positions.size());
  for (auto _ : state) {
    const Mat3 r = rotation(t.params.pitch, t.params.yaw, t.params.roll);
    for (size_t i = 0; i < out.size(); ++i) out[i] = rotate(r, t.mesh.positions[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * out.size());
}
BENCHMARK(BM_Transform);

void BM_Cull(benchmark::State& state) {
  Torus& t = torus();
  std::vector<ScreenVertex> corners;
  for (auto _ : state) {
    int front = 0;
    for (const Polygon& p : t.mesh.polygons) {
      corners.clear();
      for (uint32_t k = 0; k < p.count; ++k) corners.push_back(t.work.screen[t.mesh.corners[p.first + k]]);
      front += signed_area2(corners.data(), static_cast<int>(corners.size())) > 0;
    }
    benchmark::DoNotOptimize(front);
  }
  state.SetItemsProcessed(state.iterations() * t.mesh.polygons.size());
}
BENCHMARK(BM_Cull);

// n.l for every vertex normal: as the engine does by default (light in object space), and
// with the normals turned and renormalised (Quality::normal_mode).
void BM_Light(benchmark::State& state) {
  Torus& t = torus();
  const auto mode = static_cast<NormalMode>(state.range(0));
  const Vec3Q12 l = rotate_inverse(t.r, t.params.light.direction);
  for (auto _ : state) {
    int64_t sum = 0;
    for (const Vec3Q12& n : t.mesh.vertex_normals) sum += dot_q24(lighting_normal(t.r, n, mode), l);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * t.mesh.vertex_normals.size());
}
BENCHMARK(BM_Light)->Arg(0)->Arg(1)->Arg(2);

// Polygon setup: triangles of about one pixel, where the edge setup is all the work.
void BM_PolygonSetup(benchmark::State& state) {
  std::vector<std::array<ScreenVertex, 3>> tris;
  for (int i = 0; i < 1000; ++i) {
    const double x = 10 + (i % 50) * 6, y = 10 + (i / 50) * 9;
    // A front face: from the top corner the list runs down the left (raster.hpp).
    tris.push_back({corner(x, y, 3), corner(x + 0.2, y + 1.6, 12), corner(x + 1.3, y + 0.4, 8)});
  }
  auto frame = std::make_unique<Frame>();
  FillStyle style{Shading::Gouraud, 16, 0};
  for (auto _ : state) {
    for (const auto& t : tris) fill_convex(t.data(), 3, style, *frame, nullptr);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * tris.size());
}
BENCHMARK(BM_PolygonSetup);

// A 200 x 150-pixel quad, flat or Gouraud, without and with dithering.
void fill_quad(benchmark::State& state, Shading shading) {
  const std::array<ScreenVertex, 4> quad = {corner(60, 25, 2), corner(60, 175, 0),
                                            corner(260, 175, 9), corner(260, 25, 15)};
  auto frame = std::make_unique<Frame>();
  FillStyle style{shading, 16, 7};
  style.dither = state.range(0) != 0;
  style.flat_value = 7 * kShadeOne + kShadeOne / 3;
  for (auto _ : state) {
    fill_convex(quad.data(), 4, style, *frame, nullptr);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 200 * 150);
}
void BM_FlatFill(benchmark::State& state) { fill_quad(state, Shading::Flat); }
void BM_GouraudFill(benchmark::State& state) { fill_quad(state, Shading::Gouraud); }
BENCHMARK(BM_FlatFill)->Arg(0)->Arg(1);
BENCHMARK(BM_GouraudFill)->Arg(0)->Arg(1);

void BM_Clear(benchmark::State& state) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  for (auto _ : state) {
    frame->clear(0);
    if (state.range(0)) depth->clear();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kFramePixels);
}
BENCHMARK(BM_Clear)->Arg(0)->Arg(1);

void BM_Present(benchmark::State& state) {
  Torus& t = torus();
  const Palette palette = default_palette();
  std::vector<uint8_t> rgb(kFramePixels * 3);
  for (auto _ : state) {
    for (int i = 0; i < kFramePixels; ++i) {
      const Rgb c = palette.colors[t.frame->pixels[i]];
      rgb[3 * i] = c.r;
      rgb[3 * i + 1] = c.g;
      rgb[3 * i + 2] = c.b;
    }
    benchmark::DoNotOptimize(rgb.data());
  }
  state.SetItemsProcessed(state.iterations() * kFramePixels);
}
BENCHMARK(BM_Present);

// Whole frames (clear and draw, render_frame) of `mode13 bench`'s scenes, every pose in
// turn: the torus, the heavy torus, the sphere, the flat cube and the L-prism, in that
// order (range 0), with the default quality (range 1 = 0) or with the light taken once per
// object (range 1 = 1: the seed's rule, the default before LightMode::Auto).
void BM_Frame(benchmark::State& state) {
  static std::vector<MeasureScene> scenes = standard_scenes(MODE13_ASSETS_DIR, 8);
  MeasureScene& scene = scenes[static_cast<size_t>(state.range(0))];
  Quality quality;
  if (state.range(1) == 1) quality.light_mode = LightMode::PerObject;
  // Third argument: the fill's lanes (src/core/kernels/choice.hpp), 0 for the widest set the
  // processor runs.
  const kernels::KernelSet set =
      state.range(2) == 0 ? kernels::widest() : kernels::widest_with_lanes(static_cast<int>(state.range(2)));
  kernels::choose(set);
  state.SetLabel(scene.name + (state.range(1) == 1 ? " light=object" : "") + " kernels=" + kernels::name(set));
  Yardstick yard(scene);
  const Mesh& mesh = yard.mesh(kPosBits);
  std::vector<DrawParams> params;
  for (size_t i = 0; i < scene.poses.size(); ++i) params.push_back(yard.params(i, quality));
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  for (auto _ : state) {
    for (const DrawParams& p : params) render_frame(mesh, p, 0, *frame, *depth, work);
    benchmark::ClobberMemory();
  }
  kernels::choose(kernels::widest());
  // Time per frame: one iteration draws every pose.
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(params.size()));
  state.counters["us_per_frame"] = benchmark::Counter(
      static_cast<double>(state.iterations() * params.size()) * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Frame)->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}, {0}})->ArgsProduct({{0, 1, 2, 3, 4}, {0}, {4}});

// assets/scenes/backdrop.toml (a wall fills the view behind a torus), frames 0..7 in turn
// with one Workspace: SceneSkips::background off (0) or on (1), the other skips on.
void BM_Backdrop(benchmark::State& state) {
  static const SceneFile scene = load_scene_file(std::string(MODE13_ASSETS_DIR) + "/scenes/backdrop.toml");
  static const SceneMeshes meshes = [] {
    Warnings warnings;
    return load_scene_file_meshes(scene, warnings);
  }();
  std::vector<std::vector<SceneItem>> frames;
  for (int i = 0; i < 8; ++i) frames.push_back(scene_items(scene, meshes, i));
  const SceneSkips skips{.bounds = true, .relight = true, .background = state.range(0) == 1};
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  for (auto _ : state) {
    for (const auto& items : frames) render_scene(items, 0, *frame, *depth, work, skips);
    benchmark::ClobberMemory();
  }
  state.counters["us_per_frame"] = benchmark::Counter(
      static_cast<double>(state.iterations() * frames.size()) * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Backdrop)->Arg(0)->Arg(1);

}  // namespace
}  // namespace mode13

BENCHMARK_MAIN();
