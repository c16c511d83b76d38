// tests/mesa_reference.cpp — the scene through Mesa's fixed-function pipeline (OSMesa).
//
// Linked against libOSMesa only: it exports the gl* entry points itself, and a binary that
// also links libGL (directly or through GLU) gets libGL's dispatch and a broken context.
#define GL_GLEXT_PROTOTYPES
#include "mesa_reference.hpp"

#include <GL/osmesa.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "mode13/frame.hpp"

namespace mode13 {
namespace {

constexpr int kWidth = kFrameWidth;
constexpr int kHeight = kFrameHeight;

// One context and one float RGBA buffer for the whole test run.
struct MesaContext {
  OSMesaContext context = nullptr;
  std::vector<float> rgba;  // kWidth * kHeight * 4, GL's row 0 (the bottom) first

  MesaContext() : rgba(static_cast<size_t>(kWidth) * kHeight * 4) {
    const int attributes[] = {OSMESA_FORMAT,       OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,   24,
                              OSMESA_STENCIL_BITS, 0,
                              OSMESA_ACCUM_BITS,   0,
                              OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE,
                              0};
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context == nullptr) context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (context == nullptr) throw std::runtime_error("OSMesa: no context");
    // GL_FLOAT keeps the continuous shade (no 8-bit quantisation of the colour).
    if (!OSMesaMakeCurrent(context, rgba.data(), GL_FLOAT, kWidth, kHeight)) {
      OSMesaDestroyContext(context);
      throw std::runtime_error("OSMesa: cannot bind a 320x200 GL_FLOAT buffer");
    }
  }
  ~MesaContext() { OSMesaDestroyContext(context); }
  MesaContext(const MesaContext&) = delete;
  MesaContext& operator=(const MesaContext&) = delete;
};

MesaContext& mesa() {
  static MesaContext instance;
  return instance;
}


Vec3d normalised(const Vec3d& v) {
  const double length = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (length == 0) return {0, 0, 0};
  return {v[0] / length, v[1] / length, v[2] / length};
}

// gluPerspective(fovy, aspect, near, far), column-major for glLoadMatrixd.
void load_perspective(double fovy_degrees, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(fovy_degrees * M_PI / 360.0);
  const double m[16] = {f / aspect, 0, 0, 0,
                        0, f, 0, 0,
                        0, 0, (far + near) / (near - far), -1,
                        0, 0, 2 * far * near / (near - far), 0};
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(m);
}

// Vertex normals of docs/design.md: the mean of the unit face normals of every polygon that uses
// the position, renormalised.
std::vector<Vec3d> vertex_normals(const MeshData& mesh) {
  std::vector<Vec3d> sum(mesh.positions.size(), Vec3d{0, 0, 0});
  for (const PolygonData& polygon : mesh.polygons) {
    const Vec3d n = seed_face_normal(mesh, polygon);
    for (uint32_t index : polygon.corners)
      for (int k = 0; k < 3; ++k) sum[index][k] += n[k];
  }
  for (Vec3d& n : sum) n = normalised(n);
  return sum;
}

}  // namespace

Vec3d seed_face_normal(const MeshData& mesh, const PolygonData& polygon) {
  if (polygon.corners.size() < 3) return {0, 0, 0};
  const Vec3d& p1 = mesh.positions[polygon.corners[0]];
  const Vec3d& p2 = mesh.positions[polygon.corners[1]];
  const Vec3d& p3 = mesh.positions[polygon.corners[2]];
  const Vec3d a = sub(p1, p2), b = sub(p1, p3);
  // nx = (y1-y2)(z1-z3) - (z1-z2)(y1-y3), and so on: the seed's formula.
  return normalised({a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]});
}

std::string mesa_renderer() {
  mesa();
  const GLubyte* name = glGetString(GL_RENDERER);
  return name ? reinterpret_cast<const char*>(name) : "unknown";
}

