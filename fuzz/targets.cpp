// fuzz/targets.cpp — the fuzz targets' bodies (targets.hpp).
#include "targets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/obj.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/ramp_spec.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

namespace mode13::fuzz {
namespace {

[[noreturn]] void broken(const std::string& what) {
  std::fprintf(stderr, "fuzz: invariant broken: %s\n", what.c_str());
  std::abort();
}

void expect_named(const std::exception& e, const std::string& name) {
  if (std::string_view(e.what()).substr(0, name.size()) != name)
    broken("message does not name " + name + ": " + e.what());
}

// A frame fenced by guard bytes, reused between inputs.
constexpr size_t kFence = 256;
constexpr uint8_t kCanary = 0xA5;
struct Target {
  uint8_t before[kFence];
  Frame frame;
  uint8_t after[kFence];
  DepthBuffer depth;
  Workspace work;
  Target() {
    for (size_t i = 0; i < kFence; ++i) before[i] = after[i] = kCanary;
  }
};

Target& target() {
  static auto t = std::make_unique<Target>();
  return *t;
}

void draw_checked(const Mesh& mesh, const DrawParams& p) {
  Target& t = target();
  render_frame(mesh, p, 0, t.frame, t.depth, t.work);
  for (size_t i = 0; i < kFence; ++i)
    if (t.before[i] != kCanary || t.after[i] != kCanary) broken("write outside the frame");
  for (uint8_t v : t.frame.pixels) {
    if (v != 0 && (v / kShadesPerRamp != p.ramp || v % kShadesPerRamp < p.ambient))
      broken("pixel " + std::to_string(v) + " outside ramp " + std::to_string(p.ramp));
  }
}

uint32_t hash(const uint8_t* data, size_t size) {
  uint32_t h = 2166136261u;  // FNV-1a
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

}  // namespace

void obj(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.obj";
  Warnings warnings;
  MeshData loaded;
  // Libraries without a disk: `m.mtl` is found, any other name is not.
  const MtlReader read_mtl = [](const std::string& library) {
    if (library != "m.mtl") return MtlText{false, library + ": not found", {}};
    return MtlText{true, "m.mtl", "newmtl A\nKd 1 0 0\nnewmtl B\nKd 0.5\n"};
  };
  try {
    loaded = parse_obj(std::string_view(reinterpret_cast<const char*>(data), size), name, warnings,
                       read_mtl);
  } catch (const LoadError& e) {
    expect_named(e, name);
    return;
  }
  for (const PolygonData& poly : loaded.polygons) {
    if (poly.corners.size() < 3 || poly.corners.size() > static_cast<size_t>(kMaxPolygonCorners))
      broken("polygon of " + std::to_string(poly.corners.size()) + " corners after cleaning");
    for (uint32_t c : poly.corners)
      if (c >= loaded.positions.size()) broken("corner index out of range after parsing");
    if (poly.material != kNoMaterial &&
        (poly.material < 0 || static_cast<size_t>(poly.material) >= loaded.materials.size()))
      broken("polygon material " + std::to_string(poly.material) + " out of range");
  }
  const uint32_t h = hash(data, size);
  for (bool fit : {true, false}) {
    MeshData mesh_data = loaded;
    if (fit) fit_unit(mesh_data);
    Mesh mesh;
    try {
      mesh = prepare_mesh(mesh_data);
    } catch (const LoadError& e) {
      expect_named(e, name);
      continue;
    }
    DrawParams p;
    p.pitch = Angle{h};
    p.yaw = Angle{h * 2654435761u};
    p.roll = Angle{h >> 7};
    p.distance = fit ? (h % 8 == 0 ? kPosOne / 4 : 3 * kPosOne) : static_cast<int32_t>(h % (4 * kPosOne));
    if (!scene_in_range(mesh, p)) continue;
    p.ambient = static_cast<int>(h % 16);
    p.ramp = static_cast<int>((h >> 4) % 16);
    p.light.direction = {Q12::from_raw(-2365), Q12::from_raw(2365), Q12::from_raw(2365)};
    p.shading = Shading::Flat;
    draw_checked(mesh, p);
    p.shading = Shading::Gouraud;
    p.depth_test = DepthTest::On;
    p.light.kind = LightKind::Point;
    p.light.position = {kPosOne, 2 * kPosOne, kPosOne};
    if (p.light.position != Vec3Pos{0, 0, -p.distance}) draw_checked(mesh, p);
  }
}

void mtl(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Warnings warnings;
  std::vector<MaterialData> materials;
  try {
    materials = parse_mtl(text, "fuzz.mtl", warnings);
  } catch (const LoadError& e) {
    expect_named(e, "fuzz.mtl:");
  }
  for (const MaterialData& m : materials) {
    if (m.name.empty()) broken("a material without a name");
    for (double v : m.kd)
      if (!(v >= 0 && v <= 1)) broken("Kd " + std::to_string(v) + " outside 0..1 accepted");
  }
  const MtlReader read_mtl = [&](const std::string& library) {
    if (library != "fuzz.mtl") return MtlText{false, library + ": not found", {}};
    return MtlText{true, "fuzz.mtl", std::string(text)};
  };
  const std::string obj =
      "mtllib fuzz.mtl gone.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\n"
      "usemtl " + (materials.empty() ? std::string("A") : materials.front().name) +
      "\nf 1 3 4\nusemtl no such name\nf 2 3 4 1\n";
  MeshData mesh;
  try {
    mesh = parse_obj(obj, "fuzz.obj", warnings, read_mtl);
  } catch (const LoadError& e) {
    if (!materials.empty()) broken(std::string("parse_obj refused a library parse_mtl read: ") + e.what());
    expect_named(e, "fuzz.mtl:");
    return;
  }
  if (mesh.materials.size() != materials.size()) broken("parse_obj read other materials than parse_mtl");
  for (const PolygonData& p : mesh.polygons) {
    if (p.material != kNoMaterial && static_cast<size_t>(p.material) >= mesh.materials.size())
      broken("polygon material out of range");
  }
}

void palette(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.pal";
  Palette read;
  try {
    read = parse_palette(std::string_view(reinterpret_cast<const char*>(data), size), name);
  } catch (const LoadError& e) {
    expect_named(e, name);
    return;
  }
  const Palette gpl = parse_palette(format_gpl(read), "again.gpl");
  if (gpl.colors != read.colors) broken("a palette read does not write and read back as .gpl");
  const Palette jasc = parse_palette(format_jasc(read), "again.pal");
  if (jasc.colors != read.colors) broken("a palette read does not write and read back as JASC-PAL");
}

void vec3(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Vec3d v{};
  if (!parse_vec3(text, v)) return;
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    broken("parse_vec3 accepted a non-finite number");
  SceneOptions o;
  o.shape = "cube";
  o.light = v;
  o.light_kind = size % 2 ? LightKind::Point : LightKind::Sun;
  // The command line's ranges: angles within +-1e6 degrees, distance 0..10000.
  if (std::abs(v[0]) <= 1e6) o.yaw = v[0];
  if (std::abs(v[1]) <= 1e6) o.pitch = v[1];
  if (std::abs(v[2]) <= 1e4) o.distance = std::abs(v[2]);
  Warnings warnings;
  try {
    const Mesh mesh = load_scene_mesh(o, warnings);
    draw_checked(mesh, draw_params(o, static_cast<int>(size % 1000)));
  } catch (const std::invalid_argument&) {
    // a zero sun, a light at the object's centre, a length beyond the range: usage errors
  } catch (const LoadError& e) {
    expect_named(e, "cube");
  }
}

void scene(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.toml";
  SceneFile file;
  try {
    file = parse_scene_file(std::string_view(reinterpret_cast<const char*>(data), size), name);
  } catch (const LoadError& e) {
    expect_named(e, name + ":");
    return;
  }
  if (file.objects.empty() || file.objects.size() > static_cast<size_t>(kMaxSceneObjects))
    broken(std::to_string(file.objects.size()) + " objects accepted");
  // Files named in the scene are not the fuzzer's to open: only built-in shapes are drawn.
  if (!file.palette_path.empty()) return;
  for (const SceneObject& o : file.objects)
    if (!o.mesh_path.empty()) return;
  Warnings warnings;
  try {
    const SceneMeshes meshes = load_scene_file_meshes(file, default_palette(), warnings);
    const int frame_index = static_cast<int>(hash(data, size) % 1000);
    const std::vector<SceneItem> items = scene_items(file, meshes, frame_index);
    Target& t = target();
    render_scene(items, static_cast<uint8_t>(file.background), t.frame, t.depth, t.work);
    for (size_t i = 0; i < kFence; ++i)
      if (t.before[i] != kCanary || t.after[i] != kCanary) broken("write outside the frame");
  } catch (const LoadError& e) {
    expect_named(e, name + ":");
  }
}

void ramp_spec(const uint8_t* data, size_t size) {
  const std::string name = "fuzz.toml";
  RampSpec spec;
  try {
    spec = parse_ramp_spec(std::string_view(reinterpret_cast<const char*>(data), size), name);
  } catch (const LoadError& e) {
    expect_named(e, name + ":");
    return;
  }
  if (spec.ramps.size() != static_cast<size_t>(kRamps)) broken("a spec of " + std::to_string(spec.ramps.size()) + " ramps");
  const Palette built = build_palette(spec);
  // What is written reads back as the same spec, and builds the same palette.
  RampSpec again;
  try {
    again = parse_ramp_spec(format_ramp_spec(spec), "again.toml");
  } catch (const LoadError& e) {
    broken(std::string("a spec read does not read back once written: ") + e.what());
  }
  if (build_palette(again).colors != built.colors) broken("a spec written and read back builds another palette");
}

}  // namespace mode13::fuzz
