// Where the run-time files are (data.hpp): never a path of the machine that built the
// library, only what the program's own build, the environment or the executable's place say.
#include "mode13/data.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "mode13/mesh_data.hpp"  // LoadError

namespace mode13 {

std::string find_data_dir(const char* configured) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("MODE13_DATA_DIR"); env && *env) candidates.emplace_back(env);
  if (configured && *configured) candidates.emplace_back(configured);
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    candidates.push_back(exe.parent_path() / ".." / "share" / "mode13");
    candidates.push_back(exe.parent_path() / "share" / "mode13");
  }
  std::string looked;
  for (const fs::path& dir : candidates) {
    if (fs::is_directory(dir, error)) return dir.lexically_normal().string();
    looked += (looked.empty() ? "" : ", ") + dir.lexically_normal().string();
  }
  throw LoadError("mode13's data folder (share/mode13) was not found; looked in: " +
                  (looked.empty() ? std::string("nowhere") : looked) +
                  " (set MODE13_DATA_DIR to the folder)");
}

std::string find_data_path(const char* configured, std::string_view name) {
  const std::filesystem::path path = std::filesystem::path(find_data_dir(configured)) / name;
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw LoadError(path.string() + ": no such file in mode13's data folder");
  return path.string();
}

}  // namespace mode13
