// The presenter's OpenGL code, shared by the window and the offscreen target. Every GL call
// goes through the Gl table, filled from the target's get-proc-address; this file never
// calls a gl* symbol directly (GL/gl.h is included for its types, constants and the
// prototypes that decltype names).
//
// Two GL dialects, chosen at build time: desktop GL 2.1 with GLSL 1.20 and a rectangle
// texture, or, with MODE13_GLES (the browser's WebGL 2), GLES 3.0 with GLSL ES 3.00 and a 2D
// texture read by texelFetch. Both fetch the same texel for every pixel.
#if MODE13_GLES
#include <GLES3/gl3.h>
#else
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#endif

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "mode13/present.hpp"

namespace mode13 {

struct GlContext::State {
  std::string name;
  GlGetProc get_proc;
  IsCurrent is_current;
  Size size;
  bool alive = true;
};

GlContext GlContext::make(std::string name, GlGetProc get_proc, IsCurrent is_current, Size size) {
  if (!get_proc || !is_current || !size)
    throw std::invalid_argument("GlContext::make: get_proc, is_current and size are all needed");
  GlContext c;
  c.state_ = std::make_shared<State>(
      State{std::move(name), std::move(get_proc), std::move(is_current), std::move(size), true});
  return c;
}

GlProc GlContext::operator()(const char* name) const {
  if (!alive()) throw std::logic_error("GL entry point " + std::string(name) + " asked of a lost context");
  return state_->get_proc(name);
}

void GlContext::lose() const {
  if (state_) state_->alive = false;
}
bool GlContext::alive() const { return state_ && state_->alive; }
bool GlContext::current() const { return alive() && state_->is_current(); }
void GlContext::size(int& width, int& height) const {
  width = height = 0;
  if (alive()) state_->size(width, height);
}
const std::string& GlContext::name() const {
  static const std::string none = "GL context";
  return state_ ? state_->name : none;
}

void GlContext::require(const char* call) const {
  if (!state_)
    throw std::logic_error(std::string(call) + ": no GL context (a default GlContext; take one "
                           "from Window::get_proc() or Offscreen::get_proc())");
  if (!state_->alive)
    throw std::logic_error(std::string(call) + ": its " + state_->name +
                           " was destroyed (destroy the Presenter before its target)");
  if (!state_->is_current())
    throw std::logic_error(std::string(call) + ": its " + state_->name +
                           "'s GL context is not current on this thread (make_current())");
}

Palette index_palette() {
  Palette p;
  for (int i = 0; i < 256; ++i) {
    const auto v = static_cast<uint8_t>(i);
    p.colors[i] = {v, v, v};
  }
  return p;
}

namespace {

// The entry points the presenter uses, each typed after its prototype.
struct Gl {
  decltype(&::glGetError) GetError = nullptr;
  decltype(&::glGetString) GetString = nullptr;
  decltype(&::glViewport) Viewport = nullptr;
  decltype(&::glClearColor) ClearColor = nullptr;
  decltype(&::glClear) Clear = nullptr;
  decltype(&::glDisable) Disable = nullptr;
  decltype(&::glPixelStorei) PixelStorei = nullptr;
  decltype(&::glReadPixels) ReadPixels = nullptr;
  decltype(&::glFinish) Finish = nullptr;
  decltype(&::glGenTextures) GenTextures = nullptr;
  decltype(&::glDeleteTextures) DeleteTextures = nullptr;
  decltype(&::glBindTexture) BindTexture = nullptr;
  decltype(&::glTexParameteri) TexParameteri = nullptr;
  decltype(&::glTexImage2D) TexImage2D = nullptr;
  decltype(&::glTexSubImage2D) TexSubImage2D = nullptr;
  decltype(&::glDrawArrays) DrawArrays = nullptr;
  decltype(&::glActiveTexture) ActiveTexture = nullptr;
  decltype(&::glGenBuffers) GenBuffers = nullptr;
  decltype(&::glDeleteBuffers) DeleteBuffers = nullptr;
  decltype(&::glBindBuffer) BindBuffer = nullptr;
  decltype(&::glBufferData) BufferData = nullptr;
  decltype(&::glCreateShader) CreateShader = nullptr;
  decltype(&::glDeleteShader) DeleteShader = nullptr;
  decltype(&::glShaderSource) ShaderSource = nullptr;
  decltype(&::glCompileShader) CompileShader = nullptr;
  decltype(&::glGetShaderiv) GetShaderiv = nullptr;
  decltype(&::glGetShaderInfoLog) GetShaderInfoLog = nullptr;
  decltype(&::glCreateProgram) CreateProgram = nullptr;
  decltype(&::glDeleteProgram) DeleteProgram = nullptr;
  decltype(&::glAttachShader) AttachShader = nullptr;
  decltype(&::glBindAttribLocation) BindAttribLocation = nullptr;
  decltype(&::glLinkProgram) LinkProgram = nullptr;
  decltype(&::glGetProgramiv) GetProgramiv = nullptr;
  decltype(&::glGetProgramInfoLog) GetProgramInfoLog = nullptr;
  decltype(&::glUseProgram) UseProgram = nullptr;
  decltype(&::glGetUniformLocation) GetUniformLocation = nullptr;
  decltype(&::glUniform1i) Uniform1i = nullptr;
  decltype(&::glUniform2f) Uniform2f = nullptr;
  decltype(&::glUniform4f) Uniform4f = nullptr;
  decltype(&::glVertexAttribPointer) VertexAttribPointer = nullptr;
  decltype(&::glEnableVertexAttribArray) EnableVertexAttribArray = nullptr;
};

template <class F>
void load(F& f, const GlGetProc& get_proc, const char* name) {
  f = reinterpret_cast<F>(get_proc(name));
  if (!f) throw GlError(std::string("OpenGL entry point ") + name + " is missing");
}

Gl load_gl(const GlGetProc& get_proc) {
  Gl gl;
  load(gl.GetError, get_proc, "glGetError");
  load(gl.GetString, get_proc, "glGetString");
  load(gl.Viewport, get_proc, "glViewport");
  load(gl.ClearColor, get_proc, "glClearColor");
  load(gl.Clear, get_proc, "glClear");
  load(gl.Disable, get_proc, "glDisable");
  load(gl.PixelStorei, get_proc, "glPixelStorei");
  load(gl.ReadPixels, get_proc, "glReadPixels");
  load(gl.Finish, get_proc, "glFinish");
  load(gl.GenTextures, get_proc, "glGenTextures");
  load(gl.DeleteTextures, get_proc, "glDeleteTextures");
  load(gl.BindTexture, get_proc, "glBindTexture");
  load(gl.TexParameteri, get_proc, "glTexParameteri");
  load(gl.TexImage2D, get_proc, "glTexImage2D");
  load(gl.TexSubImage2D, get_proc, "glTexSubImage2D");
  load(gl.DrawArrays, get_proc, "glDrawArrays");
  load(gl.ActiveTexture, get_proc, "glActiveTexture");
  load(gl.GenBuffers, get_proc, "glGenBuffers");
  load(gl.DeleteBuffers, get_proc, "glDeleteBuffers");
  load(gl.BindBuffer, get_proc, "glBindBuffer");
  load(gl.BufferData, get_proc, "glBufferData");
  load(gl.CreateShader, get_proc, "glCreateShader");
  load(gl.DeleteShader, get_proc, "glDeleteShader");
  load(gl.ShaderSource, get_proc, "glShaderSource");
  load(gl.CompileShader, get_proc, "glCompileShader");
  load(gl.GetShaderiv, get_proc, "glGetShaderiv");
  load(gl.GetShaderInfoLog, get_proc, "glGetShaderInfoLog");
  load(gl.CreateProgram, get_proc, "glCreateProgram");
  load(gl.DeleteProgram, get_proc, "glDeleteProgram");
  load(gl.AttachShader, get_proc, "glAttachShader");
  load(gl.BindAttribLocation, get_proc, "glBindAttribLocation");
  load(gl.LinkProgram, get_proc, "glLinkProgram");
  load(gl.GetProgramiv, get_proc, "glGetProgramiv");
  load(gl.GetProgramInfoLog, get_proc, "glGetProgramInfoLog");
  load(gl.UseProgram, get_proc, "glUseProgram");
  load(gl.GetUniformLocation, get_proc, "glGetUniformLocation");
  load(gl.Uniform1i, get_proc, "glUniform1i");
  load(gl.Uniform2f, get_proc, "glUniform2f");
  load(gl.Uniform4f, get_proc, "glUniform4f");
  load(gl.VertexAttribPointer, get_proc, "glVertexAttribPointer");
  load(gl.EnableVertexAttribArray, get_proc, "glEnableVertexAttribArray");
  return gl;
}

// A full-viewport quad; the viewport is the image rectangle.
// The frame arrives as a 320x200 RGBA texture (rectangle on desktop GL, 2D on GLES) (the palette already applied on the
// CPU: one fetch a fragment, not an index fetch and a dependent palette fetch, which costs
// llvmpipe about a third more at 640x480). Rectangle textures take texel coordinates and
// nearest sampling picks the texel a coordinate falls in; the shader maps gl_FragCoord to a
// texel index and samples that texel's centre, so that no texture unit's own coordinate
// rounding (often 8 fraction bits) can move the choice.
// u_origin = the image's left and top edge in window coordinates (origin bottom left), so
// t = distance from those edges = (p + 1/2) for target pixel p of the image, exactly.
// u_map = (320 / width, 200 / height, 1/2 / width, 1/2 / height), rounded to float.
// The exact value (320 t + 1/2) / width is an integer k plus 1/(2 width), or at least
// 1/(2 width) below the next integer (320 t is an integer), so its floor is
// floor((p + 1/2) * 320 / width), the rule of present.hpp. The float result t * u_map.x +
// u_map.z is off by at most three roundings near 320 (u_map.x's relative 2^-24 times
// t <= width, the product's and the sum's half ulp: < 6e-5 in all, fused or not), less than
// 1/(2 width) = 1.2e-4 for any width up to 4096; the same for rows with 200 and the height.
// The floor is taken in the shader, and the texel's centre (floor + 1/2) sampled; GLES has
// no rectangle textures, and texelFetch takes that floor as the texel's integer index.
#if MODE13_GLES
constexpr GLenum kFrameTarget = GL_TEXTURE_2D;
constexpr const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_position;
void main() { gl_Position = vec4(a_position, 0.0, 1.0); }
)";
constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_frame;
uniform vec2 u_origin;
uniform vec4 u_map;
out vec4 colour;
void main() {
  vec2 t = vec2(gl_FragCoord.x - u_origin.x, u_origin.y - gl_FragCoord.y);
  colour = texelFetch(u_frame, ivec2(floor(t * u_map.xy + u_map.zw)), 0);
}
)";
#else
constexpr GLenum kFrameTarget = GL_TEXTURE_RECTANGLE;
constexpr const char* kVertexShader = R"(#version 120
attribute vec2 a_position;
void main() { gl_Position = vec4(a_position, 0.0, 1.0); }
)";
constexpr const char* kFragmentShader = R"(#version 120
#extension GL_ARB_texture_rectangle : require
uniform sampler2DRect u_frame;
uniform vec2 u_origin;
uniform vec4 u_map;
void main() {
  vec2 t = vec2(gl_FragCoord.x - u_origin.x, u_origin.y - gl_FragCoord.y);
  gl_FragColor = texture2DRect(u_frame, floor(t * u_map.xy + u_map.zw) + 0.5);
}
)";
#endif

}  // namespace

