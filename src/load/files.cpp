// files.cpp — whole-file reads and atomic writes (files.hpp).
#include "mode13/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace mode13 {
namespace {

[[noreturn]] void fail_write(const std::string& path, const std::string& reason) {
  throw IoError(path + ": cannot write: " + reason);
}

// What a file that is not regular is, for the message.
std::string kind_of(mode_t mode) {
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

}  // namespace

// O_NONBLOCK keeps the open of a FIFO from waiting for a writer (it has no effect on a
// regular file); fstat then refuses everything but a regular file before a byte is read.
// The read stops one byte past the limit, so that a file growing meanwhile is refused too.
std::string read_file(const std::string& path, size_t max_bytes) {
  const auto cannot_read = [&](const std::string& reason) {
    return LoadError(path + ": cannot read: " + reason);
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw cannot_read(std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw cannot_read(std::strerror(error));
  }
  const auto too_large = [&](const std::string& size) {
    return cannot_read(size + ", larger than the limit of " + std::to_string(max_bytes) +
                       " bytes for this kind of file");
  };
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) throw cannot_read(std::strerror(EISDIR));
    throw cannot_read(kind_of(st.st_mode) + ", not a regular file");
  }
  if (static_cast<uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw too_large(std::to_string(st.st_size) + " bytes");
  }
  std::string text;
  text.reserve(static_cast<size_t>(st.st_size));
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw cannot_read(std::strerror(error));
    }
    if (n == 0) break;
    if (text.size() + static_cast<size_t>(n) > max_bytes) {
      ::close(fd);
      throw too_large("more than " + std::to_string(max_bytes) + " bytes");
    }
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
