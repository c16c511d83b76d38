// The GLFW window target, in the order of GLFW's triangle-opengl.c: error callback, init,
// checked window creation, callbacks; the loop is the app's. GLFW loads libGL itself
// (dlopen) and the presenter takes GL through glfwGetProcAddress, so nothing here links
// libGL (see offscreen_osmesa.cpp).
#include <GLFW/glfw3.h>
#ifdef __EMSCRIPTEN__
#include <emscripten/html5.h>
#endif

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <string>
#include <utility>

#include "mode13/platform/window.hpp"

namespace mode13::platform {
namespace {

std::string g_last_error;  // GLFW reports errors through a plain function: no user pointer

void on_error(int, const char* description) { g_last_error = description ? description : "?"; }

// GLFW's key code for each Key, in the enum's order.
constexpr std::array<int, kKeyCount> kGlfwKeys = {
    GLFW_KEY_ESCAPE, GLFW_KEY_F11, GLFW_KEY_ENTER, GLFW_KEY_LEFT, GLFW_KEY_RIGHT, GLFW_KEY_UP,
    GLFW_KEY_DOWN, GLFW_KEY_SPACE, GLFW_KEY_TAB, GLFW_KEY_BACKSPACE, GLFW_KEY_PAGE_UP,
    GLFW_KEY_PAGE_DOWN, GLFW_KEY_HOME, GLFW_KEY_END, GLFW_KEY_F1, GLFW_KEY_F2, GLFW_KEY_F3,
    GLFW_KEY_F4, GLFW_KEY_F5, GLFW_KEY_F6, GLFW_KEY_F7, GLFW_KEY_F8, GLFW_KEY_F9, GLFW_KEY_F10,
    GLFW_KEY_F12, GLFW_KEY_A, GLFW_KEY_B, GLFW_KEY_C, GLFW_KEY_D, GLFW_KEY_E, GLFW_KEY_F,
    GLFW_KEY_G, GLFW_KEY_H, GLFW_KEY_I, GLFW_KEY_J, GLFW_KEY_K, GLFW_KEY_L, GLFW_KEY_M,
    GLFW_KEY_N, GLFW_KEY_O, GLFW_KEY_P, GLFW_KEY_Q, GLFW_KEY_R, GLFW_KEY_S, GLFW_KEY_T,
    GLFW_KEY_U, GLFW_KEY_V, GLFW_KEY_W, GLFW_KEY_X, GLFW_KEY_Y, GLFW_KEY_Z, GLFW_KEY_0,
    GLFW_KEY_1, GLFW_KEY_2, GLFW_KEY_3, GLFW_KEY_4, GLFW_KEY_5, GLFW_KEY_6, GLFW_KEY_7,
    GLFW_KEY_8, GLFW_KEY_9, GLFW_KEY_LEFT_SHIFT, GLFW_KEY_LEFT_CONTROL, GLFW_KEY_LEFT_ALT};

// The Key of a GLFW key code (both sides of a modifier, the keypad's Enter), or -1.
int key_of(int glfw_key) {
  switch (glfw_key) {
    case GLFW_KEY_KP_ENTER: return static_cast<int>(Key::Enter);
    case GLFW_KEY_RIGHT_SHIFT: return static_cast<int>(Key::Shift);
    case GLFW_KEY_RIGHT_CONTROL: return static_cast<int>(Key::Control);
    case GLFW_KEY_RIGHT_ALT: return static_cast<int>(Key::Alt);
    default: break;
  }
  for (int k = 0; k < kKeyCount; ++k)
    if (kGlfwKeys[k] == glfw_key) return k;
  return -1;
}

constexpr std::array<const char*, kKeyCount> kKeyNames = {
    "Escape", "F11", "Enter", "Left", "Right", "Up", "Down", "Space", "Tab", "Backspace",
    "PageUp", "PageDown", "Home", "End", "F1", "F2", "F3", "F4", "F5", "F6", "F7", "F8", "F9",
    "F10", "F12", "A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O",
    "P", "Q", "R", "S", "T", "U", "V", "W", "X", "Y", "Z", "0", "1", "2", "3", "4", "5", "6",
    "7", "8", "9", "Shift", "Control", "Alt"};

int key_index(Key key, const char* call) {
  const int k = static_cast<int>(key);
  if (k < 0 || k >= kKeyCount)
    throw std::invalid_argument(std::string(call) + ": Key " + std::to_string(k) +
                                " is not a key (0.." + std::to_string(kKeyCount - 1) + ")");
  return k;
}

}  // namespace

const char* key_name(Key key) { return kKeyNames[key_index(key, "key_name")]; }

struct Window::Impl {
  GLFWwindow* window = nullptr;
  bool dragging = false;
  double last_x = 0, last_y = 0;
  int windowed_x = 0, windowed_y = 0, windowed_w = 0, windowed_h = 0;
  // Keys held (each side of a modifier on its own) and keys gone down during the last poll.
  std::array<uint8_t, kKeyCount> held{};
  std::array<bool, kKeyCount> pressed{};
  GlContext gl;  // what presenters draw through; lost when the window goes

