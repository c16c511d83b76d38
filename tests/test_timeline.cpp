// The timeline (issue 25): Rocket's interpolations in integers against Rocket's own formulas,
// demo files and their messages, Rocket project files, and frames that depend on the frame
// number alone.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "mode13/timeline.hpp"
#include "support.hpp"

using namespace mode13;

namespace {

// Rocket's sync_get_val (lib/track.c), in double, on the same keys.
double rocket_value(const std::vector<TrackKey>& keys, double row) {
  if (keys.empty()) return 0;
  const auto value = [](const TrackKey& k) { return static_cast<double>(k.value) / kTrackOne; };
  const int irow = static_cast<int>(std::floor(row));
  int idx = -1;
  for (size_t k = 0; k < keys.size(); ++k)
    if (keys[k].row <= irow) idx = static_cast<int>(k);
  if (idx < 0) return value(keys.front());
  if (idx > static_cast<int>(keys.size()) - 2) return value(keys.back());
  const TrackKey &a = keys[idx], &b = keys[idx + 1];
  double t = (row - a.row) / (b.row - a.row);
  switch (a.interpolation) {
    case KeyInterpolation::Step: return value(a);
    case KeyInterpolation::Linear: break;
    case KeyInterpolation::Smooth: t = t * t * (3 - 2 * t); break;
    case KeyInterpolation::Ramp: t = std::pow(t, 2.0); break;
  }
  return value(a) + (value(b) - value(a)) * t;
}

std::string demo_error(const std::string& text) {
  Warnings warnings;
  try {
    parse_demo(text, "demo.toml", warnings);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

// One part of 16 rows at 8 a second; the top-level keys and the part's own keys are put in.
std::string one_part(const std::string& top = "", const std::string& part = "") {
  return "rows_per_second = 8\n" + top + "[[part]]\nname = \"one\"\nlength = 16\n" + part + R"([part.scene]
[[part.scene.object]]
name = "cube"
shape = "cube"
position = [0, 0, -3]
)";
}

}  // namespace

TEST(Track, RocketsRulesAtTheEdges) {
  const DemoClock clock{7, 1, 70};  // 10 frames a row
  EXPECT_EQ(track_value({}, clock, 100), 0);
  const std::vector<TrackKey> keys = {{4, 3 * kTrackOne, KeyInterpolation::Linear}, {8, 5 * kTrackOne, KeyInterpolation::Linear}};
  EXPECT_EQ(track_value(keys, clock, 0), 3 * kTrackOne);                      // before the first key
  EXPECT_EQ(track_value(keys, clock, frame_at(clock, 4)), 3 * kTrackOne);     // on it
  EXPECT_EQ(track_value(keys, clock, frame_at(clock, 6)), 4 * kTrackOne);     // halfway
  EXPECT_EQ(track_value(keys, clock, frame_at(clock, 8)), 5 * kTrackOne);     // the last
  EXPECT_EQ(track_value(keys, clock, frame_at(clock, 1000)), 5 * kTrackOne);  // after it
}

// Every interpolation, on random keys and clocks, at every row and between rows: within
// the bound track.hpp states of Rocket's double.
TEST(Track, EachInterpolationIsRocketsWithinItsRounding) {
  std::mt19937 rng(25);
  for (int round = 0; round < 200; ++round) {
    DemoClock clock{1 + static_cast<int64_t>(rng() % 64), 1 + static_cast<int64_t>(rng() % 4),
                    static_cast<int32_t>(round % 3 == 0 ? 70 : 1 + rng() % 120)};
    std::vector<TrackKey> keys;
    int row = static_cast<int>(rng() % 8);
    for (int k = 0; k < 8; ++k) {
      const double v = (static_cast<double>(rng() % 2000001) - 1e6) * (round % 2 ? 1 : 1e-3);
      keys.push_back({row, std::llround(v * kTrackOne), static_cast<KeyInterpolation>(rng() % 4)});
      row += 1 + static_cast<int>(rng() % 40);
    }
    const int64_t last = frame_at(clock, row + 4);
    for (int64_t f = 0; f <= last; ++f) {
      const double exact = rocket_value(keys, static_cast<double>(f) * clock.rows / (clock.rate * clock.seconds));
      double largest_step = 0;
      for (size_t k = 1; k < keys.size(); ++k)
        largest_step = std::max(largest_step, std::abs(static_cast<double>(keys[k].value - keys[k - 1].value)) / kTrackOne);
      const double got = static_cast<double>(track_value(keys, clock, f)) / kTrackOne;
      ASSERT_LE(std::abs(got - exact), largest_step * std::ldexp(1, -28) + std::ldexp(1, -17) + 1e-9)
          << "round " << round << " frame " << f << ": " << got << " against " << exact;
    }
  }
}

TEST(Track, AnglesWrapAndRound) {
  EXPECT_EQ(angle_from_track(0).raw, 0u);
  EXPECT_EQ(angle_from_track(90 * kTrackOne).raw, 1u << 30);
  EXPECT_EQ(angle_from_track(-90 * kTrackOne).raw, 3u << 30);
  EXPECT_EQ(angle_from_track(450 * kTrackOne).raw, 1u << 30);
  EXPECT_EQ(angle_from_track(1'000'000 * kTrackOne).raw, angle_from_track(280 * kTrackOne).raw);
}

TEST(DemoFile, BadInputNamesFileLineAndWhatWasExpected) {
  const std::string base = one_part();
  struct Case {
    std::string text, says;
  };
  const Case cases[] = {
      {base + "[[track]]\nname = \"cube:wobble\"\nkeys = [[0, 1]]\n", "demo.toml:10: unknown track \"cube:wobble\""},
      {base + "[[track]]\nname = \"sphere:x\"\nkeys = [[0, 1]]\n", "demo.toml:10: unknown track \"sphere:x\""},
      {base + "[[track]]\nname = \"cube:x\"\nkeys = [[4, 1], [2, 3]]\n", "demo.toml:12: cube:x has row 2 after row 4"},
      {base + "[[track]]\nname = \"cube:x\"\nkeys = [[4, 1], [4, 3]]\n", "demo.toml:12: cube:x has two keys on row 4"},
      {base + "[[track]]\nname = \"cube:x\"\nkeys = [[0, 20000]]\n", "demo.toml:12: cube:x value 20000 is out of range (expected a number from -10000 to 10000)"},
      {base + "[[track]]\nname = \"palette:fade\"\nkeys = [[0, 1.5]]\n", "palette:fade value 1.5 is out of range"},
      {base + "[[track]]\nname = \"cube:x\"\nkeys = [[0, 1, \"bouncy\"]]\n", "unknown interpolation \"bouncy\""},
      {base + "[[part]]\nstart = 10\nlength = 4\nscene = \"x.toml\"\n", "demo.toml:11: part \"part 2\" starts at row 10, inside the part before"},
      {base + "[[part]]\nstart = 20\nlength = 4\nscene = \"x.toml\"\n", "leaving rows 16 to 19 empty"},
      {one_part("bpm = 120\n"), "rows_per_second and bpm both given"},
      {base + "[[part]]\nlength = 4\n", "has no scene"},
      {"rows_per_second = 8\n", "no [[part]] tables"},
      {base + "[[part]]\nlength = 4\nfade_in = 3\nfade_out = 2\n[part.scene]\n[[part.scene.object]]\nshape = \"cube\"\n",
       "fades for 5 rows of its 4"},
      {one_part("wobble = 1\n"), "demo.toml:2: unknown key 'wobble'"},
      {one_part("", "wobble = 1\n"), "demo.toml:5: unknown key 'wobble' in [[part]]"},
  };
  for (const Case& c : cases) {
    const std::string message = demo_error(c.text);
    EXPECT_NE(message.find(c.says), std::string::npos) << c.says << "\n got: " << message;
    EXPECT_LT(message.size(), 400u);
  }
  EXPECT_EQ(demo_error(base), "");
}

// A Rocket project written by hand in the editor's format, all four interpolations: its
// values at every row and between rows are Rocket's.
TEST(Rocket, AProjectFileDrivesAPart) {
  const std::string rocket = R"(<?xml version="1.0" encoding="utf-8"?>
<sync rows="128">
  <tracks>
    <!-- one track per interpolation, and one the demo has no use for -->
    <track name="cube:x" folded="0" muteKeyCount="0" color="ffb27474">
      <key row="0" value="-1.5" interpolation="0"/>
      <key row="4" value="0.25" interpolation="1"/>
      <key row="12" value="1" interpolation="2"/>
      <key row="20" value="-0.5" interpolation="3"/>
      <key row="28" value="2" interpolation="0"/>
    </track>
    <track name="cube:yaw"><key row="0" value="0" interpolation="2"/><key row="32" value="360" interpolation="0"/></track>
    <track name="clear.r"><key row="0" value="0.5" interpolation="1"/></track>
  </tracks>
  <bookmarks><bookmark row="4"/></bookmarks>
</sync>
)";
  mode13::testing::TempDir dir;
  dir.write("sync.rocket", rocket);
  const std::string text = one_part("rocket = \"sync.rocket\"\n");
  Warnings warnings;
  const Demo demo = parse_demo(text, dir / "demo.toml", warnings);
  ASSERT_EQ(demo.tracks.size(), 2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("Rocket track \"clear.r\" animates nothing"), std::string::npos) << warnings[0];
  const std::vector<TrackKey>& keys = demo.tracks[0].keys;
  ASSERT_EQ(keys.size(), 5u);
  for (int64_t f = 0; f < demo.frames; ++f) {
    const double row = static_cast<double>(f) * 8 / 70;
    EXPECT_NEAR(static_cast<double>(track_value(keys, demo.clock, f)) / kTrackOne, rocket_value(keys, row), 1e-4) << f;
  }
  // And the part draws it: the cube's place is the track's.
  const DemoMeshes meshes = load_demo_meshes(demo, warnings);
  const DemoFrame at_row_8 = demo_frame(demo, meshes, frame_at(demo.clock, 8));
  ASSERT_EQ(at_row_8.items.size(), 1u);
  EXPECT_EQ(at_row_8.items[0].params.position->x, std::llround((0.25 + 0.75 * 0.5) * kTrackOne));