struct Presenter::Impl {
  GlContext context;
  Gl gl;
  GLuint program = 0;
  GLuint frame_texture = 0, quad = 0;
  GLint origin_uniform = -1, map_uniform = -1;
  std::array<uint32_t, 256> colors{};  // the palette as RGBA texels, bytes in memory order
  std::vector<uint32_t> texels = std::vector<uint32_t>(kFramePixels);  // the frame, expanded
  // The indices and palette the texture holds (uploaded is false until the first draw and
  // after set_palette): an unchanged frame is neither expanded nor uploaded again.
  std::vector<uint8_t> uploaded_indices = std::vector<uint8_t>(kFramePixels);
  bool uploaded = false;
  std::vector<uint8_t> rgba;  // read-back scratch

  GLuint compile(GLenum kind, const char* source) {
    const GLuint shader = gl.CreateShader(kind);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = 0;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      std::array<char, 2048> log{};
      gl.GetShaderInfoLog(shader, log.size(), nullptr, log.data());
      gl.DeleteShader(shader);
      throw GlError(std::string("presenter shader does not compile: ") + log.data());
    }
    return shader;
  }

  void check(const char* what) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR) throw GlError(std::string(what) + ": GL error " + std::to_string(e));
  }
};

Presenter::Presenter(const GlContext& context) : impl_(std::make_unique<Impl>()) {
  context.require("Presenter");
  Impl& m = *impl_;
  m.context = context;
  m.gl = load_gl([&context](const char* name) { return context(name); });
  Gl& gl = m.gl;
  if (!gl.GetString(GL_VERSION)) throw GlError("no current OpenGL context");

  const GLuint vs = m.compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = m.compile(GL_FRAGMENT_SHADER, kFragmentShader);
  m.program = gl.CreateProgram();
  gl.AttachShader(m.program, vs);
  gl.AttachShader(m.program, fs);
  gl.BindAttribLocation(m.program, 0, "a_position");
  gl.LinkProgram(m.program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(m.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::array<char, 2048> log{};
    gl.GetProgramInfoLog(m.program, log.size(), nullptr, log.data());
    throw GlError(std::string("presenter shader does not link: ") + log.data());
  }
  gl.UseProgram(m.program);
  gl.Uniform1i(gl.GetUniformLocation(m.program, "u_frame"), 0);
  m.origin_uniform = gl.GetUniformLocation(m.program, "u_origin");
  m.map_uniform = gl.GetUniformLocation(m.program, "u_map");

  // Texture unit 0: the frame, 320 x 200 RGBA texels, sampled nearest.
  gl.GenTextures(1, &m.frame_texture);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(kFrameTarget, m.frame_texture);
  gl.TexParameteri(kFrameTarget, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(kFrameTarget, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(kFrameTarget, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(kFrameTarget, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexImage2D(kFrameTarget, 0, GL_RGBA8, kFrameWidth, kFrameHeight, 0, GL_RGBA,
                GL_UNSIGNED_BYTE, nullptr);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);

  constexpr std::array<GLfloat, 8> kQuad = {-1, -1, 1, -1, -1, 1, 1, 1};
  gl.GenBuffers(1, &m.quad);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.quad);
  gl.BufferData(GL_ARRAY_BUFFER, sizeof kQuad, kQuad.data(), GL_STATIC_DRAW);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl.EnableVertexAttribArray(0);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_DITHER);  // a palette colour must reach the framebuffer as it is
  set_palette(default_palette());
  m.check("presenter setup");
}

Presenter::~Presenter() {
  // A lost context took the objects with it; one current elsewhere keeps them until it goes.
  if (!impl_->context.current()) return;
  Gl& gl = impl_->gl;
  gl.DeleteBuffers(1, &impl_->quad);
  gl.DeleteTextures(1, &impl_->frame_texture);
  gl.DeleteProgram(impl_->program);
}

void Presenter::set_palette(const Palette& palette) {
  for (int i = 0; i < 256; ++i) {
    const Rgb c = palette.colors[i];
    const std::array<uint8_t, 4> texel = {c.r, c.g, c.b, 255};
    std::memcpy(&impl_->colors[i], texel.data(), sizeof(uint32_t));
  }
  impl_->uploaded = false;
}

namespace {

// Throws std::invalid_argument naming `call` unless 0 <= width, height (least: 1 when
// `least_one`) and both fit the context's framebuffer.
void check_size(const GlContext& context, const char* call, int width, int height, bool least_one) {
  int have_w = 0, have_h = 0;
  context.size(have_w, have_h);
  const int least = least_one ? 1 : 0;
  if (width < least || height < least || width > have_w || height > have_h)
    throw std::invalid_argument(std::string(call) + ": " + std::to_string(width) + "x" +
                                std::to_string(height) + " does not fit the " + context.name() +
                                "'s " + std::to_string(have_w) + "x" + std::to_string(have_h) +
                                " framebuffer (each side " + std::to_string(least) + ".." +
                                "its size)");
}

}  // namespace

Rect Presenter::draw(const Frame& frame, int width, int height, Aspect aspect) {
  Impl& m = *impl_;
  m.context.require("Presenter::draw");
  check_size(m.context, "Presenter::draw", width, height, false);
  Gl& gl = m.gl;
  const Rect r = letterbox(width, height, aspect);
  gl.Viewport(0, 0, width, height);
  gl.ClearColor(0, 0, 0, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  if (r.width == 0) return r;
  if (!m.uploaded || std::memcmp(m.uploaded_indices.data(), frame.pixels.data(), kFramePixels) != 0) {
    for (int p = 0; p < kFramePixels; ++p) m.texels[p] = m.colors[frame.pixels[p]];
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(kFrameTarget, m.frame_texture);
    gl.TexSubImage2D(kFrameTarget, 0, 0, 0, kFrameWidth, kFrameHeight, GL_RGBA,
                     GL_UNSIGNED_BYTE, m.texels.data());
    std::memcpy(m.uploaded_indices.data(), frame.pixels.data(), kFramePixels);
    m.uploaded = true;
  }
  // GL's window origin is the bottom left; Rect's is the top left.
  const int gl_y = height - r.y - r.height;
  gl.Viewport(r.x, gl_y, r.width, r.height);
  gl.Uniform2f(m.origin_uniform, static_cast<GLfloat>(r.x), static_cast<GLfloat>(gl_y + r.height));
  gl.Uniform4f(m.map_uniform, static_cast<GLfloat>(kFrameWidth) / static_cast<GLfloat>(r.width),
               static_cast<GLfloat>(kFrameHeight) / static_cast<GLfloat>(r.height),
               0.5F / static_cast<GLfloat>(r.width), 0.5F / static_cast<GLfloat>(r.height));
  gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  m.check("present");
  return r;
}

void Presenter::finish() {
  impl_->context.require("Presenter::finish");
  impl_->gl.Finish();
}

RgbImage Presenter::read_rgb(int width, int height) {
  impl_->context.require("Presenter::read_rgb");
  check_size(impl_->context, "Presenter::read_rgb", width, height, true);
  Gl& gl = impl_->gl;
  RgbImage image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  // RGBA is the framebuffer's own layout, which Mesa copies straight; asking for RGB costs
  // a per-pixel conversion path several times slower than this loop.
  impl_->rgba.resize(static_cast<size_t>(width) * height * 4);
  gl.Finish();
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, impl_->rgba.data());
  impl_->check("read-back");
  for (int y = 0; y < height; ++y) {  // GL's rows run bottom up
    const uint8_t* from = impl_->rgba.data() + static_cast<size_t>(height - 1 - y) * width * 4;
    uint8_t* to = image.rgb.data() + static_cast<size_t>(y) * width * 3;
    for (int x = 0; x < width; ++x, from += 4, to += 3) {
      to[0] = from[0];
      to[1] = from[1];
      to[2] = from[2];
    }
  }
  return image;
}

std::string Presenter::renderer() const {
  impl_->context.require("Presenter::renderer");
  const Gl& gl = impl_->gl;
  const auto* r = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  return std::string(r ? r : "?") + " (" + (v ? v : "?") + ")";
}

}  // namespace mode13
