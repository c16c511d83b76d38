// Scene analysis about light (issue 7): LightMode::Auto takes a point light per object only
// where that is provably within half a shade of the per-position light (checked here on
// random meshes, poses and lights against the engine's per-vertex shades and an exact
// double one), and SceneSkips::relight reuses an object's Gouraud shades while its light in
// object space is unchanged, leaving every frame byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <random>
#include <span>

#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/raster.hpp"
#include "mode13/scene.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/shapes.hpp"
#include "kernel_sets.hpp"
#include "support.hpp"

using namespace mode13;

namespace {

constexpr double kPi = 3.14159265358979323846;

using M3 = std::array<std::array<double, 3>, 3>;

M3 mul(const M3& a, const M3& b) {
  M3 out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) out[i][j] += a[i][k] * b[k][j];
  return out;
}

// The exact rotation of a pose: Rx(pitch) Ry(yaw) Rz(roll), from the binary angles.
M3 exact_rotation(const DrawParams& p) {
  auto rad = [](Angle a) { return a.raw * (2 * kPi / 4294967296.0); };
  const double a = rad(p.pitch), b = rad(p.yaw), g = rad(p.roll);
  const M3 rx{{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}};
  const M3 ry{{{std::cos(b), 0, std::sin(b)}, {0, 1, 0}, {-std::sin(b), 0, std::cos(b)}}};
  const M3 rz{{{std::cos(g), -std::sin(g), 0}, {std::sin(g), std::cos(g), 0}, {0, 0, 1}}};
  return mul(mul(rx, ry), rz);
}

// The Gouraud shade at each position with the light taken exactly there (double): the
// engine's normals turned by the exact rotation, the position placed exactly, the shade not
// rounded (ambient + 15 max(0, n.l), clamped to 15).
std::vector<double> exact_shades(const Mesh& mesh, const DrawParams& p) {
  const M3 r = exact_rotation(p);
  const Vec3Pos c = object_position(p);
  const double unit = std::ldexp(1.0, -mesh.pos_bits), pos = 1.0 / kPosOne, q12 = 1.0 / kQ12One;
  const double light[3] = {p.light.position.x * pos, p.light.position.y * pos, p.light.position.z * pos};
  std::vector<double> out;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const double v[3] = {mesh.positions[i].x * unit, mesh.positions[i].y * unit, mesh.positions[i].z * unit};
    const double nv[3] = {mesh.vertex_normals[i].x.raw() * q12, mesh.vertex_normals[i].y.raw() * q12,
                          mesh.vertex_normals[i].z.raw() * q12};
    double l[3], n[3], len = 0;
    for (int k = 0; k < 3; ++k) {
      const double centre = k == 0 ? c.x * pos : k == 1 ? c.y * pos : c.z * pos;
      l[k] = light[k] - (r[k][0] * v[0] + r[k][1] * v[1] + r[k][2] * v[2] + centre);
      n[k] = r[k][0] * nv[0] + r[k][1] * nv[1] + r[k][2] * nv[2];
      len += l[k] * l[k];
    }
    len = std::sqrt(len);
    const double n_dot_l = (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]) / len;
    out.push_back(std::min(15.0, p.ambient + 15 * std::max(0.0, n_dot_l)));
  }
  return out;
}

MeshData scaled(MeshData data, double s) {
  for (Vec3d& v : data.positions)
    for (double& x : v) x *= s;
  return data;
}

// The shapes scaled by 0.05, 1 and 50, each in three position formats (8, 12 and 16 bits),
// with vertex normals: those keep(scale, pos_bits) holds.
template <class Keep>
std::vector<Mesh> scaled_meshes(std::initializer_list<const char*> shapes, Keep keep) {
  std::vector<Mesh> meshes;
  for (const char* shape : shapes)
    for (const double scale : {0.05, 1.0, 50.0})
      for (const int pos_bits : {8, 12, 16})
        if (keep(scale, pos_bits))
          meshes.push_back(prepare_mesh(scaled(builtin_shape(shape), scale), {.vertex_normals = true, .pos_bits = pos_bits}));
  return meshes;
}

