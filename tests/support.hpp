#pragma once
// What the test programs share: a temporary directory, reading a file whole, running the
// built mode13 executable as a user would, decoding a PNG, and Newell's normal in double.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "mode13/mesh_data.hpp"

namespace mode13::testing {

struct RunResult {
  int status = -1;
  std::string out, err;
};

// Runs MODE13_EXE with the arguments (no shell: each is passed as it is) in `directory`.
// With `hang_seconds`, a run still going after that long is killed (SIGALRM: status 142),
// so that a test of something that once hung fails instead of hanging.
RunResult run_mode13(const std::vector<std::string>& args, const std::string& directory = MODE13_SOURCE_DIR,
                     unsigned hang_seconds = 0);

// The file's bytes, or "" when it cannot be read (tests compare; they do not report).
std::string read_file(const std::string& path);

// Reads a FIFO as another program would, until its writer closes it: "" when no writer
// comes within `timeout_seconds` (so that a test whose writer replaced the FIFO fails
// instead of hanging). With `max_bytes`, it closes the FIFO after reading that many.
std::string read_fifo(const std::string& path, int timeout_seconds, size_t max_bytes = SIZE_MAX);

// A fresh, empty temporary directory, removed with its contents (and any permissions a
// test took away) by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string operator/(const std::string& name) const { return file(name); }
  // Writes `text` to the named file and returns its path.
  std::string write(const std::string& name, const std::string& text) const;
  // The names directly inside the directory.
  std::set<std::string> entries() const;

 private:
  std::string path_;
};

// A PNG decoded to 8-bit RGB rows, top first; empty (0 x 0) when `bytes` is no PNG.
struct RgbImage {
  int width = 0, height = 0;
  std::string rgb;
  const uint8_t* at(int x, int y) const {
    return reinterpret_cast<const uint8_t*>(rgb.data()) + (static_cast<size_t>(y) * width + x) * 3;
  }
};
RgbImage decode_png(const std::string& bytes);

// Newell's normal of a polygon (not normalised): length twice its area.
Vec3d newell(const MeshData& mesh, const std::vector<uint32_t>& corners);

}  // namespace mode13::testing
