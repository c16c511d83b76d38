// files.cpp — whole-file reads and the one writer of outputs (files.hpp).
#include "mode13/files.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace mode13 {
namespace {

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

// ---- Writing ------------------------------------------------------------------------------

namespace {

constexpr int kMaxLinks = 40;          // symbolic links followed, as the kernel's own limit
constexpr size_t kMaxShownPath = 400;  // longer paths are shown cut in the middle
constexpr size_t kShownEnd = 150;      // bytes shown of each end of a cut path

// `path` for a message: whole, or its two ends around the number of bytes left out, each
// cut at a UTF-8 character boundary.
std::string shown(const std::string& path) {
  if (path.size() <= kMaxShownPath) return path;
  const auto continuation = [&](size_t i) { return (static_cast<unsigned char>(path[i]) & 0xC0) == 0x80; };
  size_t head = kShownEnd, tail = path.size() - kShownEnd;
  while (head > 0 && continuation(head)) --head;
  while (tail < path.size() && continuation(tail)) ++tail;
  return path.substr(0, head) + "[... " + std::to_string(tail - head) + " bytes ...]" + path.substr(tail);
}

[[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& reason) {
  throw IoError(shown(path) + ": " + what + ": " + reason);
}

[[noreturn]] void fail_write(const std::string& path, const std::string& reason) {
  fail(path, "cannot write", reason);
}

// Writes all of `bytes` to `fd`; 0 or the errno of the failure. SIGPIPE (a FIFO whose
// reader has gone) is held back meanwhile, so that it is the write's EPIPE, not the end of
// the process.
// (The browser's file system has no FIFOs and no signals.)
int write_all(int fd, std::string_view bytes) {
#if !defined(__EMSCRIPTEN__)
  sigset_t pipe_signal, old_mask, pending;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
#endif
  int error = 0;
  const char* data = bytes.data();
  size_t left = bytes.size();
  while (left > 0 && error == 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
    } else if (n == 0) {
      error = EIO;
    } else {
      data += n;
      left -= static_cast<size_t>(n);
    }
  }
#if !defined(__EMSCRIPTEN__)
  if (error == EPIPE && !was_pending) {  // take the signal this write raised
    const timespec now{};
    while (sigtimedwait(&pipe_signal, nullptr, &now) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
#endif
  return error;
}

// Where a new or regular `path` ends after the symbolic links at its end: a relative link
// is taken from the link's folder. IoError for a loop or a path that cannot be looked up.
std::string final_target(const std::string& path) {
  std::string p = path;
  for (int links = 0;; ++links) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return p;  // a new file (perhaps a dangling link's target)
      fail_write(path, std::strerror(errno));
    }
    if (!S_ISLNK(st.st_mode)) return p;
    if (links == kMaxLinks) fail_write(path, std::strerror(ELOOP));
    std::string link(PATH_MAX + 1, '\0');
    const ssize_t n = ::readlink(p.c_str(), link.data(), link.size());
    if (n < 0) fail_write(path, std::strerror(errno));
    if (static_cast<size_t>(n) >= link.size()) fail_write(path, std::strerror(ENAMETOOLONG));
    link.resize(static_cast<size_t>(n));
    const size_t slash = p.rfind('/');
    p = link.starts_with('/') || slash == std::string::npos ? link : p.substr(0, slash + 1) + link;
  }
}

// A name for a temporary in `target`'s folder, short whatever the target's length.
std::string temporary_beside(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  const size_t slash = target.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  return folder + ".mode13-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
}

}  // namespace

OutputFiles::~OutputFiles() {
  if (!done_) rollback();
}

void OutputFiles::rollback() noexcept {
  for (Pending& p : pending_) {
    if (p.fd >= 0) ::close(p.fd);
    if (!p.temp.empty()) ::unlink(p.temp.c_str());
    p.fd = -1;
    p.temp.clear();
  }
  pending_.clear();
  for (auto f = folders_.rbegin(); f != folders_.rend(); ++f) ::rmdir(f->c_str());  // only if empty
  folders_.clear();
}

// A regular target's temporary is created with O_EXCL and mode 0666 (less the umask, as for
// any new file); a FIFO or device is only looked at (it is opened by commit), so that an
// add() never waits and an add() undone is a check. The caller's rollback removes what this
// made if it throws.
OutputFiles::Pending& OutputFiles::prepare(const std::string& path, bool stream) {
  if (done_) throw std::logic_error(std::string("OutputFiles::") + (stream ? "add_stream" : "add") + " after commit");
  if (path.empty()) throw IoError("cannot write: an empty path");
  Pending p;
  p.path = path;
  p.stream = stream;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) fail_write(path, std::strerror(EISDIR));
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode))
      fail_write(path, kind_of(st.st_mode) + " (expected a regular file, a FIFO or a character device)");
  } else if (errno != ENOENT) {
    fail_write(path, std::strerror(errno));
  }
  if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) {
    p.special = true;
    pending_.push_back(std::move(p));
    return pending_.back();
  }
  p.target = final_target(path);
  pending_.push_back(std::move(p));
  Pending& q = pending_.back();  // its temporary is removed by a rollback from here on
  for (int attempt = 0; attempt < 100 && q.fd < 0; ++attempt) {
    std::string temp = temporary_beside(q.target);
    q.fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (q.fd >= 0) q.temp = std::move(temp);
    if (q.fd < 0 && errno != EEXIST) fail_write(path, std::strerror(errno));
  }
  if (q.fd < 0) fail_write(path, "no free temporary name");
  return q;
}

