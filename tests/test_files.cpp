// test_files.cpp — the one writer of outputs (files.hpp): what each kind of path gets (a
// FIFO and a character device written through, a symbolic link followed, a directory, block
// device or socket refused), the messages of paths that cannot be looked up, and
// OutputFiles writing all or nothing, streams too.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <limits.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>

#include "mode13/files.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::read_file;
using testing::TempDir;

std::string io_error_message(const std::function<void()>& write) {
  try {
    write();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no IoError)";
}

mode_t lstat_mode(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? st.st_mode : 0;
}

// Reads a FIFO to its end on a thread of its own, as another program would (60 s at most).
class FifoReader {
 public:
  explicit FifoReader(const std::string& path, size_t max_bytes = SIZE_MAX)
      : thread_([this, path, max_bytes] { bytes_ = testing::read_fifo(path, 60, max_bytes); }) {}
  ~FifoReader() {
    if (thread_.joinable()) thread_.join();
  }
  const std::string& bytes() {
    thread_.join();
    return bytes_;
  }

 private:
  std::string bytes_;
  std::thread thread_;
};

TEST(Writer, AFifoIsWrittenThroughAndStaysAFifo) {
  TempDir dir;
  const std::string fifo = dir / "out.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  FifoReader reader(fifo);
  const std::string bytes(200000, 'x');  // more than a pipe holds: the reader takes it in turns
  write_file_atomically(fifo, bytes);
  EXPECT_EQ(reader.bytes(), bytes);
  EXPECT_TRUE(S_ISFIFO(lstat_mode(fifo)));
  EXPECT_EQ(dir.entries(), std::set<std::string>{"out.png"});
}

TEST(Writer, AFifoWhoseReaderLeavesIsAnIoErrorNotTheEndOfTheProcess) {
  TempDir dir;
  const std::string fifo = dir / "out.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  FifoReader reader(fifo, 1);  // gone with most of it unread: the writer's next write is EPIPE
  const std::string message = io_error_message([&] { write_file_atomically(fifo, std::string(1 << 20, 'x')); });
  EXPECT_EQ(reader.bytes(), "x");
  EXPECT_EQ(message, fifo + ": cannot write: " + std::strerror(EPIPE));
  EXPECT_TRUE(S_ISFIFO(lstat_mode(fifo)));
}

TEST(Writer, CharacterDevicesAreWrittenThroughNeverReplaced) {
  struct stat before {};
  ASSERT_EQ(::lstat("/dev/null", &before), 0);
  ASSERT_TRUE(S_ISCHR(before.st_mode));
  write_file_atomically("/dev/null", "bytes");
  struct stat after {};
  ASSERT_EQ(::lstat("/dev/null", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(after.st_rdev, before.st_rdev);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(io_error_message([] { write_file_atomically("/dev/full", "bytes"); }),
            std::string("/dev/full: cannot write: ") + std::strerror(ENOSPC));
  EXPECT_TRUE(S_ISCHR(lstat_mode("/dev/full")));
  // Nothing beside them either (the temporary of a rename would be in /dev).
  for (const auto& e : std::filesystem::directory_iterator("/dev"))
    EXPECT_FALSE(e.path().filename().string().starts_with(".mode13-")) << e.path();
}

TEST(Writer, ASymbolicLinkIsFollowedAndStaysALink) {
  TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  write_file_atomically(dir / "real.png", "old");
  std::filesystem::create_symlink("../real.png", dir / "sub/relative.png");  // from the link's folder
  std::filesystem::create_symlink(dir / "sub/relative.png", dir / "absolute.png");
  write_file_atomically(dir / "absolute.png", "new");
  EXPECT_EQ(read_file(dir / "real.png"), "new");
  EXPECT_TRUE(S_ISLNK(lstat_mode(dir / "absolute.png")));
  EXPECT_TRUE(S_ISLNK(lstat_mode(dir / "sub/relative.png")));
  EXPECT_EQ(std::filesystem::read_symlink(dir / "sub/relative.png"), "../real.png");
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"absolute.png", "real.png", "sub"}));
  // A dangling link: its target is created; a link to a folder is refused as the folder is.
  std::filesystem::create_symlink("made.png", dir / "dangling.png");
  write_file_atomically(dir / "dangling.png", "made");
  EXPECT_EQ(read_file(dir / "made.png"), "made");
  EXPECT_TRUE(S_ISLNK(lstat_mode(dir / "dangling.png")));
  std::filesystem::create_symlink("sub", dir / "folder.png");
  EXPECT_EQ(io_error_message([&] { write_file_atomically(dir / "folder.png", "x"); }),
            dir / "folder.png: cannot write: " + std::strerror(EISDIR));
  EXPECT_EQ(std::filesystem::read_symlink(dir / "folder.png"), "sub");
}