  void begin_poll() { pressed.fill(false); }
};

Window::Window() : impl_(std::make_unique<Impl>()) {}

std::unique_ptr<Window> Window::open(const std::string& title, int width, int height,
                                     std::string& error) {
  for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}})
    if (value < 1 || value > kMaxImageSide)
      throw std::invalid_argument("Window::open: " + std::string(name) + " " + std::to_string(value) +
                                  " is outside 1.." + std::to_string(kMaxImageSide));
  glfwSetErrorCallback(on_error);
  if (!glfwInit()) {
    error = g_last_error.empty() ? "no display" : g_last_error;
    return nullptr;
  }
#ifdef __EMSCRIPTEN__
  // In the browser the window is the page's canvas, and the page sets its size.
  emscripten_get_canvas_element_size("#canvas", &width, &height);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);  // WebGL 2
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
#else
  // Fit the screen: the largest whole multiple of the request's 4:3 steps within 80% of it.
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
    if (const GLFWvidmode* mode = glfwGetVideoMode(monitor)) {
      while (width > 320 && (width > mode->width * 4 / 5 || height > mode->height * 4 / 5)) {
        width -= 320;
        height -= 240;
      }
    }
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
#endif
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  GLFWwindow* w = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!w) {
    const std::string why = g_last_error;
    glfwTerminate();
    throw GlError("cannot open a window with OpenGL 2.1: " + why);
  }
  std::unique_ptr<Window> self(new Window());
  self->impl_->window = w;
  glfwSetWindowUserPointer(w, self.get());
  glfwMakeContextCurrent(w);
  glfwSwapInterval(1);  // vsync

  self->impl_->gl = GlContext::make(
      "window", [](const char* name) { return reinterpret_cast<GlProc>(glfwGetProcAddress(name)); },
      [w] { return glfwGetCurrentContext() == w; },
      [w](int& fw, int& fh) { glfwGetFramebufferSize(w, &fw, &fh); });

  glfwSetKeyCallback(w, [](GLFWwindow* gw, int glfw_key, int, int action, int mods) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    const int k = key_of(glfw_key);
    if (k < 0) return;
    Impl& m = *win->impl_;
    // A modifier is held while either side is: count the sides down.
    const bool sided = glfw_key == GLFW_KEY_LEFT_SHIFT || glfw_key == GLFW_KEY_RIGHT_SHIFT ||
                       glfw_key == GLFW_KEY_LEFT_CONTROL || glfw_key == GLFW_KEY_RIGHT_CONTROL ||
                       glfw_key == GLFW_KEY_LEFT_ALT || glfw_key == GLFW_KEY_RIGHT_ALT ||
                       glfw_key == GLFW_KEY_ENTER || glfw_key == GLFW_KEY_KP_ENTER;
    if (action == GLFW_PRESS) {
      m.held[k] = sided ? static_cast<uint8_t>(std::min(m.held[k] + 1, 2)) : 1;
      m.pressed[k] = true;
    } else if (action == GLFW_RELEASE) {
      m.held[k] = m.held[k] > 0 ? static_cast<uint8_t>(m.held[k] - 1) : 0;
      return;
    }
    if (win->events.key) win->events.key(static_cast<Key>(k), (mods & GLFW_MOD_ALT) != 0);
  });
  glfwSetCharCallback(w, [](GLFWwindow* gw, unsigned codepoint) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    if (win->events.text) win->events.text(static_cast<char32_t>(codepoint));
  });
  glfwSetMouseButtonCallback(w, [](GLFWwindow* gw, int button, int action, int) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    win->impl_->dragging = action == GLFW_PRESS;
    glfwGetCursorPos(gw, &win->impl_->last_x, &win->impl_->last_y);
  });
  glfwSetCursorPosCallback(w, [](GLFWwindow* gw, double x, double y) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    Impl& m = *win->impl_;
    if (m.dragging && win->events.drag) win->events.drag(x - m.last_x, y - m.last_y);
    m.last_x = x;
    m.last_y = y;
  });
  glfwSetDropCallback(w, [](GLFWwindow* gw, int count, const char** paths) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    if (count == 0 || !win->events.drop) return;
    // An OBJ dropped with its .mtl (the browser's way of giving both): load the OBJ.
    const char* chosen = paths[0];
    for (int i = 0; i < count; ++i) {
      std::string name = paths[i];
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (name.size() >= 4 && name.compare(name.size() - 4, 4, ".obj") == 0) {
        chosen = paths[i];
        break;
      }
    }
    win->events.drop(chosen);
  });
  glfwSetWindowRefreshCallback(w, [](GLFWwindow* gw) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    if (win->events.refresh) win->events.refresh();
  });
  return self;
}

