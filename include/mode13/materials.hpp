#pragma once
// mode13/materials.hpp — an OBJ file's materials to the palette's ramps (docs/design.md, Palette
// and frame). Load time only: floating point is allowed.
//
// CONVENTIONS
//   A material takes, in this order: the ramp chosen for it by hand (--material NAME=RAMP,
//   a scene object's `materials`); the ramp of the same name, case-insensitive; the ramp
//   whose lit end (shade 15) is nearest its Kd in OKLab (Euclidean distance, Kd read as
//   linear RGB 0..1, the palette's colours as sRGB bytes). Polygons with no material, and
//   every polygon when the object's ramp was given explicitly (then only the materials
//   chosen by hand keep a ramp of their own), take the object's ramp (kObjectRamp).
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/mesh.hpp"
#include "mode13/mesh_data.hpp"
#include "mode13/palette.hpp"
#include "mode13/ramp_spec.hpp"

namespace mode13 {

// A material's ramp chosen by hand: a ramp index 0..15 or a ramp name of the palette.
struct MaterialChoice {
  std::string material;
  std::string ramp;
};

// "NAME=RAMP" (the --material value); false, `out` unspecified, when there is no '=' or
// either side is empty.
bool parse_material_choice(std::string_view text, MaterialChoice& out);

// The ramp `text` names: an index 0..15 written as digits, else the palette's ramp of that
// name, case-insensitive. -1 when it names none.
int find_ramp(const Palette& palette, std::string_view text);

// The ramp whose shade 15 is nearest `kd` (linear RGB 0..1) in OKLab; the lowest index on
// a tie.
int nearest_ramp(const Palette& palette, const Vec3d& kd);

// OKLab (L, a, b) of a linear RGB colour; the sRGB byte form decodes first.
std::array<double, 3> oklab_from_linear(const Vec3d& rgb);
std::array<double, 3> oklab_from_srgb(Rgb c);

enum class RampReason { Chosen, Name, Nearest, Object };

struct MaterialRamp {
  std::string material;
  uint8_t ramp = kObjectRamp;  // kObjectRamp with RampReason::Object
  RampReason reason = RampReason::Object;
};

// Sets every polygon's ramp by the rules above and returns each material's ramp, in the
// order of mesh.materials. `ramp_given`: the object's ramp was given explicitly. Throws
// std::invalid_argument (a usage error: exit 2) for a choice that names no material of the
// mesh, or a ramp that is neither 0..15 nor a name of the palette.
std::vector<MaterialRamp> assign_ramps(MeshData& mesh, const Palette& palette,
                                       std::span<const MaterialChoice> chosen, bool ramp_given);

// The ramps a mesh's polygons draw in when the object's ramp is `object_ramp`, ascending.
std::vector<int> ramps_used(const Mesh& mesh, int object_ramp);

// A ramp spec of the mesh's materials (those its polygons use; all of them when none is
// used): each a `base` ramp named after it (its first 32 characters) with its Kd as the lit
// colour and the spec's defaults for the rest, in ramps 1..15 and then 0 (so that the
// background, index 0, stays the built-in black while there are at most 15). Beyond 16 the
// two nearest colours (OKLab) are merged, again and again: the group takes the name of its
// first material and the mean of its colours in linear light, and a line of `merged` says
// which materials share it. Ramps left over are the built-in palette's, at the same index
// (renamed "NAME (built-in)" where a material took their name). LoadError (naming the
// mesh) when it has no materials.
RampSpec spec_from_materials(const MeshData& mesh, Warnings& merged);

// One line per material: "material NAME: ramp R (NAME), by name" (the --explain text).
std::string describe(std::span<const MaterialRamp> ramps, const Palette& palette);

}  // namespace mode13
