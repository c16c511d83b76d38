// The GLFW window target, in the order of GLFW's triangle-opengl.c: error callback, init,
// checked window creation, callbacks; the loop is the app's. GLFW loads libGL itself
// (dlopen) and the presenter takes GL through glfwGetProcAddress, so nothing here links
// libGL (see offscreen_osmesa.cpp).
#include <GLFW/glfw3.h>
#ifdef __EMSCRIPTEN__
#include <emscripten/html5.h>
#endif

#include <algorithm>
#include <cctype>
#include <string>

#include "mode13/platform/window.hpp"

namespace mode13::platform {
namespace {

std::string g_last_error;  // GLFW reports errors through a plain function: no user pointer

void on_error(int, const char* description) { g_last_error = description ? description : "?"; }

}  // namespace

struct Window::Impl {
  GLFWwindow* window = nullptr;
  bool dragging = false;
  double last_x = 0, last_y = 0;
  int windowed_x = 0, windowed_y = 0, windowed_w = 0, windowed_h = 0;
};

Window::Window() : impl_(std::make_unique<Impl>()) {}

std::unique_ptr<Window> Window::open(const std::string& title, int width, int height,
                                     std::string& error) {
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

  glfwSetKeyCallback(w, [](GLFWwindow* gw, int key, int, int action, int mods) {
    auto* win = static_cast<Window*>(glfwGetWindowUserPointer(gw));
    if (action == GLFW_RELEASE || !win->events.key) return;
    const bool alt = (mods & GLFW_MOD_ALT) != 0;
    switch (key) {
      case GLFW_KEY_ESCAPE: win->events.key(Key::Escape, alt); break;
      case GLFW_KEY_F11: win->events.key(Key::F11, alt); break;
      case GLFW_KEY_ENTER:
      case GLFW_KEY_KP_ENTER: win->events.key(Key::Enter, alt); break;
      case GLFW_KEY_LEFT: win->events.key(Key::Left, alt); break;
      case GLFW_KEY_RIGHT: win->events.key(Key::Right, alt); break;
      case GLFW_KEY_UP: win->events.key(Key::Up, alt); break;
      case GLFW_KEY_DOWN: win->events.key(Key::Down, alt); break;
      default: break;
    }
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

GlGetProc Window::get_proc() const {
  return [](const char* name) { return reinterpret_cast<GlProc>(glfwGetProcAddress(name)); };
}

void Window::swap_buffers() { glfwSwapBuffers(impl_->window); }
void Window::poll_events() { glfwPollEvents(); }
void Window::wait_events(double timeout) { glfwWaitEventsTimeout(timeout); }
double Window::time() const { return glfwGetTime(); }

}  // namespace mode13::platform
