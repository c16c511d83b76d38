// `mode13 render` as a user types it: outputs, exit statuses, and messages.
#include <gtest/gtest.h>

#include <png.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "support.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/scene.hpp"

using namespace mode13;
using namespace mode13::testing;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The library's frame for the same options, to hold the executable to.
std::string library_frame(const SceneOptions& options, int frame_index) {
  Warnings warnings;
  const Mesh mesh = load_scene_mesh(options, warnings);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  render_frame(mesh, draw_params(options, frame_index), 0, *frame, *depth, work);
  return std::string(frame->pixels.begin(), frame->pixels.end());
}

}  // namespace

TEST(Cli, RenderWritesThePngAndTheRawFrame) {
  TempDir dir;
  const RunResult r = run_mode13({"render", "--out", dir / "t.png", "--indices", dir / "t.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("t.png"), std::string::npos);
  const std::string raw = read_file(dir / "t.raw");
  ASSERT_EQ(raw.size(), 64000u);
  EXPECT_EQ(raw, library_frame(SceneOptions{}, 0));

  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, (dir / "t.png").c_str()));
  EXPECT_EQ(image.width, 320u);
  EXPECT_EQ(image.height, 200u);
  png_image_free(&image);
}

TEST(Cli, FramesWritesTheLastFrameOfTheSpin) {
  TempDir dir;
  const RunResult r = run_mode13({"render", "--frames", "7", "--yaw", "10", "--shading", "flat",
                                  "--indices", dir / "f.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  SceneOptions options;
  options.yaw = 10;
  options.shading = Shading::Flat;
  const std::string raw = read_file(dir / "f.raw");
  EXPECT_EQ(raw, library_frame(options, 6));
  EXPECT_NE(raw, library_frame(options, 0));
}

TEST(Cli, TheDefaultOutputIsNamed) {
  TempDir dir;
  const RunResult r = run_mode13({"render"}, dir.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "mode13.png"));
  EXPECT_NE(r.out.find("mode13.png"), std::string::npos);
}

TEST(Cli, BadUsageExitsTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"paint"},
      {"render", "--bogus"},
      {"render", "--ambient", "16"},
      {"render", "--ambient", "-1"},
      {"render", "--ramp", "16"},
      {"render", "--shading", "phong"},
      {"render", "--shape", "teapot"},
      {"render", "--light", "1,2"},
      {"render", "--sun", "1,2,x"},
      {"render", "--light", "1,2,3", "--sun", "1,1,1"},
      {"render", "--shape", "cube", "--mesh", "assets/cube.obj"},
      {"render", "--frames", "0"},
      {"render", "--distance", "-1"},
      {"render", "--yaw", "abc"},
      {"render", "--sun", "0,0,0"},
      {"render", "--light", "0,0,-3"},  // at the object's centre
  };
  for (const auto& args : cases) {
    const RunResult r = run_mode13(args);
    std::string line;
    for (const auto& a : args) line += a + " ";
    EXPECT_EQ(r.status, 2) << line << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << line;
  }
}

TEST(Cli, BadFilesExitOneNamingFileAndLine) {
  TempDir dir;
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n");
  RunResult r = run_mode13({"render", "--mesh", dir / "bad.obj", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.obj:3:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));

  r = run_mode13({"render", "--mesh", dir / "missing.obj", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;

  write_text(dir / "bad.gpl", "GIMP Palette\nName: x\n#\n0 0 0\n1 2\n");
  r = run_mode13({"render", "--palette", dir / "bad.gpl", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.gpl:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(Cli, AnUnwritableOutputExitsOneAndLeavesNothing) {
  TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  RunResult r = run_mode13({"render", "--out", dir / "no/such/dir/x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("x.png"), std::string::npos) << r.err;
  r = run_mode13({"render", "--indices", dir / "sub"});  // a directory
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "sub"));
  EXPECT_TRUE(std::filesystem::is_empty(dir / "sub"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

TEST(Cli, TheAssetsDrawWhatTheBuiltInShapesDraw) {
  TempDir dir;
  for (const std::string shape : {"torus", "sphere", "cube"}) {
    std::vector<std::string> from_file = {"render", "--mesh", "assets/" + shape + ".obj",
                                          "--yaw", "33", "--pitch", "21", "--indices", dir / "a.raw"};
    if (shape == "torus") from_file.push_back("--no-fit");  // docs/design.md's size, not fitted
    ASSERT_EQ(run_mode13(from_file).status, 0) << shape;
    ASSERT_EQ(run_mode13({"render", "--shape", shape, "--yaw", "33", "--pitch", "21",
                          "--indices", dir / "b.raw"}).status, 0);
    EXPECT_EQ(read_file(dir / "a.raw"), read_file(dir / "b.raw")) << shape;
  }
}

TEST(Cli, TheDefaultPaletteFileIsTheBuiltInPalette) {
  TempDir dir;
  ASSERT_EQ(run_mode13({"render", "--out", dir / "a.png"}).status, 0);
  ASSERT_EQ(run_mode13({"render", "--palette", "assets/palettes/default.gpl", "--out", dir / "b.png"}).status, 0);
  EXPECT_EQ(read_file(dir / "a.png"), read_file(dir / "b.png"));
}
