// files.cpp — whole-file reads and atomic writes (files.hpp).
#include "mode13/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace mode13 {
namespace {

[[noreturn]] void fail_write(const std::string& path, const std::string& reason) {
  throw IoError(path + ": cannot write: " + reason);
}

}  // namespace

std::string read_file(const std::string& path) {
  const auto cannot_read = [&](int error) {
    return LoadError(path + ": cannot read: " + std::strerror(error));
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw cannot_read(errno);
  std::string text;
  char buffer[16384];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {  // a directory opens but fails here with EISDIR
      const int error = errno;
      ::close(fd);
      throw cannot_read(error);
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

// The temporary is PATH.tmp-PID-N, created with O_EXCL and mode 0666 (less the umask, as
// for any new file); it is written, fsync'ed, closed and renamed over PATH. On any failure
// it is removed and IoError names PATH.
void write_file_atomically(const std::string& path, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  std::string temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temp = path + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail_write(path, std::strerror(errno));
  }
  if (fd < 0) fail_write(path, "no free temporary name");
  const char* data = bytes.data();
  size_t left = bytes.size();
  int error = 0;
  while (left > 0 && error == 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
    } else {
      data += n;
      left -= static_cast<size_t>(n);
    }
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    std::remove(temp.c_str());
    fail_write(path, std::strerror(error));
  }
}

}  // namespace mode13
