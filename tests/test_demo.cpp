// `mode13 demo` in a real X server: the test starts Xvfb on a free display, runs the demo on
// it with --quit-after, takes a screenshot of the whole screen with xwd, and stops Xvfb by
// its own PID. Without a display the demo says so and points to `mode13 capture`.
#include <gtest/gtest.h>
#include <png.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fcntl.h>
#include <thread>

#include "support.hpp"
#include "xvfb.hpp"
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13::testing {
namespace {

using namespace std::chrono_literals;

struct Screenshot {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;
  Rgb at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

uint32_t big_endian(const std::string& s, size_t at) {
  return (uint32_t{static_cast<uint8_t>(s[at])} << 24) | (uint32_t{static_cast<uint8_t>(s[at + 1])} << 16) |
         (uint32_t{static_cast<uint8_t>(s[at + 2])} << 8) | uint32_t{static_cast<uint8_t>(s[at + 3])};
}

// X Window Dump, as xwd writes a TrueColor screen: a header of big-endian CARD32s, the
// window name, the colour map, then ZPixmap rows of bytes_per_line bytes, bits_per_pixel
// apart (Xvfb's 24-bit screen: 3 bytes a pixel, rows padded to 4 bytes a pixel).
Screenshot read_xwd(const std::string& bytes) {
  Screenshot shot;
  if (bytes.size() < 100) return shot;
  const auto field = [&](int i) { return big_endian(bytes, 4 * static_cast<size_t>(i)); };
  const uint32_t header_size = field(0), format = field(2), width = field(4), height = field(5),
                 byte_order = field(7), bits_per_pixel = field(11), bytes_per_line = field(12),
                 red_mask = field(14), green_mask = field(15), blue_mask = field(16),
                 ncolors = field(19);
  if (format != 2 || width == 0 || red_mask == 0 || green_mask == 0 || blue_mask == 0) return shot;
  const uint32_t stride = bits_per_pixel / 8;
  if (stride < 3 || stride > 4) return shot;
  const size_t data = header_size + 12 * static_cast<size_t>(ncolors);
  if (bytes.size() < data + static_cast<size_t>(bytes_per_line) * height) return shot;
  const auto channel = [](uint32_t v, uint32_t mask) {
    return static_cast<uint8_t>((v & mask) >> __builtin_ctz(mask));
  };
  shot.width = static_cast<int>(width);
  shot.height = static_cast<int>(height);
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const size_t at = data + y * static_cast<size_t>(bytes_per_line) + stride * x;
      uint32_t v = 0;
      for (uint32_t b = 0; b < stride; ++b) {
        const uint32_t byte = static_cast<uint8_t>(bytes[at + b]);
        v |= byte_order == 0 ? byte << (8 * b) : byte << (8 * (stride - 1 - b));  // 0: LSBFirst
      }
      shot.pixels.push_back({channel(v, red_mask), channel(v, green_mask), channel(v, blue_mask)});
    }
  return shot;
}

TEST(Demo, WithoutADisplayItSaysSoAndPointsToCapture) {
  TempDir dir;
  const pid_t pid = spawn({MODE13_EXE, "demo", "--quit-after", "1"}, "", dir / "log");
  const int status = wait_for(pid, 30000ms);
  const std::string log = read_file(dir / "log");
  EXPECT_EQ(status, 1) << log;
  EXPECT_NE(log.find("no display"), std::string::npos) << log;
  EXPECT_NE(log.find("mode13 capture"), std::string::npos) << log;
}

// Frame `frame` of a capture into `folder` (frame-NNNN.png) as RGB bytes, or none.
std::vector<uint8_t> captured_frame(const std::string& folder, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "/frame-%04d.png", frame);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, (folder + name).c_str())) return {};
  image.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) return {};
  return rgb;
}

// What a screenshot of the demo holds against `mode13 capture`'s frame at 640x480.
struct ScreenCheck {
  long differ = 0;   // window pixels below the overlay's text that are not capture's
  long object = 0;   // of those, pixels of one of `ramps`
  long outside = 0;  // non-black pixels outside the window
  long text = 0;     // pixels of the overlay's ink above kBelowText
  std::string first_difference;
};

