#pragma once
// mode13/platform/audio.hpp (mode13::platform)
// A demo's music played through the default sound device (SDL2's audio subsystem alone: the
// window stays GLFW's). The device pulls the samples from the Music on its own thread.
//
// CONVENTIONS
//   Format    what music.hpp gives: kMusicRate sample frames a second of 16-bit stereo. The
//             device is asked for exactly that; when it runs otherwise SDL converts, so the
//             Music's samples are what the device is handed, unchanged.
//   Clock     position() is the first sample frame of the last buffer handed to the device:
//             the one it is playing. Before the first buffer, and after seek(s) until the
//             next, it is the position the Music was at (s). It moves in steps of
//             buffer_frames(); the device's own latency beyond its buffer (a few ms through
//             PulseAudio or ALSA) is not counted, as SDL2 does not report it.
//   Threads   one object, used from one thread; its Music is the device thread's while the
//             device is open, and seek() changes it under the device's lock. position() is
//             an atomic read and never waits.
//   Start     open() leaves the device paused: nothing plays until resume().
//   No device open() returns null with `why` saying why (no audio driver, or no device for
//             it). libasound's own complaints on stderr are silenced, so the caller's one
//             message is the only one.
//   Drivers   SDL's environment chooses: SDL_AUDIODRIVER (pulseaudio, alsa, pipewire, disk,
//             dummy, …); with disk, SDL_DISKAUDIOFILE names the file it writes the raw
//             samples to, at the pace of a device.
#include <cstdint>
#include <memory>
#include <string>

#include "mode13/music.hpp"

namespace mode13::platform {

// The device's buffer, in sample frames, by default: 10.7 ms, less than a frame at 70 a
// second, so the clock never steps over a whole frame of a demo at its default rate.
inline constexpr int kAudioBufferFrames = 512;

class AudioOut {
 public:
  // The default device, playing `music` from its position(), paused, with a buffer of about
  // `buffer_frames` sample frames (a power of two in 64..16384; std::invalid_argument
  // otherwise). Null, `why` set, when there is no device.
  static std::unique_ptr<AudioOut> open(Music music, std::string& why, int buffer_frames = kAudioBufferFrames);
  ~AudioOut();
  AudioOut(const AudioOut&) = delete;
  AudioOut& operator=(const AudioOut&) = delete;

  // The sample frame playing (Clock above).
  int64_t position() const;
  void pause();
  void resume();
  bool playing() const { return playing_; }
  // Seeks the music to sample frame `sample` (>= 0; std::invalid_argument otherwise): the
  // next buffer the device takes starts there.
  void seek(int64_t sample);

  int buffer_frames() const;   // the device's buffer, as SDL gave it
  std::string driver() const;  // SDL's name for the driver ("pulseaudio", "alsa", "disk", …)

 private:
  struct Impl;
  explicit AudioOut(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  bool playing_ = false;
};

}  // namespace mode13::platform
