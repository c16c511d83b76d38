// Hostile input at the command line (issue 6): every bad file exits 1 with a message naming
// file:line (or the file) and what was expected, and leaves no output file behind. Issue 28:
// outputs onto special files, several outputs at once, paths the file system refuses, the
// plot's name and gnuplot, and bad option values (NaN, empty paths, overflowing sizes).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <limits.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

using namespace mode13::testing;

namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The names directly inside a folder.
std::set<std::string> entries_of(const std::string& folder) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(folder)) names.insert(e.path().filename().string());
  return names;
}

}  // namespace

TEST(CliHostile, BadMeshFilesExitOneNamingFileLineAndWhatWasExpected) {
  TempDir dir;
  std::mt19937 rng(6);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    const char* name;
    std::string text;
    std::string says;  // after "NAME"
  };
  const Case cases[] = {
      {"empty.obj", "", ": no polygons (expected at least one `f` record)"},
      {"blank.obj", "\n\n# only a comment\n", ": no polygons"},
      {"garbage.obj", garbage, ":1: binary data"},
      {"long_number.obj", "v " + std::string(1 << 20, '7') + " 0 0\n", ""},
      {"long_line.obj", tri + "f 1 2 3" + std::string(1 << 20, ' ') + "x\n", ":4: malformed face corner `x`"},
      {"mid_line.obj", tri + "v 1 1", ":4: `v` record with 2 numbers (expected `v x y z [w]`)"},
      {"mid_face.obj", tri + "f 1 2", ":4: face with 2 vertices (expected at least 3)"},
      {"nan.obj", "v 0 0 nan\n" + tri + "f 2 3 4\n", ":1: coordinate `nan` is not finite"},
      {"inf.obj", "v 0 -inf 0\n" + tri + "f 2 3 4\n", ":1: coordinate `-inf` is not finite"},
      {"overflow.obj", "v 0 1e999 0\n" + tri + "f 2 3 4\n", ":1: coordinate `1e999` is not finite"},
      {"malformed.obj", "v 0 0 0.0.1\n", ":1: malformed number `0.0.1`"},
      {"index.obj", tri + "f 1 2 4\n", ":4: vertex index 4 out of range (expected 1..3 or -3..-1"},
      {"zero.obj", tri + "f 0 1 2\n", ":4: vertex index 0"},
      {"huge_index.obj", tri + "f 1 2 99999999999999999999\n", ":4: malformed face corner"},
      {"beyond.obj", "v 20000 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n", ": coordinate 20000 beyond the limit"},
  };
  for (const Case& c : cases) {
    const std::string path = dir / c.name;
    write_bytes(path, c.text);
    const RunResult r = run_mode13({"render", "--mesh", path, "--no-fit", "--out", dir / "out.png"});
    EXPECT_EQ(r.status, 1) << c.name << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, path + c.says)) << c.name << "\n" << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 1000u) << c.name << ": the message quotes too much";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

