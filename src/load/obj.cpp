// obj.cpp — Wavefront OBJ in and out (obj.hpp). Hand-written, so that every complaint can
// name the line it is about.
//
// Accepted: `v x y z [w]` (w, a curve weight, is read and ignored; the common
// `v x y z r g b` vertex-colour extension is read too, colours ignored) and `f` with corners
// `v`, `v/vt`, `v//vn`, `v/vt/vn`; a negative index counts back from the latest `v`.
// Ignored: every other record, and `#` to the end of a line. Lines end in \n or \r\n.
// Not supported: `\` line continuation.
#include "mode13/obj.hpp"

#include "mode13/files.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace mode13 {
namespace {

std::string where(const std::string& name, int line) {
  return name + ":" + std::to_string(line) + ": ";
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

// The whitespace-separated tokens of one line, `#` comment removed.
std::vector<std::string_view> tokens_of(std::string_view line) {
  if (size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// The whole token as a double, or false. from_chars rejects a leading '+'; OBJ writers
// occasionally emit one, so it is skipped here.
bool parse_double(std::string_view token, double& value) {
  std::string_view t = token;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
#if !defined(__cpp_lib_to_chars)
  // libc++ 14 (Emscripten 3.1.6's, the browser build) has no floating-point from_chars:
  // strtod reads the same tokens, less the hex floats that the general format refuses.
  if (t.empty() || t.find_first_of("xX") != std::string_view::npos) return false;
  const std::string text(t);
  char* stop = nullptr;
  value = std::strtod(text.c_str(), &stop);
  return stop == text.c_str() + text.size();
#else
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    // Well-formed but beyond a double: strtod gives +-inf for an overflow (reported as not
    // finite by the caller) and 0 or a denormal for an underflow (accepted).
    value = std::strtod(std::string(t).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == end;
#endif
}

bool parse_int(std::string_view t, long long& value) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, value);
  return ec == std::errc() && ptr == end && !t.empty();
}

std::string quoted(std::string_view token) {
  constexpr size_t kMaxShown = 40;
  std::string s(token.substr(0, kMaxShown));
  if (token.size() > kMaxShown) s += "...";
  return "`" + s + "`";
}

// "1..N or -N..-1": the indices valid after N `v` records.
std::string valid_range(size_t n) {
  return std::to_string(1) + ".." + std::to_string(n) + " or -" + std::to_string(n) + "..-1";
}

// Bytes that never occur in an OBJ text file: NUL and the other control characters
// (tab, line feed, vertical tab, form feed and carriage return are text).
bool is_binary_byte(unsigned char c) {
  return c == 0x7f || (c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r');
}

void parse_vertex(const std::vector<std::string_view>& tok, const std::string& at,
                  MeshData& mesh) {
  size_t n = tok.size() - 1;
  if (n != 3 && n != 4 && n != 6) {
    throw LoadError(at + "`v` record with " + std::to_string(n) +
                    " numbers (expected `v x y z [w]`)");
  }
  Vec3d p{};
  for (size_t k = 1; k <= n; ++k) {
    double value = 0;
    if (!parse_double(tok[k], value)) {
      throw LoadError(at + "malformed number " + quoted(tok[k]) +
                      " in `v` record (expected a decimal number such as -1.25e-3)");
    }
    if (!std::isfinite(value)) {
      throw LoadError(at + "coordinate " + quoted(tok[k]) +
                      " is not finite (expected a finite number)");
    }
    if (k <= 3) p[k - 1] = value;
  }
  mesh.positions.push_back(p);
}

void parse_face(const std::vector<std::string_view>& tok, const std::string& at, int line,
                MeshData& mesh) {
  const size_t n_vertices = mesh.positions.size();
  if (n_vertices == 0) {
    throw LoadError(at + "`f` record before any `v` record (expected vertices first)");
  }
  if (tok.size() - 1 < 3) {
    throw LoadError(at + "face with " + std::to_string(tok.size() - 1) +
                    " vertices (expected at least 3)");
  }
  PolygonData poly;
  poly.line = line;
  poly.corners.reserve(tok.size() - 1);
  for (size_t k = 1; k < tok.size(); ++k) {
    std::string_view corner = tok[k];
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
      throw LoadError(at + "malformed face corner " + quoted(corner) +
                      " (expected v, v/vt, v//vn or v/vt/vn with integer indices)");
    }
    const long long n = static_cast<long long>(n_vertices);
    if (index == 0) {
      throw LoadError(at + "vertex index 0 (expected " + valid_range(n_vertices) +
                      "; OBJ indices start at 1)");
    }
    if (index > n || index < -n) {
      throw LoadError(at + "vertex index " + std::to_string(index) + " out of range (expected " +
                      valid_range(n_vertices) + ", there being " + std::to_string(n) +
                      " vertices so far)");
    }
    poly.corners.push_back(static_cast<uint32_t>(index > 0 ? index - 1 : n + index));
  }
  mesh.polygons.push_back(std::move(poly));
}

}  // namespace

MeshData parse_obj(std::string_view text, const std::string& name, Warnings& warnings) {
  MeshData mesh;
  mesh.source = name;
  int line = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    std::string_view row = text.substr(pos, eol == std::string_view::npos ? eol : eol - pos);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    for (char c : row) {
      if (is_binary_byte(static_cast<unsigned char>(c))) {
        throw LoadError(where(name, line) + "binary data (" +
                        (c == 0 ? std::string("a NUL byte") : "control character " + std::to_string(
                                                                  static_cast<unsigned char>(c))) +
                        ") (expected a text OBJ file)");
      }
    }
    std::vector<std::string_view> tok = tokens_of(row);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      parse_vertex(tok, where(name, line), mesh);
    } else if (tok[0] == "f") {
      parse_face(tok, where(name, line), line, mesh);
    }
  }
  if (mesh.polygons.empty()) {
    throw LoadError(name + ": no polygons (expected at least one `f` record)");
  }
  clean_polygons(mesh, warnings);
  if (mesh.polygons.empty()) {
    throw LoadError(name + ": no polygons left after dropping degenerate ones (expected at "
                    "least one polygon with area)");
  }
  return mesh;
}

MeshData load_obj(const std::string& path, Warnings& warnings) {
  return parse_obj(read_file(path), path, warnings);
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
