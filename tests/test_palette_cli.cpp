// test_palette_cli.cpp — `mode13 palette make | convert | show | check`, and ramp specs
// given to --palette, through the executable.
#include <gtest/gtest.h>

#include <fstream>

#include "support.hpp"
#include "mode13/palette.hpp"
#include "mode13/ramp_spec.hpp"

namespace mode13 {
namespace {

using testing::read_file;
using testing::run_mode13;
using testing::TempDir;

const std::string kSpec = "assets/palettes/default.toml";

// Width and height from a PNG's IHDR chunk.
std::pair<int, int> png_size(const std::string& bytes) {
  auto be32 = [&](size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {0, 0};
  return {be32(16), be32(20)};
}

TEST(PaletteCli, MakeBuildsTheDefaultGplFromItsSpec) {
  TempDir dir;
  const auto r = run_mode13({"palette", "make", kSpec, "--out", dir / "d.gpl", "--preview", dir / "d.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(dir / "d.gpl"), read_file(std::string(MODE13_SOURCE_DIR) + "/assets/palettes/default.gpl"));
  EXPECT_EQ(png_size(read_file(dir / "d.png")), png_size(read_file(std::string(MODE13_SOURCE_DIR) + "/docs/palette.png")));
  ASSERT_EQ(run_mode13({"palette", "make", kSpec, "--out", dir / "d.pal"}).status, 0);
  EXPECT_EQ(read_file(dir / "d.pal"), format_jasc(default_palette()));
}

TEST(PaletteCli, ConvertRoundTripsGplPalAndSpec) {
  TempDir dir;
  ASSERT_EQ(run_mode13({"palette", "convert", "assets/palettes/default.gpl", dir / "a.pal"}).status, 0);
  ASSERT_EQ(run_mode13({"palette", "convert", dir / "a.pal", dir / "b.toml"}).status, 0);
  ASSERT_EQ(run_mode13({"palette", "convert", dir / "b.toml", dir / "c.gpl"}).status, 0);
  EXPECT_EQ(load_palette(dir / "c.gpl").colors, default_palette().colors);
  ASSERT_EQ(run_mode13({"palette", "convert", kSpec, dir / "d.toml"}).status, 0);  // a spec stays a spec
  EXPECT_EQ(load_ramp_spec(dir / "d.toml"), default_ramp_spec());
}

TEST(PaletteCli, ShowDrawsASwatch) {
  TempDir dir;
  const auto r = run_mode13({"palette", "show", "assets/palettes/default.gpl", "--out", dir / "s.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(png_size(read_file(dir / "s.png")).first, 16 * 16);
}

TEST(PaletteCli, CheckValidatesAndBadFilesAreExitOneWithFileAndLine) {
  TempDir dir;
  const auto ok = run_mode13({"palette", "check", kSpec});
  EXPECT_EQ(ok.status, 0);
  EXPECT_NE(ok.out.find("ok, 256 colours in 16 ramps: grey, red,"), std::string::npos) << ok.out;
  { std::ofstream(dir / "bad.toml") << "[[ramp]]\nname = \"a\"\nbase = \"#12\"\n"; }
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"palette", "check", dir / "bad.toml"},
        {"palette", "make", dir / "bad.toml", "--out", dir / "x.gpl"},
        {"palette", "show", dir / "bad.toml", "--out", dir / "x.png"},
        {"render", "--palette", dir / "bad.toml", "--out", dir / "x.png"}}) {
    const auto r = run_mode13(args);
    EXPECT_EQ(r.status, 1) << args[1];
    EXPECT_NE(r.err.find(dir / "bad.toml:3: bad base colour \"#12\""), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_mode13({"palette", "check", dir / "missing.gpl"}).status, 1);
  EXPECT_EQ(run_mode13({"palette", "make", kSpec, "--out", dir / "x.png"}).status, 2);  // usage
  EXPECT_EQ(run_mode13({"palette"}).status, 2);
}

TEST(PaletteCli, ASpecIsAcceptedAsPalette) {
  TempDir dir;
  ASSERT_EQ(run_mode13({"render", "--out", dir / "a.png"}).status, 0);
  ASSERT_EQ(run_mode13({"render", "--palette", kSpec, "--out", dir / "b.png"}).status, 0);
  EXPECT_EQ(read_file(dir / "a.png"), read_file(dir / "b.png"));
}

}  // namespace
}  // namespace mode13
