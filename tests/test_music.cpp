// Music (music.hpp): a module's samples from libopenmpt, exact seeking, silence past the
// end, the clock's frames and samples, and the demo file's `music` key. The module is made
// here, a ProTracker MOD of one pattern, so that the test owns every byte of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <vector>

#include "mode13/music.hpp"
#include "mode13/timeline.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

// A 4-channel "M.K." MOD: one pattern of 64 rows at 120 BPM, speed 6 (8 rows a second, so
// 8 s), a looped square wave played on channel `c` at row 16 c, a period a channel.
std::vector<uint8_t> tiny_mod() {
  std::vector<uint8_t> m(20 + 31 * 30 + 2 + 128 + 4, 0);
  std::memcpy(m.data(), "tiny test", 9);
  constexpr int kSampleBytes = 64;
  uint8_t* s = m.data() + 20;  // sample 1
  std::memcpy(s, "square", 6);
  s[22] = 0, s[23] = kSampleBytes / 2;  // length in words, big-endian
  s[25] = 64;                           // volume
  s[26] = 0, s[27] = 0;                 // loop start
  s[28] = 0, s[29] = kSampleBytes / 2;  // loop length in words
  uint8_t* song = m.data() + 20 + 31 * 30;
  song[0] = 1;    // one position
  song[1] = 127;  // restart (unused)
  std::memcpy(song + 2 + 128, "M.K.", 4);
  std::vector<uint8_t> pattern(64 * 4 * 4, 0);
  auto cell = [&](int row, int channel) { return pattern.data() + (row * 4 + channel) * 4; };
  cell(0, 0)[2] = 0x0f, cell(0, 0)[3] = 6;    // F06: speed 6
  cell(0, 1)[2] = 0x0f, cell(0, 1)[3] = 120;  // F78: 120 BPM
  const int periods[4] = {428, 381, 339, 285};  // C-2, D-2, E-2, G-2
  for (int c = 0; c < 4; ++c) {
    uint8_t* e = cell(16 * c, c);
    e[0] = static_cast<uint8_t>(periods[c] >> 8);
    e[1] = static_cast<uint8_t>(periods[c] & 0xff);
    e[2] = static_cast<uint8_t>(1 << 4 | e[2]);  // sample 1 (low nibble in the third byte)
  }
  m.insert(m.end(), pattern.begin(), pattern.end());
  for (int i = 0; i < kSampleBytes; ++i) m.push_back(i < kSampleBytes / 2 ? 0x60 : 0xa0);
  return m;
}

std::vector<int16_t> samples(Music& music, int64_t frames) {
  std::vector<int16_t> out(static_cast<size_t>(frames) * kMusicChannels);
  music.render(out);
  return out;
}

TEST(Music, ReadsAModuleAndRendersTheSameSamplesEveryTime) {
  const std::vector<uint8_t> bytes = tiny_mod();
  Music a = Music::parse(bytes, "tiny.mod");
  EXPECT_EQ(a.channels(), 4);
  EXPECT_EQ(a.title(), "tiny test");
  EXPECT_EQ(a.length(), 8 * kMusicRate);  // 64 rows at 8 a second
  EXPECT_DOUBLE_EQ(a.rows_per_second(), 8);  // F06 and F78: speed 6 at 120 BPM
  const std::vector<int16_t> first = samples(a, a.length());
  EXPECT_EQ(a.position(), a.length());
  Music b = Music::parse(bytes, "tiny.mod");
  EXPECT_EQ(samples(b, b.length()), first);
  // The same whatever the reads: a video takes a frame's samples (685 or 686 at 70 frames a
  // second), a sound device its buffer's.
  for (int64_t piece : {685, 1, 4096, 333}) {
    SCOPED_TRACE(piece);
    Music c = Music::parse(bytes, "tiny.mod");
    std::vector<int16_t> pieces;
    while (c.position() < c.length()) {
      const std::vector<int16_t> got = samples(c, std::min(piece, c.length() - c.position()));
      pieces.insert(pieces.end(), got.begin(), got.end());
    }
    EXPECT_EQ(pieces, first);
  }
  // Silent until channel 0's note at row 0, then sounding: nothing is all zeros.
  EXPECT_TRUE(std::any_of(first.begin(), first.end(), [](int16_t v) { return v != 0; }));
}

TEST(Music, PastTheEndIsSilence) {
  Music music = Music::parse(tiny_mod(), "tiny.mod");
  samples(music, music.length() + kMusicRate);  // the song, and the tail libopenmpt gives
  const std::vector<int16_t> after = samples(music, kMusicRate / 2);
  EXPECT_TRUE(std::all_of(after.begin(), after.end(), [](int16_t v) { return v == 0; }));
  EXPECT_EQ(music.position(), music.length() + kMusicRate * 3 / 2);
  music.seek(music.length() * 1000);  // far past the end: at once, silent
  EXPECT_EQ(music.position(), music.length() * 1000);
  const std::vector<int16_t> far = samples(music, 100);
  EXPECT_TRUE(std::all_of(far.begin(), far.end(), [](int16_t v) { return v == 0; }));
}

