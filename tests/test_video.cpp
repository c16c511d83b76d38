// test_video.cpp — video capture (video.hpp, `capture --demo --out FILE.mp4|.webm|.mkv`):
//   - the lossless MKV of the example demo, decoded again by the ffmpeg CLI, has every frame
//     of the demo as the library draws it (pixel for pixel, scaled) and the music as Music
//     renders it (sample for sample), and as many frames as the demo;
//   - a demo's music at a rate that splits samples unevenly, to the sample;
//   - the same input gives the same bytes; MP4 and WebM start their pictures and sound
//     together;
//   - the MP4 and the WebM play in headless Chromium, a screenshot of the <video> at a known
//     time showing its frame within the codec's loss (and no other frame);
//   - bad paths, /dev/full, a full disk, a file that is no module: exit 1, nothing left;
//     misuse of VideoWriter: exceptions naming it.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>

#include "mode13/aspect.hpp"
#include "mode13/files.hpp"
#include "mode13/music.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/timeline.hpp"
#include "mode13/video.hpp"
#include "chromium.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::decode_png;
using testing::RgbImage;
using testing::read_file;
using testing::run_mode13;
using testing::TempDir;

const std::string kIntro = std::string(MODE13_SOURCE_DIR) + "/assets/demos/intro.toml";

// A program run without a shell; its standard output read as it comes, its stderr kept.
class Program {
 public:
  explicit Program(const std::vector<std::string>& args) {
    int out[2];
    if (::pipe(out) != 0) std::abort();
    err_path_ = dir_ / "stderr";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(err, 2);
      ::close(out[0]);
      std::vector<std::string> copy = args;
      std::vector<char*> argv;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    fd_ = out[0];
  }
  ~Program() { wait(); }

  // Exactly `bytes` more bytes of its output, or false at its end.
  bool read(std::string& into, size_t bytes) {
    into.resize(bytes);
    size_t got = 0;
    while (got < bytes) {
      const ssize_t n = ::read(fd_, into.data() + got, bytes - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      got += static_cast<size_t>(n);
    }
    return true;
  }
  std::string rest() {
    std::string all, piece;
    char buffer[65536];
    for (ssize_t n; (n = ::read(fd_, buffer, sizeof buffer)) != 0;)
      if (n > 0) all.append(buffer, static_cast<size_t>(n));
      else if (errno != EINTR) break;
    return all;
  }
  int wait() {
    if (pid_ > 0) {
      ::close(fd_);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      pid_ = -1;
    }
    return status_;
  }
  std::string err() const { return read_file(err_path_); }

 private:
  TempDir dir_;
  std::string err_path_;
  pid_t pid_ = -1;
  int fd_ = -1;
  int status_ = -1;
};

// A program's whole output (and its status) once it ends.
std::string output_of(const std::vector<std::string>& args, int* status = nullptr) {
  Program p(args);
  std::string out = p.rest();
  const int s = p.wait();
  if (status) *status = s;
  return out;
}

bool installed(const std::string& program) {
  return output_of({"sh", "-c", "command -v \"$0\"", program}).size() > 0;
}

// ffprobe's value of one entry (e.g. "stream=nb_read_frames") of the file's first stream of
// the kind (v or a), "" when it has none.
std::string probe(const std::string& file, const std::string& streams, const std::string& entry,
                  bool count = false) {
  std::vector<std::string> args = {"ffprobe", "-v", "error", "-select_streams", streams, "-show_entries", entry,
                                   "-of", "default=noprint_wrappers=1:nokey=1"};
  if (count) args.push_back("-count_frames");
  args.push_back(file);
  std::string out = output_of(args);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.substr(0, out.find('\n'));
}

// The demo as the library draws it, frame by frame, every frame drawn whole: the oracle that
// the capture (through DemoPlayer, which skips what it may) is held to.
class NativeDemo {
 public:
  explicit NativeDemo(const std::string& path) : demo_(load_demo(path, warnings_)), meshes_(load_demo_meshes(demo_, warnings_)) {}
  const Demo& demo() const { return demo_; }
  // Frame n's RGB scaled to width x height by aspect.hpp's rule.
  std::string rgb(int64_t n, int width, int height) {
    const DemoFrame f = demo_frame(demo_, meshes_, n);
    render_scene(f.items, f.background, *frame_, *depth_, work_, SceneSkips{});
    const std::vector<uint8_t> indices = scale_frame(*frame_, width, height);
    std::string out(indices.size() * 3, '\0');
    for (size_t i = 0; i < indices.size(); ++i) {
      const Rgb c = f.palette.colors[indices[i]];
      out[3 * i] = static_cast<char>(c.r), out[3 * i + 1] = static_cast<char>(c.g), out[3 * i + 2] = static_cast<char>(c.b);
    }
    return out;
  }

