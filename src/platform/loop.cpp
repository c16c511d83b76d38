// The demo's clock and main loop (loop.hpp).
#include "mode13/platform/loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mode13::platform {
namespace {

int checked(const char* what, int value) {
  if (value < 1 || value > 1000)
    throw std::invalid_argument(std::string(what) + " " + std::to_string(value) + " is outside 1..1000");
  return value;
}

}  // namespace

FixedStep::FixedStep(int rate_hz, int max_steps)
    : rate_(checked("FixedStep: rate_hz", rate_hz)), max_steps_(checked("FixedStep: max_steps", max_steps)) {}

void FixedStep::start(double now) {
  started_ = true;
  start_ = now;
  frames_ = 0;
}

int FixedStep::advance(double now) {
  if (!std::isfinite(now)) throw std::invalid_argument("FixedStep::advance: the time is not finite");
  if (!started_) start(now);
  // Frames due by now: frame n at start + n / rate, so floor((now - start) rate) + 1.
  const int64_t due = static_cast<int64_t>(std::floor((now - start_) * rate_)) + 1;
  int64_t steps = due - frames_;
  if (steps <= 0) return 0;
  if (steps > max_steps_) {  // too far behind: drop the time, not the pace
    start_ += static_cast<double>(steps - max_steps_) / rate_;
    steps = max_steps_;
  }
  frames_ += steps;
  return static_cast<int>(steps);
}

double FixedStep::next_due() const { return start_ + static_cast<double>(frames_) / rate_; }

MainLoop::MainLoop(Window& window, int rate_hz, int max_steps)
    : window_(window), clock_(rate_hz, max_steps) {}

bool MainLoop::next() {
  pressed_.fill(false);
  auto poll = [&](double timeout) {
    if (timeout > 0)
      window_.wait_events(timeout);
    else
      window_.poll_events();
    for (int k = 0; k < kKeyCount; ++k) pressed_[k] = pressed_[k] || window_.key_pressed(static_cast<Key>(k));
  };
  poll(0);
  // The limiter: sleep (in the event wait) until the next frame is due.
  while ((steps_ = clock_.advance(window_.time())) == 0 && !window_.should_close())
    poll(clock_.next_due() - window_.time());
  if (close_on_escape && pressed_[static_cast<int>(Key::Escape)]) window_.close();
  return !window_.should_close();
}

bool MainLoop::key_pressed(Key key) const {
  const int k = static_cast<int>(key);
  if (k < 0 || k >= kKeyCount)
    throw std::invalid_argument("MainLoop::key_pressed: Key " + std::to_string(k) + " is not a key");
  return pressed_[k];
}

}  // namespace mode13::platform