bool same_as_playback(const std::vector<int16_t>& got, const std::vector<int16_t>& all, int64_t at) {
  return std::equal(got.begin(), got.end(), all.begin() + at * kMusicChannels);
}

TEST(Music, SeeksExactlyInPositionAndForwardInSamples) {
  const std::vector<uint8_t> bytes = tiny_mod();
  Music whole = Music::parse(bytes, "tiny.mod");
  const std::vector<int16_t> all = samples(whole, whole.length());
  Music music = Music::parse(bytes, "tiny.mod");
  // Short steps forward, mid-row and on rows: the samples of a playback.
  for (int64_t at : {int64_t{1}, int64_t{6000}, int64_t{7001}, int64_t{50000}, int64_t{50700 + kExactSeekSamples}}) {
    SCOPED_TRACE(at);
    music.seek(at);
    EXPECT_EQ(music.position(), at);
    EXPECT_TRUE(same_as_playback(samples(music, 700), all, at));
  }
  // Back and far: libopenmpt's seek, exact in position; back to the start, exact in samples.
  for (int64_t at : {int64_t{250001}, int64_t{100000}, int64_t{383999}, int64_t{0}}) {
    SCOPED_TRACE(at);
    music.seek(at);
    EXPECT_EQ(music.position(), at);
    samples(music, 1);
    EXPECT_EQ(music.position(), at + 1);
    if (at == 0) EXPECT_TRUE(same_as_playback(samples(music, 4000), all, 1));
  }
  // Mid-row, far back: in the row that holds it (row 16 starts at 96000), not the next.
  music.seek(300000);
  music.seek(100000);
  EXPECT_EQ(music.place().row, 16);
}

TEST(Music, PlacesTheSongInOrdersAndRows) {
  Music music = Music::parse(tiny_mod(), "tiny.mod");
  samples(music, kMusicRate * 5 / 2);  // 2.5 s: row 20
  const Music::Place place = music.place();
  EXPECT_EQ(place.order, 0);
  EXPECT_EQ(place.pattern, 0);
  EXPECT_EQ(place.row, 20);
}

TEST(Music, RefusesWhatIsNotAModule) {
  const std::vector<uint8_t> text(2000, 'x');
  try {
    Music::parse(text, "notes.txt");
    FAIL() << "parsed";
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt: not a module"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Music::load("/nonexistent/song.mod"), LoadError);
  Music music = Music::parse(tiny_mod(), "tiny.mod");
  std::vector<int16_t> odd(3);
  EXPECT_THROW(music.render(odd), std::invalid_argument);
  EXPECT_THROW(music.seek(-1), std::invalid_argument);
  Music taken = std::move(music);
  EXPECT_EQ(taken.channels(), 4);
  std::vector<int16_t> pair(2);
  EXPECT_THROW(music.render(pair), std::logic_error);  // NOLINT(bugprone-use-after-move): the misuse tested
  EXPECT_THROW(static_cast<void>(music.length()), std::logic_error);
}

TEST(Music, FramesAndSamplesOfTheClockAreInverse) {
  for (int32_t rate : {70, 25, 50, 60, 1, 7, 1000}) {
    const DemoClock clock{8, 1, rate};
    for (int64_t f = 0; f < 5000; ++f) {
      const int64_t s = frame_sample(clock, f);
      ASSERT_EQ(music_frame(clock, s), f) << rate;
      if (f > 0) ASSERT_EQ(music_frame(clock, s - 1), f - 1) << rate;
    }
  }
  EXPECT_EQ(frame_sample(DemoClock{8, 1, 70}, 1400), 20 * kMusicRate);
}

TEST(Music, ADemoFileNamesItsModuleBesideItself) {
  Warnings warnings;
  const std::string part = "[[part]]\nlength = 8\n[part.scene]\n[[part.scene.object]]\nshape = \"cube\"\n";
  const Demo demo = parse_demo("music = \"song.mod\"\n" + part, "/some/folder/demo.toml", warnings);
  EXPECT_EQ(std::filesystem::path(demo.music), std::filesystem::path("/some/folder/song.mod"));
  EXPECT_EQ(demo.music_line, 1);
  EXPECT_TRUE(parse_demo(part, "demo.toml", warnings).music.empty());
  EXPECT_THROW(parse_demo("music = 3\n" + part, "demo.toml", warnings), LoadError);
  EXPECT_THROW(parse_demo("music = \"\"\n" + part, "demo.toml", warnings), LoadError);
}

}  // namespace
}  // namespace mode13
