// music.cpp — Music (music.hpp) over libopenmpt's C++ interface.
#include "mode13/music.hpp"

#include <libopenmpt/libopenmpt.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mode13/files.hpp"

namespace mode13 {

// libopenmpt's last bit depends on how its output is cut into reads (a song read 685 sample
// frames at a time differs from one read 512 at a time in about one value in 5000), so it is
// always read in blocks of kBlock, whatever the caller asks for: every consumer, the sound
// device's and a video's, gets the same samples.
constexpr size_t kBlock = 512;

struct Music::Impl {
  std::ostringstream log;  // libopenmpt's warnings, which would go to std::clog
  openmpt::module module;
  int64_t length = 0;
  bool ended = false;  // the song has played through: silence from here
  std::vector<int16_t> block = std::vector<int16_t>(kBlock * kMusicChannels);
  size_t next = 0, filled = 0;  // block[next, filled) are still to be given (values)

  // Refills the block; false once the song has ended.
  bool refill() {
    next = 0;
    filled = ended ? 0 : module.read_interleaved_stereo(kMusicRate, kBlock, block.data()) * kMusicChannels;
    if (filled == 0) ended = true;
    return filled != 0;
  }

  Impl(std::span<const uint8_t> bytes)
      : module(bytes.data(), bytes.size(), log, {{"seek.sync_samples", "1"}, {"dither", "0"}}) {}
};

Music::Impl& Music::impl() const {
  if (!impl_) throw std::logic_error("Music: used after it was moved from");
  return *impl_;
}

Music::Music(std::unique_ptr<Impl> impl, std::string name) : impl_(std::move(impl)), name_(std::move(name)) {}
Music::Music(Music&&) noexcept = default;
Music& Music::operator=(Music&&) noexcept = default;
Music::~Music() = default;

Music Music::load(const std::string& path) {
  const std::string bytes = read_file(path, kMaxModuleFileBytes);
  return parse({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}, path);
}

Music Music::parse(std::span<const uint8_t> bytes, const std::string& name) {
  std::unique_ptr<Impl> impl;
  try {
    impl = std::make_unique<Impl>(bytes);
  } catch (const std::exception& e) {  // openmpt::exception, std::bad_alloc
    throw LoadError(name + ": not a module libopenmpt can play (" + e.what() + ")");
  }
  impl->module.set_repeat_count(0);
  const double seconds = impl->module.get_duration_seconds();
  if (!(seconds >= 0) || seconds > static_cast<double>(kMaxMusicSeconds))
    throw LoadError(name + ": a song of " + std::to_string(seconds) + " s, where at most " +
                    std::to_string(kMaxMusicSeconds) + " s is played");
  impl->length = static_cast<int64_t>(std::ceil(seconds * kMusicRate));
  // Row 1's time, as libopenmpt works it out from row 0's speed and tempo; then back to the
  // start, where a fresh module is (position 0 renders as it would).
  const double row = impl->module.set_position_order_row(0, 1);
  impl->module.set_position_order_row(0, 0);
  Music music(std::move(impl), name);
  music.rows_per_second_ = row > 0 ? 1 / row : 0;
  return music;
}

std::string Music::title() const { return impl().module.get_metadata("title"); }
int Music::channels() const { return impl().module.get_num_channels(); }
int64_t Music::length() const { return impl().length; }

void Music::render(std::span<int16_t> out) {
  if (out.size() % kMusicChannels != 0)
    throw std::invalid_argument("Music::render: " + std::to_string(out.size()) +
                                " values, not whole sample frames of two channels");
  Impl& m = impl();
  size_t done = 0;
  while (done < out.size() && (m.next < m.filled || m.refill())) {
    const size_t n = std::min(out.size() - done, m.filled - m.next);
    std::copy_n(m.block.begin() + static_cast<ptrdiff_t>(m.next), n, out.begin() + static_cast<ptrdiff_t>(done));
    m.next += n;
    done += n;
  }
  std::fill(out.begin() + static_cast<ptrdiff_t>(done), out.end(), int16_t{0});
  position_ += static_cast<int64_t>(out.size() / kMusicChannels);
}

void Music::seek(int64_t sample) {
  if (sample < 0) throw std::invalid_argument("Music::seek: sample " + std::to_string(sample) + " is before the start");
  Impl& m = impl();
  if (sample >= m.length) {  // past the song: nothing left to render
    m.next = m.filled = 0;
    m.ended = true;
    position_ = sample;
    return;
  }
  if (sample < position_ || sample - position_ > kExactSeekSamples) {
    // libopenmpt goes to the first row at or after the time asked: ask earlier until that
    // row starts at or before `sample`.
    m.ended = false;
    m.next = m.filled = 0;  // the block is the old position's
    const double seconds = static_cast<double>(sample) / kMusicRate;
    double back = 0, at = 0;
    for (;;) {
      at = m.module.set_position_seconds(std::max(0.0, seconds - back));
      if (at <= seconds || back >= seconds) break;
      back = back == 0 ? 0.25 : 2 * back;
    }
    position_ = std::min(sample, static_cast<int64_t>(std::llround(at * kMusicRate)));
  }
  std::vector<int16_t> dropped(static_cast<size_t>(sample - position_) * kMusicChannels);
  render(dropped);
}

Music load_demo_music(const Demo& demo) {
  try {
    return Music::load(demo.music);
  } catch (const LoadError& e) {
    throw LoadError(demo.source + ":" + std::to_string(demo.music_line) + ": music: " + e.what());
  }
}

Music::Place Music::place() const {
  const Impl& m = impl();
  return {m.module.get_current_order(), m.module.get_current_pattern(), m.module.get_current_row()};
}

}  // namespace mode13