// Runs `mode13 demo --paused --quit-after 4 ARGS...` on an Xvfb of its own, types `keys`
// into it (xdotool key names), screenshots it, and compares the window with `mode13 capture
// --size 640x480 CAPTURE...` (the same scene). Paused, the demo shows spin frame 0, which
// capture draws too, or `frame` (the demo given --frame, capture drawing frames 0..frame).
// With keys, the bottom text lines (the keys' messages) are not compared.
ScreenCheck check_demo_screen(const std::vector<std::string>& demo_args,
                              const std::vector<std::string>& capture_args, const std::vector<int>& ramps,
                              const std::vector<std::string>& keys = {}, int frame = 0) {
  ScreenCheck check;
  TempDir dir;
  Xvfb x(dir / "xvfb.log");
  EXPECT_FALSE(x.display.empty()) << "no Xvfb display could start: " << read_file(dir / "xvfb.log");
  if (x.display.empty()) return check;

  std::vector<std::string> args = {MODE13_EXE, "demo", "--paused", "--quit-after", "4"};
  args.insert(args.end(), demo_args.begin(), demo_args.end());
  const pid_t demo = spawn(args, x.display, dir / "demo.log");
  // The demo prints one line once its first frame is on the screen.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (read_file(dir / "demo.log").find("showing") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline && wait_for(demo, 50ms) == -1) {
  }
  if (!keys.empty()) {
    std::vector<std::string> type = {"xdotool", "search", "--name", "^mode13$", "key", "--window", "%1"};
    type.insert(type.end(), keys.begin(), keys.end());
    EXPECT_EQ(wait_for(spawn(type, x.display, dir / "xdotool.log"), 20000ms), 0) << read_file(dir / "xdotool.log");
  }
  std::this_thread::sleep_for(500ms);
  const pid_t xwd = spawn({"xwd", "-root", "-silent", "-out", dir / "screen.xwd"}, x.display, dir / "xwd.log");
  EXPECT_EQ(wait_for(xwd, 20000ms), 0) << read_file(dir / "xwd.log");
  const int status = wait_for(demo, 30000ms);
  if (status == -1) kill(demo, SIGKILL), waitpid(demo, nullptr, 0);
  EXPECT_EQ(status, 0) << read_file(dir / "demo.log");
  x.stop();

  const Screenshot shot = read_xwd(read_file(dir / "screen.xwd"));
  EXPECT_EQ(shot.width, 800);
  EXPECT_EQ(shot.height, 600);
  if (shot.width != 800 || shot.height != 600) return check;

  // The window: 1280x960 shrunk in 320x240 steps to fit 80% of the screen, so 640x480, at
  // the top left (Xvfb has no window manager to place it elsewhere).
  std::vector<std::string> capture = {"capture", "--size", "640x480", "--out", dir / "want",
                                      "--frames", std::to_string(frame + 1)};
  capture.insert(capture.end(), capture_args.begin(), capture_args.end());
  const RunResult captured = run_mode13(capture);
  EXPECT_EQ(captured.status, 0) << captured.err;
  const std::vector<uint8_t> want = captured_frame(dir / "want", frame);
  if (want.empty()) {
    ADD_FAILURE() << "capture wrote no frame";
    return check;
  }

  // Below the overlay's three lines of text (frame rows 0..30, screen rows 0..74), the
  // window is that image; the rest of the screen is empty.
  const Palette palette = default_palette();
  const auto in_ramps = [&](Rgb c) {
    for (int ramp : ramps)
      for (int shade = 0; shade < kShadesPerRamp; ++shade)
        if (palette.colors[palette_index(ramp, shade)] == c) return true;
    return false;
  };
  constexpr int kBelowText = 80;
  const int above_messages = keys.empty() ? 480 : 480 - 3 * 24;  // text lines are 24 screen rows
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x) {
      const Rgb c = shot.at(x, y);
      if (x >= 640 || y >= 480) {
        check.outside += !(c == Rgb{0, 0, 0});
        continue;
      }
      if (y < kBelowText) {
        check.text += c == palette.colors[palette_index(0, kMaxShade)];
        continue;
      }
      if (y >= above_messages) continue;
      const uint8_t* w = &want[(static_cast<size_t>(y) * 640 + x) * 3];
      if (!(c == Rgb{w[0], w[1], w[2]}) && check.differ++ == 0)
        check.first_difference = "first at (" + std::to_string(x) + ", " + std::to_string(y) + "): " +
                                 std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) +
                                 " for " + std::to_string(w[0]) + "," + std::to_string(w[1]) + "," +
                                 std::to_string(w[2]);
      check.object += in_ramps(c);
    }
  return check;
}