TEST(Writer, PathsThatCannotBeLookedUpAreIoErrorsNamingThem) {
  TempDir dir;
  std::filesystem::create_symlink("loop2", dir / "loop1");
  std::filesystem::create_symlink("loop1", dir / "loop2");
  write_file_atomically(dir / "file", "x");
  const std::string long_name = dir / (std::string(300, 'n') + ".png");
  struct Case {
    std::string path, says;
  };
  const Case cases[] = {
      {dir / "loop1", dir / "loop1: cannot write: " + std::strerror(ELOOP)},
      {long_name, ": cannot write: " + std::string(std::strerror(ENAMETOOLONG))},
      {dir / "file/x.png", dir / "file/x.png: cannot write: " + std::strerror(ENOTDIR)},
      {dir / "missing/x.png", dir / "missing/x.png: cannot write: " + std::strerror(ENOENT)},
      {"", "cannot write: an empty path"},
  };
  for (const Case& c : cases) {
    const std::string message = io_error_message([&] { write_file_atomically(c.path, "x"); });
    EXPECT_TRUE(message.ends_with(c.says)) << message;
  }
  EXPECT_TRUE(io_error_message([&] { write_file_atomically(long_name, "x"); }).starts_with(dir / "nnn"));
  // A path over PATH_MAX is named by its two ends around what is left out.
  std::string deep = dir.path();
  while (deep.size() <= PATH_MAX) deep += "/folder";
  deep += "/x.png";
  const std::string message = io_error_message([&] { write_file_atomically(deep, "x"); });
  EXPECT_TRUE(message.starts_with(dir.path())) << message;
  EXPECT_TRUE(message.ends_with("folder/folder/x.png: cannot write: " + std::string(std::strerror(ENAMETOOLONG))))
      << message;
  EXPECT_NE(message.find(" bytes ...]"), std::string::npos) << message;
  EXPECT_LT(message.size(), 500u);
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"file", "loop1", "loop2"}));
}

TEST(Writer, SocketsAndBlockDevicesAreRefused) {
  TempDir dir;
  const std::string socket_path = dir / "out.png";
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  std::strcpy(address.sun_path, socket_path.c_str());
  ASSERT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  EXPECT_EQ(io_error_message([&] { write_file_atomically(socket_path, "x"); }),
            socket_path + ": cannot write: a socket (expected a regular file, a FIFO or a character device)");
  EXPECT_TRUE(S_ISSOCK(lstat_mode(socket_path)));
  ::close(s);
  for (const auto& e : std::filesystem::directory_iterator("/dev")) {
    if (!S_ISBLK(lstat_mode(e.path().string()))) continue;
    EXPECT_EQ(io_error_message([&] { write_file_atomically(e.path().string(), "x"); }),
              e.path().string() + ": cannot write: a block device (expected a regular file, a FIFO or a character device)");
    EXPECT_TRUE(S_ISBLK(lstat_mode(e.path().string())));
    return;
  }
  GTEST_SKIP() << "no block device in /dev (the socket was checked)";
}

TEST(OutputFiles, NothingIsWrittenUnlessEverythingIs) {
  TempDir dir;
  write_file_atomically(dir / "kept.png", "old");
  {  // the second output fails at commit: the first is not put in place
    OutputFiles out;
    out.add(dir / "kept.png", "new");
    out.add(dir / "new.raw", "raw");
    out.add("/dev/full", "bytes");
    EXPECT_EQ(io_error_message([&] { out.commit(); }), std::string("/dev/full: cannot write: ") + std::strerror(ENOSPC));
  }
  EXPECT_EQ(read_file(dir / "kept.png"), "old");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"kept.png"});
  {  // an add fails: what was added before is undone at once
    OutputFiles out;
    out.add(dir / "new.raw", "raw");
    EXPECT_EQ(io_error_message([&] { out.add(dir / "missing/x.png", "x"); }),
              dir / "missing/x.png: cannot write: " + std::strerror(ENOENT));
    EXPECT_EQ(dir.entries(), std::set<std::string>{"kept.png"});
  }
  {  // never committed (an exception elsewhere)
    OutputFiles out;
    out.add(dir / "kept.png", "new");
    out.add(dir / "new.raw", "raw");
    EXPECT_EQ(dir.entries().size(), 3u);  // the two temporaries and kept.png
  }
  EXPECT_EQ(dir.entries(), std::set<std::string>{"kept.png"});
  EXPECT_EQ(read_file(dir / "kept.png"), "old");
  {
    OutputFiles out;
    out.add(dir / "kept.png", "new");
    out.add(dir / "new.raw", "raw");
    out.add("/dev/null", "bytes");
    out.commit();
  }
  EXPECT_EQ(read_file(dir / "kept.png"), "new");
  EXPECT_EQ(read_file(dir / "new.raw"), "raw");
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"kept.png", "new.raw"}));
}

