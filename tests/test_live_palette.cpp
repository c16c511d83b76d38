// test_live_palette.cpp — the demo's live palette without a window: a new file is used at
// the next poll (the demo polls before each frame it draws), a broken one is never
// half-applied, and the ramp editor's edits and write-back.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "support.hpp"
#include "mode13/files.hpp"
#include "mode13/frame.hpp"
#include "mode13/live_palette.hpp"

namespace mode13 {
namespace {

using testing::TempDir;

std::string spec_with_red(const std::string& red) {
  std::string text(default_ramp_spec_text());
  const std::string old = "base = \"#dc2828\"";
  text.replace(text.find(old), old.size(), "base = \"" + red + "\"");
  return text;
}

// Writes a file as an editor would, and moves its time on: file times are coarse (a few
// ms), so two writes in a row may share one, and the watcher goes by time and size.
void write(const std::string& path, const std::string& text) {
  const auto before = std::filesystem::exists(path) ? std::filesystem::last_write_time(path)
                                                    : std::filesystem::file_time_type{};
  { std::ofstream(path, std::ios::binary) << text; }
  if (std::filesystem::last_write_time(path) <= before)
    std::filesystem::last_write_time(path, before + std::chrono::milliseconds(10));
}

TEST(LivePalette, ANewFileIsUsedAtTheNextPoll) {
  TempDir dir;
  const std::string path = dir / "live.toml";
  write(path, spec_with_red("#dc2828"));
  LivePalette live(path);
  EXPECT_EQ(live.palette(), default_palette());
  EXPECT_FALSE(live.poll());  // nothing changed

  write(path, spec_with_red("#ff0000"));
  const auto change = live.poll();
  ASSERT_TRUE(change);
  EXPECT_FALSE(change->error);
  EXPECT_EQ(change->message, "palette reloaded from " + path);
  EXPECT_EQ(live.palette().colors[palette_index(1, 15)], (Rgb{255, 0, 0}));
  EXPECT_FALSE(live.poll());
}

TEST(LivePalette, ABrokenFileKeepsTheOldPaletteAndSaysWhy) {
  TempDir dir;
  const std::string path = dir / "live.toml";
  write(path, spec_with_red("#ff0000"));
  LivePalette live(path);
  const Palette good = live.palette();
  const std::string broken[] = {
      spec_with_red("#ff00"),                                          // bad colour
      spec_with_red("#ff0000").substr(0, 400),                         // truncated
      spec_with_red("#ff0000") + "\n[[ramp]]\nname = \"x\"\nbase = \"#000000\"\n",  // 17 ramps
      "GIMP Palette\n0 0 0\n",                                         // 1 colour
  };
  for (const std::string& text : broken) {
    write(path, text);
    const auto change = live.poll();
    ASSERT_TRUE(change);
    EXPECT_TRUE(change->error);
    EXPECT_TRUE(change->message.starts_with(path + ":")) << change->message;
    EXPECT_TRUE(change->message.ends_with("(keeping the old palette)")) << change->message;
    EXPECT_EQ(live.palette(), good);
  }
  write(path, spec_with_red("#00ff00"));  // fixed: applies again
  ASSERT_TRUE(live.poll());
  EXPECT_EQ(live.palette().colors[palette_index(1, 15)], (Rgb{0, 255, 0}));
  std::filesystem::remove(path);  // gone: says so, keeps the palette
  const auto gone = live.poll();
  ASSERT_TRUE(gone);
  EXPECT_TRUE(gone->error);
  EXPECT_EQ(live.palette().colors[palette_index(1, 15)], (Rgb{0, 255, 0}));
}

TEST(LivePalette, AGplFileIsFollowedToo) {
  TempDir dir;
  const std::string path = dir / "p.gpl";
  write(path, format_gpl(default_palette()));
  LivePalette live(path);
  Palette changed = default_palette();
  changed.colors[palette_index(2, 3)] = Rgb{1, 2, 3};
  write(path, format_gpl(changed));
  ASSERT_TRUE(live.poll());
  EXPECT_EQ(live.palette(), changed);
}

TEST(LivePalette, EditsChangeTheRampAtOnce) {
  LivePalette live;  // the built-in palette
  live.nudge(1, RampEnd::Lit, 0, 4);    // red's lit red 220 -> 224
  live.nudge(1, RampEnd::Lit, 1, -100); // green 40 -> 0 (clamped)
  EXPECT_EQ(live.palette().colors[palette_index(1, 15)], (Rgb{224, 0, 40}));
  EXPECT_EQ(live.spec().ramps[1].form, RampForm::Base);  // the lit end keeps a base ramp
  EXPECT_EQ(live.end_colour(1, RampEnd::Dark), live.palette().colors[palette_index(1, 0)]);
  live.nudge(1, RampEnd::Dark, 2, 8);   // dark blue: becomes an ends ramp
  EXPECT_EQ(live.spec().ramps[1].form, RampForm::Ends);
  EXPECT_EQ(live.palette().colors[palette_index(1, 0)], live.end_colour(1, RampEnd::Dark));
  EXPECT_EQ(live.palette().colors[palette_index(1, 0)].b, default_palette().colors[palette_index(1, 0)].b + 8);
  const Rgb mid = live.palette().colors[palette_index(1, 7)];
  live.nudge_gamma(1, 1.1);
  EXPECT_DOUBLE_EQ(live.gamma(1), 1.1);
  EXPECT_LT(live.palette().colors[palette_index(1, 7)].r, mid.r);  // gamma > 1 darkens the middle
  // Other ramps are untouched.
  for (int i = 0; i < 256; ++i)
    if (i / 16 != 1) {
      EXPECT_EQ(live.palette().colors[i], default_palette().colors[i]);
    }
}

TEST(LivePalette, WritesTheSpecBackAndAPaletteFileGetsASpecBesideIt) {
  TempDir dir;
  const std::string spec = dir / "mine.toml";
  write(spec, std::string(default_ramp_spec_text()));
  LivePalette live(spec);
  live.nudge(3, RampEnd::Lit, 2, 12);
  EXPECT_EQ(live.write_spec(), spec);
  EXPECT_FALSE(live.poll());  // its own write is no change
  EXPECT_EQ(load_palette(spec), live.palette());

  const std::string gpl = dir / "p.gpl";
  write(gpl, format_gpl(default_palette()));
  write(dir / "p.toml", "someone else's file");
  LivePalette from_gpl(gpl);
  EXPECT_FALSE(from_gpl.is_spec());
  from_gpl.nudge(0, RampEnd::Dark, 0, 20);
  const std::string written = from_gpl.write_spec();
  EXPECT_EQ(written, dir / "p-1.toml");  // p.toml exists: not overwritten
  EXPECT_EQ(testing::read_file(dir / "p.toml"), "someone else's file");
  EXPECT_TRUE(from_gpl.is_spec());
  EXPECT_EQ(from_gpl.path(), written);  // from now on the spec is followed
  EXPECT_EQ(load_palette(written), from_gpl.palette());
  EXPECT_EQ(load_palette(gpl), default_palette());  // the .gpl is left alone
  EXPECT_EQ(spec_path_for(""), "mode13-palette.toml");
  EXPECT_EQ(spec_path_for("a/b.toml"), "a/b.toml");
}

}  // namespace
}  // namespace mode13