std::string render_items(std::span<const SceneItem> items, uint8_t background, Workspace& work,
                         const SceneSkips& skips, DrawStats* stats = nullptr) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  const DrawStats s = render_scene(items, background, *frame, *depth, work, skips);
  if (stats) *stats = s;
  return std::string(frame->pixels.begin(), frame->pixels.end());
}

// A sun from the upper left, towards the viewer (DrawParams' light has no direction of its own).
Light sun() {
  Light l;
  l.kind = LightKind::Sun;
  l.direction = {Q12::from_raw(-2365), Q12::from_raw(2365), Q12::from_raw(2365)};
  return l;
}

std::string render_one(const Mesh& mesh, const DrawParams& p) {
  Workspace work;
  const SceneItem item{&mesh, p};
  return render_items(std::span(&item, 1), 0, work, {});
}

const char* const kExampleScenes[] = {"one_torus", "several", "static", "off_screen", "near_plane", "backdrop"};

SceneFile example_scene(const std::string& name) {
  return load_scene_file(std::string(MODE13_SOURCE_DIR) + "/assets/scenes/" + name + ".toml");
}

}  // namespace

// ---- LightMode::Auto ------------------------------------------------------------------

// Where Auto takes one vector per object, its shades are within half a shade of the
// per-position ones — the engine's (PerVertex) and exact ones — at every position, for
// meshes of radius 0.05 to 70 units in three position formats, every normal mode, and
// lights from just past the bound to twice as far.
TEST(AutoLight, PerObjectOnlyWithinHalfAShadeOfPerVertex) {
  std::mt19937 rng(7001);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<Mesh> meshes = scaled_meshes({"torus", "sphere", "cube"}, [](double scale, int pos_bits) {
    return !(scale * 1.4 * 8 > 16384.0 / 32 && pos_bits == 16);  // keep the light in range
  });
  int per_object = 0, per_vertex = 0;
  double worst_engine = 0, worst_exact = 0;
  for (int n = 0; n < 3000; ++n) {
    const Mesh& mesh = meshes[rng() % meshes.size()];
    DrawParams p;
    p.quality.light_mode = LightMode::Auto;
    p.quality.normal_mode = static_cast<NormalMode>(rng() % 3);
    p.quality.shade_bits = kMaxShadeBits;
    p.shading = Shading::Gouraud;
    p.ambient = static_cast<int>(rng() % 6);
    p.yaw = angle_from_degrees(360 * u(rng));
    p.pitch = angle_from_degrees(360 * u(rng));
    p.roll = angle_from_degrees(360 * u(rng));
    const double unit = std::ldexp(1.0, -mesh.pos_bits);
    const double bound = auto_light_distance(mesh) * unit;  // units
    const double radius = mesh.radius * unit;
    const Vec3d centre{4 * radius * u(rng), 4 * radius * u(rng), -(2 + 3 * (u(rng) + 1)) * radius};
    p.position = Vec3Pos{pos_from_units(centre[0]), pos_from_units(centre[1]), pos_from_units(centre[2])};
    // A light at 0.9 .. 2 times the bound from the centre, in a random direction.
    const double x = u(rng), y = u(rng), z = u(rng), len = std::max(std::sqrt(x * x + y * y + z * z), 1e-3);
    const double d = bound * (0.9 + 1.1 * (u(rng) + 1) / 2);
    p.light.kind = LightKind::Point;
    p.light.position = Vec3Pos{pos_from_units(centre[0] + d * x / len), pos_from_units(centre[1] + d * y / len),
                               pos_from_units(centre[2] + d * z / len)};
    ASSERT_TRUE(scene_in_range(mesh, p));
    const std::vector<int32_t> automatic = gouraud_vertex_shades(mesh, p);
    DrawParams v = p;
    v.quality.light_mode = LightMode::PerVertex;
    const std::vector<int32_t> vertex = gouraud_vertex_shades(mesh, v);
    if (!light_per_object(mesh, p)) {
      ++per_vertex;
      ASSERT_EQ(automatic, vertex) << "case " << n;  // Auto, per vertex: PerVertex exactly
      continue;
    }
    ++per_object;
    DrawParams o = p;
    o.quality.light_mode = LightMode::PerObject;
    ASSERT_EQ(automatic, gouraud_vertex_shades(mesh, o)) << "case " << n;  // PerObject exactly
    const std::vector<double> exact = exact_shades(mesh, p);
    const double one = std::ldexp(1.0, p.quality.shade_bits);
    for (size_t i = 0; i < automatic.size(); ++i) {
      worst_engine = std::max(worst_engine, std::abs(automatic[i] - vertex[i]) / one);
      worst_exact = std::max(worst_exact, std::abs(automatic[i] / one - exact[i]));
    }
    ASSERT_LE(worst_engine, 0.5) << "case " << n;
    ASSERT_LE(worst_exact, 0.5) << "case " << n;
  }
  EXPECT_GT(per_object, 1000);
  EXPECT_GT(per_vertex, 100);
  // The bound is not loose: somewhere it comes within a tenth of a shade of its limit.
  EXPECT_GT(worst_exact, 0.35);
  RecordProperty("worst_engine", std::to_string(worst_engine));
  RecordProperty("worst_exact", std::to_string(worst_exact));
}