TEST(OutputFiles, FoldersItMadeAreRemovedWithItsOutputs) {
  TempDir dir;
  std::filesystem::create_directory(dir / "old");
  {
    OutputFiles out;
    out.make_folder(dir / "old/new/newer/");
    out.add(dir / "old/new/newer/frame-0000.png", "png");
    EXPECT_TRUE(std::filesystem::is_directory(dir / "old/new/newer"));
  }
  EXPECT_EQ(dir.entries(), std::set<std::string>{"old"});
  EXPECT_TRUE(std::filesystem::is_empty(dir / "old"));
  {
    OutputFiles out;
    out.make_folder(dir / "old/new");
    out.add(dir / "old/new/frame-0000.png", "png");
    out.commit();
  }
  EXPECT_EQ(read_file(dir / "old/new/frame-0000.png"), "png");
  write_file_atomically(dir / "file", "x");
  OutputFiles out;
  EXPECT_EQ(io_error_message([&] { out.make_folder(dir / "file/sub"); }),
            dir / "file/sub: cannot make the folder: " + dir / "file is a file");
  EXPECT_EQ(io_error_message([&] { out.make_folder(""); }), "cannot make the folder: an empty path");
  std::filesystem::create_symlink("loop", dir / "loop");
  EXPECT_EQ(io_error_message([&] { out.make_folder(dir / "loop/sub"); }),
            dir / "loop/sub: cannot make the folder: " + std::strerror(ELOOP));
}

TEST(OutputFiles, AStreamIsWrittenPieceByPieceIntoItsTemporary) {
  TempDir dir;
  write_file_atomically(dir / "video.mkv", "old");
  {  // pieces out of order, a gap, a piece rewritten (a muxer filling in a size): in place at commit
    OutputFiles out;
    const size_t stream = out.add_stream(dir / "video.mkv");
    out.write_at(stream, 4, "efgh");
    out.write_at(stream, 10, "kl");
    out.write_at(stream, 0, "abcd");
    out.write_at(stream, 5, "F");
    EXPECT_EQ(read_file(dir / "video.mkv"), "old");  // not yet
    EXPECT_EQ(dir.entries().size(), 2u);             // the target and its temporary
    out.commit();
  }
  EXPECT_EQ(read_file(dir / "video.mkv"), std::string("abcdeFgh\0\0kl", 12));
  EXPECT_EQ(dir.entries(), std::set<std::string>{"video.mkv"});
  {  // never committed: the temporary goes, the old file stays
    OutputFiles out;
    out.write_at(out.add_stream(dir / "video.mkv"), 0, "new");
  }
  EXPECT_EQ(read_file(dir / "video.mkv").size(), 12u);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"video.mkv"});
  {  // a device keeps the bytes for commit, which fails on a full one, and undoes the rest
    OutputFiles out;
    out.write_at(out.add_stream(dir / "video.mkv"), 0, "new");
    out.write_at(out.add_stream("/dev/full"), 0, "bytes");
    EXPECT_EQ(io_error_message([&] { out.commit(); }), std::string("/dev/full: cannot write: ") + std::strerror(ENOSPC));
  }
  EXPECT_EQ(read_file(dir / "video.mkv").size(), 12u);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"video.mkv"});
  {  // a FIFO is given the stream's bytes, in their places, by commit
    const std::string fifo = dir / "out.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    FifoReader reader(fifo);
    OutputFiles out;
    const size_t stream = out.add_stream(fifo);
    out.write_at(stream, 3, "def");
    out.write_at(stream, 0, "abc");
    out.commit();
    EXPECT_EQ(reader.bytes(), "abcdef");
  }
  OutputFiles out;
  EXPECT_EQ(io_error_message([&] { out.add_stream(dir / "missing/video.mkv"); }),
            dir / "missing/video.mkv: cannot write: " + std::strerror(ENOENT));
  out.add(dir / "x.png", "x");
  EXPECT_THROW(out.write_at(0, 0, "x"), std::logic_error);  // an add(), not a stream
  EXPECT_THROW(out.write_at(7, 0, "x"), std::logic_error);
}

}  // namespace
}  // namespace mode13
