// scene_file.cpp — scene files (TOML, read with toml++) to objects, and objects to the
// pipeline's SceneItems. Load time only: floating point is allowed here.
#include "mode13/scene_file.hpp"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cctype>
#include <map>
#include <set>

#include <sys/stat.h>

#include "mode13/files.hpp"
#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"
#include "shown.hpp"
#include "scene_table.hpp"
#include "toml_support.hpp"

namespace mode13 {
namespace {

// Positions and the light: within the pipeline's coordinate limit, with room for a mesh.
constexpr double kMaxUnits = 10000;
constexpr double kMaxDegrees = 1e6;
constexpr double kMaxSpin = 360;  // degrees per frame
constexpr size_t kMaxPathBytes = 4096;  // PATH_MAX: no longer name can be opened

using toml_support::count_lines;
using toml_support::fail;
using toml_support::line_of;
using toml_support::type_name;


using toml_support::shortest_text;

struct Reader {
  const std::string& file;
  std::filesystem::path folder;  // paths in the file are relative to it

  [[noreturn]] void bad(const toml::node& node, const std::string& what) const {
    fail(file, line_of(node), what);
  }

  double number(const toml::node& node, const std::string& what, double limit) const {
    const std::string expected = " (expected a number from " + shortest_text(-limit) + " to " +
                                 shortest_text(limit) + ")";
    if (!node.is_number()) bad(node, what + " is " + type_name(node) + expected);
    const double v = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                       : node.as_floating_point()->get();
    if (!std::isfinite(v) || std::abs(v) > limit)
      bad(node, what + " " + shortest_text(v) + " is out of range" + expected);
    return v;
  }

  Vec3d vec3(const toml::node& node, const std::string& what, double limit) const {
    const std::string expected = " (expected [x, y, z], three numbers)";
    const auto* a = node.as_array();
    if (!a) bad(node, what + " is " + type_name(node) + expected);
    if (a->size() != 3) bad(node, what + " has " + std::to_string(a->size()) + " values" + expected);
    Vec3d v;
    for (size_t i = 0; i < 3; ++i) v[i] = number(*a->get(i), what + " value", limit);
    return v;
  }

  int integer(const toml::node& node, const std::string& what, int lo, int hi) const {
    const std::string expected =
        " (expected an integer " + std::to_string(lo) + ".." + std::to_string(hi) + ")";
    if (!node.is_integer()) bad(node, what + " is " + type_name(node) + expected);
    const int64_t v = node.as_integer()->get();
    if (v < lo || v > hi) bad(node, what + " " + std::to_string(v) + " is out of range" + expected);
    return static_cast<int>(v);
  }

  // A string without control characters: a NUL would cut a file name short where it is
  // opened, and the rest would be silently ignored.
  std::string string(const toml::node& node, const std::string& what, const std::string& expected) const {
    const auto* s = node.as_string();
    if (!s) bad(node, what + " is " + type_name(node) + " (expected " + expected + ")");
    for (unsigned char c : s->get())
      if (c < 0x20 || c == 0x7f)
        bad(node, what + " holds control character " + std::to_string(c) + " (expected " + expected + ")");
    return s->get();
  }

  std::string path(const toml::node& node, const std::string& what) const {
    const std::string text = string(node, what, "a file name");
    if (text.empty()) bad(node, what + " is empty (expected a file name)");
    if (text.size() > kMaxPathBytes)
      bad(node, what + " is " + std::to_string(text.size()) + " bytes long (expected a file name of at most " +
                    std::to_string(kMaxPathBytes) + ")");
    const std::filesystem::path p(text);
    return p.is_absolute() ? text : (folder / p).string();
  }

  bool boolean(const toml::node& node, const std::string& what) const {
    if (!node.is_boolean()) bad(node, what + " is " + type_name(node) + " (expected true or false)");
    return node.as_boolean()->get();
  }