// A point light per position is taken eight positions at a time by the AVX-512 kernels where
// the processor has them (kernels/avx512.cpp): its shades are every other set's (the scalar
// rule, light.cpp), for meshes from 0.05 to 50 units in three position
// formats, lights from inside the mesh to far away, every ambient and shade precision.
TEST(PointLight, ShadesInLanesAreTheScalarOnes) {
  std::mt19937 rng(7919);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<Mesh> meshes = scaled_meshes({"torus", "sphere"}, [](double scale, int pos_bits) {
    return scale * 1.4 < 16384.0 / 4 / (1 << (pos_bits - 8));
  });
  size_t lit = 0, shades = 0;
  int far = 0, on_position = 0;
  for (int n = 0; n < 1500; ++n) {
    const Mesh& mesh = meshes[rng() % meshes.size()];
    DrawParams p;
    p.quality.light_mode = LightMode::PerVertex;
    p.quality.shade_bits = kMinShadeBits + static_cast<int>(rng() % (kMaxShadeBits - kMinShadeBits + 1));
    p.shading = Shading::Gouraud;
    p.ambient = static_cast<int>(rng() % 16);
    p.yaw = angle_from_degrees(360 * u(rng));
    p.pitch = angle_from_degrees(360 * u(rng));
    const double radius = std::ldexp(mesh.radius, -mesh.pos_bits);  // units
    p.distance = pos_from_units(3 * radius + 0.1);
    // A light inside the mesh, near it or far from it, or thousands of units away (where
    // normalize_q12 scales the vector down), or on one of the mesh's positions (light_from's
    // case, unrotated in the default format so that it lands there exactly).
    const double reach = radius * std::array{0.3, 1.5, 4.0, 40.0}[n % 4];
    p.light.kind = LightKind::Point;
    p.light.position = Vec3Pos{pos_from_units(reach * u(rng)), pos_from_units(reach * u(rng)),
                               pos_from_units(-3 * radius - 0.1 + reach * u(rng))};
    if (n % 10 == 5)
      p.light.position = Vec3Pos{pos_from_units(16000 * u(rng)), pos_from_units(16000 * u(rng)),
                                 pos_from_units(16000 * u(rng))};
    if (n % 10 == 7 && mesh.pos_bits == kPosBits) {
      p.yaw = p.pitch = Angle{};
      const Vec3Pos on = mesh.positions[rng() % mesh.positions.size()];
      p.light.position = Vec3Pos{on.x, on.y, on.z - p.distance};
    }
    if (!scene_in_range(mesh, p)) continue;
    far += n % 10 == 5;
    on_position += n % 10 == 7 && mesh.pos_bits == kPosBits;
    const std::vector<int32_t> lanes = gouraud_vertex_shades(mesh, p);  // the widest set
    for (const kernels::KernelSet set : test::available_kernel_sets()) {
      const test::WithKernelSet with(set);
      ASSERT_EQ(gouraud_vertex_shades(mesh, p), lanes) << kernels::name(set) << ", case " << n;
    }
    lit += std::count_if(lanes.begin(), lanes.end(), [&](int32_t s) { return s > (p.ambient << p.quality.shade_bits); });
    shades += lanes.size();
  }
  EXPECT_GT(shades, 500000u);
  EXPECT_GT(far, 20);
  EXPECT_GT(on_position, 10);
  EXPECT_GT(lit, shades / 4);  // lit above the ambient (and below 15) at many of them
}

