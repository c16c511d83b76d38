#pragma once
// mode13/platform/offscreen.hpp (mode13::platform)
// The offscreen target: an OSMesa context rendering into a buffer in memory (no display).
// libOSMesa is loaded at run time (dlopen), and GL reaches the presenter only through
// OSMesaGetProcAddress (docs/architecture.md, "The presenter", says why).
#include <memory>

#include "mode13/present.hpp"

namespace mode13::platform {

// The largest side of an offscreen buffer (OSMesa's own limit).
inline constexpr int kMaxOffscreenSide = 16384;

class Offscreen {
 public:
  // A width x height RGBA context (with a depth buffer of depth_bits, 0 for none), made
  // current on this thread. std::invalid_argument for a side outside 1..kMaxOffscreenSide or
  // depth_bits outside 0..32; GlError when OSMesa is missing or fails.
  Offscreen(int width, int height, int depth_bits = 0);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  int width() const;
  int height() const;
  // The context for a Presenter (lost when this target is destroyed).
  GlContext get_proc() const;
  // Makes this target's context current on this thread again (after another one was).
  void make_current();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