  // `materials = { Body = 3, Tyre = "grey" }`: a ramp index or name per material.
  std::vector<MaterialChoice> materials(const toml::node& node) const {
    const std::string expected = " (expected a table of material = ramp, e.g. { Body = 3, Tyre = \"grey\" })";
    const auto* t = node.as_table();
    if (!t) bad(node, "materials is " + type_name(node) + expected);
    std::vector<MaterialChoice> out;
    for (auto&& [key, value] : *t) {
      const std::string what = "material '" + shown(key.str()) + "'";
      if (value.is_integer()) {
        out.push_back({std::string(key.str()), std::to_string(integer(value, what, 0, kRamps - 1))});
      } else if (value.is_string()) {
        out.push_back({std::string(key.str()), value.as_string()->get()});
      } else {
        bad(value, what + " is " + type_name(value) + " (expected a ramp: 0..15 or a ramp name)");
      }
    }
    return out;
  }

  SceneObject object(const toml::table& table) const {
    SceneObject o;
    o.line = line_of(table);
    const toml::node *mesh = nullptr, *shape = nullptr;
    for (auto&& [key, node] : table) {
      const std::string_view k = key.str();
      if (k == "mesh") {
        mesh = &node;
        o.mesh_path = path(node, "mesh");
      } else if (k == "shape") {
        shape = &node;
        o.shape = string(node, "shape", "\"torus\", \"sphere\" or \"cube\"");
        if (o.shape != "torus" && o.shape != "sphere" && o.shape != "cube")
          bad(node, "unknown shape \"" + shown(o.shape) + "\" (expected \"torus\", \"sphere\" or \"cube\")");
      } else if (k == "name") {
        o.name = string(node, "name", "a name of letters, digits, '_', '-' or '.'");
        if (o.name.empty() || o.name.size() > 32 ||
            !std::all_of(o.name.begin(), o.name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; }))
          bad(node, "bad name \"" + shown(o.name) + "\" (expected 1 to 32 letters, digits, '_', '-' or '.')");
        o.name_line = line_of(node);
      } else if (k == "fit") {
        o.fit = boolean(node, "fit");
      } else if (k == "shading") {
        const std::string s = string(node, "shading", "\"flat\" or \"gouraud\"");
        if (s != "flat" && s != "gouraud")
          bad(node, "unknown shading \"" + shown(s) + "\" (expected \"flat\" or \"gouraud\")");
        o.shading = s == "flat" ? Shading::Flat : Shading::Gouraud;
      } else if (k == "position") {
        o.position = vec3(node, "position", kMaxUnits);
      } else if (k == "angles") {
        o.angles = vec3(node, "angles", kMaxDegrees);
      } else if (k == "spin") {
        o.spin = vec3(node, "spin", kMaxSpin);
      } else if (k == "ramp") {
        o.ramp = integer(node, "ramp", 0, kRamps - 1);
        o.ramp_given = true;
      } else if (k == "materials") {
        o.materials = materials(node);
        o.materials_line = line_of(node);
      } else {
        bad(node, "unknown key '" + shown(k) +
                      "' in [[object]] (expected name, mesh, shape, fit, shading, position, angles, "
                      "spin, ramp or materials)");
      }
    }
    if (mesh && shape) bad(*shape, "both mesh and shape (expected one of them)");
    return o;
  }

  void light(const toml::table& table, SceneFile& scene) const {
    for (auto&& [key, node] : table) {
      const std::string_view k = key.str();
      if (k != "sun" && k != "point")
        bad(node, "unknown key '" + shown(k) + "' in [light] (expected sun or point)");
    }
    const toml::node *sun = table.get("sun"), *point = table.get("point");
    if (sun && point)
      bad(line_of(*sun) > line_of(*point) ? *sun : *point, "a second light (expected one of sun or point)");
    for (auto&& [key, node] : table) {
      const std::string_view k = key.str();
      scene.light_kind = k == "sun" ? LightKind::Sun : LightKind::Point;
      scene.light = vec3(node, std::string(k), kMaxUnits);
      if (scene.light_kind == LightKind::Sun && scene.light == Vec3d{0, 0, 0})
        bad(node, "the sun's direction is zero (expected a non-zero vector towards the light)");
    }
  }

