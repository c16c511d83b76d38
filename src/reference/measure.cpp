// The engine against the reference (measure.hpp).
#include "mode13/measure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "mode13/obj.hpp"
#include "mode13/prepare.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

namespace mode13 {
namespace {

Vec3d to_double(Vec3Q12 v) {
  return {v.x.raw() / double(kQ12One), v.y.raw() / double(kQ12One), v.z.raw() / double(kQ12One)};
}

// R n in double with the engine's matrix entries.
Vec3d turn(const Mat3& r, const Vec3d& n) {
  Vec3d out{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) out[i] += r.m[i][k].raw() / double(kQ12One) * n[k];
  return out;
}

}  // namespace

double time_frames(const Mesh& mesh, std::span<const DrawParams> params, int repeat, Frame& frame,
                   DepthBuffer& depth, Workspace& work) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  for (int r = 0; r < repeat; ++r)
    for (const DrawParams& p : params) render_frame(mesh, p, 0, frame, depth, work);
  return std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
         (repeat * double(params.size()));
}

Yardstick::Yardstick(MeasureScene scene) : scene_(std::move(scene)) {
  for (const Vec3d& pose : scene_.poses) reference_.push_back(render_reference(reference_scene(pose, false)));
}

// The reference renderer's scene of one pose, under GL's fan rule or the edge-and-span rule.
ReferenceScene Yardstick::reference_scene(const Vec3d& pose, bool fan) const {
  ReferenceScene r;
  r.mesh = &scene_.mesh;
  r.shading = scene_.shading;
  r.yaw = pose[0];
  r.pitch = pose[1];
  r.roll = pose[2];
  r.distance = scene_.distance;
  r.light_kind = scene_.light_kind == LightKind::Sun ? ReferenceLight::Sun : ReferenceLight::Point;
  r.light = scene_.light;
  r.ambient = scene_.ambient;
  r.fan = fan;
  return r;
}

// The reference of pose i under the setting's Gouraud rule: each rule is measured against
// its own exact version (docs/design.md: both are valid Gouraud; the two agree on triangles).
const ReferenceFrame& Yardstick::reference(size_t pose, GouraudRule rule) {
  if (rule == GouraudRule::EdgeAndSpan || scene_.shading != Shading::Gouraud) return reference_[pose];
  if (reference_fan_.empty()) {
    for (const Vec3d& p : scene_.poses) reference_fan_.push_back(render_reference(reference_scene(p, true)));
  }
  return reference_fan_[pose];
}

const Mesh& Yardstick::mesh(int pos_bits) {
  for (const auto& [bits, mesh] : meshes_)
    if (bits == pos_bits) return mesh;
  meshes_.emplace_back(pos_bits, prepare_mesh(scene_.mesh, {.vertex_normals = true, .pos_bits = pos_bits}));
  return meshes_.back().second;
}

DrawParams Yardstick::params(size_t pose, const Quality& quality) const {
  SceneOptions options;
  options.shading = scene_.shading;
  options.yaw = scene_.poses[pose][0];
  options.pitch = scene_.poses[pose][1];
  options.roll = scene_.poses[pose][2];
  options.distance = scene_.distance;
  options.light_kind = scene_.light_kind;
  options.light = scene_.light;
  options.ambient = scene_.ambient;
  options.ramp = 1;
  DrawParams p = draw_params(options, 0);
  p.quality = quality;
  return p;
}

SettingError Yardstick::measure(const Setting& setting) {
  const Mesh& m = mesh(setting.pos_bits);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  SettingError out;
  std::vector<double> position_errors, normal_errors;
  const bool gouraud = scene_.shading == Shading::Gouraud;
  for (size_t pose = 0; pose < scene_.poses.size(); ++pose) {
    const DrawParams p = params(pose, setting.quality);
    render_frame(m, p, 0, *frame, *depth, work);
    const ReferenceFrame& ref = reference(pose, setting.quality.gouraud_rule);
    const FrameError e = compare_images(shade_image(*frame), ref.image);
    out.coverage_percent += e.coverage_mismatch_percent;
    out.shade.mean += e.shade.mean;
    out.shade.p99 += e.shade.p99;
    out.shade.max = std::max(out.shade.max, e.shade.max);
    out.shade.count += e.shade.count;
    out.box.mean += e.box.mean;
    out.box.p99 += e.box.p99;
    out.box.max = std::max(out.box.max, e.box.max);
    out.box.count += e.box.count;

    const double sub = std::ldexp(1.0, setting.quality.subpixel_bits);
    for (size_t i = 0; i < m.positions.size(); ++i) {
      if (work.outside[i] != 0 || !ref.in_front[i]) continue;
      position_errors.push_back(std::hypot(work.screen[i].x / sub - ref.screen[i][0],
                                           work.screen[i].y / sub - ref.screen[i][1]));
    }
    const Mat3 r = rotation(p.pitch, p.yaw, p.roll, setting.quality.sine_bits);
    auto engine_view_normal = [&](Vec3Q12 n) {
      if (setting.quality.normal_mode == NormalMode::LightInObjectSpace) return turn(r, to_double(n));
      return to_double(lighting_normal(r, n, setting.quality.normal_mode));
    };
    if (gouraud) {
      std::vector<uint8_t> used(m.positions.size(), 0);
      for (uint32_t c : m.corners) used[c] = 1;
      for (size_t i = 0; i < m.positions.size(); ++i)
        if (used[i])
          normal_errors.push_back(angle_degrees(engine_view_normal(m.vertex_normals[i]),
                                                ref.vertex_normals_view[i]));
    } else {
      for (size_t k = 0; k < m.polygons.size(); ++k)
        normal_errors.push_back(angle_degrees(engine_view_normal(m.polygons[k].normal),
                                              ref.face_normals_view[k]));
    }
  }
  const double poses = static_cast<double>(std::max<size_t>(1, scene_.poses.size()));
  out.coverage_percent /= poses;
  out.shade.mean /= poses;
  out.shade.p99 /= poses;
  out.box.mean /= poses;
  out.box.p99 /= poses;
  const ErrorStats pos = error_stats(std::move(position_errors));
  const ErrorStats nor = error_stats(std::move(normal_errors));
  out.position_mean_px = pos.mean;
  out.position_max_px = pos.max;
  out.normal_mean_deg = nor.mean;
  out.normal_max_deg = nor.max;
  return out;
}

