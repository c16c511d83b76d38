// `mode13 capture` as a user runs it: OSMesa and the presenter against `mode13 render`.
#include <gif_lib.h>
#include <algorithm>
#include <cstdlib>
#include <gtest/gtest.h>

#include "mode13/frame.hpp"
#include "mode13/palette.hpp"
#include "support.hpp"

namespace mode13::testing {
namespace {

RgbImage read_png(const std::string& path) { return decode_png(read_file(path)); }

RgbImage render_png(const TempDir& dir, int frames, const std::vector<std::string>& scene) {
  std::vector<std::string> args = {"render", "--frames", std::to_string(frames), "--out", dir / "render.png"};
  args.insert(args.end(), scene.begin(), scene.end());
  const RunResult r = run_mode13(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return read_png(dir / "render.png");
}

// Nearest-neighbour scaling samples at pixel centres: row y of 480 shows row
// floor((y + 1/2) * 200 / 480) of the frame (columns of 640 are plain doubling).
int source_row(int y) { return (2 * y + 1) * 200 / 960; }

RunResult capture(const std::vector<std::string>& options, const std::vector<std::string>& scene = {}) {
  std::vector<std::string> args = {"capture"};
  args.insert(args.end(), options.begin(), options.end());
  args.insert(args.end(), scene.begin(), scene.end());
  return run_mode13(args);
}

TEST(Capture, SquareAt320x200EqualsRenderPixelForPixel) {
  TempDir dir;
  const std::vector<std::string> scene = {"--shape", "sphere", "--shading", "flat", "--ramp", "4"};
  const RunResult r = capture({"--frames", "3", "--size", "320x200", "--aspect", "square", "--out", dir / "frames"}, scene);
  ASSERT_EQ(r.status, 0) << r.err;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame-%04d.png", i);
    const RgbImage got = read_png(dir / name);
    const RgbImage want = render_png(dir, i + 1, scene);
    ASSERT_EQ(got.width, 320) << name;
    ASSERT_EQ(got.height, 200);
    EXPECT_TRUE(got.rgb == want.rgb) << name;
  }
}

// Every example scene file, as the issue asks: capture --scene at 320x200 square is
// render --scene --frames k, frame for frame.
TEST(Capture, SceneFilesAt320x200EqualRenderPixelForPixel) {
  constexpr int kFrames = 3;
  for (const char* name : {"one_torus", "several", "static", "off_screen", "near_plane", "backdrop"}) {
    TempDir dir;
    const std::vector<std::string> scene = {"--scene", std::string(MODE13_SOURCE_DIR) + "/assets/scenes/" + name + ".toml"};
    const RunResult r = capture({"--frames", std::to_string(kFrames), "--size", "320x200", "--aspect", "square",
                                 "--out", dir / "frames"}, scene);
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    for (int i = 0; i < kFrames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "frames/frame-%04d.png", i);
      const RgbImage got = read_png(dir / file);
      const RgbImage want = render_png(dir, i + 1, scene);
      ASSERT_EQ(got.width, 320) << name << " " << file;
      ASSERT_EQ(got.height, 200);
      ASSERT_EQ(want.width, 320);
      EXPECT_TRUE(got.rgb == want.rgb) << name << " " << file;
    }
  }
}

TEST(Capture, ExplainPrintsWhatRenderExplainPrints) {
  TempDir dir;
  for (const char* name : {"several", "one_torus", "off_screen"}) {
    const std::string scene = std::string(MODE13_SOURCE_DIR) + "/assets/scenes/" + name + ".toml";
    for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--no-skips"}}) {
      std::vector<std::string> cap = {"--scene", scene, "--explain", "--size", "32x20", "--out", dir / "f"};
      std::vector<std::string> ren = {"render", "--scene", scene, "--explain", "--indices", dir / "f.raw"};
      cap.insert(cap.end(), extra.begin(), extra.end());
      ren.insert(ren.end(), extra.begin(), extra.end());
      const RunResult c = capture(cap);
      const RunResult r = run_mode13(ren);
      ASSERT_EQ(c.status, 0) << c.err;
      ASSERT_EQ(r.status, 0) << r.err;
      // Each prints the explanation, then its "wrote ..." line.
      const std::string explained = r.out.substr(0, r.out.find("wrote "));
      EXPECT_NE(explained.find("z-buffer:"), std::string::npos) << r.out;
      EXPECT_EQ(c.out.substr(0, c.out.find("wrote ")), explained) << name;
    }
  }
}

