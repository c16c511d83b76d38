#pragma once
// mode13/files.hpp — reading and writing whole files, with the messages users are owed.
//   read_file             reads a regular file of at most `max_bytes`; anything else is
//                         LoadError "PATH: cannot read: reason" (missing, a directory, a
//                         device or FIFO — /dev/zero, /dev/urandom, a pipe —, unreadable,
//                         or larger than the limit), so that no input can take unbounded
//                         memory or block forever.
//   write_file_atomically writes a temporary file beside PATH and renames it into place,
//                         so a failure leaves neither a half-written target nor the
//                         temporary; IoError "PATH: cannot write: reason".
#include <cstddef>
#include <stdexcept>
#include <string>

#include "mode13/mesh_data.hpp"  // LoadError

namespace mode13 {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The size limits of input files, derived from the mesh limits (mesh_data.hpp).
//   OBJ: 128 bytes for each of kMaxPositions vertices and kMaxPolygons polygons — room for a
//     vertex's `v`, `vt` and `vn` records (~40 characters each) and a quad of v/vt/vn
//     corners per polygon: 256 MB.
//   MTL: 16 MiB — a material is a few lines (~200 bytes), so some 80 000 materials,
//     far more than a mesh can use (16 ramps).
//   Palettes, ramp specs and scene files: 1 MiB — a palette is 256 colours, a ramp spec
//     16 ramps, a scene file a few lines per object.
inline constexpr size_t kMaxObjFileBytes = 128 * (kMaxPositions + kMaxPolygons);
inline constexpr size_t kMaxMtlFileBytes = size_t{16} << 20;
inline constexpr size_t kMaxTextFileBytes = size_t{1} << 20;

std::string read_file(const std::string& path, size_t max_bytes = kMaxTextFileBytes);

void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace mode13