TEST(CliHostile, MissingDirectoryAndUnreadableFilesExitOne) {
  TempDir dir;
  std::filesystem::create_directory(dir / "folder.obj");
  write_bytes(dir / "secret.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::permissions(dir / "secret.obj", std::filesystem::perms::none);
  const bool root = ::geteuid() == 0;  // root reads any file
  for (const std::string option : {"--mesh", "--palette"}) {
    for (const std::string name : {"missing.obj", "folder.obj", "secret.obj"}) {
      if (name == "secret.obj" && root) continue;
      const RunResult r = run_mode13({"render", option, dir / name, "--out", dir / "out.png"});
      EXPECT_EQ(r.status, 1) << option << " " << name << "\n" << r.err;
      EXPECT_TRUE(contains(r.err, dir / name + ": cannot read: ")) << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

// Files that are no regular file, or too large, are refused before a byte is read: these
// once never ended (a FIFO blocked, /dev/zero filled memory). A generous hang guard turns a
// regression into a failure.
TEST(CliHostile, DevicesFifosAndHugeFilesExitOneInsteadOfHanging) {
  constexpr unsigned kHangSeconds = 60;
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo.obj").c_str(), 0600), 0);
  write_bytes(dir / "zero_mesh.toml", "[[object]]\nmesh = \"/dev/zero\"\n");
  write_bytes(dir / "fifo_mesh.toml", "[[object]]\nmesh = \"" + dir / "fifo.obj" + "\"\n");
  write_bytes(dir / "zero_mtl.obj", "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  // A palette one byte over its limit (1 MiB), a sparse file so that it costs no disk.
  { std::ofstream(dir / "huge.gpl"); }
  std::filesystem::resize_file(dir / "huge.gpl", (1 << 20) + 1);
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const Case cases[] = {
      {{"--mesh", "/dev/zero"}, "/dev/zero: cannot read: a character device, not a regular file"},
      {{"--mesh", "/dev/urandom"}, "/dev/urandom: cannot read: a character device, not a regular file"},
      {{"--mesh", dir / "fifo.obj"}, dir / "fifo.obj: cannot read: a FIFO, not a regular file"},
      {{"--palette", "/dev/zero"}, "/dev/zero: cannot read: a character device, not a regular file"},
      {{"--palette", dir / "fifo.obj"}, dir / "fifo.obj: cannot read: a FIFO, not a regular file"},
      {{"--palette", dir / "huge.gpl"},
       dir / "huge.gpl: cannot read: 1048577 bytes, larger than the limit of 1048576 bytes"},
      {{"--scene", dir / "zero_mesh.toml"}, "/dev/zero: cannot read: a character device"},
      {{"--scene", dir / "fifo_mesh.toml"}, dir / "fifo.obj: cannot read: a FIFO"},
      {{"--scene", "/dev/zero"}, "/dev/zero: cannot read: a character device"},
      {{"--mesh", dir / "zero_mtl.obj"}, "/dev/zero: cannot read: a character device"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"render"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.insert(args.end(), {"--out", dir / "out.png"});
    const RunResult r = run_mode13(args, MODE13_SOURCE_DIR, kHangSeconds);
    EXPECT_EQ(r.status, 1) << c.args[1] << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.says)) << c.args[1] << "\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

// Materials at the command line: a missing library and an unknown `usemtl` are warnings
// naming the OBJ's line (the mesh draws); a malformed library is an error naming its line.
TEST(CliHostile, MaterialLibrariesWarnOrFailNamingTheirLines) {
  TempDir dir;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  write_bytes(dir / "missing.obj", tri + "mtllib none.mtl\nusemtl A\nf 1 2 3\n");
  RunResult r = run_mode13({"render", "--mesh", dir / "missing.obj", "--indices", dir / "ok.raw"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "warning: " + dir / "missing.obj:4: material library `none.mtl` not found"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "warning: " + dir / "missing.obj:5: usemtl `A`: no such material")) << r.err;
  write_bytes(dir / "bad.mtl", "newmtl A\nKd 0.5 1.5 0\n");
  write_bytes(dir / "bad.obj", tri + "mtllib bad.mtl\nusemtl A\nf 1 2 3\n");
  r = run_mode13({"render", "--mesh", dir / "bad.obj", "--indices", dir / "no.raw"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, dir / "bad.mtl:2: `Kd` value `1.5` outside 0..1 (expected")) << r.err;
  write_bytes(dir / "binary.mtl", std::string("newmtl A\n\0\0\0", 12));
  write_bytes(dir / "binary.obj", tri + "mtllib binary.mtl\nf 1 2 3\n");
  r = run_mode13({"render", "--mesh", dir / "binary.obj", "--indices", dir / "no.raw"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, dir / "binary.mtl:2: binary data (a NUL byte)")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "no.raw"));
}

TEST(CliHostile, AMeshBeyondTheViewRangeExitsOneSayingWhy) {
  // Radius 1e4 with --no-fit is fine at distance 6000 and too far at 7000: radius +
  // distance must stay within 16384 units (the pipeline's fixed-point range).
  TempDir dir;
  write_bytes(dir / "big.obj", "v 10000 0 0\nv 0 10000 0\nv 0 0 10000\nf 1 2 3\n");
  RunResult r = run_mode13({"render", "--mesh", dir / "big.obj", "--no-fit", "--distance", "6000",
                            "--indices", dir / "ok.raw"});
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_mode13({"render", "--mesh", dir / "big.obj", "--no-fit", "--distance", "7000", "--indices",
                  dir / "no.raw"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, dir / "big.obj: mesh radius 10000 at distance 7000 reaches 17000 units"))
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "no.raw"));
  r = run_mode13({"render", "--mesh", dir / "big.obj", "--distance", "7000", "--indices", dir / "fit.raw"});
  EXPECT_EQ(r.status, 0) << r.err;  // fitted, the same file draws
}

TEST(CliHostile, UnwritableOutputsLeaveNothingBehind) {
  TempDir dir;
  std::filesystem::create_directory(dir / "ro");
  std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const bool root = ::geteuid() == 0;
  for (const std::string& out : {dir / "missing/x.png", dir / "ro/x.png", dir.path()}) {
    if (out == dir / "ro/x.png" && root) continue;
    const RunResult r = run_mode13({"render", "--out", out});
    EXPECT_EQ(r.status, 1) << out << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, out + ": cannot write")) << r.err;
  }
  std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_all);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "ro"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

// ---- Outputs and the command line (issue 28) ---------------------------------------------

namespace {

mode_t lstat_mode(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? st.st_mode : 0;
}

// Runs mode13 in `directory` with its stdout on `stdout_path` (/dev/full: a full disk);
// the status and stderr.
RunResult run_with_stdout(const std::vector<std::string>& args, const std::string& directory,
                          const std::string& stdout_path) {
  TempDir capture;
  const std::string err_path = capture / "stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(stdout_path.c_str(), O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (::chdir(directory.c_str()) != 0) ::_exit(127);
    ::alarm(60);
    std::vector<std::string> copy = args;
    std::string exe = MODE13_EXE;
    std::vector<char*> argv{exe.data()};
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  RunResult r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = read_file(err_path);
  return r;
}

const std::string kPalette = std::string(MODE13_SOURCE_DIR) + "/assets/palettes/default.toml";
const std::string kNoSpace = std::string(": cannot write: ") + std::strerror(ENOSPC);
// bench at its quickest (about a second): one scene, no llvmpipe.
const std::vector<std::string> kQuickBench = {"bench", "--quick", "--scenes", "cube", "--no-llvmpipe"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

}  // namespace

// A FIFO and a character device are written through and stay what they are: /dev/null is
// never replaced (these runs are often root's), /dev/full is a full disk.
TEST(CliHostile, OutputsOntoFifosAndDevicesWriteThroughAndNeverReplaceThem) {
  TempDir dir;
  const std::string fifo = dir / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = read_fifo(fifo, 60); });
  RunResult r = run_mode13({"render", "--out", fifo}, dir.path(), 60);
  reader.join();
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(received.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_TRUE(S_ISFIFO(lstat_mode(fifo)));

  struct stat null_before {};
  ASSERT_EQ(::lstat("/dev/null", &null_before), 0);
  for (const std::string option : {"--out", "--indices"}) {
    r = run_mode13({"render", option, "/dev/null"}, dir.path());
    EXPECT_EQ(r.status, 0) << r.err;
    r = run_mode13({"render", option, "/dev/full"}, dir.path());
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "mode13: /dev/full" + kNoSpace)) << r.err;
    EXPECT_FALSE(contains(r.out, "wrote")) << r.out;
  }
  r = run_mode13({"palette", "show", kPalette, "--out", "/dev/full"}, dir.path());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "/dev/full" + kNoSpace)) << r.err;
  struct stat null_after {};
  ASSERT_EQ(::lstat("/dev/null", &null_after), 0);
  EXPECT_TRUE(S_ISCHR(null_after.st_mode));
  EXPECT_EQ(null_after.st_ino, null_before.st_ino);
  EXPECT_EQ(null_after.st_rdev, null_before.st_rdev);
  EXPECT_TRUE(S_ISCHR(lstat_mode("/dev/full")));
  EXPECT_EQ(dir.entries(), std::set<std::string>{"fifo.png"});
}