// A sun is one vector everywhere, at any distance: always per object. PerObject is per
// object at any distance too; Auto with a light near or inside the object never is.
TEST(AutoLight, SunAlwaysPerObjectNearLightNever) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  DrawParams p;
  p.quality.light_mode = LightMode::Auto;
  p.light = sun();
  EXPECT_TRUE(light_per_object(torus, p));
  p.light.kind = LightKind::Point;
  for (const Vec3d light : {Vec3d{0, 0, -3.5}, Vec3d{0.5, 0, -3}, Vec3d{2, 1, 1}, Vec3d{10, 10, 10}}) {
    p.light.position = {pos_from_units(light[0]), pos_from_units(light[1]), pos_from_units(light[2])};
    for (const Shading shading : {Shading::Flat, Shading::Gouraud}) {
      p.shading = shading;
      EXPECT_FALSE(light_per_object(torus, p));
      DrawParams o = p;
      o.quality.light_mode = LightMode::PerObject;
      EXPECT_TRUE(light_per_object(torus, o));
    }
  }
  // 32 radii (1.4 units, widened) away and further: per object.
  p.light.position = {0, 0, pos_from_units(-3 + 46)};
  EXPECT_TRUE(light_per_object(torus, p));
  p.light.position = {0, 0, pos_from_units(-3 + 44)};
  EXPECT_FALSE(light_per_object(torus, p));
}

// Auto draws PerVertex's frame (flat: the per-polygon light of PerVertex) when the light is
// near, PerObject's when it is far, byte for byte.
TEST(AutoLight, FramesAreThoseOfPerVertexOrPerObject) {
  const Mesh sphere = prepare_mesh(builtin_shape("sphere"));
  for (const Shading shading : {Shading::Flat, Shading::Gouraud})
    for (const double far : {1.0, 30.0}) {
      DrawParams p;
      p.shading = shading;
      p.pitch = angle_from_degrees(30);
      p.light.kind = LightKind::Point;
      p.light.position = {pos_from_units(2 * far), pos_from_units(far), pos_from_units(far)};
      p.quality.light_mode = LightMode::Auto;
      DrawParams same = p;
      same.quality.light_mode = far > 1 ? LightMode::PerObject : LightMode::PerVertex;
      DrawParams other = p;
      other.quality.light_mode = far > 1 ? LightMode::PerVertex : LightMode::PerObject;
      EXPECT_EQ(light_per_object(sphere, p), far > 1);
      EXPECT_EQ(render_one(sphere, p), render_one(sphere, same));
      EXPECT_NE(render_one(sphere, p), render_one(sphere, other));  // the choice shows
    }
}

// The example scenes' point lights are close to their objects: Auto lights them per vertex.
TEST(AutoLight, ExampleScenesPointLightsArePerVertex) {
  for (const char* name : {"several", "near_plane"}) {
    const SceneFile scene = example_scene(name);
    Warnings warnings;
    const SceneMeshes meshes = load_scene_file_meshes(scene, warnings);
    for (SceneItem item : scene_items(scene, meshes, 0)) {
      item.params.quality.light_mode = LightMode::Auto;
      EXPECT_EQ(item.params.light.kind, LightKind::Point);
      EXPECT_FALSE(light_per_object(*item.mesh, item.params)) << name;
    }
  }
}

// ---- SceneSkips::relight ----------------------------------------------------------------