  void camera(const toml::table& table, SceneFile& scene) const {
    for (auto&& [key, node] : table) {
      if (key.str() != "background")
        bad(node, "unknown key '" + shown(key.str()) +
                      "' in [camera] (expected background; the camera itself is fixed at the "
                      "origin, looking down -z)");
      scene.background = integer(node, "background", 0, 255);
    }
  }
};

// Each object's name: its own, or its shape's or mesh file's stem, numbered from the second
// of a name on ("torus", "torus2"). Two objects given one name are an error.
void name_objects(SceneFile& scene) {
  std::set<std::string> given;
  for (const SceneObject& o : scene.objects)
    if (o.name_line && !given.insert(o.name).second)
      fail(scene.source, o.name_line, "a second object named \"" + o.name + "\" (expected names of their own)");
  std::set<std::string> taken = given;
  for (SceneObject& o : scene.objects) {
    if (o.name_line) continue;
    std::string base = o.mesh_path.empty() ? o.shape : std::filesystem::path(o.mesh_path).stem().string();
    std::replace_if(base.begin(), base.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.'; }, '_');
    base = base.substr(0, 28);
    if (base.empty()) base = "object";
    o.name = base;
    for (int n = 2; taken.count(o.name); ++n) o.name = base + std::to_string(n);
    taken.insert(o.name);
  }
}

}  // namespace

SceneFile scene_from_table(const toml::table& root, const std::string& name, int end_line) {
  const Reader read{name, std::filesystem::path(name).parent_path()};
  SceneFile scene;
  scene.source = name;
  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k == "object") {
      const toml::array* objects = node.as_array();
      if (!objects || !objects->is_array_of_tables())
        read.bad(node, "object is " + type_name(node) + " (expected [[object]] tables)");
      for (size_t i = 0; i < objects->size(); ++i) {
        const toml::table& table = *objects->get(i)->as_table();
        if (static_cast<int>(i) == kMaxSceneObjects)
          fail(name, line_of(table), "too many objects (expected at most " +
                                         std::to_string(kMaxSceneObjects) + ")");
        scene.objects.push_back(read.object(table));
      }
    } else if (k == "light") {
      if (!node.is_table()) read.bad(node, "light is " + type_name(node) + " (expected a [light] table)");
      read.light(*node.as_table(), scene);
    } else if (k == "camera") {
      if (!node.is_table()) read.bad(node, "camera is " + type_name(node) + " (expected a [camera] table)");
      read.camera(*node.as_table(), scene);
    } else if (k == "ambient") {
      scene.ambient = read.integer(node, "ambient", 0, kMaxShade);
    } else if (k == "palette") {
      scene.palette_path = read.path(node, "palette");
    } else {
      read.bad(node, "unknown key '" + shown(k) +
                         "' (expected [[object]], [light], [camera], ambient or palette)");
    }
  }
  if (scene.objects.empty()) fail(name, end_line, "no [[object]] tables (expected at least one)");
  name_objects(scene);
  return scene;
}

SceneFile parse_scene_file(std::string_view text, const std::string& name) {
  return scene_from_table(toml_support::parse(text, name, "a TOML scene file"), name, count_lines(text) + 1);
}

SceneFile load_scene_file(const std::string& path) { return parse_scene_file(read_file(path), path); }