TEST(CliHostile, ASymbolicLinkOutputIsFollowedAndSocketsAreRefused) {
  TempDir dir;
  write_bytes(dir / "real.png", "old");
  std::filesystem::create_symlink("real.png", dir / "link.png");
  RunResult r = run_mode13({"render", "--out", dir / "link.png"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(S_ISLNK(lstat_mode(dir / "link.png")));
  EXPECT_EQ(read_file(dir / "real.png").substr(0, 8), "\x89PNG\r\n\x1a\n");

  const std::string socket_path = dir / "socket.png";
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  std::strcpy(address.sun_path, socket_path.c_str());
  ASSERT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  r = run_mode13({"render", "--out", socket_path});
  ::close(s);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, socket_path + ": cannot write: a socket (expected a regular file, a FIFO or a character device)"))
      << r.err;
  EXPECT_TRUE(S_ISSOCK(lstat_mode(socket_path)));
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"link.png", "real.png", "socket.png"}));
}

// What is printed must arrive: a full stdout is exit 1 with a message, never 0.
TEST(CliHostile, AFullStdoutExitsOne) {
  TempDir dir;
  const std::vector<std::vector<std::string>> commands = {
      {"render", "--hash"},
      {"render", "--hash", "--frames", "2000"},  // more than stdout's buffer: fails on the way
      {"render", "--explain", "--indices", dir / "x.raw"},
      {"palette", "check", kPalette},
      {"--help"},
  };
  for (const auto& args : commands) {
    const RunResult r = run_with_stdout(args, dir.path(), "/dev/full");
    EXPECT_EQ(r.status, 1) << args[0] << " " << args[1] << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "mode13: standard output: cannot write")) << r.err;
  }
  EXPECT_EQ(run_with_stdout({"render", "--hash"}, dir.path(), "/dev/null").status, 0);
}