// Every example scene, over many frames in one Workspace, draws the same with the relight
// skip on and off, each light mode; static.toml and one_torus (a sun) reuse shades.
TEST(Relight, ExampleScenesDrawTheSameWithTheSkipOnAndOff) {
  for (const std::string name : kExampleScenes) {
    const SceneFile scene = example_scene(name);
    Warnings warnings;
    const SceneMeshes meshes = load_scene_file_meshes(scene, warnings);
    for (const LightMode mode : {LightMode::PerObject, LightMode::PerVertex, LightMode::Auto}) {
      Workspace on, off;
      int reused = 0;
      for (int i = 0; i < 120; ++i) {
        std::vector<SceneItem> items = scene_items(scene, meshes, i);
        for (SceneItem& item : items) item.params.quality.light_mode = mode;
        DrawStats stats;
        const std::string a = render_items(items, static_cast<uint8_t>(scene.background), on,
                                           {.bounds = true, .relight = true}, &stats);
        const std::string b = render_items(items, static_cast<uint8_t>(scene.background), off, {.bounds = true});
        ASSERT_EQ(a, b) << name << " frame " << i;
        reused += stats.shades_reused;
      }
      if (name == "static") {
        EXPECT_EQ(reused, 119) << "the torus, every frame after the first";
      }
      if (name == "several") {
        EXPECT_EQ(reused, 0) << "every Gouraud object spins";
      }
    }
  }
}

// A still object under a still light reuses its shades every frame and draws what a fresh
// Workspace draws; turning it, moving the light, changing the ambient or the shade bits
// relights it (the frame is a fresh Workspace's, and differs from the old one).
TEST(Relight, StillObjectReusesChangesRelight) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  const Mesh sphere = prepare_mesh(builtin_shape("sphere"));
  std::vector<SceneItem> items(2);
  items[0].mesh = &torus;
  items[0].params.position = Vec3Pos{pos_from_units(-1.2), 0, pos_from_units(-4)};
  items[0].params.yaw = angle_from_degrees(30);
  items[1].mesh = &sphere;
  items[1].params.position = Vec3Pos{pos_from_units(1.3), 0, pos_from_units(-4)};
  for (SceneItem& item : items) {
    item.params.light.kind = LightKind::Point;
    item.params.light.position = {pos_from_units(0), pos_from_units(1), pos_from_units(-2)};
    item.params.quality.light_mode = LightMode::Auto;
  }
  const SceneSkips skips{.bounds = true, .relight = true};
  auto fresh = [&] {
    Workspace work;
    return render_items(items, 0, work, skips);
  };
  Workspace work;
  DrawStats stats;
  const std::string first = render_items(items, 0, work, skips, &stats);
  EXPECT_EQ(stats.shades_reused, 0);
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(render_items(items, 0, work, skips, &stats), first) << i;
    ASSERT_EQ(stats.shades_reused, 2) << i;
  }
  std::string previous = first;
  auto changed = [&](const char* what, int expect_reused) {
    const std::string frame = render_items(items, 0, work, skips, &stats);
    EXPECT_EQ(stats.shades_reused, expect_reused) << what;
    EXPECT_EQ(frame, fresh()) << what;
    EXPECT_NE(frame, previous) << what;
    previous = frame;
  };
  items[0].params.yaw = angle_from_degrees(31);
  changed("the torus turned", 1);
  items[1].params.light.position.x += pos_from_units(0.1);
  changed("the sphere's light moved", 1);
  for (SceneItem& item : items) item.params.ambient = 5;
  changed("the ambient", 0);
  for (SceneItem& item : items) item.params.quality.shade_bits = 6;
  changed("the shade bits", 0);
  std::swap(items[0], items[1]);  // the slots are by index: each now holds the other mesh
  EXPECT_EQ(render_items(items, 0, work, skips, &stats), fresh());
  EXPECT_EQ(stats.shades_reused, 0);
}

namespace {

// A mesh turned (30°, 20°) under a point light taken at each position: the relight tests
// that move the two together, placing both themselves.
SceneItem torus_lit_per_position(const Mesh& torus) {
  SceneItem item{&torus, {}};
  item.params.quality.light_mode = LightMode::PerVertex;
  item.params.light.kind = LightKind::Point;
  item.params.yaw = angle_from_degrees(30);
  item.params.pitch = angle_from_degrees(20);
  return item;
}

}  // namespace

