#pragma once
// mode13/music.hpp — a tracker module (MOD, S3M, XM, IT, …) played by libopenmpt: a demo's
// music (docs/demos.md, "Music"), as samples for a sound device or a video.
//
// CONVENTIONS
//   Samples  16-bit stereo, left then right, kMusicRate sample frames a second. Counts and
//            positions are in sample frames (one left and one right value).
//   Play     the song once through (no repeat): length() is its duration; libopenmpt
//            may render a short tail past it (notes still dying away), then render()
//            gives silence, so a demo longer than its music ends in silence. Rendered from
//            the start, the same module gives the same samples on every run, however the
//            calls to render() cut them (libopenmpt's mixer at its defaults, without dither,
//            read in blocks of its own size).
//   Seek     exact in position: seek(s) makes position() s. A seek forward of at most
//            kExactSeekSamples renders the samples between and drops them, so what follows
//            is what a playback gives. Any other seek is libopenmpt's: it starts the row
//            that holds s with the notes it finds sounding there (not always as a playback
//            left them), and the samples from the row's start up to s are rendered and
//            dropped.
//   Clock    a demo's frame for the sample position p is floor(p * rate / kMusicRate)
//            (music_frame); a frame's first sample is the least p with that frame.
//   Misuse   an odd count to render(), a negative seek: std::invalid_argument; any call
//            but assignment on a Music moved from: std::logic_error.
//   Errors   not a module: LoadError "FILE: not a module libopenmpt can play (its reason)";
//            a file that cannot be read: LoadError "FILE: cannot read: …" (files.hpp); a
//            module longer than kMaxMusicSeconds: LoadError.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "mode13/timeline.hpp"  // Demo
#include "mode13/track.hpp"     // DemoClock

namespace mode13 {

inline constexpr int kMusicRate = 48000;
inline constexpr int kMusicChannels = 2;
inline constexpr int64_t kMaxMusicSeconds = 3 * 3600;
inline constexpr int64_t kExactSeekSamples = 2 * kMusicRate;
// Module files are small: 64 MiB is far above any tracker's.
inline constexpr size_t kMaxModuleFileBytes = size_t{64} << 20;

class Music {
 public:
  // A module file, or its bytes (`name` names it in messages).
  static Music load(const std::string& path);
  static Music parse(std::span<const uint8_t> bytes, const std::string& name);
  Music(Music&&) noexcept;
  Music& operator=(Music&&) noexcept;
  ~Music();

  const std::string& name() const { return name_; }
  std::string title() const;   // the module's own title ("" when it has none)
  int channels() const;        // the module's channels (4 for a ProTracker MOD)
  int64_t length() const;      // sample frames of the song, once through (rounded up)
  // The rows a second of the song's first row, at the speed and tempo that row sets: a
  // demo keyed at the module's rows gives its clock this (docs/demos.md, "Music").
  double rows_per_second() const { return rows_per_second_; }

  int64_t position() const { return position_; }  // the next sample frame render() gives
  // Fills `out` (interleaved, an even count) with the next out.size() / 2 sample frames.
  void render(std::span<int16_t> out);
  void seek(int64_t sample);  // 0 <= sample; past the end: silence from there

  // The module's place about position() (as libopenmpt has read: up to 512 sample frames
  // ahead): its order (position in the song), pattern and row.
  struct Place {
    int order = 0, pattern = 0, row = 0;
  };
  Place place() const;

 private:
  struct Impl;
  Music(std::unique_ptr<Impl> impl, std::string name);
  Impl& impl() const;  // std::logic_error once moved from
  std::unique_ptr<Impl> impl_;
  std::string name_;
  int64_t position_ = 0;
  double rows_per_second_ = 0;
};

// A demo file's music (demo.music, which must be set): a module that does not load is the
// demo file's bad input, LoadError "DEMO:LINE: music: FILE: …".
Music load_demo_music(const Demo& demo);

// The demo frame playing at sample frame `sample`, and the first sample frame of `frame`.
int64_t music_frame(const DemoClock& clock, int64_t sample);
int64_t frame_sample(const DemoClock& clock, int64_t frame);

}  // namespace mode13
