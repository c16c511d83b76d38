// Where the run-time files are: relative to the executable, never through a path of the
// machine that built it (an installed or unpacked copy works with the source tree gone).
#include <filesystem>
#include <system_error>

#include "commands.hpp"

#ifndef MODE13_DATA_FROM_BIN
#define MODE13_DATA_FROM_BIN "../share/mode13"
#endif

namespace mode13::app {

std::string data_dir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {};
  // Installed: DATADIR/mode13 as seen from BINDIR. Build tree: share/mode13 beside it.
  for (const std::filesystem::path& dir :
       {exe.parent_path() / MODE13_DATA_FROM_BIN, exe.parent_path() / "share" / "mode13"}) {
    if (std::filesystem::is_directory(dir, error)) return dir.lexically_normal().string();
  }
  return {};
}

}  // namespace mode13::app
