#pragma once
// audio_web.hpp — a demo's music in the browser, through Web Audio: the page has no libopenmpt,
// so it plays the module as the native build rendered it, MODULE.wav beside the module on
// the page's server (tools/web writes them with `mode13 music MODULE --out MODULE.wav`).
// The window player (demo_play.cpp) uses it as it uses platform::AudioOut natively.
//
// CONVENTIONS
//   Fetch     open() fetches and decodes the WAV in the background (an AudioBufferSourceNode
//             plays it): state() Loading, then Failed (failed() says why: a 404, a file that
//             does not decode) or Waiting.
//   Gesture   a browser lets a page make sound only after a click or a key (Waiting): the
//             first one anywhere on the page starts the AudioContext (Ready).
//   Clock     position() is the sample frame playing: the offset it started from plus the
//             AudioContext's time since, at kMusicRate (the context's currentTime, which
//             moves a render quantum, 128 frames, at a time); the output's own latency is
//             not counted, as natively.
//   Play      resume() starts the sound when Ready (else nothing: the player keeps its own
//             clock and calls again); pause() stops it where it is; seek() moves it.
#include <cstdint>
#include <memory>
#include <string>

namespace mode13::web {

class WebSound {
 public:
  // The module's sound from sample frame `sample`, paused. Never null in a browser with Web
  // Audio; null with `why` set without it.
  static std::unique_ptr<WebSound> open(const std::string& module, int64_t sample, std::string& why);
  ~WebSound();
  WebSound(const WebSound&) = delete;
  WebSound& operator=(const WebSound&) = delete;

  enum class State { Loading, Waiting, Ready, Failed };
  State state() const;
  // Why the sound cannot play (Failed), or "".
  std::string failed() const;
  int64_t position() const;
  void pause();
  void resume();
  bool playing() const;
  void seek(int64_t sample);

 private:
  WebSound() = default;
};

}  // namespace mode13::web
