// obj.cpp — Wavefront OBJ and MTL in, OBJ out (obj.hpp). Hand-written, so that every
// complaint can name the line it is about.
//
// Accepted: `v x y z [w]` (w, a curve weight, is read and ignored; the common
// `v x y z r g b` vertex-colour extension is read too, colours ignored), `f` with corners
// `v`, `v/vt`, `v//vn`, `v/vt/vn` (a negative index counts back from the latest `v`),
// `mtllib NAME...` and `usemtl NAME`. From a `.mtl`: `newmtl NAME` and `Kd r [g b]`.
// Ignored: every other record, and `#` to the end of a line. Lines end in \n or \r\n.
// Not supported: `\` line continuation, names with spaces in `mtllib` (its names are
// separated by spaces); `usemtl` and `newmtl` take the rest of the line as the name.
//
// Speed: one pass over the text with no allocation per line — a line's tokens are read one
// at a time, a message's "file:line: " is built only when there is something to say.
#include "mode13/obj.hpp"

#include "mode13/files.hpp"
#include "obj_text.hpp"
#include "shown.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>
#include <unordered_map>
#include <vector>

namespace mode13 {
namespace {

std::string backticked(std::string_view token) { return "`" + shown(token) + "`"; }

// "1..N or -N..-1": the indices valid after N `v` records.
std::string valid_range(size_t n) {
  return std::to_string(1) + ".." + std::to_string(n) + " or -" + std::to_string(n) + "..-1";
}

// Where a polygon's `usemtl` came from, until the libraries are read.
struct UsedName {
  std::string name;
  int line;  // of its first `usemtl`
};

// The text parse of OBJ records, material names still unresolved (polygon.material indexes
// `used`).
struct ObjRecords {
  MeshData mesh;
  std::vector<UsedName> used;
  std::vector<std::pair<std::string, int>> libraries;  // `mtllib` names and their lines
  WrittenPrecision precision;
};

void parse_vertex(Tokens& tok, const std::string& name, int line, MeshData& mesh,
                  Digits& finest) {
  std::string_view numbers[7];
  size_t n = 0;
  for (std::string_view t = tok.next(); !t.empty(); t = tok.next()) {
    if (n < 7) numbers[n] = t;
    ++n;
  }
  if (n != 3 && n != 4 && n != 6) {
    throw LoadError(where(name, line) + "`v` record with " + std::to_string(n) +
                    " numbers (expected `v x y z [w]`)");
  }
  Vec3d p{};
  for (size_t k = 0; k < n; ++k) {
    double value = 0;
    if (!parse_double(numbers[k], value)) {
      throw LoadError(where(name, line) + "malformed number " + backticked(numbers[k]) +
                      " in `v` record (expected a decimal number such as -1.25e-3)");
    }
    if (!std::isfinite(value)) {
      throw LoadError(where(name, line) + "coordinate " + backticked(numbers[k]) +
                      " is not finite (expected a finite number)");
    }
    if (k < 3) {
      p[k] = value;
      const Digits d = digits_of(numbers[k]);
      finest.decimals = std::max(finest.decimals, d.decimals);
      finest.significant = std::max(finest.significant, d.significant);
    }
  }
  mesh.positions.push_back(p);
}

// Reads a face into mesh.polygons and returns how many corners it has. Of a face of more than
// kMaxFaceCorners, every index is checked but only kMaxFaceCorners + 1 corners are kept: the
// caller drops it.
size_t parse_face(Tokens& tok, const std::string& name, int line, int32_t material,
                  MeshData& mesh) {
  const size_t n_vertices = mesh.positions.size();
  if (n_vertices == 0) {
    throw LoadError(where(name, line) + "`f` record before any `v` record (expected vertices first)");
  }
  // A face of fewer than three corners is that error before any of its corners' errors.
  const auto too_few = [&](Tokens rest, size_t read) {
    while (!rest.next().empty()) ++read;
    if (read < 3) {
      throw LoadError(where(name, line) + "face with " + std::to_string(read) +
                      " vertices (expected at least 3)");
    }
  };
  const Tokens corners = tok;
  PolygonData poly;
  poly.line = line;
  poly.material = material;
  poly.corners.reserve(4);
  size_t read = 0;
  for (std::string_view corner = tok.next(); !corner.empty(); corner = tok.next()) {
    // v, v/vt, v//vn, v/vt/vn: up to three fields; vt and vn must be integers when present
    // (their values are not used).
    std::string_view fields[3];
    size_t count = 0;
    size_t start = 0;
    bool malformed = false;
    while (true) {
      size_t slash = corner.find('/', start);
      if (count == 3) { malformed = true; break; }
      fields[count++] = corner.substr(start, slash == std::string_view::npos ? slash : slash - start);
      if (slash == std::string_view::npos) break;
      start = slash + 1;
    }
    long long index = 0;
    long long ignored = 0;
    if (!malformed) malformed = !parse_int(fields[0], index);
    for (size_t f = 1; f < count && !malformed; ++f) {
      if (!fields[f].empty() && !parse_int(fields[f], ignored)) malformed = true;
    }
    if (malformed) {
      too_few(corners, 0);
      throw LoadError(where(name, line) + "malformed face corner " + backticked(corner) +
                      " (expected v, v/vt, v//vn or v/vt/vn with integer indices)");
    }
    const long long n = static_cast<long long>(n_vertices);
    if (index == 0 || index > n || index < -n) too_few(corners, 0);
    if (index == 0) {
      throw LoadError(where(name, line) + "vertex index 0 (expected " + valid_range(n_vertices) +
                      "; OBJ indices start at 1)");
    }
    if (index > n || index < -n) {
      throw LoadError(where(name, line) + "vertex index " + std::to_string(index) +
                      " out of range (expected " + valid_range(n_vertices) + ", there being " +
                      std::to_string(n) + " vertices so far)");
    }
    if (poly.corners.size() <= kMaxFaceCorners)
      poly.corners.push_back(static_cast<uint32_t>(index > 0 ? index - 1 : n + index));
    ++read;
  }
  too_few(tok, read);
  mesh.polygons.push_back(std::move(poly));
  return read;
}

// FAST PATHS for the lines that make up nearly all of a large file: `v x y z` with plain
// decimals and `f` with plain positive indices (v, v/vt, v//vn or v/vt/vn). Each reads the
// line at once from a pointer and returns false, having changed nothing, at anything else —
// another form, a comment, a bad index, any byte outside digits, '.', '-', '/', space and
// tab (so no binary byte passes) — and the general path then reads the line and says what
// is wrong with it. Both paths give the same values (parse_double's fast form is exact).

// Skips spaces and tabs; true when something other than the end follows.
bool skip_blanks(const char*& p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  return p < end;
}

bool fast_vertex(std::string_view row, MeshData& mesh, Digits& finest) {
  const char* p = row.data() + 1;  // after the `v`
  const char* end = row.data() + row.size();
  Vec3d v;
  Digits d[3];
  for (int k = 0; k < 3; ++k) {
    if (!at_boundary(p, end) || !skip_blanks(p, end) || !fast_decimal(p, end, v[k], d[k])) return false;
  }
  if (skip_blanks(p, end)) return false;  // w, colours, a comment: the general path
  for (const Digits& x : d) {
    finest.decimals = std::max(finest.decimals, x.decimals);
    finest.significant = std::max(finest.significant, x.significant);
  }
  mesh.positions.push_back(v);
  return true;
}

// Digits only, up to 9 of them (none when `optional`), as an index.
bool fast_index(const char*& p, const char* end, uint32_t& value, bool optional) {
  const char* q = p;  // a local cursor, kept in a register
  const char* last = end - q > 10 ? q + 10 : end;  // a tenth digit is too many
  uint32_t v = 0;
  while (q < last && static_cast<unsigned char>(*q - '0') < 10) v = v * 10 + static_cast<unsigned>(*q++ - '0');
  const long digits = q - p;
  p = q;
  value = v;
  return digits <= 9 && (digits > 0 || optional);
}

bool fast_face(std::string_view row, int line, int32_t material, MeshData& mesh) {
  const char* p = row.data() + 1;  // after the `f`
  const char* end = row.data() + row.size();
  const size_t n = mesh.positions.size();
  PolygonData poly;
  poly.line = line;
  poly.material = material;
  poly.corners.reserve(4);
  while (at_boundary(p, end) && skip_blanks(p, end)) {
    uint32_t index = 0, ignored = 0;
    if (!fast_index(p, end, index, false) || index == 0 || index > n) return false;
    for (int field = 0; field < 2 && p < end && *p == '/'; ++field) {
      ++p;
      if (!fast_index(p, end, ignored, true)) return false;
    }
    if (!at_boundary(p, end) || poly.corners.size() == kMaxFaceCorners) return false;
    poly.corners.push_back(index - 1);
  }
  if (p != end || poly.corners.size() < 3) return false;
  mesh.polygons.push_back(std::move(poly));
  return true;
}

// "NAME:LINE: more than LIMIT WHAT (expected at most LIMIT)".
[[noreturn]] void too_many(const std::string& name, int line, size_t limit, const char* what) {
  throw LoadError(where(name, line) + "more than " + std::to_string(limit) + " " + what +
                  " (expected at most " + std::to_string(limit) + ")");
}

ObjRecords parse_records(std::string_view text, const std::string& name, Warnings& warnings) {
  ObjRecords r;
  r.mesh.source = name;
  // A file of N bytes holds fewer than N / 8 `v` records ("v 0 0 0\n") and N / 8 `f`
  // records; a third of that is closer for most files and saves regrowing twice.
  r.mesh.positions.reserve(text.size() / 64);
  r.mesh.polygons.reserve(text.size() / 64);
  std::unordered_map<std::string, int32_t> used_index;
  std::unordered_map<std::string, bool> library_names;
  int32_t material = kNoMaterial;
  Digits finest;
  bool any_vertex = false;
  size_t corners = 0;
  // Each vertex and face counted as it is read, so that a file of tens of millions of them
  // is refused at the first one too many, not after taking gigabytes.
  const auto count_face = [&](int line) {
    if (r.mesh.polygons.size() > kMaxPolygons) too_many(name, line, kMaxPolygons, "polygons");
    corners += r.mesh.polygons.back().corners.size();
    if (corners > kMaxCorners) too_many(name, line, kMaxCorners, "polygon corners in all");
  };
  for_each_line(text, [&](std::string_view row, int line) {
    if (row.size() > 1 && row[0] == 'v' && fast_vertex(row, r.mesh, finest)) {
      if (r.mesh.positions.size() > kMaxPositions) too_many(name, line, kMaxPositions, "vertices");
      any_vertex = true;
      return;
    }
    if (row.size() > 1 && row[0] == 'f' && fast_face(row, line, material, r.mesh)) return count_face(line);
    check_text(row, name, line, "OBJ");
    Tokens tok(row);
    const std::string_view key = tok.next();
    if (key == "v") {
      parse_vertex(tok, name, line, r.mesh, finest);
      if (r.mesh.positions.size() > kMaxPositions) too_many(name, line, kMaxPositions, "vertices");
      any_vertex = true;
    } else if (key == "f") {
      const size_t read = parse_face(tok, name, line, material, r.mesh);
      if (read > kMaxFaceCorners) {
        r.mesh.polygons.pop_back();
        warnings.push_back(where(name, line) + "face with " + std::to_string(read) + " corners dropped (expected at most " +
                           std::to_string(kMaxFaceCorners) + ")");
        return;
      }
      count_face(line);
    } else if (key == "usemtl") {
      const std::string_view used = tok.rest();
      if (used.empty()) {
        material = kNoMaterial;  // `usemtl` alone: no material from here on
        return;
      }
      auto [it, added] = used_index.try_emplace(std::string(used), static_cast<int32_t>(r.used.size()));
      if (added) r.used.push_back({std::string(used), line});
      material = it->second;
    } else if (key == "mtllib") {
      for (std::string_view lib = tok.next(); !lib.empty(); lib = tok.next()) {
        if (!library_names.emplace(std::string(lib), true).second) continue;  // each name once
        if (r.libraries.size() == kMaxMaterialLibraries)
          too_many(name, line, kMaxMaterialLibraries, "material libraries");
        r.libraries.emplace_back(std::string(lib), line);
      }
    }
  });
  if (any_vertex) {
    r.precision.absolute = 0.5 * std::pow(10.0, -finest.decimals);
    r.precision.relative = 0.5 * std::pow(10.0, 1 - std::max(finest.significant, 1));
  }
  return r;
}

// Reads the libraries through `read_mtl` and points each polygon at its material in
// mesh.materials, or at none (with a warning) when its `usemtl` names no material found.
void resolve_materials(ObjRecords& r, const MtlReader& read_mtl, Warnings& warnings) {
  MeshData& mesh = r.mesh;
  const std::string& name = mesh.source;
  std::unordered_map<std::string, size_t> index;  // of mesh.materials, by name
  for (const auto& [library, line] : r.libraries) {
    const MtlText mtl = read_mtl(library);
    if (!mtl.found) {
      warnings.push_back(where(name, line) + "material library " + backticked(library) +
                         " not found (" + mtl.name + "); its materials' polygons take the "
                         "object's ramp");
      continue;
    }
    if (mtl.again) continue;
    for (MaterialData& m : parse_mtl(mtl.text, mtl.name, warnings)) {
      const auto [same, added] = index.try_emplace(m.name, mesh.materials.size());
      if (!added) {
        const MaterialData& first = mesh.materials[same->second];
        warnings.push_back(where(m.file, m.line) + "material " + backticked(m.name) +
                           " defined again (first at " + first.file + ":" +
                           std::to_string(first.line) + "), the first kept");
        continue;
      }
      if (mesh.materials.size() == kMaxMaterials) too_many(m.file, m.line, kMaxMaterials, "materials");
      mesh.materials.push_back(std::move(m));
    }
  }
  std::vector<int32_t> to_material(r.used.size(), kNoMaterial);
  for (size_t k = 0; k < r.used.size(); ++k) {
    if (const auto it = index.find(r.used[k].name); it != index.end()) {
      to_material[k] = static_cast<int32_t>(it->second);
    } else {
      warnings.push_back(where(name, r.used[k].line) + "usemtl " + backticked(r.used[k].name) +
                         ": no such material in the file's material libraries (" +
                         std::to_string(r.libraries.size()) +
                         " named); its polygons take the object's ramp");
    }
  }
  for (PolygonData& p : mesh.polygons) {
    if (p.material != kNoMaterial) p.material = to_material[static_cast<size_t>(p.material)];
  }
}

}  // namespace

std::vector<MaterialData> parse_mtl(std::string_view text, const std::string& name,
                                    Warnings& warnings) {
  std::vector<MaterialData> materials;
  std::unordered_map<std::string, int> first_line;
  bool skipping = false;  // a repeated or empty `newmtl`: its keys are read and dropped
  bool any_newmtl = false;
  for_each_line(text, [&](std::string_view row, int line) {
    check_text(row, name, line, "MTL");
    Tokens tok(row);
    const std::string_view key = tok.next();
    if (key == "newmtl") {
      any_newmtl = true;
      const std::string_view material = tok.rest();
      if (material.empty()) {
        // Blender writes an empty material slot so; `usemtl` without a name, its use, gives
        // polygons no material, and so the object's ramp.
        warnings.push_back(where(name, line) + "`newmtl` without a name (an empty material slot): its "
                           "polygons take the object's ramp");
        skipping = true;
        return;
      }
      auto [it, added] = first_line.try_emplace(std::string(material), line);
      skipping = !added;
      if (skipping) {
        warnings.push_back(where(name, line) + "material " + backticked(material) +
                           " defined again (first at line " + std::to_string(it->second) +
                           "), the first kept");
        return;
      }
      if (materials.size() == kMaxMaterials) too_many(name, line, kMaxMaterials, "materials");
      materials.push_back({std::string(material), {0.8, 0.8, 0.8}, name, line});
    } else if (key == "Kd") {
      constexpr const char* kExpected = "(expected `Kd r g b`, each a number from 0 to 1)";
      if (!any_newmtl) {
        throw LoadError(where(name, line) + "`Kd` before any `newmtl` (expected `newmtl NAME` first)");
      }
      std::string_view t[4];
      size_t n = 0;
      for (std::string_view s = tok.next(); !s.empty(); s = tok.next()) {
        if (n < 4) t[n] = s;
        ++n;
      }
      if (n > 0 && (t[0] == "spectral" || t[0] == "xyz")) {
        warnings.push_back(where(name, line) + "`Kd " + std::string(t[0]) +
                           "` is not supported, the material keeps grey 0.8");
        return;
      }
      if (n != 1 && n != 3) {
        throw LoadError(where(name, line) + "`Kd` with " + std::to_string(n) + " numbers " + kExpected);
      }
      Vec3d kd{};
      for (size_t k = 0; k < n; ++k) {
        double v = 0;
        if (!parse_double(t[k], v)) {
          throw LoadError(where(name, line) + "malformed number " + backticked(t[k]) + " in `Kd` " + kExpected);
        }
        if (!std::isfinite(v) || v < 0 || v > 1) {
          throw LoadError(where(name, line) + "`Kd` value " + backticked(t[k]) +
                          (std::isfinite(v) ? " outside 0..1 " : " not finite ") + kExpected);
        }
        kd[k] = v;
      }
      if (n == 1) kd[1] = kd[2] = kd[0];  // one number: a grey
      if (!skipping) materials.back().kd = kd;
    }
  });
  return materials;
}

MeshData parse_obj(std::string_view text, const std::string& name, Warnings& warnings,
                   const MtlReader& read_mtl) {
  ObjRecords r = parse_records(text, name, warnings);
  if (r.mesh.polygons.empty()) {
    throw LoadError(name + ": no polygons (expected at least one `f` record)");
  }
  if (read_mtl) {
    resolve_materials(r, read_mtl, warnings);
  } else {
    for (PolygonData& p : r.mesh.polygons) p.material = kNoMaterial;
  }
  const size_t warned = warnings.size();
  clean_polygons(r.mesh, warnings, r.precision);
  if (r.mesh.polygons.empty()) {
    // The caller may not show the warnings when loading fails: the first one says why.
    const std::string first = warnings.size() > warned ? "; " + warnings[warned] : "";
    throw LoadError(name + ": no polygons left after dropping degenerate ones (expected at "
                    "least one polygon with area" + first + ")");
  }
  return std::move(r.mesh);
}

MeshData load_obj(const std::string& path, Warnings& warnings) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(path).parent_path();
  std::set<std::pair<dev_t, ino_t>> read;  // the libraries read, by file however named
  const MtlReader read_mtl = [&](const std::string& library) {
    const std::string mtl_path = (folder / library).string();
    struct stat st {};
    if (::stat(mtl_path.c_str(), &st) != 0 && errno == ENOENT) {
      return MtlText{false, mtl_path + ": " + std::strerror(ENOENT), {}};
    }
    if (!read.emplace(st.st_dev, st.st_ino).second) return MtlText{true, mtl_path, {}, true};
    return MtlText{true, mtl_path, read_file(mtl_path, kMaxMtlFileBytes)};
  };
  return parse_obj(read_file(path, kMaxObjFileBytes), path, warnings, read_mtl);
}

void write_obj(const MeshData& mesh, const std::string& path, std::string_view comment) {
  std::string text;
  char line[128];
  size_t start = 0;
  while (!comment.empty() && start <= comment.size()) {
    const size_t eol = comment.find('\n', start);
    text += "# ";
    text += comment.substr(start, eol == std::string_view::npos ? eol : eol - start);
    text += '\n';
    if (eol == std::string_view::npos) break;
    start = eol + 1;
  }
  // + 0.0 turns -0 into 0, which reads the same and looks less odd.
  for (const Vec3d& p : mesh.positions) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p[0] + 0.0, p[1] + 0.0, p[2] + 0.0);
    text += line;
  }
  for (const PolygonData& poly : mesh.polygons) {
    text += 'f';
    for (uint32_t c : poly.corners) text += ' ' + std::to_string(uint64_t{c} + 1);
    text += '\n';
  }
  write_file_atomically(path, text);
}

}  // namespace mode13
