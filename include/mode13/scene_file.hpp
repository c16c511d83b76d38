#pragma once
// mode13/scene_file.hpp — scene files: several objects, one light, the ambient shade and the
// background, in TOML (docs/scenes.md). Load time only: floating point is allowed.
//
// CONVENTIONS
//   The camera is docs/design.md's: at the origin looking down -z, x right, y up. Positions are
//   the objects' centres in view space, in units; angles are degrees, the spin in degrees
//   per frame: frame i of an object is at angles + i * spin (yaw, pitch, roll).
//   Mesh and palette paths are relative to the scene file's folder.
//   Errors are LoadError "FILE:LINE: what (expected ...)".
#include <string>
#include <string_view>
#include <vector>

#include "mode13/mesh.hpp"
#include "mode13/mesh_data.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/scene.hpp"

namespace mode13 {

inline constexpr int kMaxSceneObjects = 64;

struct SceneObject {
  std::string name;              // its own, or its shape's or mesh file's (numbered when taken)
  int name_line = 0;             // where `name` was given; 0: the name was made
  std::string mesh_path;         // empty: the built-in `shape`; else resolved against the file
  std::string shape = "torus";   // torus | sphere | cube
  bool fit = true;
  Shading shading = Shading::Gouraud;
  Vec3d position = {0, 0, -3};   // units, view space
  Vec3d angles = {0, 0, 0};      // yaw, pitch, roll at frame 0, degrees
  Vec3d spin = {0, 0, 0};        // yaw, pitch, roll added per frame, degrees
  int ramp = 1;
  bool ramp_given = false;       // `ramp` written: the whole object in it (materials.hpp)
  std::vector<MaterialChoice> materials;  // `materials = { NAME = RAMP, ... }`
  int materials_line = 0;
  int line = 1;                  // where the [[object]] table starts, for messages
};

struct SceneFile {
  std::string source;            // the file's name, for messages
  std::vector<SceneObject> objects;
  LightKind light_kind = LightKind::Sun;
  Vec3d light = {-1, 1, 1};      // Point: position; Sun: direction towards the light
  int ambient = 3;
  int background = 0;            // palette index
  std::string palette_path;      // empty: the built-in palette
};

// Parses a scene file's text; `name` names it in messages and mesh paths are resolved
// against its folder. LoadError on a TOML error, an unknown key or a bad value.
SceneFile parse_scene_file(std::string_view text, const std::string& name);
SceneFile load_scene_file(const std::string& path);

// The polygons a scene may hold in all, counting each distinct mesh once: as many as one
// mesh may (kMaxPolygons), so that a scene takes no more memory than its largest mesh could.
inline constexpr size_t kMaxScenePolygons = kMaxPolygons;

// The prepared meshes of a scene's objects. Objects that load the same file (or shape) the
// same way — fit, shading's vertex normals, materials — share one mesh.
struct SceneMeshes {
  std::vector<Mesh> meshes;           // each distinct mesh once
  std::vector<uint32_t> of_object;    // per object, its mesh's index in `meshes`
  const Mesh& operator[](size_t object) const { return meshes[of_object[object]]; }
  size_t size() const { return of_object.size(); }
};

// Loads (or builds) and prepares every object's mesh, its materials given ramps of
// `palette` (assign_ramps), each file read once; warnings are appended. LoadError (naming
// the scene file and the object's line) when an object is beyond the pipeline's range
// (scene_in_range), its `materials` name a material or ramp that is not there, or the
// scene's meshes hold more than kMaxScenePolygons polygons.
SceneMeshes load_scene_file_meshes(const SceneFile& scene, const Palette& palette, Warnings& warnings);
// The same with the scene's own palette (load_scene_file_palette).
SceneMeshes load_scene_file_meshes(const SceneFile& scene, Warnings& warnings);

Palette load_scene_file_palette(const SceneFile& scene);

// The objects of frame `frame_index`, one per object, pointing into `meshes` (as loaded by
// load_scene_file_meshes, for this scene). LoadError for a zero sun direction or a point light at an
// object's centre.
std::vector<SceneItem> scene_items(const SceneFile& scene, const SceneMeshes& meshes, int frame_index);

}  // namespace mode13
