// The OSMesa offscreen target.
//
// Why dlopen: libOSMesa exports the whole gl* API itself, and so does libGL. A binary that
// links both (the mode13 executable needs GLFW's window, which reaches libGL, and OSMesa's
// capture) gets one set of gl* symbols bound for both, and an OSMesa context then runs
// libGL's entry points, which know nothing of it. Debian's libglfw3 does not link libGL; it
// dlopens libGL.so.1 when a window is made. So this file dlopens libOSMesa.so.8 with
// RTLD_LOCAL, and every GL call of the presenter goes through OSMesaGetProcAddress: no
// gl* symbol of OSMesa's is ever in the global scope, and the two never meet (a process
// uses one or the other anyway). osmesa.h is included for its types and constants only.
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mode13/platform/offscreen.hpp"

namespace mode13::platform {
namespace {

constexpr const char* kOsmesaLibrary = "libOSMesa.so.8";

// The OSMesa calls the target needs, resolved from the library handle.
struct Osmesa {
  void* handle = nullptr;
  decltype(&::OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
  decltype(&::OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&::OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&::OSMesaGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&::OSMesaGetProcAddress) GetProcAddress = nullptr;
};

template <class F>
void resolve(void* handle, F& f, const char* name) {
  f = reinterpret_cast<F>(dlsym(handle, name));
  if (!f) throw GlError(std::string(kOsmesaLibrary) + " lacks " + name);
}

Osmesa open_osmesa() {
  Osmesa o;
  o.handle = dlopen(kOsmesaLibrary, RTLD_NOW | RTLD_LOCAL);
  if (!o.handle) {
    const char* why = dlerror();
    throw GlError(std::string("cannot load ") + kOsmesaLibrary + " (OSMesa, for offscreen "
                  "rendering; Debian: apt-get install libosmesa6): " + (why ? why : "?"));
  }
  resolve(o.handle, o.CreateContextAttribs, "OSMesaCreateContextAttribs");
  resolve(o.handle, o.DestroyContext, "OSMesaDestroyContext");
  resolve(o.handle, o.MakeCurrent, "OSMesaMakeCurrent");
  resolve(o.handle, o.GetCurrentContext, "OSMesaGetCurrentContext");
  resolve(o.handle, o.GetProcAddress, "OSMesaGetProcAddress");
  return o;
}

}  // namespace

struct Offscreen::Impl {
  Osmesa osmesa;
  OSMesaContext context = nullptr;
  int width = 0, height = 0;
  std::vector<unsigned char> buffer;  // RGBA, OSMesa's colour buffer
  GlContext gl;  // what presenters draw through; lost when the target goes
};

Offscreen::Offscreen(int width, int height, int depth_bits) : impl_(std::make_unique<Impl>()) {
  for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}})
    if (value < 1 || value > kMaxOffscreenSide)
      throw std::invalid_argument("Offscreen: " + std::string(name) + " " + std::to_string(value) +
                                  " is outside 1.." + std::to_string(kMaxOffscreenSide));
  if (depth_bits < 0 || depth_bits > 32)
    throw std::invalid_argument("Offscreen: depth_bits " + std::to_string(depth_bits) +
                                " is outside 0..32");
  Impl& m = *impl_;
  m.osmesa = open_osmesa();
  // A GL 2.1 compatibility context: the presenter's GLSL 1.20 needs no more.
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, depth_bits, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
  m.context = m.osmesa.CreateContextAttribs(attribs, nullptr);
  if (!m.context) {
    dlclose(m.osmesa.handle);
    throw GlError("OSMesa could not create a GL 2.1 context");
  }
  m.width = width;
  m.height = height;
  m.buffer.resize(static_cast<size_t>(width) * height * 4);
  if (!m.osmesa.MakeCurrent(m.context, m.buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    m.osmesa.DestroyContext(m.context);
    dlclose(m.osmesa.handle);
    throw GlError("OSMesa could not make a " + std::to_string(width) + "x" +
                  std::to_string(height) + " buffer current");
  }
  auto get = m.osmesa.GetProcAddress;
  auto current = m.osmesa.GetCurrentContext;
  OSMesaContext context = m.context;
  m.gl = GlContext::make(
      "offscreen target", [get](const char* name) { return reinterpret_cast<GlProc>(get(name)); },
      [current, context] { return current() == context; },
      [width, height](int& w, int& h) { w = width, h = height; });
}

Offscreen::~Offscreen() {
  impl_->gl.lose();
  impl_->osmesa.DestroyContext(impl_->context);
  // libOSMesa stays loaded: unloading a GL driver mid-process is asking for trouble (it
  // registers atexit handlers and thread-local state).
}

int Offscreen::width() const { return impl_->width; }
int Offscreen::height() const { return impl_->height; }

GlContext Offscreen::get_proc() const { return impl_->gl; }

void Offscreen::make_current() {
  Impl& m = *impl_;
  if (!m.osmesa.MakeCurrent(m.context, m.buffer.data(), GL_UNSIGNED_BYTE, m.width, m.height))
    throw GlError("OSMesa could not make the offscreen context current");
}

}  // namespace mode13::platform