// Shades lit where front faces use them (the cull stage's marks: in every set for an object
// crossing a clip plane, and in a set without the AVX-512 kernels) hold -1 elsewhere: a frame
// that takes them all at once (AVX-512, an object inside every plane) must light them again,
// not reuse them, though the light in object space is the same. The object moves with its
// point light, so the key's light stays.
TEST(Relight, MarkedShadesAreNotReusedAsWhole) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  SceneItem item = torus_lit_per_position(torus);
  auto place = [&](double x, double z) {
    item.params.position = Vec3Pos{pos_from_units(x), 0, pos_from_units(z)};
    item.params.light.position = Vec3Pos{pos_from_units(x + 1), pos_from_units(1), pos_from_units(z + 1)};
  };
  const SceneSkips skips{.bounds = true, .relight = true};
  auto fresh = [&] {
    Workspace work;
    return render_items(std::span(&item, 1), 0, work, skips);
  };
  for (const bool switch_copies : {true, false}) {
    Workspace work;
    // First where marked: in the portable set, seen from the side (other faces to the
    // front), or crossing the near plane.
    if (switch_copies) {
      kernels::choose(kernels::KernelSet::Portable);
      place(4, -3);
    } else {
      place(0, -1);
    }
    const std::string first = render_items(std::span(&item, 1), 0, work, skips);
    EXPECT_EQ(first, fresh());
    kernels::choose(kernels::widest());
    place(0, -3);
    const std::string second = render_items(std::span(&item, 1), 0, work, skips);
    ASSERT_EQ(second, fresh()) << (switch_copies ? "portable, then the widest set" : "crossing, then inside");
    EXPECT_GT(std::count_if(second.begin(), second.end(), [](char c) { return c != 0; }), 3000);
  }
}

// A point light that moves with the mesh keeps its key, but not the eye's place in object
// space: the shades lit for the first frame are those its front faces use, and the frames
// after it, seen from elsewhere, light those their own front faces add, drawing what a
// fresh Workspace draws (in every set; an object crossing the near plane where the widest
// would light every position).
TEST(Relight, MarkedShadesAreLitWhenSeenFromElsewhere) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  for (const kernels::KernelSet set : test::available_kernel_sets()) {
    const test::WithKernelSet chosen(set);
    const double depth = set == kernels::KernelSet::Avx512 ? -1.2 : -3;  // (AVX-512: crossing)
    SceneItem item = torus_lit_per_position(torus);
    const SceneSkips skips{.bounds = true, .relight = true};
    Workspace work;
    size_t unknown_before = 0;
    const double places[][2] = {{0, depth}, {0.3, depth}, {-0.3, depth}, {0, depth + 0.1}};
    for (size_t i = 0; i < std::size(places); ++i) {
      const double x = places[i][0], z = places[i][1];
      item.params.position = Vec3Pos{pos_from_units(x), 0, pos_from_units(z)};
      // (Behind the mesh: the positions facing away from the eye are lit, not in the dark.)
      item.params.light.position = Vec3Pos{pos_from_units(x + 1), pos_from_units(1), pos_from_units(z - 1.5)};
      DrawStats stats;
      const std::string frame = render_items(std::span(&item, 1), 0, work, skips, &stats);
      Workspace fresh;
      ASSERT_EQ(frame, render_items(std::span(&item, 1), 0, fresh, {})) << kernels::name(set) << " " << i;
      EXPECT_EQ(stats.shades_reused, i > 0 ? 1 : 0) << i;
      const std::vector<int32_t>& shades = work.shade_cache.at(0).shades;
      const size_t unknown = static_cast<size_t>(std::count(shades.begin(), shades.end(), -1));
      if (i == 0) EXPECT_GT(unknown, shades.size() / 10) << kernels::name(set);  // on the far side
      if (i == 1) EXPECT_LT(unknown, unknown_before) << kernels::name(set);      // some lit for this frame
      unknown_before = unknown;
    }
  }
}