TEST(Demo, ShowsTheSpinningObjectUnderXvfb) {
  if (!on_path("Xvfb") || !on_path("xwd")) GTEST_SKIP() << "needs Xvfb and xwd (tools/setup installs them)";
  // Ramp 2 (orange) rather than the default shows that the options arrive.
  const std::vector<std::string> scene = {"--ramp", "2", "--yaw", "30", "--pitch", "25"};
  const ScreenCheck c = check_demo_screen(scene, scene, {2});
  EXPECT_EQ(c.differ, 0) << "the window differs from mode13 capture's frame; " << c.first_difference;
  EXPECT_GT(c.object, 20000) << "too little of the object on the screen";
  EXPECT_EQ(c.outside, 0) << "something outside the window";
  EXPECT_GT(c.text, 100) << "the overlay's text is missing";
}

// --frame and --no-overlay (the browser page's frame=N and bare=1): capture's frame N, and
// no text over it.
TEST(Demo, StartsAtAFrameWithTheOverlayOff) {
  if (!on_path("Xvfb") || !on_path("xwd")) GTEST_SKIP() << "needs Xvfb and xwd (tools/setup installs them)";
  const ScreenCheck c = check_demo_screen({"--shape", "sphere", "--frame", "40", "--no-overlay"},
                                          {"--shape", "sphere"}, {1}, {}, 40);
  EXPECT_EQ(c.differ, 0) << "the window differs from mode13 capture's frame 40; " << c.first_difference;
  EXPECT_GT(c.object, 20000) << "too little of the object on the screen";
  EXPECT_EQ(c.outside, 0) << "something outside the window";
  EXPECT_EQ(c.text, 0) << "the overlay is on";
}

TEST(Demo, ShowsASceneFileUnderXvfb) {
  if (!on_path("Xvfb") || !on_path("xwd")) GTEST_SKIP() << "needs Xvfb and xwd (tools/setup installs them)";
  // The scene file given as the positional argument; capture takes it as --scene. Its four
  // objects are of ramps 1, 4, 6 and 9.
  const std::string scene = std::string(MODE13_SOURCE_DIR) + "/assets/scenes/several.toml";
  const ScreenCheck c = check_demo_screen({scene}, {"--scene", scene}, {1, 4, 6, 9});
  EXPECT_EQ(c.differ, 0) << "the window differs from mode13 capture --scene's frame; " << c.first_difference;
  EXPECT_GT(c.object, 20000) << "too little of the objects on the screen";
  EXPECT_EQ(c.outside, 0) << "something outside the window";
  EXPECT_GT(c.text, 100) << "the overlay's text is missing";
}

// F with a scene file: as in the file -> all flat -> all Gouraud. All Gouraud draws the flat
// objects Gouraud too (their meshes need vertex normals the loader skips for flat ones):
// what capture draws of the file with every object Gouraud.
TEST(Demo, FTurnsEverySceneObjectGouraud) {
  if (!on_path("Xvfb") || !on_path("xwd") || !on_path("xdotool"))
    GTEST_SKIP() << "needs Xvfb, xwd and xdotool";
  TempDir dir;
  const std::string assets = std::string(MODE13_SOURCE_DIR) + "/assets";
  std::string text = read_file(assets + "/scenes/several.toml");
  ASSERT_NE(text.find("\"flat\""), std::string::npos);
  for (size_t at; (at = text.find("\"flat\"")) != std::string::npos;) text.replace(at, 6, "\"gouraud\"");
  for (size_t at; (at = text.find("\"../")) != std::string::npos;) text.replace(at, 4, "\"" + assets + "/");
  const std::string gouraud = dir.write("gouraud.toml", text);
  const ScreenCheck c = check_demo_screen({assets + "/scenes/several.toml"}, {"--scene", gouraud}, {1, 4, 6, 9},
                                          {"f", "f"});
  EXPECT_EQ(c.differ, 0) << "the window differs from the all-Gouraud scene's frame; " << c.first_difference;
  EXPECT_GT(c.object, 20000) << "too little of the objects on the screen";
}

