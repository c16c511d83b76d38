#pragma once
// mode13/obj.hpp — Wavefront OBJ in and out.
//
// Reads `v` and `f` records (`f v`, `f v/vt`, `f v//vn`, `f v/vt/vn`, negative indices
// counting back from the latest `v`); every other record is ignored. Polygons are then
// checked (clean_polygons): zero-area ones are dropped, non-planar or non-convex ones are
// split into convex pieces, ones wound against their neighbours are reversed — each with a
// warning naming file:line. Malformed input throws LoadError naming file:line.
#include <string>
#include <string_view>

#include "mode13/mesh_data.hpp"

namespace mode13 {

// Parses OBJ text; `name` is used in messages.
MeshData parse_obj(std::string_view text, const std::string& name, Warnings& warnings);

// Reads and parses a file (LoadError when it cannot be read).
MeshData load_obj(const std::string& path, Warnings& warnings);

// The checks and repairs described above, in place.
void clean_polygons(MeshData& mesh, Warnings& warnings);

// Writes `v` and `f` records with %.9g coordinates, atomically (temporary file + rename);
// each line of `comment`, if any, first as a `# ` line. IoError naming `path` on failure.
void write_obj(const MeshData& mesh, const std::string& path, std::string_view comment = {});

}  // namespace mode13
