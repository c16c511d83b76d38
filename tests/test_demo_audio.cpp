// A demo file's music in the window (`mode13 demo DEMO.toml` under Xvfb): the sound goes out
// through SDL's disk driver (SDL_AUDIODRIVER=disk writes the device's raw samples to
// SDL_DISKAUDIOFILE at a device's pace), and is held to what Music renders, sample for sample;
// the frames shown (--log-frames) follow that sound, not the window's clock; without a device
// the demo plays silent and says so once.
//
// The file holds what the device was handed: 16-bit stereo at 48 kHz, native byte order (the
// format AudioOut asks for; the disk driver takes it as it is), and silence while the device
// is paused — it starts paused, so the music follows a few buffers of silence.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <thread>

#include "mode13/music.hpp"
#include "mode13/timeline.hpp"
#include "support.hpp"
#include "xvfb.hpp"

namespace mode13::testing {
namespace {

using namespace std::chrono_literals;

const std::string kModule = std::string(MODE13_SOURCE_DIR) + "/assets/music/intro.mod";

// A demo of 20 s at 70 frames a second, one sphere crossing the screen, with the module.
std::string write_demo(const TempDir& dir) {
  return dir.write("music.toml", "rows_per_second = 8\nmusic = \"" + kModule + R"("
[[part]]
name = "only"
length = 160
[part.scene]
light = { point = [1, 2, 0] }
[[part.scene.object]]
name = "ball"
shape = "sphere"
position = [0, 0, -3]
ramp = 9
[[track]]
name = "ball:x"
keys = [[0, -1, "smooth"], [160, 1]]
)");
}

Demo parsed_demo(const std::string& path) {
  Warnings warnings;
  return load_demo(path, warnings);
}

struct DemoRun {
  int status = -1;
  std::string log;                             // stdout and stderr
  std::vector<std::pair<int64_t, int64_t>> frames;  // --log-frames: (frame, sample)
};

// Runs `mode13 demo DEMO ARGS... --log-frames FILE` on an Xvfb of its own with `env`, typing
// `keys` (xdotool key names) once it plays.
DemoRun run_demo(const TempDir& dir, const std::string& demo, const std::vector<std::string>& args,
             const std::vector<std::pair<std::string, std::string>>& env, const std::vector<std::string>& keys = {}) {
  DemoRun run;
  Xvfb x(dir / "xvfb.log");
  EXPECT_FALSE(x.display.empty()) << "no Xvfb display could start: " << read_file(dir / "xvfb.log");
  if (x.display.empty()) return run;
  std::vector<std::string> command = {MODE13_EXE, "demo", demo, "--log-frames", dir / "frames.log"};
  command.insert(command.end(), args.begin(), args.end());
  const pid_t player = spawn(command, x.display, dir / "demo.log", env);
  if (!keys.empty()) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (read_file(dir / "demo.log").find("playing") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline && wait_for(player, 50ms) == -1) {
    }
    std::vector<std::string> type = {"xdotool", "search", "--name", "^mode13", "key", "--window", "%1"};
    type.insert(type.end(), keys.begin(), keys.end());
    EXPECT_EQ(wait_for(spawn(type, x.display, dir / "xdotool.log"), 20000ms), 0) << read_file(dir / "xdotool.log");
  }
  run.status = wait_for(player, 60000ms);
  if (run.status == -1) kill(player, SIGKILL), waitpid(player, nullptr, 0);
  run.log = read_file(dir / "demo.log");
  std::istringstream lines(read_file(dir / "frames.log"));
  int64_t frame = 0, sample = 0;
  while (lines >> frame >> sample) run.frames.emplace_back(frame, sample);
  return run;
}

// The raw file's sample frames as int16 pairs, interleaved.
std::vector<int16_t> raw_samples(const std::string& path) {
  const std::string bytes = read_file(path);
  EXPECT_EQ(bytes.size() % (kMusicChannels * sizeof(int16_t)), 0u) << "not whole 16-bit stereo frames";
  std::vector<int16_t> out(bytes.size() / sizeof(int16_t));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(int16_t));
  return out;
}

// Where in `written` the music starts: the sample frame after the leading silence, less the
// music's own leading silence (`music` from the position played). -1 when all is silent.
int64_t music_start(const std::vector<int16_t>& written, const std::vector<int16_t>& music) {
  const auto first_sound = [](const std::vector<int16_t>& s) {
    const auto at = std::find_if(s.begin(), s.end(), [](int16_t v) { return v != 0; });
    return at == s.end() ? int64_t{-1} : static_cast<int64_t>(at - s.begin()) / kMusicChannels;
  };
  const int64_t heard = first_sound(written), own = first_sound(music);
  return heard < 0 || own < 0 ? -1 : heard - own;
}