 private:
  Warnings warnings_;
  Demo demo_;
  DemoMeshes meshes_;
  std::unique_ptr<Frame> frame_ = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth_ = std::make_unique<DepthBuffer>();
  Workspace work_;
};

// The music's first `sample_frames`, as Music renders them from the start.
std::string music_bytes(const std::string& module, int64_t sample_frames) {
  Music music = Music::load(module);
  std::vector<int16_t> samples(static_cast<size_t>(sample_frames) * kMusicChannels);
  music.render(samples);
  std::string out(samples.size() * 2, '\0');
  for (size_t i = 0; i < samples.size(); ++i) {  // s16le, as ffmpeg writes it
    out[2 * i] = static_cast<char>(samples[i] & 0xff);
    out[2 * i + 1] = static_cast<char>((samples[i] >> 8) & 0xff);
  }
  return out;
}

// Decodes the MKV's pictures and checks each against the native frame; the sound against
// the module's samples (or that there is none); and the frame count against `frames`.
void expect_lossless(const std::string& mkv, NativeDemo& native, int width, int height, int fps, int64_t frames) {
  const Demo& demo = native.demo();
  EXPECT_EQ(probe(mkv, "v", "stream=nb_read_frames", true), std::to_string(frames));
  Program pictures({"ffmpeg", "-v", "error", "-i", mkv, "-map", "0:v", "-fps_mode", "passthrough", "-f", "rawvideo",
                    "-pix_fmt", "rgb24", "pipe:1"});
  std::string got;
  int64_t k = 0, differing = 0;
  for (; pictures.read(got, static_cast<size_t>(width) * height * 3); ++k) {
    if (k >= frames) continue;  // counted, not compared
    const int64_t n = k * demo.clock.rate / fps;
    if (got != native.rgb(n, width, height) && differing++ < 3) ADD_FAILURE() << "frame " << k << " (the demo's " << n << ") differs";
  }
  EXPECT_EQ(k, frames);
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(pictures.wait(), 0) << pictures.err();

  const DemoClock clock{.rate = fps};
  if (demo.music.empty()) {
    EXPECT_EQ(probe(mkv, "a", "stream=codec_name"), "");
    return;
  }
  EXPECT_EQ(probe(mkv, "a", "stream=codec_name"), "flac");
  Program sound({"ffmpeg", "-v", "error", "-i", mkv, "-map", "0:a", "-f", "s16le", "pipe:1"});
  const std::string decoded = sound.rest();
  EXPECT_EQ(sound.wait(), 0) << sound.err();
  const int64_t samples = frame_sample(clock, frames);  // the pictures' length, to the sample
  EXPECT_EQ(decoded.size(), static_cast<size_t>(samples) * kMusicChannels * 2);
  EXPECT_TRUE(decoded == music_bytes(demo.music, samples)) << "the sound is not the module's samples";
}

TEST(Video, TheLosslessMkvOfTheExampleDemoIsItsFramesAndItsMusicExactly) {
  TempDir dir;
  const testing::RunResult r =
      run_mode13({"capture", "--demo", kIntro, "--out", dir / "intro.mkv", "--size", "320x240"});
  ASSERT_EQ(r.status, 0) << r.err;
  NativeDemo native(kIntro);
  EXPECT_EQ(r.out, "wrote " + std::to_string(native.demo().frames) + " frames" +
                       (native.demo().music.empty() ? "" : " and their music") + " to " + dir / "intro.mkv\n");
  expect_lossless(dir / "intro.mkv", native, 320, 240, native.demo().clock.rate, native.demo().frames);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"intro.mkv"});
}