// Commands with several outputs write all or none, and leave what was there as it was.
TEST(CliHostile, SeveralOutputsAreWrittenAllOrNothing) {
  TempDir dir;
  write_bytes(dir / "kept.png", "old");
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const Case cases[] = {
      {{"render", "--out", dir / "kept.png", "--indices", "/dev/full"}, "/dev/full" + kNoSpace},
      {{"render", "--out", dir / "new.png", "--indices", "/dev/full"}, "/dev/full" + kNoSpace},
      {{"render", "--out", "/dev/full", "--indices", dir / "new.raw"}, "/dev/full" + kNoSpace},
      {{"render", "--out", dir / "new.png", "--indices", dir / "missing/x.raw"}, dir / "missing/x.raw: cannot write"},
      {{"palette", "make", kPalette, "--out", dir / "new.gpl", "--preview", "/dev/full"}, "/dev/full" + kNoSpace},
      {{"palette", "make", kPalette, "--out", dir / "new.gpl", "--preview", dir / "missing/x.png"},
       dir / "missing/x.png: cannot write"},
      {with(kQuickBench, {"--csv", dir / "new.csv", "--plot", "/dev/full"}), "/dev/full" + kNoSpace},
  };
  for (const Case& c : cases) {
    const RunResult r = run_mode13(c.args, dir.path(), 120);
    EXPECT_EQ(r.status, 1) << c.args[1] << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.says)) << r.err;
    EXPECT_FALSE(contains(r.out, "wrote")) << r.out;
  }
  EXPECT_EQ(read_file(dir / "kept.png"), "old");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"kept.png"});
}

