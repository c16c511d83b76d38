// The presenter's OpenGL code, shared by the window and the offscreen target. Every GL call
// goes through the Gl table, filled from the target's get-proc-address; this file never
// calls a gl* symbol directly (GL/gl.h is included for its types, constants and the
// prototypes that decltype names).
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>

#include "mode13/present.hpp"

namespace mode13 {

Rect letterbox(int width, int height, Aspect aspect) {
  // The image is k units of (aw x ah) pixels: exactly the aspect, as large as fits.
  const int aw = aspect == Aspect::Display4x3 ? 4 : 16;
  const int ah = aspect == Aspect::Display4x3 ? 3 : 10;
  const int k = std::max(0, std::min(width / aw, height / ah));
  Rect r;
  r.width = k * aw;
  r.height = k * ah;
  r.x = (width - r.width) / 2;
  r.y = (height - r.height) / 2;
  return r;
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
  load(gl.Uniform4f, get_proc, "glUniform4f");
  load(gl.VertexAttribPointer, get_proc, "glVertexAttribPointer");
  load(gl.EnableVertexAttribArray, get_proc, "glEnableVertexAttribArray");
  return gl;
}

// A full-viewport quad; the viewport is the image rectangle.
constexpr const char* kVertexShader = R"(#version 120
attribute vec2 a_position;
void main() { gl_Position = vec4(a_position, 0.0, 1.0); }
)";

// u_rect = (x, y, width, height) of the image in window coordinates (origin bottom left).
// The frame texel comes from gl_FragCoord, not from an interpolated coordinate, so that the
// mapping is exactly the rule of present.hpp. (p + 1/2) * 320 is exact in float; the exact
// quotient (p + 1/2) * 320 / width is an integer or at least 1/width away from one, so
// adding 1/2 before the division moves both cases 1/(2 width) clear of the step, more than
// the division's few ulp (an ulp at 320 is 3e-5 of a texel) for any width up to 4096.
constexpr const char* kFragmentShader = R"(#version 120
uniform sampler2D u_frame;
uniform sampler2D u_palette;
uniform vec4 u_rect;
void main() {
  float col = floor(((gl_FragCoord.x - u_rect.x) * 320.0 + 0.5) / u_rect.z);
  float row = floor(((u_rect.y + u_rect.w - gl_FragCoord.y) * 200.0 + 0.5) / u_rect.w);
  float index = texture2D(u_frame, vec2((col + 0.5) / 320.0, (row + 0.5) / 200.0)).r;
  gl_FragColor = vec4(texture2D(u_palette, vec2((index * 255.0 + 0.5) / 256.0, 0.5)).rgb, 1.0);
}
)";

}  // namespace

struct Presenter::Impl {
  Gl gl;
  GLuint program = 0;
  GLuint frame_texture = 0, palette_texture = 0, quad = 0;
  GLint rect_uniform = -1;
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

Presenter::Presenter(const GlGetProc& get_proc) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.gl = load_gl(get_proc);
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
  gl.Uniform1i(gl.GetUniformLocation(m.program, "u_palette"), 1);
  m.rect_uniform = gl.GetUniformLocation(m.program, "u_rect");

  // Texture unit 0: the frame, one byte a texel (rows of 320 bytes: no padding needed at
  // alignment 1). Unit 1: the palette, 256 x 1 RGB.
  const auto make_texture = [&gl](GLenum unit, GLint internal, GLenum format, int w, int h) {
    GLuint t = 0;
    gl.GenTextures(1, &t);
    gl.ActiveTexture(unit);
    gl.BindTexture(GL_TEXTURE_2D, t);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.TexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, GL_UNSIGNED_BYTE, nullptr);
    return t;
  };
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  m.frame_texture = make_texture(GL_TEXTURE0, GL_LUMINANCE8, GL_LUMINANCE, kFrameWidth, kFrameHeight);
  m.palette_texture = make_texture(GL_TEXTURE1, GL_RGB8, GL_RGB, 256, 1);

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
  Gl& gl = impl_->gl;
  gl.DeleteBuffers(1, &impl_->quad);
  gl.DeleteTextures(1, &impl_->frame_texture);
  gl.DeleteTextures(1, &impl_->palette_texture);
  gl.DeleteProgram(impl_->program);
}

void Presenter::set_palette(const Palette& palette) {
  std::array<uint8_t, 256 * 3> rgb{};
  for (int i = 0; i < 256; ++i) {
    rgb[3 * i] = palette.colors[i].r;
    rgb[3 * i + 1] = palette.colors[i].g;
    rgb[3 * i + 2] = palette.colors[i].b;
  }
  Gl& gl = impl_->gl;
  gl.ActiveTexture(GL_TEXTURE1);
  gl.BindTexture(GL_TEXTURE_2D, impl_->palette_texture);
  gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 256, 1, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
}

Rect Presenter::draw(const Frame& frame, int width, int height, Aspect aspect) {
  Gl& gl = impl_->gl;
  const Rect r = letterbox(width, height, aspect);
  gl.Viewport(0, 0, width, height);
  gl.ClearColor(0, 0, 0, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  if (r.width == 0) return r;
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, impl_->frame_texture);
  gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, kFrameWidth, kFrameHeight, GL_LUMINANCE,
                   GL_UNSIGNED_BYTE, frame.pixels.data());
  // GL's window origin is the bottom left; Rect's is the top left.
  const int gl_y = height - r.y - r.height;
  gl.Viewport(r.x, gl_y, r.width, r.height);
  gl.Uniform4f(impl_->rect_uniform, static_cast<GLfloat>(r.x), static_cast<GLfloat>(gl_y),
               static_cast<GLfloat>(r.width), static_cast<GLfloat>(r.height));
  gl.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  impl_->check("present");
  return r;
}

void Presenter::finish() { impl_->gl.Finish(); }

RgbImage Presenter::read_rgb(int width, int height) {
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
  const Gl& gl = impl_->gl;
  const auto* r = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  return std::string(r ? r : "?") + " (" + (v ? v : "?") + ")";
}

}  // namespace mode13
