#include "mode13/scene.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {

namespace {

// A length for a message: %g's six digits, so that 1e300 is not 301 of them.
std::string shortest_units(double units) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", units);
  return text;
}

}  // namespace

Angle angle_from_degrees(double degrees) {
  if (!std::isfinite(degrees)) throw std::invalid_argument("angle " + std::to_string(degrees) + " degrees is not a finite number");
  const double turns = degrees / 360.0;
  const double fraction = turns - std::floor(turns);  // [0, 1)
  return Angle{static_cast<uint32_t>(static_cast<uint64_t>(std::llround(fraction * 4294967296.0)))};
}

int32_t pos_from_units(double units) {
  if (!(std::abs(units) < static_cast<double>(kMaxCoord) / kPosOne))
    throw std::invalid_argument("length " + shortest_units(units) + " is beyond the limit of ±" +
                                std::to_string(kMaxCoord / kPosOne) + " units");
  return static_cast<int32_t>(std::lround(units * kPosOne));
}

bool parse_vec3(const std::string& text, Vec3d& out) {
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  in >> out[0] >> comma1 >> out[1] >> comma2 >> out[2];
  if (!in || comma1 != ',' || comma2 != ',' || !(in >> std::ws).eof()) return false;
  return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

Mesh load_scene_mesh(const SceneOptions& options, const Palette& palette, Warnings& warnings,
                     std::vector<MaterialRamp>* ramps) {
  MeshData data;
  if (options.mesh_path.empty()) {
    data = builtin_shape(options.shape);  // built-in shapes keep their stated size
  } else {
    data = load_obj(options.mesh_path, warnings);
    if (options.fit) fit_unit(data);
  }
  std::vector<MaterialRamp> assigned = assign_ramps(data, palette, options.materials, options.ramp_given);
  if (ramps) *ramps = std::move(assigned);
  Mesh mesh = prepare_mesh(data, {.vertex_normals = options.shading == Shading::Gouraud,
                                  .pos_bits = options.pos_bits});
  // The pipeline's one range limit (scene_in_range): the farthest point of the object from
  // the camera, radius + distance, within kMaxCoord units in every direction.
  DrawParams params;
  params.distance = pos_from_units(options.distance);
  if (!scene_in_range(mesh, params)) {
    const double limit = static_cast<double>(kMaxCoord) / kPosOne;
    char message[200];
    std::snprintf(message, sizeof message,
                  ": mesh radius %.6g at distance %.6g reaches %.6g units from the camera "
                  "(expected radius + distance at most %.0f; scale the mesh down or drop --no-fit)",
                  static_cast<double>(mesh.radius) / kPosOne, options.distance,
                  static_cast<double>(mesh.radius) / kPosOne + std::abs(options.distance), limit);
    throw LoadError(data.source + message);
  }
  return mesh;
}

Mesh load_scene_mesh(const SceneOptions& options, Warnings& warnings) {
  return load_scene_mesh(options, load_scene_palette(options), warnings);
}

Palette load_scene_palette(const SceneOptions& options) {
  return options.palette_path.empty() ? default_palette() : load_palette(options.palette_path);
}

DrawParams draw_params(const SceneOptions& options, int frame_index) {
  DrawParams p;
  p.yaw = angle_from_degrees(options.yaw + kSpinYawPerFrame * frame_index);
  p.pitch = angle_from_degrees(options.pitch + kSpinPitchPerFrame * frame_index);
  p.roll = angle_from_degrees(options.roll);
  p.distance = pos_from_units(options.distance);
  p.shading = options.shading;
  p.ambient = options.ambient;
  p.ramp = options.ramp;
  p.quality = options.quality;
  p.light.kind = options.light_kind;
  const auto [x, y, z] = options.light;
  if (options.light_kind == LightKind::Sun) {
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!(length > 0) || !std::isfinite(length))
      throw std::invalid_argument("the sun's direction must be a non-zero finite vector");
    auto unit = [&](double c) { return Q12::from_raw(static_cast<int32_t>(std::lround(c / length * kQ12One))); };
    p.light.direction = {unit(x), unit(y), unit(z)};
  } else {
    p.light.position = {pos_from_units(x), pos_from_units(y), pos_from_units(z)};
    if (p.light.position == Vec3Pos{0, 0, -p.distance})
      throw std::invalid_argument("the point light sits at the object's centre");
  }
  return p;
}

}  // namespace mode13