// A 4-channel "M.K." MOD of one pattern at speed 3 and 125 BPM (16.7 rows a second, so
// 3.84 s): a looped square wave, a note every four rows on a channel in turn.
std::string beeps_mod() {
  std::string m(20 + 31 * 30 + 2 + 128 + 4, '\0');
  std::memcpy(m.data(), "video test", 10);
  char* s = m.data() + 20;  // sample 1: 32 words, looped whole, at full volume
  std::memcpy(s, "square", 6);
  s[23] = 16, s[25] = 64, s[29] = 16;
  char* song = m.data() + 20 + 31 * 30;
  song[0] = 1;
  std::memcpy(song + 2 + 128, "M.K.", 4);
  std::string pattern(64 * 4 * 4, '\0');
  pattern[2] = 0x0f, pattern[3] = 3;  // row 0, channel 0: F03, speed 3
  const int periods[4] = {428, 339, 285, 214};
  for (int row = 0; row < 64; row += 4) {
    const int channel = row / 4 % 4;
    char* e = pattern.data() + (row * 4 + channel) * 4;
    e[0] = static_cast<char>(periods[channel] >> 8);
    e[1] = static_cast<char>(periods[channel] & 0xff);
    e[2] = static_cast<char>(e[2] | 1 << 4);
  }
  m += pattern;
  for (int i = 0; i < 32; ++i) m.push_back(static_cast<char>(i < 16 ? 0x50 : 0xb0));
  return m;
}

// A demo of a spinning cube, `seconds` long at 70 frames a second, with `extra` keys.
std::string cube_demo(int seconds, const std::string& extra) {
  return extra + "rate = 70\nrows_per_second = 8\n[[part]]\nname = \"cube\"\nlength = " + std::to_string(8 * seconds) +
         "\n[part.scene]\n[[part.scene.object]]\nname = \"cube\"\nshape = \"cube\"\nposition = [0, 0, -4]\n"
         "spin = [2, 1, 0]\n";
}

TEST(Video, TheMusicAtARateThatSplitsSamplesUnevenlyIsExactToTheSample) {
  TempDir dir;
  dir.write("beeps.mod", beeps_mod());
  const std::string demo = dir.write("demo.toml", cube_demo(3, "music = \"beeps.mod\"\n"));
  // 48000 / 9 is no whole number: frames carry 5333 or 5334 sample frames.
  const testing::RunResult r =
      run_mode13({"capture", "--demo", demo, "--out", dir / "cube.mkv", "--size", "320x200", "--fps", "9"});
  ASSERT_EQ(r.status, 0) << r.err;
  NativeDemo native(demo);
  ASSERT_EQ(native.demo().frames, 210);
  expect_lossless(dir / "cube.mkv", native, 320, 200, 9, 27);  // ceil(210 * 9 / 70)
  // The music (3.84 s) is longer than the demo (3 s): cut at the last frame's end.
  EXPECT_EQ(probe(dir / "cube.mkv", "a", "stream=sample_rate"), "48000");
}

// The shift, in sample frames within +-`range`, that best lines the decoded sound's left
// channel up with the module's (s16le both), by correlation over a window from 0.25 s. The
// range stays under the period of the module's lowest note (185 sample frames), whose
// repeats would correlate as well.
int best_lag(const std::string& decoded, const std::string& module, int range) {
  const auto left = [](const std::string& s16, int64_t i) -> double {
    const size_t at = static_cast<size_t>(i) * kMusicChannels * 2;
    return at + 1 < s16.size() ? static_cast<int16_t>(static_cast<uint8_t>(s16[at]) | s16[at + 1] << 8) : 0;
  };
  const int64_t start = kMusicRate / 4, length = kMusicRate / 4;
  double best = -1e300;
  int lag_of_best = 0;
  for (int lag = -range; lag <= range; ++lag) {
    double sum = 0;
    for (int64_t i = start; i < start + length; ++i) sum += left(module, i) * left(decoded, i + lag);
    if (sum > best) best = sum, lag_of_best = lag;
  }
  return lag_of_best;
}