MesaFrame render_with_mesa(const MesaScene& scene) {
  if (scene.mesh == nullptr) throw std::invalid_argument("render_with_mesa: no mesh");
  MesaContext& context = mesa();
  const MeshData& mesh = *scene.mesh;

  glViewport(0, 0, kWidth, kHeight);
  glDisable(GL_DITHER);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  glEnable(GL_CULL_FACE);
  glEnable(GL_NORMALIZE);
  glDisable(GL_COLOR_MATERIAL);

  load_perspective(60.0, 4.0 / 3.0, 0.05, 100.0);

  // The light, set under the identity modelview so that its direction is in view space.
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const GLfloat position[4] = {static_cast<GLfloat>(scene.sun[0]),
                               static_cast<GLfloat>(scene.sun[1]),
                               static_cast<GLfloat>(scene.sun[2]), 0.0f};
  const GLfloat white[4] = {1, 1, 1, 1};
  const GLfloat black[4] = {0, 0, 0, 1};
  const GLfloat ambient = static_cast<GLfloat>(scene.ambient / 15.0);
  const GLfloat model_ambient[4] = {ambient, ambient, ambient, 1};
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, model_ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
  const GLfloat lit[4] = {1, 1, scene.ramps ? 0.0f : 1.0f, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, lit);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, lit);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, black);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 0);

  glTranslated(0, 0, -scene.distance);
  glRotated(scene.pitch, 1, 0, 0);
  glRotated(scene.yaw, 0, 1, 0);
  glRotated(scene.roll, 0, 0, 1);

  // Column-major, as GL keeps them.
  double modelview[16], projection[16];
  if (scene.screen_linear) {
    glGetDoublev(GL_MODELVIEW_MATRIX, modelview);
    glGetDoublev(GL_PROJECTION_MATRIX, projection);
    glLoadIdentity();
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
  }
  auto send = [&](const Vec3d& n, const Vec3d& p) {
    if (!scene.screen_linear) {
      glNormal3d(n[0], n[1], n[2]);
      glVertex3d(p[0], p[1], p[2]);
      return;
    }
    double eye[4], clip[4];
    for (int r = 0; r < 4; ++r)
      eye[r] = modelview[r] * p[0] + modelview[4 + r] * p[1] + modelview[8 + r] * p[2] +
               modelview[12 + r];
    for (int r = 0; r < 4; ++r)
      clip[r] = projection[r] * eye[0] + projection[4 + r] * eye[1] +
                projection[8 + r] * eye[2] + projection[12 + r] * eye[3];
    if (!(clip[3] > 0.05))
      throw std::runtime_error("render_with_mesa: screen_linear needs every corner in front");
    // The modelview is a rotation and a translation: its 3x3 turns normals as is.
    glNormal3d(modelview[0] * n[0] + modelview[4] * n[1] + modelview[8] * n[2],
               modelview[1] * n[0] + modelview[5] * n[1] + modelview[9] * n[2],
               modelview[2] * n[0] + modelview[6] * n[1] + modelview[10] * n[2]);
    glVertex4d(clip[0] / clip[3], clip[1] / clip[3], clip[2] / clip[3], 1.0);
  };

  glShadeModel(scene.gouraud ? GL_SMOOTH : GL_FLAT);
  const std::vector<Vec3d> corner_normals =
      scene.gouraud ? vertex_normals(mesh) : std::vector<Vec3d>{};
  for (const PolygonData& polygon : mesh.polygons) {
    const Vec3d face = seed_face_normal(mesh, polygon);
    const size_t count = polygon.corners.size();
    if (scene.ramps) {
      const int ramp = polygon.ramp == kObjectRamp ? scene.object_ramp : polygon.ramp;
      const GLfloat emission[4] = {0, 0, static_cast<GLfloat>(ramp / 15.0), 1};
      glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, emission);
    }
    glBegin(GL_POLYGON);
    for (size_t k = 0; k < count; ++k) {
      const uint32_t index = polygon.corners[(k + static_cast<size_t>(scene.fan_start)) % count];
      const Vec3d& n = scene.gouraud ? corner_normals[index] : face;
      send(n, mesh.positions[index]);
    }
    glEnd();
  }
  glFinish();
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OSMesa: GL error");

  MesaFrame out;
  out.shade.assign(static_cast<size_t>(kWidth) * kHeight, 0.0f);
  out.covered.assign(static_cast<size_t>(kWidth) * kHeight, 0);
  if (scene.ramps) out.ramp.assign(out.covered.size(), 0);
  for (int row = 0; row < kHeight; ++row) {
    const float* source = context.rgba.data() + static_cast<size_t>(kHeight - 1 - row) * kWidth * 4;
    for (int x = 0; x < kWidth; ++x) {
      const float* pixel = source + x * 4;
      const size_t i = static_cast<size_t>(row) * kWidth + x;
      out.shade[i] = 15.0f * pixel[0];
      out.covered[i] = pixel[3] > 0.5f ? 1 : 0;
      if (scene.ramps) out.ramp[i] = static_cast<uint8_t>(std::lround(15.0f * pixel[2]));
    }
  }
  return out;
}

}  // namespace mode13
