#pragma once
// Runs the built mode13 executable as a user would, capturing its exit status and output.
#include <string>
#include <vector>

namespace mode13::testing {

struct RunResult {
  int status = -1;
  std::string out, err;
};

// Runs MODE13_EXE with the arguments (no shell: each is passed as it is) in `directory`.
RunResult run_mode13(const std::vector<std::string>& args, const std::string& directory = MODE13_SOURCE_DIR);

std::string read_file(const std::string& path);

// A fresh, empty temporary directory, removed by the destructor.
struct TempDir {
  TempDir();
  ~TempDir();
  std::string path;
  std::string operator/(const std::string& name) const { return path + "/" + name; }
};

}  // namespace mode13::testing