  const char* const broken[] = {"<sync><tracks><track><key row=\"0\" value=\"1\" interpolation=\"0\"/></track></tracks></sync>",
                                "<sync><tracks><track name=\"cube:x\"><key row=\"0\" value=\"x\" interpolation=\"0\"/></track></tracks></sync>",
                                "<sync><tracks><track name=\"cube:x\"><key row=\"0\" value=\"1\" interpolation=\"7\"/></track></tracks></sync>",
                                "<sync><tracks><track name=\"cube:x\">",
                                "<html></html>",
                                "GIMP Palette\n"};
  for (const char* bad : broken) {
    try {
      parse_rocket(bad, "bad.rocket");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const LoadError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.rocket:", 0), 0u) << e.what();
    }
  }
}

namespace {

std::string indices_of(const Demo& demo, const DemoMeshes& meshes, int64_t n, Frame& frame, DepthBuffer& depth,
                       Workspace& work) {
  const DemoFrame f = demo_frame(demo, meshes, n);
  render_scene(f.items, f.background, frame, depth, work, SceneSkips{.bounds = true, .relight = true, .background = true});
  return std::string(frame.pixels.begin(), frame.pixels.end());
}

}  // namespace

// Frame N drawn alone is frame N of a playback from the start, and a fade draws nothing new.
TEST(DemoFrames, AFrameAloneIsTheFrameOfAPlayback) {
  const std::string text = one_part("", "fade_in = 8\n") + R"([[part]]
name = "two"
length = 8
fade_out = 8
fade_colour = "#ffffff"
[part.scene]
light = { point = [1, 2, 0] }
[[part.scene.object]]
shape = "torus"
position = [0, 0, -4]
spin = [2, 1, 0]
[[track]]
name = "cube:yaw"
keys = [[0, 0, "smooth"], [16, 270]]
[[track]]
name = "light:x"
keys = [[16, -2, "linear"], [24, 2]]
)";
  Warnings warnings;
  const Demo demo = parse_demo(text, "two.toml", warnings);
  const DemoMeshes meshes = load_demo_meshes(demo, warnings);
  ASSERT_EQ(demo.frames, 210);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace playing;
  std::vector<std::string> played;
  for (int64_t n = 0; n < demo.frames; ++n) played.push_back(indices_of(demo, meshes, n, *frame, *depth, playing));
  for (int64_t n : {0, 1, 69, 70, 139, 140, 141, 209}) {
    Workspace fresh;
    EXPECT_EQ(indices_of(demo, meshes, n, *frame, *depth, fresh), played[static_cast<size_t>(n)]) << n;
  }
  // The fade in changes the palette frame by frame; the cube turns too, so it draws anew.
  const DemoFrame a = demo_frame(demo, meshes, 10), b = demo_frame(demo, meshes, 11);
  EXPECT_NE(a.palette, b.palette);
  EXPECT_FALSE(same_geometry(a, b));
  EXPECT_EQ(demo_frame(demo, meshes, 0).palette.colors[17], (Rgb{0, 0, 0}));  // from black
  EXPECT_EQ(demo_frame(demo, meshes, 209).part, 1);
}