TEST(Video, TheSameInputGivesTheSameBytesAndPicturesStartWithTheirSound) {
  TempDir dir;
  dir.write("beeps.mod", beeps_mod());
  const std::string demo = dir.write("demo.toml", cube_demo(1, "music = \"beeps.mod\"\n"));
  for (const char* format : {"mkv", "mp4", "webm"}) {
    std::string first;
    for (int run = 0; run < 2; ++run) {
      const std::string out = dir / ("cube." + std::string(format));
      const testing::RunResult r = run_mode13({"capture", "--demo", demo, "--out", out, "--size", "320x240"});
      ASSERT_EQ(r.status, 0) << r.err;
      const std::string bytes = read_file(out);
      if (run == 0) first = bytes;
      EXPECT_TRUE(bytes == first) << format << ": a second run wrote other bytes";
      EXPECT_EQ(bytes.find("Lavf5"), std::string::npos) << format << ": the file names libavformat's version";
    }
    // Frame 0 at 0 s; the sound's first sample too (Opus's pre-skip lies before it: -6.5 ms).
    const std::string file = dir / ("cube." + std::string(format));
    EXPECT_EQ(probe(file, "v", "stream=start_time"), "0.000000") << format;
    const double sound_start = std::stod(probe(file, "a", "stream=start_time"));
    EXPECT_LE(sound_start, 0.0) << format;
    EXPECT_GE(sound_start, std::string(format) == "webm" ? -0.007 : 0.0) << format;
    EXPECT_EQ(probe(file, "v", "stream=nb_read_frames", true), "70") << format;
    // The lossy sound, decoded, lies where the module's samples do (within a sample).
    const std::string decoded = output_of({"ffmpeg", "-v", "error", "-i", file, "-map", "0:a", "-f", "s16le", "pipe:1"});
    EXPECT_LE(std::abs(best_lag(decoded, music_bytes(dir / "beeps.mod", kMusicRate), 50)), 1) << format;
  }
}

// ---- Chromium --------------------------------------------------------------------------------


double mean_absolute_error(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || a.empty()) return 1e9;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i)
    sum += std::abs(static_cast<int>(static_cast<uint8_t>(a[i])) - static_cast<int>(static_cast<uint8_t>(b[i])));
  return sum / static_cast<double>(a.size());
}

// The page seeks its video to ?t= and, once the seek is done and two frames have been drawn
// since, sets window.shown to its query: what the test waits for before its screenshot.
constexpr const char* kPage = R"(<!doctype html>
<html><head><style>html, body { margin: 0; background: #000; overflow: hidden } video { display: block }</style></head>
<body><video id="v" muted preload="auto"></video><script>
const v = document.getElementById('v'), query = new URLSearchParams(location.search);
v.addEventListener('loadedmetadata', () => { v.currentTime = parseFloat(query.get('t')); });
v.addEventListener('seeked', () => requestAnimationFrame(() => requestAnimationFrame(() => { window.shown = location.search; })));
v.src = query.get('src');
</script></body></html>
)";

// The page's screenshot with `video` at `seconds`.
RgbImage screenshot(testing::Chromium& browser, const TempDir& dir, const std::string& video, double seconds) {
  char query[256];
  std::snprintf(query, sizeof query, "?src=%s&t=%.6f", video.c_str(), seconds);
  browser.open("file://" + dir / "page.html" + query);
  EXPECT_TRUE(browser.wait_until("window.shown === '" + std::string(query) + "'"))
      << video << " never showed " << seconds << " s: " << browser.evaluate("document.getElementById('v').error");
  return decode_png(browser.screenshot());
}