namespace {

// What makes two objects' meshes the same: the file (by device and inode, however it is
// spelled) or the shape, and how it is loaded.
struct MeshKey {
  std::string source;  // "shape:NAME", "file:DEV:INODE", or the path when it cannot be stat'ed
  bool fit = true;
  bool vertex_normals = true;
  bool ramp_given = false;
  std::vector<std::pair<std::string, std::string>> materials;
  friend bool operator==(const MeshKey&, const MeshKey&) = default;
};

std::string source_of(const SceneObject& o) {
  if (o.mesh_path.empty()) return "shape:" + o.shape;
  struct stat st {};
  if (::stat(o.mesh_path.c_str(), &st) != 0) return "path:" + o.mesh_path;  // load_obj says why
  return "file:" + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

// The object must fit in the pipeline's range at its place, its mesh's radius and all.
void check_in_range(const SceneFile& scene, const SceneObject& o, const Mesh& mesh) {
  DrawParams params;
  params.position = Vec3Pos{pos_from_units(o.position[0]), pos_from_units(o.position[1]),
                            pos_from_units(o.position[2])};
  if (scene_in_range(mesh, params)) return;
  char message[200];
  std::snprintf(message, sizeof message,
                "mesh radius %.6g at this position reaches beyond %.0f units from the camera "
                "(expected radius + |coordinate| at most that; scale the mesh down or drop fit = false)",
                static_cast<double>(mesh.radius) / kPosOne, static_cast<double>(kMaxCoord) / kPosOne);
  fail(scene.source, o.line, message);
}

}  // namespace

SceneMeshes load_scene_file_meshes(const SceneFile& scene, const Palette& palette, Warnings& warnings) {
  SceneMeshes out;
  std::vector<MeshKey> keys;               // of out.meshes
  std::map<std::string, MeshData> loaded;  // each file read once, before fitting
  size_t polygons = 0;
  for (const SceneObject& o : scene.objects) {
    MeshKey key{source_of(o), o.fit, o.shading == Shading::Gouraud, o.ramp_given, {}};
    for (const MaterialChoice& m : o.materials) key.materials.emplace_back(m.material, m.ramp);
    size_t index = static_cast<size_t>(std::find(keys.begin(), keys.end(), key) - keys.begin());
    if (index == keys.size()) {
      auto file = loaded.find(key.source);
      if (file == loaded.end()) {
        MeshData read = o.mesh_path.empty() ? builtin_shape(o.shape) : load_obj(o.mesh_path, warnings);
        file = loaded.emplace(key.source, std::move(read)).first;
      }
      MeshData data = file->second;
      if (!o.mesh_path.empty() && o.fit) fit_unit(data);
      try {
        assign_ramps(data, palette, o.materials, o.ramp_given);
      } catch (const std::invalid_argument& e) {
        std::string what = e.what();
        if (what.rfind("--material ", 0) == 0) what = "materials: " + what.substr(what.find(": ") + 2);
        fail(scene.source, o.materials_line, what);
      }
      out.meshes.push_back(prepare_mesh(data, {.vertex_normals = o.shading == Shading::Gouraud}));
      keys.push_back(std::move(key));
      polygons += out.meshes.back().polygons.size();
      if (polygons > kMaxScenePolygons) {
        fail(scene.source, o.line,
             "the scene's meshes hold " + std::to_string(polygons) + " polygons with this object's (expected at most " +
                 std::to_string(kMaxScenePolygons) + " in all; objects of one mesh count it once)");
      }
    }
    out.of_object.push_back(static_cast<uint32_t>(index));
    check_in_range(scene, o, out.meshes[index]);
  }
  return out;
}

SceneMeshes load_scene_file_meshes(const SceneFile& scene, Warnings& warnings) {
  return load_scene_file_meshes(scene, load_scene_file_palette(scene), warnings);
}

Palette load_scene_file_palette(const SceneFile& scene) {
  return scene.palette_path.empty() ? default_palette() : load_palette(scene.palette_path);
}

std::vector<SceneItem> scene_items(const SceneFile& scene, const SceneMeshes& meshes, int frame_index) {
  Light light;
  light.kind = scene.light_kind;
  const auto [x, y, z] = scene.light;
  if (light.kind == LightKind::Sun) {
    // As draw_params (scene.cpp) does it, so that one object draws what `mode13 render` does.
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!(length > 0) || !std::isfinite(length))
      throw LoadError(scene.source + ": the sun's direction must be a non-zero finite vector");
    auto unit = [&](double c) { return Q12::from_raw(static_cast<int32_t>(std::lround(c / length * kQ12One))); };
    light.direction = {unit(x), unit(y), unit(z)};
  } else {
    light.position = {pos_from_units(x), pos_from_units(y), pos_from_units(z)};
  }
  std::vector<SceneItem> items;
  items.reserve(scene.objects.size());
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& o = scene.objects[k];
    SceneItem item;
    item.mesh = &meshes[k];
    DrawParams& p = item.params;
    p.yaw = angle_from_degrees(o.angles[0] + o.spin[0] * frame_index);
    p.pitch = angle_from_degrees(o.angles[1] + o.spin[1] * frame_index);
    p.roll = angle_from_degrees(o.angles[2] + o.spin[2] * frame_index);
    p.position = Vec3Pos{pos_from_units(o.position[0]), pos_from_units(o.position[1]),
                         pos_from_units(o.position[2])};
    p.distance = -p.position->z;
    p.shading = o.shading;
    p.ambient = scene.ambient;
    p.ramp = o.ramp;
    p.light = light;
    if (light.kind == LightKind::Point && light.position == *p.position)
      fail(scene.source, o.line, "the point light sits at this object's centre (expected it elsewhere)");
    items.push_back(item);
  }
  return items;
}

}  // namespace mode13