// capture checks everything before it makes its folder, and a failure among the frames
// removes those written and the folder it made.
TEST(CliHostile, CaptureLeavesNoFolderOrFramesBehindWhenItFails) {
  TempDir dir;
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string says;
  };
  const Case cases[] = {
      {{"--light", "0,0,-3"}, 2, "the point light sits at the object's centre"},
      {{"--sun", "0,0,0"}, 2, "the sun's direction must be a non-zero finite vector"},
      {{"--mesh", dir / "missing.obj"}, 1, dir / "missing.obj: cannot read"},
      {{"--palette", dir / "missing.gpl"}, 1, dir / "missing.gpl: cannot read"},
      {{"--scene", dir / "missing.toml"}, 1, dir / "missing.toml: cannot read"},
  };
  for (const Case& c : cases) {
    const RunResult r = run_mode13(with({"capture", "--size", "32x24", "--out", dir / "frames/sub"}, c.args));
    EXPECT_EQ(r.status, c.status) << c.args[0] << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.says)) << r.err;
  }
  EXPECT_TRUE(dir.entries().empty());
  // The second frame's name is taken by a folder: the first frame goes too.
  std::filesystem::create_directories(dir / "frames/frame-0001.png");
  RunResult r = run_mode13({"capture", "--frames", "3", "--size", "32x24", "--out", dir / "frames"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, dir / "frames/frame-0001.png: cannot write: " + std::strerror(EISDIR))) << r.err;
  EXPECT_EQ(std::set<std::string>(entries_of(dir / "frames")), std::set<std::string>{"frame-0001.png"});
  std::filesystem::remove(dir / "frames/frame-0001.png");
  r = run_mode13({"capture", "--frames", "2", "--size", "32x24", "--out", dir / "frames/new/"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(entries_of(dir / "frames/new"), (std::set<std::string>{"frame-0000.png", "frame-0001.png"}));
}

// Paths the file system refuses to look up were uncaught std::filesystem_error (SIGABRT):
// each is exit 1 naming the path (cut in the middle when long).
TEST(CliHostile, PathsThatCannotBeLookedUpExitOneInsteadOfAborting) {
  TempDir dir;
  std::filesystem::create_symlink("loop2.gpl", dir / "loop1.gpl");
  std::filesystem::create_symlink("loop1.gpl", dir / "loop2.gpl");
  write_bytes(dir / "file", "x");
  // Every name ends in .gpl, which palette convert needs; the others write any name.
  const std::string long_name = dir / (std::string(300, 'n') + ".gpl");
  std::string deep = dir.path();
  while (deep.size() <= PATH_MAX) deep += "/folder";
  deep += "/x.gpl";
  struct Case {
    std::string path, says, capture_says;
  };
  const Case cases[] = {
      {long_name, std::strerror(ENAMETOOLONG), std::strerror(ENAMETOOLONG)},
      {dir / "loop1.gpl", std::strerror(ELOOP), std::strerror(ELOOP)},
      {deep, std::strerror(ENAMETOOLONG), std::strerror(ENAMETOOLONG)},
      {dir / "file/x.gpl", std::strerror(ENOTDIR), dir / "file/x.gpl: cannot make the folder: " + dir / "file is a file"},
  };
  const std::vector<std::vector<std::string>> commands = {
      {"render", "--out"},
      {"render", "--indices"},
      {"capture", "--size", "32x24", "--out"},
      {"palette", "show", kPalette, "--out"},
      {"palette", "convert", kPalette},
  };
  for (const Case& c : cases) {
    for (std::vector<std::string> args : commands) {
      args.push_back(c.path);
      const RunResult r = run_mode13(args, dir.path());
      EXPECT_EQ(r.status, 1) << args[0] << " " << args[1] << " " << c.path.size() << "\n" << r.err;
      EXPECT_TRUE(contains(r.err, args[0] == "capture" ? c.capture_says : c.says)) << r.err;
      EXPECT_LT(r.err.size(), 600u) << r.err;
    }
  }
  // bench refuses its outputs before minutes of measuring, not after.
  for (const std::string& plot : {std::string("/proc/mode13-plot.png"), dir / "file/x.png", deep}) {
    const RunResult r = run_mode13(with(kQuickBench, {"--plot", plot}), dir.path(), 120);
    EXPECT_EQ(r.status, 1) << plot.substr(0, 40) << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, ": cannot write: ")) << r.err;
    EXPECT_FALSE(contains(r.err, "measurements done")) << r.err;
  }
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"file", "loop1.gpl", "loop2.gpl"}));
}

// The plot's name reaches neither a shell nor gnuplot's script: it is written as named.
TEST(CliHostile, BenchPlotNamesRunNoShell) {
  TempDir dir;
  for (const std::string name : {"x';touch PWNED;'.png", "$(touch PWNED).png", "a\"b'\nset output 'PWNED'.png"}) {
    const RunResult r = run_mode13(with(kQuickBench, {"--plot", name}), dir.path(), 120);
    EXPECT_EQ(r.status, 0) << name << "\n" << r.err;
    EXPECT_EQ(read_file(dir / name).substr(0, 8), "\x89PNG\r\n\x1a\n") << name;
    EXPECT_FALSE(std::filesystem::exists(dir / "PWNED")) << name;
    std::filesystem::remove(dir / name);
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliHostile, CaptureSizesAreParsedWithoutOverflow) {
  TempDir dir;
  for (const std::string size : {"4294967616x200", "320x4294967496", "-320x200", "+320x200", " 320x200",
                                 "320x200x", "0x200", "4097x200", "320x", "x200", "320X200", "1e3x200"}) {
    const RunResult r = run_mode13({"capture", "--size", size, "--out", dir / "frames"});
    EXPECT_EQ(r.status, 2) << size << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "--size: expected WxH, each 1..4096, got '" + size + "'")) << r.err;
  }
  EXPECT_TRUE(dir.entries().empty());
  const RunResult r = run_mode13({"capture", "--size", "0032x0024", "--out", dir / "frames"});
  EXPECT_EQ(r.status, 0) << r.err;
}