std::vector<Setting> standard_settings() {
  std::vector<Setting> out;
  auto add = [&](std::string name, auto change, int pos_bits = kPosBits) {
    Setting s;
    s.name = std::move(name);
    change(s.quality);
    s.pos_bits = pos_bits;
    out.push_back(s);
  };
  auto same = [](Quality&) {};
  add("default", same);
  for (int bits : {2, 3, 6, 8})
    add("subpixel=" + std::to_string(bits), [bits](Quality& q) { q.subpixel_bits = bits; });
  for (int bits : {4, 8, 12})
    add("shade=" + std::to_string(bits), [bits](Quality& q) { q.shade_bits = bits; });
  for (int bits : {6, 8, 10})
    add("sine=" + std::to_string(bits), [bits](Quality& q) { q.sine_bits = bits; });
  for (int bits : {8, 10, 12}) add("pos=" + std::to_string(bits), same, bits);
  add("light=polygon", [](Quality& q) { q.light_mode = LightMode::PerPolygon; });
  add("light=vertex", [](Quality& q) { q.light_mode = LightMode::PerVertex; });
  add("light=object", [](Quality& q) { q.light_mode = LightMode::PerObject; });
  add("normals=rotate", [](Quality& q) { q.normal_mode = NormalMode::RotateNormals; });
  add("normals=renorm", [](Quality& q) { q.normal_mode = NormalMode::RotateAndRenormalize; });
  add("gouraud=edge-span", [](Quality& q) { q.gouraud_rule = GouraudRule::EdgeAndSpan; });
  add("dither", [](Quality& q) { q.dither = true; });
  add("dither+light=vertex", [](Quality& q) {
    q.dither = true;
    q.light_mode = LightMode::PerVertex;
  });
  add("light=vertex+subpixel=8", [](Quality& q) {
    q.light_mode = LightMode::PerVertex;
    q.subpixel_bits = 8;
  });
  add("coarse", [](Quality& q) {
    q.subpixel_bits = 2;
    q.shade_bits = 8;
    q.sine_bits = 8;
  }, 10);
  return out;
}

std::vector<MeasureScene> standard_scenes(const std::string& assets_dir, int poses) {
  std::vector<Vec3d> pose_list;
  for (int i = 0; i < poses; ++i)
    pose_list.push_back({30.0 + 37.0 * i, 20.0 + 23.0 * i, 10.0 * i});
  std::vector<MeasureScene> out;
  auto add = [&](std::string name, MeshData mesh, Shading shading, LightKind kind, Vec3d light,
                 int ambient) {
    MeasureScene s;
    s.name = std::move(name);
    s.mesh = std::move(mesh);
    s.shading = shading;
    s.light_kind = kind;
    s.light = light;
    s.ambient = ambient;
    s.poses = pose_list;
    out.push_back(std::move(s));
  };
  add("torus", make_torus(), Shading::Gouraud, LightKind::Sun, {-1, 1, 1}, 3);
  add("heavy_torus", make_torus(128, 64), Shading::Gouraud, LightKind::Point, {1.5, 1.5, -1}, 2);
  add("sphere", make_sphere(), Shading::Gouraud, LightKind::Point, {2, 1, 1}, 2);
  add("cube", make_cube(), Shading::Flat, LightKind::Sun, {0.2, 0.5, 1}, 3);
  Warnings warnings;
  MeshData prism = load_obj(assets_dir + "/l_prism.obj", warnings);
  fit_unit(prism);
  add("l_prism", std::move(prism), Shading::Gouraud, LightKind::Point, {-1, 1, 0}, 4);
  return out;
}

}  // namespace mode13
