#pragma once
// mode13/platform/window.hpp (mode13::platform)
// The window target: a resizable GLFW window with a GL 2.1 context and vsync, its input
// turned into a few plain events. The app sees no GLFW type.
#include <functional>
#include <memory>
#include <string>

#include "mode13/present.hpp"

namespace mode13::platform {

enum class Key { Escape, F11, Enter, Left, Right, Up, Down };

struct WindowEvents {
  std::function<void(Key key, bool alt)> key;             // pressed or repeated
  std::function<void(char32_t codepoint)> text;           // typed characters (layout-aware)
  std::function<void(double dx, double dy)> drag;         // left-button drag, screen pixels
  std::function<void(const std::string& path)> drop;      // a file dropped on the window
  std::function<void()> refresh;                          // the contents must be drawn again
};

class Window {
 public:
  // Opens a window of about width x height (shrunk to fit the screen), its context current
  // on this thread. Returns null with `error` set when there is no display to open it on.
  // Throws GlError for anything else.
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
  GlGetProc get_proc() const;
  void swap_buffers();
  void poll_events();
  // Sleeps until an event arrives or `timeout` seconds pass, then handles the events.
  void wait_events(double timeout);
  double time() const;  // seconds since the window opened

  WindowEvents events;

 private:
  Window();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