// NaN passes every range check (its comparisons are false): each number of the command line
// refuses NaN and Inf instead of drawing them as 0 or never quitting.
TEST(CliHostile, NanAndInfAreRefusedByEveryNumberOption) {
  TempDir dir;
  for (const std::string value : {"nan", "NaN", "-nan", "inf", "-inf", "infinity"}) {
    for (const std::string option : {"--yaw", "--pitch", "--roll", "--distance"}) {
      const RunResult r = run_mode13({"render", option, value, "--out", dir / "x.png"});
      EXPECT_EQ(r.status, 2) << option << " " << value << "\n" << r.err;
      EXPECT_TRUE(contains(r.err, option + ": expected a number in ")) << r.err;
      EXPECT_TRUE(contains(r.err, "got '" + value + "'")) << r.err;
    }
    for (const std::string option : {"--light", "--sun"}) {
      const RunResult r = run_mode13({"render", option, value + ",0,0", "--out", dir / "x.png"});
      EXPECT_EQ(r.status, 2) << option << " " << value << "\n" << r.err;
    }
  }
  for (const std::string value : {"nan", "inf", "0", "-1", "1e7", "soon"}) {
    // Refused before any window: with no display it would be exit 1, and it never ended.
    const RunResult r = run_mode13({"demo", "--quit-after", value}, dir.path(), 60);
    EXPECT_EQ(r.status, 2) << value << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "--quit-after: expected seconds, more than 0 and at most 1000000, got '" + value + "'"))
        << r.err;
  }
  EXPECT_TRUE(dir.entries().empty());
  const RunResult r = run_mode13({"render", "--yaw", "-1e6", "--distance", "0.5", "--indices", dir / "ok.raw"});
  EXPECT_EQ(r.status, 0) << r.err;  // the ends of the ranges are still numbers
}

// Empty values were ignored (--mesh "" drew the torus) or gave odd messages (": cannot
// make the folder"): each is a usage error naming the option.
TEST(CliHostile, EmptyPathsAreUsageErrors) {
  TempDir dir;
  const std::string spec = kPalette;
  const std::string obj = std::string(MODE13_SOURCE_DIR) + "/assets/colour_cube.obj";
  struct Case {
    std::vector<std::string> args;
    std::string option;
  };
  const Case cases[] = {
      {{"render", "--mesh", ""}, "--mesh"},
      {{"render", "--palette", ""}, "--palette"},
      {{"render", "--scene", ""}, "--scene"},
      {{"render", "--out", ""}, "--out"},
      {{"render", "--indices", ""}, "--indices"},
      {{"capture", "--out", ""}, "--out"},
      {{"capture", "--mesh", "", "--out", "frames"}, "--mesh"},
      {{"demo", ""}, "--scene"},
      {{"demo", "--palette", ""}, "--palette"},
      {{"bench", "--csv", ""}, "--csv"},
      {{"bench", "--plot", ""}, "--plot"},
      {{"bench", "--assets", ""}, "--assets"},
      {{"bench", "--scene", ""}, "--scene"},
      {{"palette", "make", "", "--out", "x.gpl"}, "SPEC"},
      {{"palette", "make", spec, "--out", ""}, "--out"},
      {{"palette", "make", spec, "--out", "x.gpl", "--preview", ""}, "--preview"},
      {{"palette", "convert", "", "x.gpl"}, "IN"},
      {{"palette", "convert", spec, ""}, "OUT"},
      {{"palette", "show", "", "--out", "x.png"}, "PAL"},
      {{"palette", "show", spec, "--out", ""}, "--out"},
      {{"palette", "check", ""}, "PAL"},
      {{"palette", "from-obj", "", "--out", "x.toml"}, "MODEL"},
      {{"palette", "from-obj", obj, "--out", ""}, "--out"},
  };
  for (const Case& c : cases) {
    const RunResult r = run_mode13(c.args, dir.path(), 60);
    EXPECT_EQ(r.status, 2) << c.args[0] << " " << c.option << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.option + ": empty path")) << c.args[0] << "\n" << r.err;
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliHostile, AnUnknownSubcommandIsNamed) {
  RunResult r = run_mode13({"rendre", "--out", "x.png"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "mode13: unknown subcommand 'rendre' (expected render, capture, demo, bench, palette or music"))
      << r.err;
  r = run_mode13({"palette", "chek", "x.gpl"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "mode13 palette: unknown subcommand 'chek' (expected make, convert, show, check or from-obj"))
      << r.err;
  r = run_mode13({"palette"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "A subcommand is required")) << r.err;  // none given: CLI11's words fit
}
