#pragma once
// mode13/platform/loop.hpp (mode13::platform)
// A demo's main loop: a clock that counts frames at a fixed rate (70 a second by default,
// VGA mode 13h's refresh rate: docs/design.md, "Time"), a frame limiter, and the keys
// pressed while waiting for each frame.
//   FixedStep  the clock alone, given the time: frame n is due at start + n / rate. It never
//              runs more than max_steps frames behind: a stall (a breakpoint, a slow frame)
//              moves the start on instead of asking for a burst of catch-up steps.
//   MainLoop   the clock on a Window: next() sleeps until the next frame is due (handling
//              events meanwhile), so a loop of next(), draw, present runs at the rate and
//              no faster, whatever the display's refresh; false once the window should close.
//   Times are seconds, steady (Window::time()). A rate is 1..1000 frames a second and
//   max_steps 1..1000 (std::invalid_argument naming either otherwise).
#include <array>
#include <cstdint>

#include "mode13/platform/window.hpp"

namespace mode13::platform {

inline constexpr int kVgaRateHz = 70;

class FixedStep {
 public:
  explicit FixedStep(int rate_hz = kVgaRateHz, int max_steps = 7);

  // The time the clock starts at: frame 0 is due then.
  void start(double now);
  // The frames that fell due by `now` since the last call (0 when none; at most max_steps),
  // added to frame(). Starts the clock at `now` on the first call (returning 1: frame 0).
  int advance(double now);
  // Frames counted so far, less one: the frame to draw (0 after the first advance).
  int64_t frame() const { return frames_ - 1; }
  // When the next frame falls due.
  double next_due() const;
  int rate() const { return rate_; }

 private:
  int rate_, max_steps_;
  bool started_ = false;
  double start_ = 0;
  int64_t frames_ = 0;  // frames due so far (0..)
};

class MainLoop {
 public:
  explicit MainLoop(Window& window, int rate_hz = kVgaRateHz, int max_steps = 7);

  // Waits until the next frame is due, handling the window's events, then returns whether
  // to go on (false once the window should close; Escape closes it unless
  // close_on_escape is false).
  bool next();
  // The demo's clock: the frame to draw now (0, 1, 2, ... at the rate; frames a slow
  // machine could not show are skipped, never slowed down).
  int64_t frame() const { return clock_.frame(); }
  // Frames that fell due since the previous next() (1 normally; more after a slow frame):
  // how many fixed steps a simulation takes.
  int steps() const { return steps_; }
  // Seconds per frame (1 / rate).
  double step_seconds() const { return 1.0 / clock_.rate(); }

  // Held now; pressed (went down) while waiting for this frame.
  bool key_down(Key key) const { return window_.key_down(key); }
  bool key_pressed(Key key) const;

  bool close_on_escape = true;

 private:
  Window& window_;
  FixedStep clock_;
  int steps_ = 0;
  std::array<bool, kKeyCount> pressed_{};
};

}  // namespace mode13::platform