void OutputFiles::add(const std::string& path, std::string_view bytes) {
  try {
    Pending& p = prepare(path, false);
    if (p.special) {
      p.bytes.assign(bytes);
      return;
    }
    int error = write_all(p.fd, bytes);
    if (error == 0 && ::fsync(p.fd) != 0) error = errno;
    if (::close(p.fd) != 0 && error == 0) error = errno;
    p.fd = -1;
    if (error != 0) fail_write(path, std::strerror(error));
  } catch (...) {
    rollback();
    throw;
  }
}

size_t OutputFiles::add_stream(const std::string& path) {
  try {
    prepare(path, true);
  } catch (...) {
    rollback();
    throw;
  }
  return pending_.size() - 1;
}

void OutputFiles::write_at(size_t stream, uint64_t offset, std::string_view bytes) {
  if (done_) throw std::logic_error("OutputFiles::write_at after commit");
  if (stream >= pending_.size() || !pending_[stream].stream)
    throw std::logic_error("OutputFiles::write_at: " + std::to_string(stream) + " is no stream of add_stream");
  Pending& p = pending_[stream];
  if (offset > static_cast<uint64_t>(INT64_MAX) - bytes.size())
    throw std::invalid_argument("OutputFiles::write_at: offset " + std::to_string(offset) + " is too large");
  try {
    if (p.special) {
      const size_t end = static_cast<size_t>(offset + bytes.size());
      if (p.bytes.size() < end) p.bytes.resize(end);
      std::copy(bytes.begin(), bytes.end(), p.bytes.begin() + static_cast<ptrdiff_t>(offset));
      return;
    }
    while (!bytes.empty()) {
      const ssize_t n = ::pwrite(p.fd, bytes.data(), bytes.size(), static_cast<off_t>(offset));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail_write(p.path, std::strerror(n < 0 ? errno : EIO));
      bytes.remove_prefix(static_cast<size_t>(n));
      offset += static_cast<uint64_t>(n);
    }
  } catch (...) {
    rollback();
    throw;
  }
}

void OutputFiles::make_folder(const std::string& path) {
  try {
    if (done_) throw std::logic_error("OutputFiles::make_folder after commit");
    if (path.empty()) throw IoError("cannot make the folder: an empty path");
    std::filesystem::path prefix;
    for (const std::filesystem::path& part : std::filesystem::path(path)) {
      prefix /= part;
      if (part.empty()) continue;  // a trailing slash
      const std::string p = prefix.string();
      struct stat st {};
      if (::stat(p.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode))
          fail(path, "cannot make the folder", shown(p) + " is " + (S_ISREG(st.st_mode) ? "a file" : kind_of(st.st_mode)));
        continue;
      }
      if (errno != ENOENT) fail(path, "cannot make the folder", std::strerror(errno));
      if (::mkdir(p.c_str(), 0777) != 0) fail(path, "cannot make the folder", std::strerror(errno));
      folders_.push_back(p);
    }
  } catch (...) {
    rollback();
    throw;
  }
}

// The FIFOs and devices first: they are the likeliest to fail (a full device, a reader
// gone), and the renames, which fail only if a folder changes meanwhile, come last. A FIFO
// or device is opened by its given name, so that the kernel follows its links (/dev/stdout's
// through /proc too); opening a FIFO waits for its reader.
void OutputFiles::commit() {
  try {
    if (done_) throw std::logic_error("OutputFiles::commit twice");
    for (Pending& p : pending_) {
      if (!p.special) continue;
      p.fd = ::open(p.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      if (p.fd < 0) fail_write(p.path, std::strerror(errno));
      struct stat st {};
      if (::fstat(p.fd, &st) != 0) fail_write(p.path, std::strerror(errno));
      if (S_ISREG(st.st_mode)) fail_write(p.path, "it turned from a FIFO or device into a regular file");
      int error = write_all(p.fd, p.bytes);
      if (::close(p.fd) != 0 && error == 0) error = errno;
      p.fd = -1;
      if (error != 0) fail_write(p.path, std::strerror(error));
    }
    for (Pending& p : pending_) {  // a stream's temporary is synced and closed as add()'s was
      if (!p.stream || p.special) continue;
      int error = ::fsync(p.fd) != 0 ? errno : 0;
      if (::close(p.fd) != 0 && error == 0) error = errno;
      p.fd = -1;
      if (error != 0) fail_write(p.path, std::strerror(error));
    }
    for (Pending& p : pending_) {
      if (p.temp.empty()) continue;
      if (std::rename(p.temp.c_str(), p.target.c_str()) != 0) fail_write(p.path, std::strerror(errno));
      p.temp.clear();
    }
  } catch (...) {
    rollback();
    throw;
  }
  pending_.clear();
  folders_.clear();
  done_ = true;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  OutputFiles out;
  out.add(path, bytes);
  out.commit();
}

}  // namespace mode13