TEST(Capture, At640x480ItIsNearestNeighbourScalingOfRender) {
  TempDir dir;
  const RunResult r = capture({"--out", dir / "f"});  // the defaults: 640x480, 4:3, 1 frame
  ASSERT_EQ(r.status, 0) << r.err;
  const RgbImage got = read_png(dir / "f/frame-0000.png");
  const RgbImage want = render_png(dir, 1, {});
  ASSERT_EQ(got.width, 640);
  ASSERT_EQ(got.height, 480);
  long bad = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      bad += !std::equal(got.at(x, y), got.at(x, y) + 3, want.at(x / 2, source_row(y)));
  EXPECT_EQ(bad, 0);
}

TEST(Capture, AWideSizeIsLetterboxedAt4To3AndCentred) {
  TempDir dir;
  const RunResult r = capture({"--size", "800x480", "--out", dir / "f"});
  ASSERT_EQ(r.status, 0) << r.err;
  const RgbImage wide = read_png(dir / "f/frame-0000.png");
  ASSERT_EQ(wide.width, 800);
  ASSERT_EQ(r.status, 0);
  ASSERT_EQ(capture({"--size", "640x480", "--out", dir / "g"}).status, 0);
  const RgbImage plain = read_png(dir / "g/frame-0000.png");
  long bad = 0, lit_bars = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 800; ++x) {
      const uint8_t* p = wide.at(x, y);
      if (x < 80 || x >= 720)
        lit_bars += p[0] || p[1] || p[2];
      else
        bad += !std::equal(p, p + 3, plain.at(x - 80, y));
    }
  EXPECT_EQ(lit_bars, 0) << "the bars are black";
  EXPECT_EQ(bad, 0) << "the image is the 640x480 one, centred";
}

TEST(Capture, AGifHoldsTheRawFramesIndexForIndex) {
  TempDir dir;
  constexpr int kFrames = 4;
  const std::vector<std::string> scene = {"--yaw", "30", "--ambient", "5"};
  const RunResult r = capture({"--frames", std::to_string(kFrames), "--size", "320x200", "--aspect", "square",
                               "--out", dir / "spin.gif"}, scene);
  ASSERT_EQ(r.status, 0) << r.err;
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "spin.gif").c_str(), &error);
  ASSERT_NE(gif, nullptr) << GifErrorString(error);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  ASSERT_EQ(gif->ImageCount, kFrames);
  ASSERT_EQ(gif->SWidth, 320);
  ASSERT_EQ(gif->SHeight, 200);
  for (int i = 0; i < kFrames; ++i) {
    std::vector<std::string> args = {"render", "--frames", std::to_string(i + 1), "--indices", dir / "f.raw"};
    args.insert(args.end(), scene.begin(), scene.end());
    ASSERT_EQ(run_mode13(args).status, 0);
    const std::string raw = read_file(dir / "f.raw");
    ASSERT_EQ(raw.size(), 64000u);
    const SavedImage& image = gif->SavedImages[i];
    ASSERT_EQ(image.ImageDesc.Width, 320);
    EXPECT_TRUE(std::equal(raw.begin(), raw.end(), reinterpret_cast<const char*>(image.RasterBits)))
        << "frame " << i;
  }
  DGifCloseFile(gif, &error);
}

