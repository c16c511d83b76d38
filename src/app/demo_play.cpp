// demo_play.cpp — `mode13 demo DEMO.toml`: a demo file (timeline.hpp) played in a window at
// its rate, from the clock: the frame shown is the one for the time elapsed, so a slow frame
// is skipped over, not slowed. The overlay (part, frame, time and a bar of the timeline with
// its parts) is drawn onto a copy of the frame, so that a frame whose geometry did not
// change is not drawn again, and one identical to the last is not even uploaded.
//
// With music (the demo file's `music`), the clock is the sound: the frame shown is
// music_frame of the sample frame the device plays (platform/audio.hpp), and pausing,
// stepping and seeking move the music with the picture. At the end the last frame holds
// and the sound stops. Without a sound device (or with --mute) the demo plays silent on the
// window's clock, saying so once.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "mode13/files.hpp"
#include "mode13/music.hpp"
#include "mode13/platform/overlay.hpp"
#include "mode13/platform/window.hpp"
#include "commands.hpp"
#include "demo_overlay.hpp"
#include "mode13/present.hpp"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#include "../web/audio_web.hpp"
#else
#include "mode13/platform/audio.hpp"
#endif

namespace mode13::app {
namespace {

using platform::Key;

constexpr double kSeekSeconds = 1;

#ifdef __EMSCRIPTEN__
using Sound = web::WebSound;
#else
using Sound = platform::AudioOut;
#endif

// The demo's music, loaded before any window opens: a module that does not load is the demo
// file's bad input (LoadError naming both). The browser has no Music: its sound is fetched.
#ifdef __EMSCRIPTEN__
struct Module {};  // nothing: the page fetches the module's sound itself (audio_web.hpp)
std::optional<Module> load_music(const Demo&) { return Module{}; }
#else
using Module = Music;
std::optional<Module> load_music(const Demo& demo) { return load_demo_music(demo); }
#endif

// The music from sample frame `sample` on a sound device, paused; null with `why` set when
// there is none.
std::unique_ptr<Sound> open_sound(Module music, const Demo& demo, int64_t sample, std::string& why) {
#ifdef __EMSCRIPTEN__
  (void)music;
  return web::WebSound::open(demo.music, sample, why);
#else
  music.seek(sample);
  // A buffer shorter than a frame, so that the clock never steps over one.
  const int buffer = std::clamp(static_cast<int>(std::bit_floor(static_cast<unsigned>(kMusicRate / demo.clock.rate))),
                                64, platform::kAudioBufferFrames);
  return platform::AudioOut::open(std::move(music), why, buffer);
#endif
}

constexpr const char* kDemoHelp =
    "Space pause  , . step a frame\n"
    "Left Right seek a second\n"
    "Up Down next/previous part\n"
    "H overlay  Esc quit";

class Player {
 public:
  Player(const PlayDemo& options, Warnings& warnings) : options_(options), player_(options.path, warnings) {
    if (!player_.demo().music.empty() && !options_.mute) music_ = load_music(player_.demo());
  }

  // Opens the window and the sound. kExitOk, or kExitBadInput with no display.
  int start() {
    const Demo& demo = player_.demo();
    if (!options_.log_frames.empty()) OutputFiles{}.add(options_.log_frames, "");  // a path that cannot be written: now
    std::string no_display;
    window_ = platform::Window::open("mode13 — " + options_.path, 4 * kFrameWidth, 3 * kFrameWidth, no_display);
    if (!window_) {
      std::cerr << "mode13 demo: no display to open a window on (" << no_display << ").\n"
                << "To render without a display, use mode13 capture, e.g.\n"
                << "  mode13 capture --demo " << options_.path << " --out demo.gif\n";
      return kExitBadInput;
    }
    presenter_ = std::make_unique<Presenter>(window_->get_proc());
    window_->events.key = [this](Key k, bool) { on_key(k); };
    window_->events.text = [this](char32_t c) { on_text(c); };
    window_->events.refresh = [this] { dirty_ = true; };
    paused_ = options_.paused;
    overlay_ = options_.no_overlay ? 2 : 0;
    position_ = static_cast<double>(std::min(options_.start_frame, demo.frames - 1));
    if (music_) {
      std::string why;
      sound_ = open_sound(std::move(*music_), demo, frame_sample(demo.clock, static_cast<int64_t>(position_)), why);
      music_.reset();
      if (!sound_) std::cerr << "mode13 demo: no sound (" << why << "); the demo plays silent" << std::endl;
      if (sound_ && !paused_) sound_->resume();
    }
    last_ = window_->time();
    return kExitOk;
  }

