#pragma once
// mode13/platform/window.hpp (mode13::platform)
// The window target: a resizable GLFW window with a GL 2.1 context and vsync, its input
// turned into plain events and a key state to poll. The app sees no GLFW type.
//   Keys   the keys a demo uses: Escape, Enter, Space, Tab, Backspace, the arrows, Page Up
//          and Down, Home, End, F1..F12, A..Z, 0..9 (the main row; the keypad's Enter is
//          Enter), and Shift, Control and Alt (either side). Letters are by position on a
//          US keyboard (GLFW's key codes); typed text, layout-aware, comes through
//          WindowEvents::text.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mode13/present.hpp"

namespace mode13::platform {

enum class Key : uint8_t {
  Escape, F11, Enter, Left, Right, Up, Down,
  Space, Tab, Backspace, PageUp, PageDown, Home, End,
  F1, F2, F3, F4, F5, F6, F7, F8, F9, F10, F12,
  A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z,
  Num0, Num1, Num2, Num3, Num4, Num5, Num6, Num7, Num8, Num9,
  Shift, Control, Alt,
};
inline constexpr int kKeyCount = static_cast<int>(Key::Alt) + 1;

// "Escape", "F11", "A", "0", ... (for messages and key bindings).
const char* key_name(Key key);

struct WindowEvents {
  std::function<void(Key key, bool alt)> key;             // pressed or repeated (any Key)
  std::function<void(char32_t codepoint)> text;           // typed characters (layout-aware)
  std::function<void(double dx, double dy)> drag;         // left-button drag, screen pixels
  std::function<void(const std::string& path)> drop;      // a file dropped on the window
  std::function<void()> refresh;                          // the contents must be drawn again
};

class Window {
 public:
  // Opens a window of about width x height (shrunk to fit the screen), its context current
  // on this thread. Returns null with `error` set when there is no display to open it on.
  // std::invalid_argument for a side outside 1..kMaxImageSide; GlError for anything else.
  static std::unique_ptr<Window> open(const std::string& title, int width, int height,
                                      std::string& error);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  bool should_close() const;
  void close();
  void toggle_fullscreen();
  // The framebuffer's size in pixels (differs from the window's on HiDPI screens).
  void framebuffer_size(int& width, int& height) const;
  // The context for a Presenter (lost when the window is destroyed).
  GlContext get_proc() const;
  // Makes the window's context current on this thread again (after another one was).
  void make_current();
  void swap_buffers();
  // Handles the events that arrived (callbacks of `events`, the key state below).
  void poll_events();
  // Sleeps until an event arrives or `timeout` seconds pass (0..1e6; std::invalid_argument
  // otherwise), then handles the events.
  void wait_events(double timeout);
  double time() const;  // seconds since the window opened

  // Whether the key is held down, as of the last poll_events or wait_events.
  bool key_down(Key key) const;
  // Whether the key went down during the last poll_events or wait_events (a key pressed and
  // released between two polls counts; a held key's repeats do not).
  bool key_pressed(Key key) const;

  WindowEvents events;

 private:
  Window();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