// A demo file plays on its clock: paused at frame 40 (of 70), the window shows capture
// --demo's frame 40, fade and all, with the status line on top and the timeline bar below.
TEST(Demo, PlaysADemoFileUnderXvfb) {
  if (!on_path("Xvfb") || !on_path("xwd")) GTEST_SKIP() << "needs Xvfb and xwd (tools/setup installs them)";
  TempDir dir;
  const std::string demo = dir.write("short.toml", R"(rows_per_second = 8
[[part]]
name = "only"
length = 8
fade_in = 8
[part.scene]
light = { point = [1, 2, 0] }
[[part.scene.object]]
name = "ball"
shape = "sphere"
position = [0, 0, -3]
ramp = 9
[[track]]
name = "ball:x"
keys = [[0, -1, "smooth"], [8, 1]]
)");
  Xvfb x(dir / "xvfb.log");
  ASSERT_FALSE(x.display.empty()) << "no Xvfb display could start: " << read_file(dir / "xvfb.log");
  const pid_t player = spawn({MODE13_EXE, "demo", demo, "--paused", "--frame", "40", "--quit-after", "4"}, x.display,
                             dir / "demo.log");
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (read_file(dir / "demo.log").find("playing") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline && wait_for(player, 50ms) == -1) {
  }
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(wait_for(spawn({"xwd", "-root", "-silent", "-out", dir / "screen.xwd"}, x.display, dir / "xwd.log"), 20000ms), 0);
  const int status = wait_for(player, 30000ms);
  if (status == -1) kill(player, SIGKILL), waitpid(player, nullptr, 0);
  EXPECT_EQ(status, 0) << read_file(dir / "demo.log");
  x.stop();
  const Screenshot shot = read_xwd(read_file(dir / "screen.xwd"));
  ASSERT_EQ(shot.width, 800);

  const RunResult captured = run_mode13({"capture", "--demo", demo, "--fps", "70", "--size", "640x480", "--out", dir / "want"});
  ASSERT_EQ(captured.status, 0) << captured.err;
  const std::vector<uint8_t> want = captured_frame(dir / "want", 40);
  ASSERT_EQ(want.size(), 640u * 480 * 3);
  // Between the status lines (frame rows 0..19, screen rows 0..48) and the bar (frame rows
  // 192.., screen 460..).
  // The overlay is drawn in the palette's grey, so it fades with the demo: it shows as
  // pixels unlike the capture's in its rows.
  long differ = 0, object = 0, text = 0, bar = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const Rgb c = shot.at(x, y);
      const uint8_t* w = &want[(static_cast<size_t>(y) * 640 + x) * 3];
      const bool same = c == Rgb{w[0], w[1], w[2]};
      if (y < 50) {
        text += !same;
      } else if (y >= 455) {
        bar += !same;
      } else {
        differ += !same;
        object += !(c == Rgb{0, 0, 0});
      }
    }
  EXPECT_EQ(differ, 0) << "the window differs from capture --demo's frame 40";
  EXPECT_GT(object, 20000) << "too little of the sphere on the screen";
  EXPECT_GT(text, 100) << "the status line is missing";
  EXPECT_GT(bar, 300) << "the timeline bar is missing";
  EXPECT_NE(read_file(dir / "demo.log").find("playing " + demo + " (1 parts, 70 frames at 70 a second)"), std::string::npos)
      << read_file(dir / "demo.log");
}

// A scene file is read before any window opens, so these need no display.
TEST(Demo, ABadSceneFileIsBadInputNamingItsLine) {
  TempDir dir;
  const std::string bad = dir.write("bad.toml", "ambient = 3\n[[object]]\nshape = \"teapot\"\n");
  for (const std::vector<std::string>& form : {std::vector<std::string>{"--scene", bad}, {bad}}) {
    std::vector<std::string> args = {MODE13_EXE, "demo", "--quit-after", "1"};
    args.insert(args.end(), form.begin(), form.end());
    const pid_t pid = spawn(args, "", dir / "log");
    const int status = wait_for(pid, 30000ms);
    const std::string log = read_file(dir / "log");
    EXPECT_EQ(status, 1) << log;
    EXPECT_NE(log.find("bad.toml:3"), std::string::npos) << log;
  }
}

TEST(Demo, ASceneFileWithSceneOptionsIsAUsageError) {
  const std::string scene = std::string(MODE13_SOURCE_DIR) + "/assets/scenes/several.toml";
  EXPECT_EQ(run_mode13({"demo", "--scene", scene, "--shape", "cube"}).status, 2);
  EXPECT_EQ(run_mode13({"demo", scene, "--ramp", "3"}).status, 2);
  EXPECT_EQ(run_mode13({"demo", scene, "--scene", scene}).status, 2);
}

}  // namespace
}  // namespace mode13::testing
