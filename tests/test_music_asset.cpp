// Issue 27: the example music, assets/music/intro.mod (tools/make_module.cpp), as libopenmpt
// reads it: a 4-channel ProTracker module with its title and six named samples, exactly as
// long as the example demo (for Music too, to the sample), each of the demo's parts starting
// on a bar of its own, sound in every part, and an ending that fades. (That the file is the
// generator's output, byte for byte, is ctest's music_asset_is_generated.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <libopenmpt/libopenmpt.hpp>

#include "mode13/music.hpp"
#include "mode13/timeline.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

constexpr int kRate = 48000;
const std::string kModule = std::string(MODE13_SOURCE_DIR) + "/assets/music/intro.mod";
const std::string kDemo = std::string(MODE13_SOURCE_DIR) + "/assets/demos/intro.toml";

openmpt::module open_module() {
  const std::string bytes = testing::read_file(kModule);
  EXPECT_FALSE(bytes.empty()) << kModule;
  return openmpt::module(bytes.data(), bytes.size());
}

Demo example_demo() {
  Warnings warnings;
  return load_demo(kDemo, warnings);
}

// Seconds from the demo's start to `row`.
double seconds_at(const Demo& demo, int64_t row) {
  return static_cast<double>(row) * static_cast<double>(demo.clock.seconds) /
         static_cast<double>(demo.clock.rows);
}

// The root mean square of both channels over [from, to) seconds, rendered from the start
// as a player does (0 to 1 of full scale).
double rms(openmpt::module& module, double from, double to) {
  module.set_position_seconds(0);
  const int64_t first = std::llround(from * kRate), last = std::llround(to * kRate);
  std::vector<int16_t> buffer(2 * 4800);
  int64_t at = 0;
  double sum = 0;
  while (at < last) {
    const size_t got = module.read_interleaved_stereo(kRate, buffer.size() / 2, buffer.data());
    if (got == 0) break;
    for (size_t i = 0; i < got; ++i, ++at) {
      if (at < first || at >= last) continue;
      const double left = buffer[2 * i], right = buffer[2 * i + 1];
      sum += left * left + right * right;
    }
  }
  EXPECT_EQ(at, last) << "the module ended before " << to << " s";
  return std::sqrt(sum / (2.0 * static_cast<double>(last - first))) / 32768.0;
}

TEST(MusicAsset, IsAFourChannelProTrackerModuleWithItsSamples) {
  openmpt::module module = open_module();
  EXPECT_EQ(module.get_num_channels(), 4);
  EXPECT_EQ(module.get_metadata("title"), "mode13 intro");
  EXPECT_EQ(module.get_metadata("type"), "mod");
  const std::vector<std::string> names = module.get_sample_names();
  ASSERT_EQ(names.size(), 31u);  // a MOD's slots, used or not
  const std::vector<std::string> used(names.begin(), names.begin() + 6);
  EXPECT_EQ(used, (std::vector<std::string>{"kick", "snare", "hat", "bass", "chord", "lead"}));
  for (size_t i = 6; i < names.size(); ++i) EXPECT_EQ(names[i], "") << "slot " << i + 1;
}

TEST(MusicAsset, LastsAsLongAsTheDemo) {
  const Demo demo = example_demo();
  openmpt::module module = open_module();
  const double end = seconds_at(demo, demo.rows());
  EXPECT_NEAR(module.get_duration_seconds(), end, 0.001);
  // Played once through, it stops there, silent, without looping back to the start
  // (libopenmpt adds a silent tail of about 0.1 s as it ends a song).
  module.set_position_seconds(end - 1);
  std::vector<int16_t> buffer(2 * kRate);
  int64_t frames = 0, loud_after_end = 0;
  while (const size_t got = module.read_interleaved_stereo(kRate, kRate, buffer.data())) {
    for (size_t i = 0; i < 2 * got; ++i) {
      if (frames + static_cast<int64_t>(i / 2) >= kRate && buffer[i] != 0) ++loud_after_end;
    }
    frames += static_cast<int64_t>(got);
    ASSERT_LT(frames, 2 * kRate) << "still playing a second after its end";
  }
  EXPECT_GE(frames, kRate);
  EXPECT_LT(frames, kRate + kRate / 5);
  EXPECT_EQ(loud_after_end, 0);
}

// Music, as the demo's player and capture see it: the demo's frames in sample frames, exactly.
TEST(MusicAsset, MusicIsTheDemosLength) {
  const Demo demo = example_demo();
  const Music music = Music::load(kModule);
  EXPECT_EQ(music.title(), "mode13 intro");
  EXPECT_EQ(music.channels(), 4);
  EXPECT_EQ(music.length(), frame_sample(demo.clock, demo.frames));
  EXPECT_EQ(music_frame(demo.clock, music.length()), demo.frames);
  // The demo's rows are the module's: its clock is the pace the module's first row sets.
  EXPECT_DOUBLE_EQ(music.rows_per_second(), static_cast<double>(demo.clock.rows) / static_cast<double>(demo.clock.seconds));
}

// Each of the demo's parts starts at the beginning of a song position (a bar of its own),
// so the music changes where the pictures do. (libopenmpt seeks to the start of the row at
// or after a time.)
TEST(MusicAsset, EachPartOfTheDemoStartsABar) {
  const Demo demo = example_demo();
  ASSERT_EQ(demo.parts.size(), 3u);
  openmpt::module module = open_module();
  int previous_order = -1;
  std::vector<int16_t> buffer(2 * kRate / 100);
  for (const DemoPart& part : demo.parts) {
    module.set_position_seconds(seconds_at(demo, part.start));
    EXPECT_NEAR(module.get_position_seconds(), seconds_at(demo, part.start), 1e-6) << part.name;
    module.read_interleaved_stereo(kRate, buffer.size() / 2, buffer.data());  // 10 ms into the row
    EXPECT_EQ(module.get_current_row(), 0) << part.name;
    EXPECT_GT(module.get_current_order(), previous_order) << part.name;
    previous_order = module.get_current_order();
  }
}

TEST(MusicAsset, SoundsInEveryPartAndFadesAtTheEnd) {
  const Demo demo = example_demo();
  openmpt::module module = open_module();
  std::vector<double> levels;
  for (const DemoPart& part : demo.parts) {
    const double from = seconds_at(demo, part.start), to = seconds_at(demo, part.start + part.length);
    levels.push_back(rms(module, from, to));
    EXPECT_GT(levels.back(), 0.03) << part.name << " is close to silent";
  }
  const double end = seconds_at(demo, demo.rows());
  const double last_second = rms(module, end - 1, end);
  EXPECT_LT(last_second, levels[1] / 3) << "the ending does not fade";
  EXPECT_GT(last_second, 0.0) << "the last second is silent: the music ends early";
}

}  // namespace
}  // namespace mode13
