#pragma once
// mode13/obj.hpp — Wavefront OBJ (and its MTL material libraries) in, OBJ out.
//
// Reads `v` and `f` records (`f v`, `f v/vt`, `f v//vn`, `f v/vt/vn`, negative indices
// counting back from the latest `v`), `mtllib` (one or more library names, on one or more
// lines, relative to the OBJ file's folder) and `usemtl`; every other record is ignored.
// From a library, `newmtl` and `Kd`; every other key is ignored. Polygons are then checked
// (clean_polygons): zero-area ones are dropped, non-planar or non-convex ones are split into
// convex pieces, ones wound against their neighbours are reversed — each with a warning
// naming file:line. Malformed input throws LoadError naming file:line.
//
// Materials: MeshData::materials holds every material of the libraries, in the order read
// (a name defined twice: the first, with a warning); each polygon's `material` is that of
// the `usemtl` before it. A library that does not exist, or a `usemtl` naming no material
// of them, is a warning naming the OBJ's line, and the polygons get kNoMaterial.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/mesh_data.hpp"

namespace mode13 {

// A material library as parse_obj's reader finds it: found, its text and the name its
// messages use; or not found (a warning), `name` then saying what was looked for and why.
struct MtlText {
  bool found = false;
  std::string name;
  std::string text;
  bool again = false;  // found, and a library read before under another name: nothing to add
};
// Given an `mtllib` name as written, returns the library (each name is asked for once);
// throws LoadError for a library that exists but cannot be read.
using MtlReader = std::function<MtlText(const std::string& library)>;

// How finely a file wrote its coordinates: a coordinate x may be off by
// max(absolute, relative * |x|) from the value it stands for — half a unit in the last place
// of the most decimals, and of the most significant digits, any coordinate of the file had
// (%f: 5e-7 absolute; %.9g: 5e-9 relative). Zero: exact (built-in shapes, hand-built data).
struct WrittenPrecision {
  double absolute = 0;
  double relative = 0;
};

// Parses OBJ text; `name` is used in messages. Without `read_mtl`, `mtllib` and `usemtl`
// are read and ignored (every polygon kNoMaterial, no warnings).
MeshData parse_obj(std::string_view text, const std::string& name, Warnings& warnings,
                   const MtlReader& read_mtl = {});

// Parses MTL text; `name` is used in messages and in each MaterialData::file.
std::vector<MaterialData> parse_mtl(std::string_view text, const std::string& name,
                                    Warnings& warnings);

// Reads and parses a file and its material libraries (LoadError when one cannot be read:
// files.hpp, kMaxObjFileBytes and kMaxMtlFileBytes).
MeshData load_obj(const std::string& path, Warnings& warnings);

// The checks and repairs described above, in place; `written` widens the planarity test to
// what the file's digits can hold.
void clean_polygons(MeshData& mesh, Warnings& warnings, WrittenPrecision written = {});

// Writes `v` and `f` records with %.9g coordinates, atomically (temporary file + rename);
// each line of `comment`, if any, first as a `# ` line. IoError naming `path` on failure.
void write_obj(const MeshData& mesh, const std::string& path, std::string_view comment = {});

}  // namespace mode13
