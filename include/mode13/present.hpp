#pragma once
// mode13/present.hpp — the presenter: shows a 320x200 index frame through OpenGL, in a
// GLFW window or an OSMesa offscreen buffer (two targets, one presenter).
//
// CONVENTIONS
//   The CPU looks each index up in the palette into a 320x200 RGBA texture, which a
//   fragment shader samples nearest, so every output pixel is exactly one palette colour.
//   A frame equal to the last one drawn (same palette) is not uploaded again.
//   Aspect, letterbox and scaling: aspect.hpp. The bars around the image are black.
//   GL        the presenter calls OpenGL only through function pointers from the target's
//             get-proc-address (glfwGetProcAddress, OSMesaGetProcAddress): the same compiled
//             code serves both, and the executable links neither libGL nor libOSMesa
//             (docs/architecture.md, "The presenter", says why that matters). GL 2.1,
//             GLSL 1.20; the browser build (MODE13_GLES): WebGL 2, GLES 3.0, GLSL ES 3.00.
//   Lifetime  a Presenter draws through a GlContext, which its window or offscreen target
//             marks gone when it is destroyed. Every call after that, and every call while
//             the target's context is not the one current on this thread, throws
//             std::logic_error saying so; destroying the Presenter then releases nothing of
//             GL's (the context took its objects with it, or keeps them until it goes).
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mode13/aspect.hpp"
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13 {

// A GL failure: no context, a shader that does not compile, a missing entry point.
struct GlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Top row first, 3 bytes a pixel.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

using GlProc = void (*)();
using GlGetProc = std::function<GlProc(const char* name)>;

// A GL context as a presenter sees it: its entry points, whether it still exists, whether it
// is current on the calling thread, and its framebuffer's size. Window::get_proc() and
// Offscreen::get_proc() give theirs; a program with a context of its own (SDL, Qt) makes one
// with make() and calls lose() before destroying that context. Copies share one state.
class GlContext {
 public:
  using IsCurrent = std::function<bool()>;
  using Size = std::function<void(int& width, int& height)>;
  // `name` ("window", "offscreen") is for messages.
  static GlContext make(std::string name, GlGetProc get_proc, IsCurrent is_current, Size size);

  // The entry point `name`, or null. Throws std::logic_error once the context is lost.
  GlProc operator()(const char* name) const;
  // Marks the context gone: every presenter drawing through it throws from now on.
  void lose() const;
  bool alive() const;
  bool current() const;  // alive and current on this thread
  void size(int& width, int& height) const;
  const std::string& name() const;
  // Throws std::logic_error naming `call` unless the context is alive and current here.
  void require(const char* call) const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

// The palette that maps index i to (i, i, i): presenting through it and reading the red
// channel back gives the scaled index image (GIF capture).
Palette index_palette();

class Presenter {
 public:
  // Loads the GL entry points of `context`, which must be current on this thread, builds
  // the shader and the textures. Throws GlError (no GL, a shader that does not compile) or
  // std::logic_error (the context is gone or not current).
  explicit Presenter(const GlContext& context);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Takes effect at the next draw (no GL call).
  void set_palette(const Palette& palette);

  // Clears the width x height framebuffer to black and draws the frame letterboxed.
  // Returns the image rectangle. std::invalid_argument when width or height is negative or
  // larger than the context's framebuffer.
  Rect draw(const Frame& frame, int width, int height, Aspect aspect);

  // Waits until the GL has drawn everything (glFinish).
  void finish();

  // Reads the framebuffer's bottom-left width x height pixels back (after glFinish), top
  // row first. std::invalid_argument unless 1 <= width, height <= the framebuffer's size.
  RgbImage read_rgb(int width, int height);

  // "GL_RENDERER (GL_VERSION)", for messages.
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13