TEST(VideoInChromium, TheMp4AndTheWebmShowTheirFrameAtAKnownTime) {
  if (!testing::chromium_installed()) GTEST_SKIP() << "no /usr/bin/chromium (tools/web installs it)";
  TempDir dir;
  dir.write("page.html", kPage);
  NativeDemo native(kIntro);
  const int rate = native.demo().clock.rate;
  constexpr int kWidth = 320, kHeight = 240;
  testing::Chromium browser(dir / "profile", kWidth, kHeight);
  // Frames of the pair and of the camera's pull-back, where things move.
  const int64_t frames[] = {520, 1000};
  for (const char* format : {"mp4", "webm"}) {
    const std::string file = std::string("intro.") + format;
    const testing::RunResult r = run_mode13({"capture", "--demo", kIntro, "--out", dir / file, "--size", "320x240"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const int64_t f : frames) {
      const RgbImage shot = screenshot(browser, dir, file, (static_cast<double>(f) + 0.5) / rate);
      ASSERT_EQ(shot.width, kWidth) << format;
      ASSERT_EQ(shot.height, kHeight) << format;
      // The frame shown is the nearest of the nine around it, by mean absolute error (so one
      // early or late fails), and within the codec's loss of it (a black or blank shot fails).
      std::string errors;
      double error = 0, nearest = 1e9;
      int64_t nearest_frame = -1;
      for (int64_t other = f - 4; other <= f + 4; ++other) {
        const double e = mean_absolute_error(shot.rgb, native.rgb(other, kWidth, kHeight));
        if (other == f) error = e;
        if (e < nearest) nearest = e, nearest_frame = other;
        errors += " " + std::to_string(other) + ": " + std::to_string(e);
      }
      EXPECT_EQ(nearest_frame, f) << format << ", mean absolute errors against the frames" << errors;
      constexpr double kCodecLoss = 2.0;  // of 255, at CRF 18 (H.264) and 24 (VP9)
      EXPECT_LT(error, kCodecLoss) << format << " frame " << f;
      EXPECT_GT(mean_absolute_error(shot.rgb, std::string(shot.rgb.size(), '\0')), kCodecLoss) << "a black shot";
      std::printf("%s at frame %lld: mean absolute error %.3f\n", format, static_cast<long long>(f), error);
    }
  }
}

// ---- Failures ----------------------------------------------------------------------------------

TEST(VideoFailures, PathsThatCannotBeWrittenExitOneAndLeaveNothing) {
  TempDir dir;
  const std::string demo = dir.write("demo.toml", cube_demo(1, ""));
  std::filesystem::create_directory(dir / "folder.mkv");
  std::filesystem::create_symlink("/dev/full", dir / "full.mkv");  // a device: written through, and full
  const std::set<std::string> before = dir.entries();
  for (const std::string& out : {dir / "missing/demo.mkv", dir / "folder.mkv", dir / "full.mkv"}) {
    const testing::RunResult r = run_mode13({"capture", "--demo", demo, "--out", out, "--size", "320x240"});
    EXPECT_EQ(r.status, 1) << out << ": " << r.err;
    EXPECT_NE(r.err.find(out + ": cannot write: "), std::string::npos) << r.err;
    EXPECT_EQ(dir.entries(), before) << out;
    EXPECT_TRUE(std::filesystem::is_empty(dir / "folder.mkv"));
  }
  const testing::RunResult full = run_mode13({"capture", "--demo", demo, "--out", dir / "full.mkv", "--size", "320x240"});
  EXPECT_NE(full.err.find(std::strerror(ENOSPC)), std::string::npos) << full.err;
}

// A real full disk: a 256 KiB tmpfs in a mount namespace of the test's own (unshare), which
// no one else sees and which goes with it. Skipped where user namespaces are not allowed.
TEST(VideoFailures, AFullDiskExitsOneAndLeavesNothing) {
  if (!installed("unshare")) GTEST_SKIP() << "no unshare (util-linux)";
  TempDir dir;
  const std::string demo = dir.write("demo.toml", cube_demo(2, ""));
  std::filesystem::create_directory(dir / "disk");
  const std::string script =
      "mount -t tmpfs -o size=256k tmpfs \"$1\" || exit 77\n"
      "\"$2\" capture --demo \"$3\" --out \"$1/demo.mkv\" --size 1280x960 2>&1\n"
      "echo \"status $?\"; ls -A \"$1\"";
  int status = 0;
  const std::string out =
      output_of({"unshare", "--map-root-user", "--mount", "sh", "-c", script, "sh", dir / "disk", MODE13_EXE, demo}, &status);
  if (status == 77 || out.find("status") == std::string::npos) GTEST_SKIP() << "no tmpfs in a namespace here: " << out;
  EXPECT_NE(out.find(dir / "disk/demo.mkv: cannot write: " + std::strerror(ENOSPC)), std::string::npos) << out;
  EXPECT_TRUE(out.ends_with("status 1\n")) << out;  // and ls found nothing after it
}

TEST(VideoFailures, MusicThatIsNoModuleExitsOneBeforeAnyOutput) {
  TempDir dir;
  dir.write("notes.mod", "these are not notes\n");
  const std::string bad = dir.write("bad.toml", cube_demo(1, "music = \"notes.mod\"\n"));
  const std::string missing = dir.write("missing.toml", cube_demo(1, "music = \"gone.mod\"\n"));
  for (const auto& [demo, message] : {std::pair{bad, dir / "notes.mod: not a module libopenmpt can play"},
                                      std::pair{missing, dir / "gone.mod: cannot read: "}}) {
    const std::set<std::string> before = dir.entries();
    const testing::RunResult r = run_mode13({"capture", "--demo", demo, "--out", dir / "demo.mp4", "--size", "320x240"});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(demo + ":"), std::string::npos) << r.err;  // the demo file's line, as the window says
    EXPECT_NE(r.err.find(": music: "), std::string::npos) << r.err;
    EXPECT_EQ(dir.entries(), before);
  }
}

