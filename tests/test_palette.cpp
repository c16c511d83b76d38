// test_palette.cpp — the built-in palette, and the .gpl / JASC-PAL readers and writers.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/files.hpp"
#include "mode13/palette.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::read_file;
using testing::TempDir;

double srgb_to_linear(uint8_t v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Relative luminance (Rec. 709 primaries) in linear light.
double luminance(Rgb c) {
  return 0.2126 * srgb_to_linear(c.r) + 0.7152 * srgb_to_linear(c.g) +
         0.0722 * srgb_to_linear(c.b);
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

// A palette with no structure, so that a reader that mixes up channels or entries fails.
Palette scrambled_palette() {
  Palette p;
  for (int i = 0; i < 256; ++i) {
    p.colors[i] = Rgb{static_cast<uint8_t>(i), static_cast<uint8_t>((i * 37 + 11) & 255),
                      static_cast<uint8_t>((255 - i) ^ 0x5a)};
  }
  for (int r = 0; r < kRamps; ++r) p.ramp_names[r] = "colour " + std::to_string(r * 3);
  p.ramp_names[5] = "dark red";
  return p;
}

std::string load_error_message(const std::string& text, const std::string& name) {
  try {
    parse_palette(text, name);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no LoadError)";
}



// ---- Built-in palette ----------------------------------------------------------------

TEST(DefaultPalette, IndexZeroIsBlackAndRampZeroIsGrey) {
  const Palette p = default_palette();
  EXPECT_EQ(p.colors.size(), 256u);
  EXPECT_EQ(p.colors[0], (Rgb{0, 0, 0}));
  for (int s = 0; s < kShadesPerRamp; ++s) {
    const Rgb c = p.colors[palette_index(0, s)];
    EXPECT_EQ(c.r, c.g) << "shade " << s;
    EXPECT_EQ(c.g, c.b) << "shade " << s;
  }
  EXPECT_EQ(p.colors[palette_index(0, kMaxShade)], (Rgb{255, 255, 255}));
}

TEST(DefaultPalette, EveryRampBrightensWithShade) {
  const Palette p = default_palette();
  for (int r = 0; r < kRamps; ++r) {
    for (int s = 1; s < kShadesPerRamp; ++s) {
      const Rgb lo = p.colors[palette_index(r, s - 1)];
      const Rgb hi = p.colors[palette_index(r, s)];
      EXPECT_LT(luminance(lo), luminance(hi)) << "ramp " << r << " shade " << s;
      EXPECT_LE(lo.r, hi.r) << "ramp " << r << " shade " << s;
      EXPECT_LE(lo.g, hi.g) << "ramp " << r << " shade " << s;
      EXPECT_LE(lo.b, hi.b) << "ramp " << r << " shade " << s;
    }
  }
}

TEST(DefaultPalette, ColourRampsStartNearBlack) {
  const Palette p = default_palette();
  for (int r = 1; r < kRamps; ++r) {
    const Rgb dark = p.colors[palette_index(r, 0)];
    const Rgb lit = p.colors[palette_index(r, kMaxShade)];
    // The dark end is 2% of the lit colour in linear light.
    EXPECT_NEAR(luminance(dark) / luminance(lit), 0.02, 0.006) << "ramp " << r;
    EXPECT_NE(dark, (Rgb{0, 0, 0})) << "ramp " << r;
  }
}

TEST(DefaultPalette, LitColoursArePairwiseDistinct) {
  const Palette p = default_palette();
  for (int a = 1; a < kRamps; ++a) {
    for (int b = a + 1; b < kRamps; ++b) {
      const Rgb ca = p.colors[palette_index(a, kMaxShade)];
      const Rgb cb = p.colors[palette_index(b, kMaxShade)];
      const double d = std::hypot(ca.r - cb.r, ca.g - cb.g, ca.b - cb.b);
      EXPECT_GE(d, 60.0) << p.ramp_names[a] << " vs " << p.ramp_names[b];
    }
  }
}

TEST(DefaultPalette, RampNamesAreUniqueLowercaseAndNonEmpty) {
  const Palette p = default_palette();
  std::set<std::string> seen;
  for (int r = 0; r < kRamps; ++r) {
    const std::string& name = p.ramp_names[r];
    EXPECT_FALSE(name.empty()) << "ramp " << r;
    for (char c : name) EXPECT_TRUE(c >= 'a' && c <= 'z') << "ramp " << r << ": " << name;
    EXPECT_TRUE(seen.insert(name).second) << "duplicate " << name;
  }
  EXPECT_EQ(p.ramp_names[0], "grey");
}

TEST(DefaultPalette, InterpolatesInLinearLight) {
  const Palette p = default_palette();
  // Grey, shade 7: linear 7/15 = 0.466667; sRGB encode 1.055 * 0.466667^(1/2.4) - 0.055
  // = 1.055 * 0.727878 - 0.055 = 0.712911; * 255 = 181.79 -> 182. (Interpolating the sRGB
  // values instead would give 7/15 * 255 = 119.)
  EXPECT_EQ(p.colors[palette_index(0, 7)], (Rgb{182, 182, 182}));
  // Grey, shade 1: linear 1/15 = 0.066667 -> 1.055 * 0.323549 - 0.055 = 0.286344 -> 73.
  EXPECT_EQ(p.colors[palette_index(0, 1)], (Rgb{73, 73, 73}));
  // Red (lit 220, 40, 40), shade 0 = 2% of lit in linear light.
  //   220: decode ((0.862745 + 0.055) / 1.055)^2.4 = 0.869901^2.4 = 0.715694;
  //        * 0.02 = 0.0143139; encode 1.055 * 0.0143139^(1/2.4) - 0.055 = 0.124842 -> 32.
  //    40: decode (0.200823)^2.4 = 0.0212190; * 0.02 = 0.000424380 (below 0.0031308, the
  //        linear segment) -> 12.92 * 0.000424380 = 0.00548299 * 255 = 1.40 -> 1.
  EXPECT_EQ(p.ramp_names[1], "red");
  EXPECT_EQ(p.colors[palette_index(1, 0)], (Rgb{32, 1, 1}));
  EXPECT_EQ(p.colors[palette_index(1, kMaxShade)], (Rgb{220, 40, 40}));
}

// ---- Round trips ---------------------------------------------------------------------

TEST(PaletteFiles, GplRoundTripKeepsColoursAndNames) {
  for (const Palette& p : {default_palette(), scrambled_palette()}) {
    const std::string text = format_gpl(p);
    EXPECT_TRUE(text.starts_with("GIMP Palette\n"));
    EXPECT_EQ(parse_palette(text, "x.gpl"), p);
  }
}

TEST(PaletteFiles, GplWritesRampAndShadeAsColourName) {
  const std::vector<std::string> lines = split(format_gpl(default_palette()));
  ASSERT_EQ(lines.size(), 4u + 256u);
  EXPECT_EQ(lines[4], "  0   0   0\tgrey 0");
  EXPECT_EQ(lines[4 + 16 + 15], "220  40  40\tred 15");
}

TEST(PaletteFiles, GplEmptyRampNameBecomesRampN) {
  Palette p = scrambled_palette();
  p.ramp_names[3] = "";
  const Palette back = parse_palette(format_gpl(p), "x.gpl");
  EXPECT_EQ(back.ramp_names[3], "ramp 3");
  EXPECT_EQ(back.colors, p.colors);
}

TEST(PaletteFiles, JascRoundTripKeepsColoursNotNames) {
  const Palette p = scrambled_palette();
  const std::string text = format_jasc(p);
  EXPECT_TRUE(text.starts_with("JASC-PAL\r\n0100\r\n256\r\n"));
  const Palette back = parse_palette(text, "x.pal");
  EXPECT_EQ(back.colors, p.colors);
  for (int r = 0; r < kRamps; ++r) EXPECT_EQ(back.ramp_names[r], "ramp " + std::to_string(r));
}

TEST(PaletteFiles, HandWrittenGplWithCommentsCrlfAndForeignNames) {
  std::string text = "GIMP Palette\r\n# a comment\r\nName: test\r\n\r\n";
  for (int i = 0; i < 256; ++i) {
    text += std::to_string(i) + "\t" + std::to_string(255 - i) + "  7";
    if (i == 0) text += " Black";
    if (i == 16) text += "  Deep Blue  ";
    text += (i == 100 ? "\r\n# between colours\r\n" : "\r\n");
  }
  const Palette p = parse_palette(text, "hand.gpl");
  EXPECT_EQ(p.colors[0], (Rgb{0, 255, 7}));
  EXPECT_EQ(p.colors[200], (Rgb{200, 55, 7}));
  EXPECT_EQ(p.colors[255], (Rgb{255, 0, 7}));
  EXPECT_EQ(p.ramp_names[0], "Black");
  EXPECT_EQ(p.ramp_names[1], "Deep Blue");
  EXPECT_EQ(p.ramp_names[2], "ramp 2");
}

TEST(PaletteFiles, TellsFormatsApartByFirstLineNotName) {
  const Palette p = scrambled_palette();
  EXPECT_EQ(parse_palette(format_jasc(p), "looks-like.gpl").colors, p.colors);
  EXPECT_EQ(parse_palette(format_gpl(p), "looks-like.pal"), p);
}

// ---- Bad files -----------------------------------------------------------------------

struct BadCase {
  const char* what;
  std::string text;
  std::string where;  // "name:LINE:"
  std::string says;   // part of the message
};

std::vector<BadCase> bad_cases() {
  const std::vector<std::string> gpl = split(format_gpl(default_palette()));  // colour i: line 5+i
  const std::vector<std::string> pal = split(format_jasc(default_palette()));  // colour i: line 4+i
  const auto with_line = [](std::vector<std::string> lines, int line_no, std::string text) {
    lines[line_no - 1] = std::move(text);
    return join(lines);
  };
  std::vector<std::string> gpl_short(gpl.begin(), gpl.end() - 1);  // 255 colours, 259 lines
  std::vector<std::string> gpl_long = gpl;
  gpl_long.push_back("1 2 3 extra");  // line 261
  std::vector<std::string> pal_short(pal.begin(), pal.begin() + 3 + 100);  // 100 colours
  std::vector<std::string> pal_long = pal;
  pal_long.push_back("1 2 3");  // line 260
  return {
      {"empty file", "", "bad:1:", "empty"},
      {"blank file", "\n", "bad:1:", "empty"},
      {"unknown header", "RIFF PAL data\n1 2 3\n", "bad:1:", "unknown palette header"},
      {"gpl too few", join(gpl_short), "bad:260:", "after 255 colours (expected exactly 256)"},
      {"gpl too many", join(gpl_long), "bad:261:", "more than 256"},
      {"gpl bad number", with_line(gpl, 10, "12 x 3 name"), "bad:10:", "bad number 'x'"},
      {"gpl fraction", with_line(gpl, 11, "1.5 0 0"), "bad:11:", "bad number '1.5'"},
      {"gpl too big", with_line(gpl, 12, "0 256 0"), "bad:12:", "256 is out of range"},
      {"gpl negative", with_line(gpl, 13, "0 0 -1"), "bad:13:", "-1 is out of range"},
      {"gpl huge", with_line(gpl, 14, "99999999999999999999 0 0"), "bad:14:", "out of range"},
      {"gpl missing", with_line(gpl, 15, "1 2"), "bad:15:", "missing blue"},
      {"jasc header only", "JASC-PAL\n", "bad:2:", "expected version line"},
      {"jasc version", with_line(pal, 2, "0200"), "bad:2:", "bad JASC-PAL version '0200'"},
      {"jasc count", with_line(pal, 3, "255"), "bad:3:", "colour count '255'"},
      {"jasc no count", "JASC-PAL\n0100\n", "bad:3:", "expected colour count 256"},
      {"jasc truncated", join(pal_short), "bad:104:", "after 100 colours (expected exactly 256)"},
      {"jasc too many", join(pal_long), "bad:260:", "more than 256"},
      {"jasc bad number", with_line(pal, 50, "1 2 z"), "bad:50:", "bad number 'z'"},
      {"jasc too big", with_line(pal, 51, "300 2 3"), "bad:51:", "300 is out of range"},
      {"jasc extra", with_line(pal, 52, "1 2 3 4"), "bad:52:", "unexpected '4'"},
  };
}

TEST(PaletteFiles, BadFilesNameFileAndLine) {
  for (const BadCase& c : bad_cases()) {
    const std::string message = load_error_message(c.text, "bad");
    EXPECT_TRUE(message.starts_with(c.where)) << c.what << ": " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.what << ": " << message;
  }
}

TEST(PaletteFiles, BadCasesDifferFromAGoodFileOnlyWhereIntended) {
  // The templates the bad cases are built from parse cleanly.
  EXPECT_NO_THROW(parse_palette(format_gpl(default_palette()), "good"));
  EXPECT_NO_THROW(parse_palette(format_jasc(default_palette()), "good"));
  EXPECT_NO_THROW(parse_palette(format_jasc(default_palette()) + "\r\n\r\n", "good"));
}

// ---- Files on disk -------------------------------------------------------------------

TEST(PaletteFiles, WriteAndLoadBothFormats) {
  TempDir dir;
  const Palette p = scrambled_palette();
  const std::string gpl = dir.path() + "/p.gpl";
  const std::string pal = dir.path() + "/p.pal";
  write_palette(p, gpl);
  write_palette(p, pal);
  EXPECT_TRUE(read_file(gpl).starts_with("GIMP Palette\n"));
  EXPECT_TRUE(read_file(pal).starts_with("JASC-PAL\r\n"));
  EXPECT_EQ(load_palette(gpl), p);
  EXPECT_EQ(load_palette(pal).colors, p.colors);
  // Nothing but the two palettes is left in the directory.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(PaletteFiles, LoadErrorsNameThePath) {
  TempDir dir;
  const std::string missing = dir.path() + "/missing.gpl";
  try {
    load_palette(missing);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(missing + ": cannot read:")) << e.what();
  }
  try {
    load_palette(dir.path());
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(dir.path() + ": cannot read:")) << e.what();
  }
  const std::string bad = dir.path() + "/bad.pal";
  std::ofstream(bad) << "JASC-PAL\n0100\n256\n1 2 3\n";
  try {
    load_palette(bad);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(bad + ":5:")) << e.what();
  }
}

TEST(PaletteFiles, UnreadableFileIsALoadError) {
  if (geteuid() == 0) GTEST_SKIP() << "root can read any file";
  TempDir dir;
  const std::string path = dir.path() + "/secret.gpl";
  write_palette(default_palette(), path);
  chmod(path.c_str(), 0);
  try {
    load_palette(path);
    FAIL() << "no LoadError";
  } catch (const LoadError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(path + ": cannot read:")) << e.what();
  }
}

TEST(PaletteFiles, WriteFailureThrowsAndLeavesNothing) {
  TempDir dir;
  const std::string target = dir.path() + "/sub";
  std::filesystem::create_directory(target);
  EXPECT_THROW(write_palette(default_palette(), target), IoError);  // a directory
  EXPECT_THROW(write_palette(default_palette(), "/nonexistent-dir/p.gpl"), IoError);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);  // just "sub"
  EXPECT_TRUE(std::filesystem::is_empty(target));
}

}  // namespace
}  // namespace mode13