// The device's buffer, as the demo's first line says it ("buffers of N sample frames").
int64_t buffer_frames(const std::string& log) {
  const size_t at = log.find("buffers of ");
  EXPECT_NE(at, std::string::npos) << log;
  return at == std::string::npos ? 0 : std::stoll(log.substr(at + 11));
}

// What the device wrote after its leading silence is the music from sample frame `from`,
// exactly, for every frame written. The music is rendered a device buffer at a time, as the
// device asked for it: libopenmpt's last bit differs now and then with the size of the
// reads (intro.mod in one read against reads of 512 frames: 12 values of 4 s). Returns the
// music's frames written.
int64_t expect_music_written(const std::string& raw, int64_t from, int64_t buffer) {
  const std::vector<int16_t> written = raw_samples(raw);
  Music music = Music::load(kModule);
  music.seek(from);
  std::vector<int16_t> want(written.size());
  const size_t step = static_cast<size_t>(std::max<int64_t>(buffer, 1)) * kMusicChannels;
  for (size_t i = 0; i < want.size(); i += step)
    music.render({want.data() + i, std::min(step, want.size() - i)});
  const int64_t start = music_start(written, want);
  EXPECT_GE(start, 0) << "the device wrote only silence";
  if (start < 0) return 0;
  const int64_t frames = static_cast<int64_t>(written.size()) / kMusicChannels - start;
  EXPECT_GE(frames, 4096) << "too little of the music written to compare";
  int64_t differ = 0, first = -1;
  for (int64_t i = 0; i < frames * kMusicChannels; ++i)
    if (written[static_cast<size_t>(start * kMusicChannels + i)] != want[static_cast<size_t>(i)] && differ++ == 0)
      first = i / kMusicChannels;
  EXPECT_EQ(differ, 0) << "of " << frames << " sample frames after " << start << " of silence; first at " << first;
  return frames;
}

std::vector<std::pair<std::string, std::string>> disk_driver(const TempDir& dir, const std::string& delay_ms = "") {
  std::vector<std::pair<std::string, std::string>> env = {{"SDL_AUDIODRIVER", "disk"},
                                                          {"SDL_DISKAUDIOFILE", dir / "sound.raw"}};
  if (!delay_ms.empty()) env.emplace_back("SDL_DISKAUDIODELAY", delay_ms);
  return env;
}

bool have_x() { return on_path("Xvfb"); }

TEST(DemoAudio, PlaysTheMusicThroughTheDiskDriverSampleForSample) {
  if (!have_x()) GTEST_SKIP() << "needs Xvfb (tools/setup installs it)";
  TempDir dir;
  const DemoRun run = run_demo(dir, write_demo(dir), {"--quit-after", "3"}, disk_driver(dir));
  EXPECT_EQ(run.status, 0) << run.log;
  EXPECT_NE(run.log.find("with its music through SDL's disk driver (buffers of "), std::string::npos) << run.log;
  expect_music_written(dir / "sound.raw", 0, buffer_frames(run.log));
}

// Started at frame 700 (10 s in), the music starts there too: the device is handed the
// module from frame_sample(700), as Music seeks there. Started paused, nothing but silence
// is written until Space.
TEST(DemoAudio, StartsTheMusicAtTheFrameShownAndHoldsItWhilePaused) {
  if (!have_x()) GTEST_SKIP() << "needs Xvfb (tools/setup installs it)";
  TempDir dir;
  const std::string demo = write_demo(dir);
  const Demo parsed = parsed_demo(demo);
  const DemoRun run = run_demo(dir, demo, {"--frame", "700", "--quit-after", "3"}, disk_driver(dir));
  EXPECT_EQ(run.status, 0) << run.log;
  ASSERT_FALSE(run.frames.empty());
  EXPECT_EQ(run.frames.front().first, 700);
  expect_music_written(dir / "sound.raw", frame_sample(parsed.clock, 700), buffer_frames(run.log));

  if (!on_path("xdotool")) GTEST_SKIP() << "the paused case needs xdotool";
  TempDir paused;
  const DemoRun held = run_demo(paused, demo, {"--frame", "700", "--paused", "--quit-after", "3"}, disk_driver(paused));
  EXPECT_EQ(held.status, 0) << held.log;
  const std::vector<int16_t> silent = raw_samples(paused / "sound.raw");
  EXPECT_GT(silent.size(), 0u);
  EXPECT_TRUE(std::all_of(silent.begin(), silent.end(), [](int16_t v) { return v == 0; }));

  TempDir resumed;  // Space: the music from frame 700
  const DemoRun played = run_demo(resumed, demo, {"--frame", "700", "--paused", "--quit-after", "4"},
                              disk_driver(resumed), {"space"});
  EXPECT_EQ(played.status, 0) << played.log;
  expect_music_written(resumed / "sound.raw", frame_sample(parsed.clock, 700), buffer_frames(played.log));
}