TEST(VideoFailures, SizesAndOptionsAVideoCannotTakeAreUsageErrors) {
  TempDir dir;
  const std::string demo = dir.write("demo.toml", cube_demo(1, ""));
  const auto capture = [&](std::vector<std::string> more) {
    std::vector<std::string> args = {"capture", "--demo", demo, "--out", dir / "demo.webm"};
    args.insert(args.end(), more.begin(), more.end());
    return run_mode13(args);
  };
  for (const std::string size : {"1000x750", "640x360", "320x250", "4000x3000"}) {
    const testing::RunResult r = capture({"--size", size});
    EXPECT_EQ(r.status, 2) << size;
    EXPECT_NE(r.err.find("--size " + size + " is no video size: 4:3 is 320k x 240k (320x240, 640x480"),
              std::string::npos) << r.err;
  }
  const testing::RunResult mixed = capture({"--size", "1280x960", "--aspect", "square"});
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.err.find("1280x960 is 4:3, not the --aspect given"), std::string::npos) << mixed.err;
  const testing::RunResult spin = run_mode13({"capture", "--shape", "cube", "--out", dir / "spin.mp4"});
  EXPECT_EQ(spin.status, 2);
  EXPECT_NE(spin.err.find("a video is made of a demo file (--demo DEMO.toml)"), std::string::npos) << spin.err;
  EXPECT_EQ(dir.entries(), std::set<std::string>{"demo.toml"});
}