// The light stage's contract: once it has run, every position a front face uses has its
// shade, the scalar rule's (gouraud_vertex_shades), whichever set runs, inside every plane
// or across one, with the light near or far; and where it lights only the marked positions,
// those left out are used by no polygon drawn whole (inside every plane and a front face).
TEST(LightStage, EveryShadeAFrontFaceUsesIsKnown) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  for (const kernels::KernelSet set : test::available_kernel_sets()) {
    const test::WithKernelSet chosen(set);
    for (const double distance : {1.2, 3.0, 10.0, 40.0}) {
      for (const double light_z : {1.0, -1.5}) {  // before the mesh, and behind it
        SceneItem item = torus_lit_per_position(torus);
        item.params.position = Vec3Pos{0, 0, pos_from_units(-distance)};
        item.params.light.position = Vec3Pos{pos_from_units(1), pos_from_units(1), pos_from_units(-distance + light_z)};
        Workspace work;
        const std::string frame = render_items(std::span(&item, 1), 0, work, {.bounds = true, .relight = true});
        Workspace fresh;
        ASSERT_EQ(frame, render_items(std::span(&item, 1), 0, fresh, {})) << distance;
        const std::vector<int32_t> exact = gouraud_vertex_shades(torus, item.params);
        const std::vector<int32_t>& shades = work.shade_cache.at(0).shades;
        ASSERT_EQ(shades.size(), exact.size());
        size_t used = 0, unknown = 0;
        std::vector<bool> front_uses(shades.size(), false);
        for (const Polygon& polygon : torus.polygons) {
          const uint32_t* index = torus.corners.data() + polygon.first;
          const int n = static_cast<int>(polygon.count);
          bool inside = true;
          for (int k = 0; k < n; ++k) inside = inside && (work.outside.empty() || work.outside[index[k]] == 0);
          if (inside && signed_area2(work.screen.data(), index, n) > 0)
            for (int k = 0; k < n; ++k) front_uses[index[k]] = true;
        }
        for (size_t i = 0; i < shades.size(); ++i) {
          if (shades[i] == -1) {
            ++unknown;
            EXPECT_FALSE(front_uses[i]) << kernels::name(set) << ": position " << i << " at " << distance;
          } else {
            EXPECT_EQ(shades[i], exact[i]) << kernels::name(set) << ": position " << i << " at " << distance;
          }
          used += front_uses[i];
        }
        EXPECT_GT(used, shades.size() / 4) << distance;
        if (set != kernels::KernelSet::Avx512 || distance < 2) EXPECT_GT(unknown, shades.size() / 10) << distance;
      }
    }
  }
}

// A mesh moved (not turned) under a sun keeps its light in object space: reused, and the
// frame is a fresh Workspace's.
TEST(Relight, MovingUnderASunReuses) {
  const Mesh torus = prepare_mesh(builtin_shape("torus"));
  SceneItem item{&torus, {}};
  item.params.pitch = angle_from_degrees(40);
  item.params.light = sun();
  Workspace work;
  const SceneSkips skips{.bounds = true, .relight = true};
  DrawStats stats;
  for (int i = 0; i < 10; ++i) {
    item.params.position = Vec3Pos{pos_from_units(0.1 * i), 0, pos_from_units(-3 - 0.2 * i)};
    const std::string frame = render_items(std::span(&item, 1), 0, work, skips, &stats);
    EXPECT_EQ(stats.shades_reused, i > 0 ? 1 : 0);
    Workspace other;
    EXPECT_EQ(frame, render_items(std::span(&item, 1), 0, other, {})) << i;
  }
}

// `mode13 render --explain` says where each object's light is taken and whether it is
// relit; --no-skips turns the relight skip off and draws the same frames.
TEST(Relight, ExplainSaysWhereTheLightIsTaken) {
  mode13::testing::TempDir dir;
  using mode13::testing::run_mode13;
  mode13::testing::RunResult r = run_mode13(
      {"render", "--scene", "assets/scenes/static.toml", "--explain", "--frames", "5", "--indices", dir / "a.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("clip tests skipped; light: a sun, one vector per object (exact); relight: skipped "
                       "while its light in object space is unchanged; ramp 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("object 2 (cube): vertex normals skipped (flat)"), std::string::npos) << r.out;
  r = run_mode13({"render", "--scene", "assets/scenes/static.toml", "--explain", "--no-skips", "--frames", "5",
                  "--indices", dir / "b.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("relight: every frame (--no-skips)"), std::string::npos) << r.out;
  EXPECT_EQ(mode13::testing::read_file(dir / "a.raw"), mode13::testing::read_file(dir / "b.raw"));
  // The default light mode is Auto: several.toml's point light is near every object.
  r = run_mode13({"render", "--scene", "assets/scenes/several.toml", "--explain", "--indices", dir / "c.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("object 1 (torus)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("light: per vertex (distance 6.4 < 44.8 units)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("light: per polygon centroid"), std::string::npos) << r.out;
}
