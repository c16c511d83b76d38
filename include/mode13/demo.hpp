#pragma once
// mode13/demo.hpp — the library at a demo's level, in units (units.hpp): models loaded with
// their materials, a scene of objects under one light, and a renderer that owns the frame.
// Underneath it is the fixed-point pipeline (pipeline.hpp), which every call here reaches
// through the same conversions as the command line, so the frames are `mode13 render`'s.
//
// CONVENTIONS
//   Model     a mesh ready to draw, immutable and checked where it is made; copies share
//             it. Its polygons' ramps come from its materials, mapped to the palette given
//             when it was loaded (materials.hpp: by name, else by the nearest colour), as
//             the command line maps them; polygons without one take the object's ramp.
//   Scene     one palette, one light, one ambient shade and one background for every
//             object, as in a scene file (docs/scenes.md).
//   Object    a model at a place (view space, units) turned by yaw, pitch and roll
//             (degrees): v_view = T(place) Rx(pitch) Ry(yaw) Rz(roll) v (docs/design.md).
//   Errors    a file that cannot be read or parsed: LoadError naming file:line. Anything
//             out of range — an ambient, a ramp, a background index, a place too far, a
//             point light at an object's centre, an object without a model — is
//             std::invalid_argument naming the object ("object 2: ...") and the value.
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/materials.hpp"
#include "mode13/mesh.hpp"
#include "mode13/mesh_data.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/units.hpp"

namespace mode13 {

struct ModelOptions {
  bool fit = true;        // centred and scaled to radius 1 (load_mesh only: shapes keep their size)
  bool materials = true;  // false: every polygon in the object's ramp (mode13 render --ramp)
  std::vector<MaterialChoice> choices;  // a material's ramp by hand (--material NAME=RAMP)
  bool vertex_normals = true;           // false: the model can be drawn flat only
};

class Model {
 public:
  Model() = default;  // no mesh: drawing an object of it is std::invalid_argument

  // A model of `data` (a mesh as loaded), its materials mapped to `palette`'s ramps.
  // options.fit applies here too. LoadError for a mesh beyond the fixed-point format,
  // std::invalid_argument for a choice naming no material or ramp.
  Model(MeshData data, const Palette& palette, const ModelOptions& options = {});

  bool empty() const { return !data_; }
  const Mesh& mesh() const;  // std::logic_error for an empty model
  // Each material's ramp and why (RampReason), in the file's order.
  const std::vector<MaterialRamp>& materials() const;
  // What loading warned about (file:line each): polygons split, dropped or reversed.
  const Warnings& warnings() const;

  struct Data;  // what copies share

 private:
  explicit Model(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  friend Model load_mesh(const std::string&, const Palette&, const ModelOptions&);
  std::shared_ptr<const Data> data_;
};

// An OBJ file and its materials (`mtllib`, `usemtl`, the .mtl's Kd) mapped to `palette`'s
// ramps, fitted unless options.fit is false.
Model load_mesh(const std::string& path, const Palette& palette, const ModelOptions& options = {});

// A built-in shape, "torus", "sphere" or "cube" (shapes.hpp), at its own size, in the
// object's ramp. std::invalid_argument for any other name.
Model shape_model(std::string_view name, const ModelOptions& options = {});

// The scene's one light: a sun (the direction towards it, any non-zero length, normalised
// here) or a point light at a place in view space.
struct SceneLight {
  LightKind kind = LightKind::Sun;
  Position place;    // Point
  double direction[3] = {-1, 1, 1};  // Sun: towards the light (not normalised)
};
SceneLight sun(double x, double y, double z);
SceneLight point_light(Position place);

struct Object {
  Model model;
  Position place{Units(0), Units(0), Units(-3)};
  Degrees yaw, pitch, roll;
  Shading shading = Shading::Gouraud;
  int ramp = 1;  // 0..15: the polygons without a ramp of their own
};

// A default Scene draws `mode13 render`'s light and colours: the built-in palette, the sun
// from (-1, 1, 1), ambient 3, background index 0.
struct Scene {
  Palette palette = default_palette();
  SceneLight light = sun(-1, 1, 1);
  int ambient = 3;     // 0..15
  int background = 0;  // 0..255, a palette index
  std::deque<Object> objects;  // a deque: adding one keeps every reference to the others

  // Appends an object and returns it, to set its angles or ramp (the reference stays good
  // while the object is in the scene).
  Object& add(Model model, Position place);
};

// The pipeline's DrawParams of object `index` of the scene (for the fixed-point layer).
DrawParams draw_params(const Scene& scene, size_t index, const Quality& quality = {});

// Draws scenes into a frame it owns, with the depth buffer and scratch space a frame needs
// (on the heap, kept between frames: after the first frame nothing is allocated). It
// belongs to the thread that first draws with it (Workspace).
class Renderer {
 public:
  Renderer();

  // Clears the frame to the background and draws every object; returns the frame.
  const Frame& draw(const Scene& scene);

  Frame& frame() { return *frame_; }  // the last frame, to draw text into before showing it
  const Frame& frame() const { return *frame_; }
  const DrawStats& stats() const { return stats_; }

  Quality quality;  // the pipeline's knobs (quality.hpp); the defaults are the engine's rules
  // What a frame may skip; each leaves it byte for byte as it was (pipeline.hpp).
  SceneSkips skips{.bounds = true, .relight = true, .background = true};

 private:
  std::unique_ptr<Frame> frame_;
  std::unique_ptr<DepthBuffer> depth_;
  Workspace work_;
  std::vector<SceneItem> items_;
  DrawStats stats_;
};

}  // namespace mode13
