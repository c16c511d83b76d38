// test_ramp_spec.cpp — ramp specs: the built-in palette's spec, hand-worked values of the
// interpolation, curves, highlight and 6-bit DAC, round trips, every bad-file case, and
// the swatch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "../src/platform/swatch.hpp"
#include "support.hpp"
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"
#include "mode13/ramp_spec.hpp"

namespace mode13 {
namespace {

using testing::read_file;

// 16 ramps "r0".."r15", each `body` (TOML lines), after `head` (global options).
std::string spec_text(const std::string& body, const std::string& head = "", int ramps = 16) {
  std::string text = head;
  for (int r = 0; r < ramps; ++r) text += "\n[[ramp]]\nname = \"r" + std::to_string(r) + "\"\n" + body + "\n";
  return text;
}

Palette build(const std::string& text) { return build_palette(parse_ramp_spec(text, "t.toml")); }

std::string error_of(const std::string& text) {
  try {
    parse_ramp_spec(text, "bad.toml");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no LoadError)";
}

// The built-in palette as palette.cpp computed it before it came from a spec (kept here,
// verbatim in its arithmetic, to prove the spec engine changed no byte).
Palette old_default_palette() {
  const std::pair<const char*, Rgb> ramps[16] = {
      {"grey", {255, 255, 255}}, {"red", {220, 40, 40}},     {"orange", {255, 128, 20}},
      {"yellow", {255, 220, 40}}, {"lime", {160, 230, 30}},  {"green", {40, 180, 60}},
      {"teal", {20, 160, 140}},   {"cyan", {60, 220, 240}},  {"sky", {100, 170, 255}},
      {"blue", {30, 60, 240}},    {"indigo", {100, 40, 180}}, {"violet", {190, 110, 250}},
      {"magenta", {230, 40, 200}}, {"pink", {255, 150, 190}}, {"brown", {140, 80, 40}},
      {"tan", {230, 185, 140}}};
  auto channel = [](uint8_t lit, int shade, double k) {
    const double t = k + (1.0 - k) * shade / kMaxShade;
    const double out = 255.0 * linear_to_srgb(t * srgb_to_linear(lit / 255.0));
    return static_cast<uint8_t>(std::lround(std::clamp(out, 0.0, 255.0)));
  };
  Palette p;
  for (int r = 0; r < 16; ++r) {
    const double k = r == 0 ? 0.0 : 0.02;
    const Rgb lit = ramps[r].second;
    for (int s = 0; s < 16; ++s)
      p.colors[palette_index(r, s)] = Rgb{channel(lit.r, s, k), channel(lit.g, s, k), channel(lit.b, s, k)};
    p.ramp_names[r] = ramps[r].first;
  }
  return p;
}

const std::string kSource = MODE13_SOURCE_DIR;

// ---- The built-in palette ------------------------------------------------------------

TEST(DefaultSpec, TheFileIsWhatIsBuiltIn) {
  EXPECT_EQ(read_file(kSource + "/assets/palettes/default.toml"), std::string(default_ramp_spec_text()));
  EXPECT_EQ(build_palette(load_ramp_spec(kSource + "/assets/palettes/default.toml")), default_palette());
  EXPECT_EQ(load_palette(kSource + "/assets/palettes/default.toml"), default_palette());
}

TEST(DefaultSpec, BuildsTheOldBuiltInPaletteByteForByte) {
  EXPECT_EQ(default_palette(), old_default_palette());
}

TEST(DefaultSpec, DefaultGplIsTheBuiltInPalette) {
  EXPECT_EQ(read_file(kSource + "/assets/palettes/default.gpl"), format_gpl(default_palette()));
}

// ---- Values worked out by hand -------------------------------------------------------

TEST(RampSpec, InterpolatesInLinearLight) {
  const Palette p = build(spec_text("dark = \"#000000\"\nlit = \"#ffffff\""));
  // Shade 5: linear 5/15 = 1/3; encode 1.055 * (1/3)^(1/2.4) - 0.055 = 0.612501; * 255
  // = 156.19 -> 156 (interpolating sRGB would give 85).
  EXPECT_EQ(p.colors[palette_index(3, 5)], (Rgb{156, 156, 156}));
  // A dark end of 64: decode ((64/255 + 0.055) / 1.055)^2.4 = 0.0512695. Shade 8:
  // 0.0512695 + (1 - 0.0512695) * 8/15 = 0.557259; encode -> 0.771881 * 255 = 196.83 -> 197.
  const Palette q = build(spec_text("dark = [64, 0, 0]\nlit = \"#FF0000\""));
  EXPECT_EQ(q.colors[palette_index(0, 8)], (Rgb{197, 0, 0}));
  EXPECT_EQ(q.colors[palette_index(0, 0)], (Rgb{64, 0, 0}));
  EXPECT_EQ(q.colors[palette_index(0, 15)], (Rgb{255, 0, 0}));
}

TEST(RampSpec, InterpolatesInSrgbWhenAsked) {
  // Shade 5 of 0..255: 255 * 5/15 = 85, globally or per ramp.
  EXPECT_EQ(build(spec_text("dark = \"#000000\"\nlit = \"#ffffff\"", "interpolation = \"srgb\"\n"))
                .colors[palette_index(2, 5)],
            (Rgb{85, 85, 85}));
  const Palette p = build(spec_text("dark = \"#000000\"\nlit = \"#ffffff\"\ninterpolation = \"srgb\""));
  EXPECT_EQ(p.colors[palette_index(2, 5)], (Rgb{85, 85, 85}));
  // A base ramp in sRGB: dark = encode(0.02 * L) of white = 0.124842 -> 31.8, so shade 0
  // is 32 and shade 15 is 255.
  const Palette b = build(spec_text("base = \"#ffffff\"\ninterpolation = \"srgb\""));
  EXPECT_EQ(b.colors[palette_index(0, 0)], (Rgb{39, 39, 39}));  // encode(0.02) = 0.152 -> 39
  EXPECT_EQ(b.colors[palette_index(0, 15)], (Rgb{255, 255, 255}));
}

TEST(RampSpec, GammaAndContrastCurves) {
  // gamma 2, shade 5: w = (1/3)^2 = 1/9; encode 0.367329 * 255 = 93.67 -> 94.
  EXPECT_EQ(build(spec_text("dark = \"#000000\"\nlit = \"#ffffff\"\ngamma = 2")).colors[palette_index(0, 5)],
            (Rgb{94, 94, 94}));
  // contrast 2, shade 5: (1/9) / (1/9 + 4/9) = 0.2; encode 0.484529 * 255 = 123.55 -> 124.
  EXPECT_EQ(build(spec_text("dark = \"#000000\"\nlit = \"#ffffff\"", "contrast = 2.0\n")).colors[palette_index(0, 5)],
            (Rgb{124, 124, 124}));
  // Neither curve moves the ends.
  const Palette p = build(spec_text("dark = \"#102030\"\nlit = \"#c0d0e0\"\ngamma = 0.5\ncontrast = 3"));
  EXPECT_EQ(p.colors[palette_index(4, 0)], (Rgb{0x10, 0x20, 0x30}));
  EXPECT_EQ(p.colors[palette_index(4, 15)], (Rgb{0xc0, 0xd0, 0xe0}));
}

TEST(RampSpec, HighlightTintsTheTopShadesTowardsWhite) {
  // A black ramp, highlight 0.5 over 2 shades: shade 15 = encode(0.5) = 0.735357 * 255 =
  // 187.5 -> 188; shade 14 = encode(0.25) = 137.0 -> 137; shade 13 untouched.
  const Palette p = build(spec_text("dark = \"#000000\"\nlit = \"#000000\"\nhighlight = 0.5\nhighlight_shades = 2"));
  EXPECT_EQ(p.colors[palette_index(1, 15)], (Rgb{188, 188, 188}));
  EXPECT_EQ(p.colors[palette_index(1, 14)], (Rgb{137, 137, 137}));
  EXPECT_EQ(p.colors[palette_index(1, 13)], (Rgb{0, 0, 0}));
}

TEST(RampSpec, Dac6QuantisesToSixBitsPerChannel) {
  // 128/255 * 63 = 31.62 -> 32 -> 32 * 255 / 63 = 129.52 -> 130.
  const Palette p = build(spec_text("dark = \"#000000\"\nlit = \"#808080\"\ninterpolation = \"srgb\"", "dac6 = true\n"));
  EXPECT_EQ(p.colors[palette_index(0, 15)], (Rgb{130, 130, 130}));
  std::set<int> levels;
  for (int v = 0; v <= 63; ++v) levels.insert(static_cast<int>(std::lround(v * 255.0 / 63)));
  for (const Palette& q : {p, build(spec_text("base = \"#dc2848\"\ndac6 = true"))})
    for (const Rgb c : q.colors) {
      EXPECT_TRUE(levels.count(c.r) && levels.count(c.g) && levels.count(c.b));
    }
  // Off, the same ramp keeps 8 bits; and a listed-shades ramp is quantised too.
  EXPECT_EQ(build(spec_text("dark = \"#000000\"\nlit = \"#808080\"")).colors[15], (Rgb{128, 128, 128}));
  std::string shades = "shades = [";
  for (int s = 0; s < 16; ++s) shades += "[1, 9, 128],";  // 9 * 63 / 255 = 2.2 -> 2 -> 8.1 -> 8
  EXPECT_EQ(build(spec_text(shades + "]\ndac6 = true")).colors[3], (Rgb{0, 8, 130}));
}

// ---- Round trips ---------------------------------------------------------------------

TEST(RampSpec, SpecTextRoundTrips) {
  const std::string text = spec_text("dark = \"#102030\"\nlit = \"#c0d0e0\"\ngamma = 1.3\nhighlight = 0.25",
                                     "interpolation = \"srgb\"\ndac6 = true\ncontrast = 1.5\nhighlight_shades = 3\n");
  const RampSpec spec = parse_ramp_spec(text, "a.toml");
  EXPECT_EQ(parse_ramp_spec(format_ramp_spec(spec), "b.toml"), spec);
  EXPECT_EQ(parse_ramp_spec(format_ramp_spec(default_ramp_spec()), "c.toml"), default_ramp_spec());
}

TEST(RampSpec, GplPalAndSpecRoundTrip) {
  const Palette from_spec = build_palette(default_ramp_spec());
  const Palette gpl = parse_palette(format_gpl(from_spec), "a.gpl");
  const Palette pal = parse_palette(format_jasc(gpl), "a.pal");
  EXPECT_EQ(gpl, from_spec);
  EXPECT_EQ(pal.colors, from_spec.colors);
  // A palette (any colours) as a spec of listed shades, and back.
  Palette scrambled;
  for (int i = 0; i < 256; ++i)
    scrambled.colors[i] = Rgb{static_cast<uint8_t>(i), static_cast<uint8_t>(i * 37 + 11), static_cast<uint8_t>(255 - i)};
  for (int r = 0; r < 16; ++r) scrambled.ramp_names[r] = "colour \"" + std::to_string(r) + "\"";
  const std::string text = format_ramp_spec(spec_from_palette(scrambled));
  EXPECT_EQ(parse_palette(text, "x.toml"), scrambled);
  EXPECT_EQ(format_gpl(parse_palette(text, "x.toml")), format_gpl(scrambled));
  EXPECT_EQ(parse_palette(format_ramp_spec(spec_from_palette(pal)), "p.toml").colors, pal.colors);
}

TEST(RampSpec, ASpecIsReadWhereverAPaletteIs) {
  const std::string text(default_ramp_spec_text());
  EXPECT_TRUE(is_ramp_spec(text, "x.txt"));  // by content: a [[ramp]] table
  EXPECT_EQ(parse_palette(text, "x.txt"), default_palette());
  EXPECT_FALSE(is_ramp_spec(format_gpl(default_palette()), "x.gpl"));
  EXPECT_FALSE(is_ramp_spec("GIMP Palette\n# not a [[ramp]]\n", "x.gpl"));  // the first line decides
}

// ---- Bad files -----------------------------------------------------------------------

struct BadCase {
  std::string text, expected;
};

TEST(RampSpec, BadFilesNameFileLineAndWhatWasExpected) {
  const std::string good = "dark = \"#000000\"\nlit = \"#ffffff\"";
  // spec_text: ramp r's [[ramp]] is on line 2 + 5r, its name on 3 + 5r, the body next.
  const BadCase cases[] = {
      {spec_text(good, "", 15), "bad.toml:76: file ends after 15 ramps (expected exactly 16)"},
      {spec_text(good, "", 17), "bad.toml:82: a 17th ramp (expected exactly 16)"},
      {"gamma = 1\n", "bad.toml:2: no [[ramp]] tables (expected exactly 16)"},
      {spec_text("dark = \"#00000\"\nlit = \"#ffffff\""), "bad.toml:4: bad dark colour \"#00000\" (expected \"#rrggbb\""},
      {spec_text("dark = \"#00000g\"\nlit = \"#ffffff\""), "bad.toml:4: bad dark colour"},
      {spec_text("dark = [0, 0]\nlit = \"#ffffff\""), "bad.toml:4: dark colour has 2 values (expected"},
      {spec_text("dark = [0, 1.5, 0]\nlit = \"#ffffff\""), "bad.toml:4: dark colour channel is a number (expected"},
      {spec_text("dark = 7\nlit = \"#ffffff\""), "bad.toml:4: dark colour is an integer (expected"},
      {spec_text("dark = [0, 256, 0]\nlit = \"#ffffff\""), "bad.toml:4: dark colour channel 256 is out of range (expected"},
      {spec_text(good + "\ngamma = -1"), "bad.toml:6: gamma -1 is out of range (expected a number above 0 and at most 10)"},
      {spec_text(good + "\ngamma = \"2\""), "bad.toml:6: gamma is a string (expected a number"},
      {spec_text(good, "highlight = 1.5\n"), "bad.toml:1: highlight 1.5 is out of range (expected a number at least 0 and at most 1)"},
      {spec_text(good, "highlight_shades = 0\n"), "bad.toml:1: highlight_shades 0 is out of range (expected an integer 1..15)"},
      {spec_text("base = \"#ffffff\"\nfloor = 2"), "bad.toml:5: floor 2 is out of range"},
      {spec_text(good, "interpolation = \"cubic\"\n"), "bad.toml:1: bad interpolation (expected \"linear\" or \"srgb\")"},
      {spec_text(good, "dac6 = 1\n"), "bad.toml:1: dac6 is an integer (expected true or false)"},
      {spec_text(good, "colour = 3\n"), "bad.toml:1: unknown key 'colour' (expected [[ramp]] or a global option"},
      {spec_text(good + "\nhue = 3"), "bad.toml:6: unknown key 'hue' in ramp 0 (expected name, dark, lit"},
      {spec_text("lit = \"#ffffff\""), "bad.toml:2: ramp 'r0' has lit alone (expected dark and lit, or base [and floor], or shades)"},
      {spec_text("base = \"#ffffff\"\n" + good), "bad.toml:4: ramp 'r0' has both base and dark/lit"},
      {spec_text(""), "bad.toml:2: ramp 'r0' has no colours (expected"},
      {spec_text("shades = [\"#000000\"]"), "bad.toml:4: ramp 'r0' has 1 shades (expected exactly 16)"},
      {spec_text("shades = [\"#000000\"]\ngamma = 2"), "bad.toml:5: ramp 'r0' lists its shades, so only dac6 applies"},
      {"[[ramp]]\n" + good + "\n", "bad.toml:1: ramp 0 has no name"},
      {"[[ramp]]\nname = \"grey\"\nbase = \"#ffffff\"\n[[ramp]]\nname = \"", "bad.toml:5:"},  // truncated
      {"[[ramp]]\nname = \"grey\"\nbase = [255, 255,", "bad.toml:3:"},                   // truncated
      {"[[ramp]\n", "bad.toml:1:"},
      {"", "bad.toml:1: no [[ramp]] tables"},
  };
  for (const BadCase& c : cases) {
    const std::string message = error_of(c.text);
    EXPECT_TRUE(message.starts_with(c.expected)) << "got:      " << message << "\nexpected: " << c.expected
                                                 << "\nin:\n" << c.text;
  }
  // Duplicate names: the second "dup" is ramp 3's name, on line 3 + 5 * 3 = 18.
  std::string dup = spec_text(good);
  dup.replace(dup.find("\"r3\""), 4, "\"r1\"");
  EXPECT_EQ(error_of(dup), "bad.toml:18: duplicate ramp name 'r1' (expected unique names)");
  // A TOML error (a duplicate key) says what TOML expected and where.
  EXPECT_TRUE(error_of(spec_text(good + "\nlit = \"#000000\"")).starts_with("bad.toml:6:")) << error_of(spec_text(good + "\nlit = \"#000000\""));
  // Through load_palette too, with the path.
  EXPECT_THROW(parse_palette(spec_text(good, "", 3), "p.toml"), LoadError);
}

// ---- The swatch ----------------------------------------------------------------------

TEST(Swatch, SixteenBySixteenCellsOfThePaletteWithNames) {
  const Palette p = default_palette();
  const platform::RgbImage image = platform::render_swatch(p);
  ASSERT_EQ(image.rgb.size(), static_cast<size_t>(image.width) * image.height * 3);
  EXPECT_GE(image.width, 16 * platform::kSwatchCell);
  EXPECT_GE(image.height, 16 * platform::kSwatchRow);
  auto at = [&](int x, int y) {
    const uint8_t* q = &image.rgb[(static_cast<size_t>(y) * image.width + x) * 3];
    return Rgb{q[0], q[1], q[2]};
  };
  // Cell (r, s) is the right-aligned grid's centres: find each colour at its cell's centre.
  const int x0 = image.width - 4 - 16 * platform::kSwatchCell, y0 = image.height - 4 - 16 * platform::kSwatchRow;
  for (int r = 0; r < 16; ++r)
    for (int s = 0; s < 16; ++s)
      EXPECT_EQ(at(x0 + s * platform::kSwatchCell + 9, y0 + r * platform::kSwatchRow + 7), p.colors[palette_index(r, s)])
          << r << " " << s;
  // Names are drawn: the label column holds ink.
  int ink = 0;
  for (int y = y0; y < y0 + 16 * platform::kSwatchRow; ++y)
    for (int x = 0; x < x0; ++x) ink += at(x, y) == (Rgb{224, 224, 224});
  EXPECT_GT(ink, 16 * 20);
}

}  // namespace
}  // namespace mode13
