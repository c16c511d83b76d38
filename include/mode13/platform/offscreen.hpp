#pragma once
// mode13/platform/offscreen.hpp (mode13::platform)
// The offscreen target: an OSMesa context rendering into a buffer in memory (no display).
// libOSMesa is loaded at run time (dlopen), and GL reaches the presenter only through
// OSMesaGetProcAddress; see offscreen_osmesa.cpp for why.
#include <memory>

#include "mode13/present.hpp"

namespace mode13::platform {

class Offscreen {
 public:
  // A width x height RGBA context (with a depth buffer of depth_bits, 0 for none), made
  // current on this thread. Throws GlError.
  Offscreen(int width, int height, int depth_bits = 0);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  int width() const;
  int height() const;
  GlGetProc get_proc() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