TEST(Capture, AScaledGifIsTheScaledIndices) {
  TempDir dir;
  ASSERT_EQ(capture({"--size", "640x480", "--out", dir / "s.gif"}).status, 0);
  ASSERT_EQ(run_mode13({"render", "--indices", dir / "f.raw"}).status, 0);
  const std::string raw = read_file(dir / "f.raw");
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "s.gif").c_str(), &error);
  ASSERT_NE(gif, nullptr);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  ASSERT_EQ(gif->ImageCount, 1);
  const uint8_t* bits = gif->SavedImages[0].RasterBits;
  long bad = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      bad += bits[y * 640 + x] != static_cast<uint8_t>(raw[source_row(y) * 320 + x / 2]);
  EXPECT_EQ(bad, 0);
  DGifCloseFile(gif, &error);
}

TEST(Capture, BadUsageAndBadInput) {
  TempDir dir;
  EXPECT_EQ(capture({"--size", "640by480", "--out", dir / "x"}).status, 2);
  EXPECT_EQ(capture({"--size", "0x480", "--out", dir / "x"}).status, 2);
  EXPECT_EQ(capture({"--aspect", "16:9", "--out", dir / "x"}).status, 2);
  EXPECT_EQ(capture({"--frames", "2"}).status, 2);  // --out is required
  const RunResult r = capture({"--mesh", dir / "missing.obj", "--out", dir / "x"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  const std::string scene = std::string(MODE13_SOURCE_DIR) + "/assets/scenes/several.toml";
  EXPECT_EQ(capture({"--scene", scene, "--shading", "flat", "--out", dir / "x"}).status, 2);
  const RunResult bad = capture({"--scene", dir.write("bad.toml", "ambient = 3\nbackground = 1\n"), "--out", dir / "x"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("bad.toml:2"), std::string::npos) << bad.err;
}

#ifdef MODE13_PALETTE_EFFECTS_EXE
// examples/palette_effects.cpp: one set of indices, a palette per GIF frame — from black,
// through the default palette with ramp 3 turning, to white.
TEST(PaletteEffectsExample, FadesAndCyclesThroughThePaletteOnly) {
  TempDir dir;
  const std::string gif_path = dir / "effects.gif";
  ASSERT_EQ(std::system((std::string(MODE13_PALETTE_EFFECTS_EXE) + " " + gif_path + " >/dev/null").c_str()), 0);
  int error = 0;
  GifFileType* gif = DGifOpenFileName(gif_path.c_str(), &error);
  ASSERT_NE(gif, nullptr);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  ASSERT_EQ(gif->ImageCount, 9 + 30 + 9);
  EXPECT_EQ(gif->SWidth, 640);
  const size_t pixels = 640 * 480;
  const Palette base = default_palette();
  for (int k = 0; k < gif->ImageCount; ++k) {
    const SavedImage& image = gif->SavedImages[k];
    ASSERT_NE(image.ImageDesc.ColorMap, nullptr) << "frame " << k;
    EXPECT_TRUE(std::equal(image.RasterBits, image.RasterBits + pixels, gif->SavedImages[0].RasterBits))
        << "frame " << k << "'s indices differ from the first's";
  }
  auto colour = [&](int k, int i) { return gif->SavedImages[k].ImageDesc.ColorMap->Colors[i]; };
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(colour(0, i).Red + colour(0, i).Green + colour(0, i).Blue, 0) << i;
    EXPECT_EQ(colour(8, i).Green, base.colors[i].g) << i;
    EXPECT_EQ(colour(47, i).Red + colour(47, i).Green + colour(47, i).Blue, 3 * 255) << i;
  }
  // Ramp 3 turning: shade 2 of frame 9 (one step) shows shade 1's colour.
  EXPECT_EQ(colour(9, palette_index(3, 2)).Red, base.colors[palette_index(3, 1)].r);
  EXPECT_EQ(colour(9, palette_index(3, 2)).Blue, base.colors[palette_index(3, 1)].b);
  // The torus is there, in ramp 3.
  const uint8_t* raster = gif->SavedImages[0].RasterBits;
  EXPECT_GT(std::count_if(raster, raster + pixels, [](uint8_t i) { return i / 16 == 3; }), 20000);
  DGifCloseFile(gif, &error);
}
#endif

}  // namespace
}  // namespace mode13::testing
