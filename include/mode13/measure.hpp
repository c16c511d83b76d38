#pragma once
// mode13/measure.hpp — the engine against the reference, for one quality setting on one
// scene: the instrument of `mode13 bench` and of the quality tests (library
// mode13_reference; floating point allowed).
//
// CONVENTIONS
//   A scene is a double mesh as drawn, its shading, light and ambient, a distance and a list
//   of poses (yaw, pitch, roll in degrees). The reference frames of every pose are drawn once.
//   Errors over the poses: coverage, shade and box means and p99s are the means over the
//   poses' frames, maxima the maximum; geometry errors are over every position in front of
//   the near plane and inside the guard band (screen, pixels) and over every normal that
//   lights something (vertex normals for Gouraud, face normals for flat), degrees.
//   Normal error: the normal the engine lights with, carried into view space — R n with the
//   engine's own matrix (sine table and Q12 rounding included) when the light is turned into
//   object space, the engine's turned normal otherwise — against the exact view normal.
#include <span>
#include <string>
#include <vector>

#include "mode13/error_metrics.hpp"
#include "mode13/mesh.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/quality.hpp"
#include "mode13/reference.hpp"

namespace mode13 {

struct MeasureScene {
  std::string name;
  MeshData mesh;  // as drawn (already fitted, or not)
  Shading shading = Shading::Gouraud;
  LightKind light_kind = LightKind::Sun;
  Vec3d light = {-1, 1, 1};
  int ambient = 3;
  double distance = 3;
  std::vector<Vec3d> poses;  // yaw, pitch, roll (degrees)
};

// A point of the quality space: the run-time knobs and the mesh's position bits.
struct Setting {
  std::string name;
  Quality quality;
  int pos_bits = kPosBits;
};

struct SettingError {
  double coverage_percent = 0;
  ErrorStats shade, box;
  double position_mean_px = 0, position_max_px = 0;
  double normal_mean_deg = 0, normal_max_deg = 0;
};

class Yardstick {
 public:
  explicit Yardstick(MeasureScene scene);

  const MeasureScene& scene() const { return scene_; }
  // The mesh prepared with pos_bits (cached).
  const Mesh& mesh(int pos_bits);
  // The engine's parameters of pose i (ramp 1 over background 0) with the setting's quality.
  DrawParams params(size_t pose, const Quality& quality) const;
  // Renders every pose with the setting and compares it with the reference.
  SettingError measure(const Setting& setting);

 private:
  MeasureScene scene_;
  std::vector<ReferenceFrame> reference_;      // the seed's edge-and-span Gouraud
  std::vector<ReferenceFrame> reference_fan_;  // GL's fan (GouraudRule::Fan), drawn when first asked
  const ReferenceFrame& reference(size_t pose, GouraudRule rule);
  ReferenceScene reference_scene(const Vec3d& pose, bool fan) const;
  std::vector<std::pair<int, Mesh>> meshes_;
};

// The clock of `mode13 bench` (and the web build's): ns a frame of render_frame (clear and
// draw) over every pose's params, each drawn `repeat` times, into the given buffers.
double time_frames(const Mesh& mesh, std::span<const DrawParams> params, int repeat, Frame& frame,
                   DepthBuffer& depth, Workspace& work);

// The settings `mode13 bench` measures: the defaults, each knob moved alone, and a few
// combinations.
std::vector<Setting> standard_settings();

// The scenes of `mode13 bench`: torus, heavy_torus (128 x 64 quads), sphere, cube (flat) and
// l_prism (assets_dir/l_prism.obj, non-convex, depth-tested), each with `poses` poses.
std::vector<MeasureScene> standard_scenes(const std::string& assets_dir, int poses);

}  // namespace mode13
