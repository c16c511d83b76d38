// Mesa's llvmpipe drawing a scene with fixed-function GL, on one thread (llvmpipe_timer.hpp).
#define GL_GLEXT_PROTOTYPES
#include "llvmpipe_timer.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "mode13/platform/offscreen.hpp"

namespace mode13::platform {
namespace {

constexpr int kWidth = 320, kHeight = 200;

// The GL entry points the timer calls, listed once, from the context's get-proc-address.
#define MODE13_LLVMPIPE_TIMER_GL(X)                                                          \
  X(glViewport) X(glEnable) X(glDisable) X(glClearColor) X(glClearDepth) X(glClear)          \
  X(glDepthFunc) X(glFrontFace) X(glCullFace) X(glMatrixMode) X(glLoadMatrixd)               \
  X(glLoadIdentity) X(glTranslated) X(glRotated) X(glLightfv) X(glLightModelfv)              \
  X(glLightModeli) X(glMaterialfv) X(glMaterialf) X(glShadeModel) X(glEnableClientState)     \
  X(glVertexPointer) X(glNormalPointer) X(glDrawElements) X(glFinish) X(glGetString)         \
  X(glGenBuffers) X(glBindBuffer) X(glBufferData) X(glReadPixels)

struct Gl {
#define MODE13_GL(name) decltype(&::name) name = nullptr;
  MODE13_LLVMPIPE_TIMER_GL(MODE13_GL)
#undef MODE13_GL
};

template <class F>
void resolve(const GlGetProc& get, F& f, const char* name) {
  f = reinterpret_cast<F>(get(name));
  if (!f) throw GlError(std::string("OSMesa lacks ") + name);
}

Gl load_gl(const GlGetProc& get) {
  Gl gl;
#define MODE13_GL(name) resolve(get, gl.name, #name);
  MODE13_LLVMPIPE_TIMER_GL(MODE13_GL)
#undef MODE13_GL
  return gl;
}

Vec3d normalised(const Vec3d& v) {
  const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (length == 0) return {0, 0, 0};
  return {v[0] / length, v[1] / length, v[2] / length};
}

// The seed's normal of the first three corners, normalised.
Vec3d face_normal(const MeshData& mesh, const PolygonData& polygon) {
  const Vec3d& p1 = mesh.positions[polygon.corners[0]];
  const Vec3d& p2 = mesh.positions[polygon.corners[1]];
  const Vec3d& p3 = mesh.positions[polygon.corners[2]];
  const Vec3d a = {p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]};
  const Vec3d b = {p1[0] - p3[0], p1[1] - p3[1], p1[2] - p3[2]};
  return normalised({a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]});
}

}  // namespace

struct LlvmpipeTimer::Impl {
  std::unique_ptr<Offscreen> offscreen;
  Gl gl;
  FixedFunctionScene scene;
  GLsizei index_count = 0;
};

