#pragma once
// mode13/files.hpp — reading and writing whole files, with the messages users are owed.
//   read_file             reads a regular file of at most `max_bytes`; anything else is
//                         LoadError "PATH: cannot read: reason" (missing, a directory, a
//                         device or FIFO — /dev/zero, /dev/urandom, a pipe —, unreadable,
//                         or larger than the limit), so that no input can take unbounded
//                         memory or block forever.
//   OutputFiles           the one writer of every output: several files written all or
//                         nothing. What a PATH is decides how it is written:
//                           - a regular file, or nothing yet: a temporary beside it is
//                             written, synced and closed, then renamed over PATH, so a
//                             failure leaves neither a half-written target nor the
//                             temporary;
//                           - a symbolic link: followed (up to 40 links); the rename
//                             happens at the link's final target and the link stays a link;
//                           - a FIFO or a character device (/dev/null, /dev/full, a
//                             terminal): written through, never replaced — opening a FIFO
//                             waits for its reader, as a shell's `>` does;
//                           - a directory, a block device or a socket: refused.
//                         Every write, sync and close is checked: IoError "PATH: cannot
//                         write: reason" (a path over 400 bytes is shown cut in the middle).
//                         An output too large to hold in memory (a video) is a stream:
//                         add_stream, then write_at piece by piece, by the same rules.
//   write_file_atomically one output alone, through OutputFiles.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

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

// Outputs written all or nothing. add() prepares each one (a regular target's temporary is
// written now, so memory holds one output at a time; a FIFO's or device's bytes are kept);
// commit() writes the FIFOs and devices through, then renames every temporary into place.
// An IoError from add() or commit(), or destruction before commit(), removes every
// temporary and every folder make_folder() created, so nothing is left that was not there
// before — except what a FIFO or device was already given, which cannot be taken back, and
// outputs already renamed if a later rename fails (only when a folder changes meanwhile).
// add() never waits and leaves no trace once undone, so an add() without a commit() is a
// check that a path can be written.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // Prepares `path` to receive `bytes` (IoError for a path that cannot be written).
  void add(const std::string& path, std::string_view bytes);
  // Prepares `path` as add() does, its bytes to come through write_at(); returns the
  // stream's number. A regular target's temporary stays open and takes each write at once;
  // a FIFO's or device's bytes are kept, as add() keeps them.
  size_t add_stream(const std::string& path);
  // Writes `bytes` at byte `offset` of stream `stream` (a muxer goes back to fill in sizes):
  // a gap reads as zeros. IoError for a failed write, after a rollback.
  void write_at(size_t stream, uint64_t offset, std::string_view bytes);
  // Creates the folder `path` and any missing parents now, so that outputs can be added
  // inside it (IoError "PATH: cannot make the folder: reason"); a rollback removes those
  // it created.
  void make_folder(const std::string& path);
  // Puts every output in place (IoError at the first failure, after a rollback).
  void commit();

 private:
  struct Pending {
    std::string path;    // as given, for messages
    std::string target;  // where the bytes go: the final target of any symbolic links
    std::string temp;    // a regular target's temporary, until renamed
    bool special = false;  // a FIFO or character device: written through by commit
    std::string bytes;     // what the FIFO or device is to be given
    int fd = -1;           // the FIFO or device while commit writes it; a stream's temporary
    bool stream = false;   // add_stream: bytes to come through write_at
  };
  Pending& prepare(const std::string& path, bool stream);
  void rollback() noexcept;
  std::vector<Pending> pending_;
  std::vector<std::string> folders_;  // created by make_folder, parents first
  bool done_ = false;
};

void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace mode13