Window::~Window() {
  impl_->gl.lose();
  glfwDestroyWindow(impl_->window);
  glfwTerminate();
}

bool Window::should_close() const { return glfwWindowShouldClose(impl_->window); }
void Window::close() {
#ifndef __EMSCRIPTEN__  // a page is closed by the browser, not by a key (Esc)
  glfwSetWindowShouldClose(impl_->window, GLFW_TRUE);
#endif
}

void Window::toggle_fullscreen() {
#ifdef __EMSCRIPTEN__
  // The browser's own (F11) instead: the canvas keeps the size the page gave it.
#else
  Impl& m = *impl_;
  if (glfwGetWindowMonitor(m.window)) {
    glfwSetWindowMonitor(m.window, nullptr, m.windowed_x, m.windowed_y, m.windowed_w,
                         m.windowed_h, GLFW_DONT_CARE);
    return;
  }
  GLFWmonitor* monitor = glfwGetPrimaryMonitor();
  const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
  if (!mode) return;
  glfwGetWindowPos(m.window, &m.windowed_x, &m.windowed_y);
  glfwGetWindowSize(m.window, &m.windowed_w, &m.windowed_h);
  glfwSetWindowMonitor(m.window, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  glfwSwapInterval(1);  // some drivers drop the interval with the mode change
#endif
}

void Window::framebuffer_size(int& width, int& height) const {
  glfwGetFramebufferSize(impl_->window, &width, &height);
}

GlContext Window::get_proc() const { return impl_->gl; }
void Window::make_current() { glfwMakeContextCurrent(impl_->window); }

void Window::swap_buffers() { glfwSwapBuffers(impl_->window); }
void Window::poll_events() {
  impl_->begin_poll();
  glfwPollEvents();
}
void Window::wait_events(double timeout) {
  if (!(timeout >= 0 && timeout <= 1e6))
    throw std::invalid_argument("Window::wait_events: timeout " + std::to_string(timeout) +
                                " s is outside 0..1e6");
  impl_->begin_poll();
  glfwWaitEventsTimeout(timeout);
}
double Window::time() const { return glfwGetTime(); }

bool Window::key_down(Key key) const { return impl_->held[key_index(key, "Window::key_down")] > 0; }
bool Window::key_pressed(Key key) const {
  return impl_->pressed[key_index(key, "Window::key_pressed")];
}

}  // namespace mode13::platform