// The progress line is for a person at a terminal: `script` gives the run one.
TEST(VideoProgress, AProgressLineOnATerminalOnly) {
  if (!installed("script")) GTEST_SKIP() << "no script (util-linux)";
  TempDir dir;
  const std::string demo = dir.write("demo.toml", cube_demo(1, ""));
  const std::string command = std::string(MODE13_EXE) + " capture --demo " + demo + " --out " + (dir / "cube.mkv") +
                              " --size 320x200";
  const std::string typescript = output_of({"script", "-qec", command, "/dev/null"});
  EXPECT_NE(typescript.find("\rmode13 capture: " + dir / "cube.mkv: frame 70 of 70 (100%)"), std::string::npos) << typescript;
  EXPECT_EQ(typescript.find("frame 71"), std::string::npos);
  const testing::RunResult piped = run_mode13({"capture", "--demo", demo, "--out", dir / "cube.mkv", "--size", "320x200"});
  EXPECT_EQ(piped.err, "");
}

// ---- The library -------------------------------------------------------------------------------

TEST(VideoWriter, MisuseIsAnExceptionNamingIt) {
  TempDir dir;
  const auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(nothing thrown)";
  };
  EXPECT_EQ(message([&] { VideoWriter(dir / "demo.avi", {}); }),
            "VideoWriter: " + dir / "demo.avi: not a video file name (expected .mp4, .webm or .mkv)");
  EXPECT_NE(message([&] { VideoWriter(dir / "demo.mkv", {.width = 640, .height = 360}); }).find("640x360 is no video size"),
            std::string::npos);
  EXPECT_EQ(message([&] { VideoWriter(dir / "demo.mkv", {.width = 320, .height = 200, .rate = 0}); }),
            "VideoWriter: rate 0 is outside 1..1000 frames a second");
  EXPECT_EQ(message([&] { VideoWriter(dir / "missing/demo.mkv", {.width = 320, .height = 200}); }),
            dir / "missing/demo.mkv: cannot write: " + std::strerror(ENOENT));
  EXPECT_EQ(dir.entries(), std::set<std::string>{});

  Frame frame;
  const Palette palette = default_palette();
  {
    VideoWriter silent(dir / "silent.mkv", {.width = 320, .height = 200});
    const std::vector<int16_t> some(100);
    EXPECT_EQ(message([&] { silent.add_frame(frame, palette, some); }),
              "VideoWriter::add_frame: frame 0 of " + dir / "silent.mkv carries 0 samples (a video without sound), not 100");
    EXPECT_EQ(message([&] { silent.finish(); }), "VideoWriter::finish: no frames for " + dir / "silent.mkv");
  }
  EXPECT_EQ(dir.entries(), std::set<std::string>{});  // never finished: nothing left
  VideoWriter writer(dir / "sound.mkv", {.width = 320, .height = 200, .rate = 70, .sound = true});
  // 48000 / 70 = 685.7: frames carry 686 or 685 sample frames, and 70 frames one second.
  EXPECT_EQ(writer.samples_for(0), 2u * 686);
  size_t total = 0;
  for (int64_t f = 0; f < 70; ++f) total += writer.samples_for(f);
  EXPECT_EQ(total, 2u * kMusicRate);
  EXPECT_EQ(message([&] { writer.add_frame(frame, palette, std::vector<int16_t>(1370)); }),
            "VideoWriter::add_frame: frame 0 of " + dir / "sound.mkv carries 1372 samples (686 stereo sample frames), "
            "not 1370");
  writer.add_frame(frame, palette, std::vector<int16_t>(writer.samples_for(0)));
  EXPECT_EQ(dir.entries().size(), 1u);  // the temporary, not yet the file
  EXPECT_FALSE(std::filesystem::exists(dir / "sound.mkv"));
  writer.finish();
  EXPECT_EQ(dir.entries(), std::set<std::string>{"sound.mkv"});
  EXPECT_EQ(message([&] { writer.add_frame(frame, palette, {}); }),
            "VideoWriter::add_frame: " + dir / "sound.mkv is already finished");
  EXPECT_EQ(message([&] { writer.finish(); }), "VideoWriter::finish: " + dir / "sound.mkv is already finished");
  EXPECT_EQ(probe(dir / "sound.mkv", "a", "stream=codec_name"), "flac");
}

}  // namespace
}  // namespace mode13