LlvmpipeTimer::LlvmpipeTimer(const FixedFunctionScene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene;
  setenv("LP_NUM_THREADS", "0", 1);  // before the context: llvmpipe reads it at creation
  m.offscreen = std::make_unique<Offscreen>(kWidth, kHeight, 24);
  m.gl = load_gl(m.offscreen->get_proc());
  const Gl& gl = m.gl;
  const MeshData& mesh = *scene.mesh;

  // Interleaved position and normal (6 floats a vertex), triangle fans as indices.
  std::vector<float> vertices;
  std::vector<GLuint> indices;
  auto push = [&](const Vec3d& p, const Vec3d& n) {
    for (double c : p) vertices.push_back(static_cast<float>(c));
    for (double c : n) vertices.push_back(static_cast<float>(c));
  };
  if (scene.gouraud) {
    std::vector<Vec3d> sum(mesh.positions.size(), Vec3d{0, 0, 0});
    for (const PolygonData& polygon : mesh.polygons) {
      const Vec3d n = face_normal(mesh, polygon);
      for (uint32_t i : polygon.corners)
        for (int k = 0; k < 3; ++k) sum[i][k] += n[k];
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) push(mesh.positions[i], normalised(sum[i]));
    for (const PolygonData& polygon : mesh.polygons)
      for (size_t k = 2; k < polygon.corners.size(); ++k)
        indices.insert(indices.end(), {polygon.corners[0], polygon.corners[k - 1], polygon.corners[k]});
  } else {
    for (const PolygonData& polygon : mesh.polygons) {
      const GLuint first = static_cast<GLuint>(vertices.size() / 6);
      const Vec3d n = face_normal(mesh, polygon);
      for (uint32_t i : polygon.corners) push(mesh.positions[i], n);
      for (GLuint k = 2; k < polygon.corners.size(); ++k)
        indices.insert(indices.end(), {first, first + k - 1, first + k});
    }
  }
  m.index_count = static_cast<GLsizei>(indices.size());
  GLuint buffers[2];
  gl.glGenBuffers(2, buffers);
  gl.glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                  vertices.data(), GL_STATIC_DRAW);
  gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
  gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)),
                  indices.data(), GL_STATIC_DRAW);
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_NORMAL_ARRAY);
  gl.glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), nullptr);
  gl.glNormalPointer(GL_FLOAT, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));

  gl.glViewport(0, 0, kWidth, kHeight);
  gl.glDisable(GL_DITHER);
  gl.glClearColor(0, 0, 0, 0);
  gl.glClearDepth(1.0);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glFrontFace(GL_CCW);
  gl.glCullFace(GL_BACK);
  gl.glEnable(GL_CULL_FACE);
  gl.glShadeModel(scene.gouraud ? GL_SMOOTH : GL_FLAT);
  // gluPerspective(60, 4/3, 0.05, 100), column-major.
  const double f = 1.0 / std::tan(60.0 * M_PI / 360.0), near = 0.05, far = 100;
  const double projection[16] = {f / (4.0 / 3.0), 0, 0, 0, 0, f, 0, 0,
                                 0, 0, (far + near) / (near - far), -1,
                                 0, 0, 2 * far * near / (near - far), 0};
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadMatrixd(projection);
  gl.glMatrixMode(GL_MODELVIEW);
  gl.glLoadIdentity();
  const GLfloat position[4] = {static_cast<GLfloat>(scene.light[0]), static_cast<GLfloat>(scene.light[1]),
                               static_cast<GLfloat>(scene.light[2]), scene.point_light ? 1.0f : 0.0f};
  const GLfloat white[4] = {1, 1, 1, 1}, black[4] = {0, 0, 0, 1};
  const GLfloat a = static_cast<GLfloat>(scene.ambient / 15.0);
  const GLfloat model_ambient[4] = {a, a, a, 1};
  gl.glEnable(GL_LIGHTING);
  gl.glEnable(GL_LIGHT0);
  gl.glLightfv(GL_LIGHT0, GL_POSITION, position);
  gl.glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
  gl.glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  gl.glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  gl.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
  gl.glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, white);
  gl.glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, white);
  gl.glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
  gl.glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 0);
  gl.glFinish();
}

LlvmpipeTimer::~LlvmpipeTimer() = default;

double LlvmpipeTimer::run(int repeat) {
  const Gl& gl = impl_->gl;
  const FixedFunctionScene& s = impl_->scene;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  for (int r = 0; r < repeat; ++r) {
    for (const Vec3d& pose : s.poses) {
      gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      gl.glLoadIdentity();
      gl.glTranslated(0, 0, -s.distance);
      gl.glRotated(pose[1], 1, 0, 0);
      gl.glRotated(pose[0], 0, 1, 0);
      gl.glRotated(pose[2], 0, 0, 1);
      gl.glDrawElements(GL_TRIANGLES, impl_->index_count, GL_UNSIGNED_INT, nullptr);
      gl.glFinish();
    }
  }
  return std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
         (repeat * static_cast<double>(s.poses.size()));
}

std::string LlvmpipeTimer::renderer() const {
  const GLubyte* name = impl_->gl.glGetString(GL_RENDERER);
  return name ? reinterpret_cast<const char*>(name) : "unknown";
}

int LlvmpipeTimer::covered_pixels() const {
  std::vector<unsigned char> rgba(kWidth * kHeight * 4);
  impl_->gl.glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  int covered = 0;
  for (size_t i = 0; i < rgba.size(); i += 4) covered += rgba[i] | rgba[i + 1] | rgba[i + 2] ? 1 : 0;
  return covered;
}

}  // namespace mode13::platform
