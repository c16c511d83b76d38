#pragma once
// mode13/present.hpp — the presenter: shows a 320x200 index frame through OpenGL, in a
// GLFW window or an OSMesa offscreen buffer (two targets, one presenter).
//
// CONVENTIONS
//   The CPU looks each index up in the palette into a 320x200 RGBA texture, which a
//   fragment shader samples nearest, so every output pixel is exactly one palette colour.
//   A frame equal to the last one drawn (same palette) is not uploaded again.
//   Aspect    Display4x3: mode 13h's display, pixels 1.2x taller than wide, the image 4:3.
//             Square: square pixels, the image 16:10 (320x200 at 1:1).
//   Letterbox the image is the largest rectangle of the aspect that fits the target,
//             centred (left and top get the smaller half of any odd margin); the bars are
//             black. Rect is in target pixels, row 0 at the top.
//   Scaling   target pixel (x, y) inside the image rectangle R shows frame pixel
//             (floor((x - R.x + 1/2) * 320 / R.width), floor((y - R.y + 1/2) * 200 / R.height)),
//             which is plain pixel replication at integer multiples.
//   GL        the presenter calls OpenGL only through function pointers from the target's
//             get-proc-address (glfwGetProcAddress, OSMesaGetProcAddress): the same compiled
//             code serves both, and the executable links neither libGL nor libOSMesa (see
//             src/platform/offscreen_osmesa.cpp for why that matters). GL 2.1, GLSL 1.20;
//             the browser build (MODE13_GLES): WebGL 2, GLES 3.0, GLSL ES 3.00.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13 {

enum class Aspect { Display4x3, Square };

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  friend constexpr bool operator==(Rect, Rect) = default;
};

// The image rectangle inside a width x height target (integers only).
Rect letterbox(int width, int height, Aspect aspect);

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

// The palette that maps index i to (i, i, i): presenting through it and reading the red
// channel back gives the scaled index image (GIF capture).
Palette index_palette();

class Presenter {
 public:
  // Loads the GL entry points of the context current on this thread, builds the shader and
  // the textures. Throws GlError.
  explicit Presenter(const GlGetProc& get_proc);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Takes effect at the next draw (no GL call).
  void set_palette(const Palette& palette);

  // Clears the width x height framebuffer to black and draws the frame letterboxed.
  // Returns the image rectangle.
  Rect draw(const Frame& frame, int width, int height, Aspect aspect);

  // Waits until the GL has drawn everything (glFinish).
  void finish();

  // Reads the framebuffer back (after glFinish), top row first.
  RgbImage read_rgb(int width, int height);

  // "GL_RENDERER (GL_VERSION)", for messages.
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13