  // One turn of the loop: shows the frame for the clock's time, if it is new. False once
  // the loop should end (the window closed, --quit-after passed).
  bool step() {
    const Demo& demo = player_.demo();
    if (window_->should_close()) return false;
    const double now = window_->time();
    if (options_.quit_after > 0 && now >= options_.quit_after) return false;
#ifdef __EMSCRIPTEN__
    follow_web_sound();
#endif
    int64_t sample = -1;  // the sound's clock, when it is the demo's
    if (!paused_) {
      if (sound_ && sound_->playing()) {
        sample = sound_->position();
        position_ = static_cast<double>(music_frame(demo.clock, sample));
      } else {
        position_ += (now - last_) * demo.clock.rate;
      }
    }
    last_ = now;
    if (position_ >= static_cast<double>(demo.frames)) {  // the end: hold the last frame, silent
      position_ = static_cast<double>(demo.frames - 1);
      set_paused(true);
    }
    const int64_t n = static_cast<int64_t>(position_);
    if (n != shown_ || dirty_) {
      if (n != shown_ && !options_.log_frames.empty())
        frame_log_ += std::to_string(n) + " " + std::to_string(sample) + "\n";
      show(n);
      if (first_) {
        std::cout << "mode13 demo: playing " << options_.path << " (" << demo.parts.size() << " parts, "
                  << demo.frames << " frames at " << demo.clock.rate << " a second) through "
                  << presenter_->renderer() << sound_line() << "; press H for the keys" << std::endl;
        first_ = false;
      }
      window_->poll_events();
#ifndef __EMSCRIPTEN__
      // --stall (for tests): a slow frame, which the clock must skip over.
      if (options_.stall > 0) std::this_thread::sleep_for(std::chrono::duration<double>(options_.stall));
#endif
    } else {
#ifdef __EMSCRIPTEN__
      window_->poll_events();  // the browser calls step once an animation frame
#else
      // Nothing new to show: wait for the next frame's time, or for a key when paused.
      window_->wait_events(paused_ ? 0.25 : 0.5 / demo.clock.rate);
#endif
    }
    return true;
  }

  int run() {
    if (const int status = start(); status != kExitOk) return status;
    while (step()) {
    }
    sound_.reset();
    presenter_.reset();
    window_.reset();
    if (!options_.log_frames.empty()) write_file_atomically(options_.log_frames, frame_log_);
    return kExitOk;
  }

 private:
  void show(int64_t n) {
    const DemoPlayer::Step step = player_.show(n);
    const bool changed = shown_ < 0 || step != DemoPlayer::Step::Skipped;
    shown_ = n;
#ifdef __EMSCRIPTEN__
    EM_ASM({ Module.mode13Frame = $0; }, static_cast<double>(n));  // for the page's tests and scripts
#endif
    if (changed || overlay_ < 2 || dirty_) {
      // The overlay on a copy: the drawn frame stays as the pipeline left it.
      *screen_ = player_.frame();
      draw_overlay(n);
      presenter_->set_palette(player_.palette());
      int width = 0, height = 0;
      window_->framebuffer_size(width, height);
      presenter_->draw(*screen_, width, height, Aspect::Display4x3);
      window_->swap_buffers();
    }
    dirty_ = false;
  }

  void draw_overlay(int64_t n) {
    if (overlay_ == 2) return;
    const Demo& demo = player_.demo();
    const int64_t row = row_at(demo.clock, n);
    int part = -1;
    for (size_t p = 0; p < demo.parts.size(); ++p)
      if (demo.parts[p].start <= row && row < demo.parts[p].start + demo.parts[p].length) part = static_cast<int>(p);
    char status[160];
    std::snprintf(status, sizeof status, "%.24s  frame %" PRId64 "/%" PRId64 "\n%.2f s  row %" PRId64 "%s",
                  part < 0 ? "(gap)" : demo.parts[static_cast<size_t>(part)].name.c_str(), n, demo.frames - 1,
                  static_cast<double>(n) / demo.clock.rate, row, paused_ ? "  paused" : "");
    platform::draw_text(*screen_, 2, 2, status, kInk, kShadow);
    if (overlay_ == 1) platform::draw_text(*screen_, 2, 2 + 3 * platform::kTextLineHeight, kDemoHelp, kInk, kShadow);
    // The timeline: a bar across the bottom, a tick at each part's start, filled to now.
    const int y = kFrameHeight - 6, left = 4, width = kFrameWidth - 8;
    const int64_t rows = std::max<int64_t>(demo.rows(), 1);
    const int filled = static_cast<int>(static_cast<int64_t>(width) * std::min(row, rows) / rows);
    for (int x = 0; x < width; ++x) {
      uint8_t* pixels = screen_->row(y) + left + x;
      pixels[0] = x < filled ? kInk : static_cast<uint8_t>(palette_index(0, 6));
      screen_->row(y + 1)[left + x] = pixels[0];
    }
    for (const DemoPart& p : demo.parts) {
      const int x = left + static_cast<int>(static_cast<int64_t>(width) * p.start / rows);
      for (int dy = -2; dy <= 3; ++dy) screen_->row(y + dy)[x] = kInk;
    }
  }