// The device at a third of real time (the disk driver sleeping 32 ms a 512-frame buffer of
// 10.7 ms) and the loop stalled 0.25 s after each frame shown (--stall): every frame shown
// is the one for the sound's clock when it was shown, frames are skipped rather than
// slowed, and the pictures never run ahead of the sound actually written — as they would
// on the window's clock, three times faster.
TEST(DemoAudio, TheFrameShownFollowsTheSoundAndSkipsWhenTheLoopStalls) {
  if (!have_x()) GTEST_SKIP() << "needs Xvfb (tools/setup installs it)";
  TempDir dir;
  const std::string demo = write_demo(dir);
  const Demo parsed = parsed_demo(demo);
  const DemoRun run = run_demo(dir, demo, {"--stall", "0.25", "--quit-after", "4"}, disk_driver(dir, "32"));
  EXPECT_EQ(run.status, 0) << run.log;
  ASSERT_GE(run.frames.size(), 4u) << run.log;
  int64_t jumps = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const auto [frame, sample] = run.frames[i];
    ASSERT_GE(sample, 0) << "frame " << frame << " was not shown on the sound's clock";
    EXPECT_EQ(frame, music_frame(parsed.clock, sample)) << "line " << i + 1;
    if (i > 0) {
      EXPECT_GT(frame, run.frames[i - 1].first) << "line " << i + 1;
      jumps += frame - run.frames[i - 1].first > 1;
    }
  }
  EXPECT_GE(jumps, static_cast<int64_t>(run.frames.size() - 1) / 2) << "frames were shown one by one, not skipped";
  const int64_t written = expect_music_written(dir / "sound.raw", 0, buffer_frames(run.log));
  EXPECT_LE(run.frames.back().second, written) << "a frame was shown for sound not yet written";
}

TEST(DemoAudio, WithoutASoundDeviceItPlaysSilentAndSaysSoOnce) {
  if (!have_x()) GTEST_SKIP() << "needs Xvfb (tools/setup installs it)";
  // No such driver; and ALSA with no such device, whose library would print its own lines.
  for (const auto& env : {std::vector<std::pair<std::string, std::string>>{{"SDL_AUDIODRIVER", "mode13-no-driver"}},
                          {{"SDL_AUDIODRIVER", "alsa"}, {"AUDIODEV", "mode13-no-device"}}}) {
    TempDir dir;
    const DemoRun run = run_demo(dir, write_demo(dir), {"--quit-after", "2"}, env);
    EXPECT_EQ(run.status, 0) << run.log;
    size_t said = 0;
    for (size_t at = run.log.find("no sound"); at != std::string::npos; at = run.log.find("no sound", at + 1)) ++said;
    EXPECT_EQ(said, 1u) << run.log;
    EXPECT_EQ(run.log.find("ALSA lib"), std::string::npos) << run.log;
    EXPECT_NE(run.log.find("silent"), std::string::npos) << run.log;
    ASSERT_FALSE(run.frames.empty()) << run.log;
    for (const auto& [frame, sample] : run.frames) EXPECT_EQ(sample, -1) << "frame " << frame;  // the window's clock
  }
}

TEST(DemoAudio, ABadModuleIsBadInputNamingTheDemoFileAndTheModule) {
  TempDir dir;
  dir.write("noise.mod", "not a module at all");
  const std::string demo = dir.write("bad.toml", "music = \"noise.mod\"\n[[part]]\nname = \"a\"\nlength = 8\n"
                                                 "[[part.scene.object]]\nname = \"b\"\nshape = \"cube\"\n");
  const RunResult result = run_mode13({"demo", demo, "--quit-after", "1"});
  EXPECT_EQ(result.status, 1) << result.err;
  EXPECT_NE(result.err.find("bad.toml:1: music:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("noise.mod"), std::string::npos) << result.err;
}

TEST(DemoAudio, TheDemoFileOptionsNeedADemoFile) {
  for (const char* option : {"--mute", "--stall"}) {
    std::vector<std::string> args = {"demo", "--shape", "cube", option};
    if (std::string(option) == "--stall") args.push_back("0.1");
    EXPECT_EQ(run_mode13(args).status, 2) << option;
  }
  EXPECT_EQ(run_mode13({"demo", "--shape", "cube", "--log-frames", "x.log"}).status, 2);
  EXPECT_EQ(run_mode13({"demo", "--stall", "nan"}).status, 2);
}

}  // namespace
}  // namespace mode13::testing
