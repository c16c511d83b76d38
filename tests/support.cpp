#include "support.hpp"

#include <fcntl.h>
#include <png.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mode13::testing {

RunResult run_mode13(const std::vector<std::string>& args, const std::string& directory,
                     unsigned hang_seconds) {
  TempDir capture;
  const std::string out_path = capture / "stdout", err_path = capture / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(out, 1);
    dup2(err, 2);
    if (chdir(directory.c_str()) != 0) _exit(127);
    if (hang_seconds > 0) alarm(hang_seconds);  // survives execv
    std::vector<char*> argv;
    std::string exe = MODE13_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  RunResult r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out_path);
  r.err = read_file(err_path);
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Opened without waiting (O_NONBLOCK), then polled: a FIFO with no writer yet reports
// neither data nor a hang-up (Linux), so nothing is read before the writer comes.
std::string read_fifo(const std::string& path, int timeout_seconds, size_t max_bytes) {
  const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd < 0) return {};
  std::string bytes;
  char buffer[65536];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_seconds * 1000) <= 0) break;
    const ssize_t n = read(fd, buffer, std::min(sizeof buffer, max_bytes - bytes.size()));
    if (n < 0 && errno == EAGAIN) continue;
    if (n <= 0) break;  // the writer closed it
    bytes.append(buffer, static_cast<size_t>(n));
    if (bytes.size() == max_bytes) break;
  }
  close(fd);
  return bytes;
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "mode13-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) std::abort();
  path_ = pattern;
}

TempDir::~TempDir() {
  namespace fs = std::filesystem;
  std::error_code ignored;
  for (const auto& e : fs::recursive_directory_iterator(path_, ignored))
    fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ignored);
  fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ignored);
  fs::remove_all(path_, ignored);
}

std::string TempDir::write(const std::string& name, const std::string& text) const {
  std::ofstream(file(name), std::ios::binary) << text;
  return file(name);
}

std::set<std::string> TempDir::entries() const {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(path_)) names.insert(e.path().filename().string());
  return names;
}

RgbImage decode_png(const std::string& bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  RgbImage out;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return out;
  image.format = PNG_FORMAT_RGB;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) out = {};
  png_image_free(&image);
  return out;
}

Vec3d newell(const MeshData& m, const std::vector<uint32_t>& c) {
  Vec3d n{0, 0, 0};
  for (size_t i = 0; i < c.size(); ++i) {
    const Vec3d& a = m.positions[c[i]];
    const Vec3d& b = m.positions[c[(i + 1) % c.size()]];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

}  // namespace mode13::testing