  // " with its music through SDL's DRIVER", or what stands in for it.
  std::string sound_line() const {
    const Demo& demo = player_.demo();
    if (demo.music.empty()) return "";
    if (options_.mute) return ", muted";
    if (!sound_) return ", silent";
#ifdef __EMSCRIPTEN__
    return ", its music through Web Audio once it loads";
#else
    return ", with its music through SDL's " + sound_->driver() + " driver (buffers of " +
           std::to_string(sound_->buffer_frames()) + " sample frames)";
#endif
  }

#ifdef __EMSCRIPTEN__
  // The browser's sound comes late (fetched, decoded, then a click or a key lets it play):
  // until then the demo plays on the window's clock, and the sound starts at the frame the
  // demo has reached.
  void follow_web_sound() {
    if (!sound_) return;
    switch (sound_->state()) {
      case Sound::State::Loading: return;
      case Sound::State::Failed:
        std::cerr << "mode13 demo: no sound (" << sound_->failed() << "); the demo plays silent" << std::endl;
        sound_.reset();
        return;
      case Sound::State::Waiting:
        if (!asked_) std::cout << "mode13 demo: click the page or press a key for the music" << std::endl;
        asked_ = true;
        return;
      case Sound::State::Ready:
        if (paused_ || sound_->playing()) return;
        sound_->seek(frame_sample(player_.demo().clock, static_cast<int64_t>(position_)));
        sound_->resume();
        if (!heard_) std::cout << "mode13 demo: the music plays, through Web Audio" << std::endl;
        heard_ = true;
        return;
    }
  }
#endif

  void set_paused(bool paused) {
    paused_ = paused;
    if (sound_) paused ? sound_->pause() : sound_->resume();
  }

  // Makes frame `frame` the clock's, and the music's position its first sample frame.
  void move_to(double frame) {
    const Demo& demo = player_.demo();
    position_ = std::clamp(frame, 0.0, static_cast<double>(demo.frames - 1));
    if (sound_) sound_->seek(frame_sample(demo.clock, static_cast<int64_t>(position_)));
    dirty_ = true;
  }

  void seek(double frames) { move_to(position_ + frames); }

  // The start of the part `step` parts from the one playing (+1 next, -1 previous: back to
  // this one's start when it is more than a second in).
  void jump_part(int step) {
    const Demo& demo = player_.demo();
    const int64_t row = row_at(demo.clock, static_cast<int64_t>(position_));
    int at = 0;
    for (size_t p = 0; p < demo.parts.size(); ++p)
      if (demo.parts[p].start <= row) at = static_cast<int>(p);
    const int64_t start = frame_at(demo.clock, demo.parts[static_cast<size_t>(at)].start);
    if (step < 0 && position_ - static_cast<double>(start) > demo.clock.rate) step = 0;
    at = std::clamp(at + step, 0, static_cast<int>(demo.parts.size()) - 1);
    move_to(static_cast<double>(frame_at(demo.clock, demo.parts[static_cast<size_t>(at)].start)));
  }

  void on_key(Key key) {
    const double second = player_.demo().clock.rate * kSeekSeconds;
    switch (key) {
      case Key::Escape: window_->close(); break;
      case Key::F11: window_->toggle_fullscreen(); break;
      case Key::Left: seek(-second); break;
      case Key::Right: seek(second); break;
      case Key::Up: jump_part(1); break;
      case Key::Down: jump_part(-1); break;
      default: break;
    }
  }

  void on_text(char32_t c) {
    switch (c) {
      case ' ': set_paused(!paused_); dirty_ = true; break;
      case ',': set_paused(true); seek(-1); break;
      case '.': set_paused(true); seek(1); break;
      case 'h': case 'H': overlay_ = (overlay_ + 1) % 3; dirty_ = true; break;
      default: break;
    }
  }

  const PlayDemo options_;
  DemoPlayer player_;
  std::unique_ptr<platform::Window> window_;
  std::unique_ptr<Presenter> presenter_;
  std::unique_ptr<Frame> screen_ = std::make_unique<Frame>();  // the frame and its overlay
  std::optional<Module> music_;   // the demo's music until the sound device has it
  std::unique_ptr<Sound> sound_;  // the music playing, when there is a device
  std::string frame_log_;         // --log-frames: "FRAME SAMPLE" a frame shown
  double position_ = 0;  // the demo's clock, in frames
  int64_t shown_ = -1;
  double last_ = 0;       // the window's time at the last step
  bool paused_ = false, dirty_ = true, first_ = true;
  bool asked_ = false, heard_ = false;  // the browser: asked for a click, the music started
  int overlay_ = 0;  // 0 the status and bar, 1 and the keys, 2 nothing
};

}  // namespace

int play_demo(const PlayDemo& options) {
  Warnings warnings;
  auto player = std::make_unique<Player>(options, warnings);
  print_warnings(warnings);
#ifdef __EMSCRIPTEN__
  // The browser calls step once an animation frame; play_demo returns at once and the
  // player lives on with the page. A throw in a step ends the loop with its message.
  if (const int status = player->start(); status != kExitOk) return status;
  emscripten_set_main_loop_arg(
      [](void* self) {
        Player& p = *static_cast<Player*>(self);
        bool more = true;
        if (run_reporting("demo", [&] { more = p.step(); return kExitOk; }) != kExitOk || !more)
          emscripten_cancel_main_loop();
      },
      player.release(), 0, false);
  return kExitOk;
#else
  return player->run();
#endif
}

}  // namespace mode13::app
