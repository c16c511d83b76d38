#pragma once
// mode13/scene.hpp — the scene options of the command line (docs/design.md), in the user's units
// (degrees, doubles), and their conversion to the pipeline's DrawParams. Load time only.
#include <optional>
#include <string>

#include <vector>

#include "mode13/materials.hpp"
#include "mode13/mesh.hpp"
#include "mode13/mesh_data.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"

namespace mode13 {

// Degrees to a binary angle, rounded to nearest, wrapped to one turn; std::invalid_argument
// for NaN or an infinity.
Angle angle_from_degrees(double degrees);

// A length in units to kPosBits fixed point, rounded to nearest.
int32_t pos_from_units(double units);

// "X,Y,Z": three finite numbers separated by commas (the --light and --sun values). False,
// with `out` unspecified, for anything else.
bool parse_vec3(const std::string& text, Vec3d& out);

struct SceneOptions {
  std::string mesh_path;          // empty: the built-in `shape`
  std::string shape = "torus";    // torus | sphere | cube
  Shading shading = Shading::Gouraud;
  double yaw = 0, pitch = 0, roll = 0;  // degrees
  double distance = 3;
  LightKind light_kind = LightKind::Sun;
  Vec3d light = {-1, 1, 1};       // Point: position; Sun: direction towards the light
  int ambient = 3;
  int ramp = 1;
  bool ramp_given = false;        // --ramp given: the whole object in `ramp` (materials.hpp)
  std::vector<MaterialChoice> materials;  // --material NAME=RAMP
  std::string palette_path;       // empty: the built-in palette
  bool fit = true;
  Quality quality;                // the pipeline's run-time knobs (quality.hpp); default: none moved
  int pos_bits = kPosBits;        // the mesh's position fraction bits (PrepareOptions)
};

// The spin animation of docs/design.md: frame i is at yaw + 0.7 i and pitch + 0.45 i degrees.
inline constexpr double kSpinYawPerFrame = 0.7;
inline constexpr double kSpinPitchPerFrame = 0.45;

// Loads (or builds) and prepares the mesh the options name, its materials given ramps of
// `palette` (assign_ramps; their ramps into *ramps when asked); warnings are appended.
// LoadError when the mesh, at options.distance, is beyond the pipeline's range
// (scene_in_range: radius + distance at most 16384 units); std::invalid_argument for a
// --material that names no material or ramp.
Mesh load_scene_mesh(const SceneOptions& options, const Palette& palette, Warnings& warnings,
                     std::vector<MaterialRamp>* ramps = nullptr);
// The same with the options' own palette (load_scene_palette).
Mesh load_scene_mesh(const SceneOptions& options, Warnings& warnings);

// The loaded palette, or the built-in one.
Palette load_scene_palette(const SceneOptions& options);

// DrawParams of spin frame `frame_index`. Throws std::invalid_argument for a zero sun
// direction or a point light at the object's centre.
DrawParams draw_params(const SceneOptions& options, int frame_index);

}  // namespace mode13
