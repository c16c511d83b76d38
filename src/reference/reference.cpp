// The double-precision reference renderer (reference.hpp): docs/design.md without fixed point.
#include "mode13/reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mode13/frame.hpp"

namespace mode13 {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNear = 0.05;
const double kFocalY = 100.0 / std::tan(kPi / 6);
const double kFocalX = 1.2 * kFocalY;
// prepare_mesh's test for three nearly collinear first corners.
constexpr double kCollinearSine = 1e-6;

Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3d unit_or(const Vec3d& a, const Vec3d& fallback) {
  const double len = length(a);
  return len > 0 ? scaled(a, 1 / len) : fallback;
}

Vec3d newell(const std::vector<Vec3d>& p) {
  Vec3d n{0, 0, 0};
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3d x = cross(sub(p[i], p[0]), sub(p[(i + 1) % p.size()], p[0]));
    for (int k = 0; k < 3; ++k) n[k] += x[k];
  }
  return n;
}

// The seed's face normal, with prepare_mesh's fallback to Newell's normal.
Vec3d face_normal(const MeshData& mesh, const PolygonData& polygon) {
  std::vector<Vec3d> p;
  for (uint32_t c : polygon.corners) p.push_back(mesh.positions[c]);
  const Vec3d e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]);
  Vec3d n = cross(e1, e2);
  const Vec3d all = newell(p);
  if (length(n) < kCollinearSine * length(e1) * length(e2) || dot(n, all) <= 0) n = all;
  return unit_or(n, {0, 0, 1});
}

struct Corner {
  Vec3d p;       // view space
  double shade;  // Gouraud: the corner's shade
};

struct ScreenCorner {
  double x, y, shade;
};

double lit(int ambient, const Vec3d& n, const Vec3d& l) {
  return std::min(15.0, ambient + 15.0 * std::max(0.0, dot(n, l)));
}

// Sutherland-Hodgman against z <= -kNear, crossings from the inside corner outwards.
std::vector<Corner> clip_near(const std::vector<Corner>& in) {
  std::vector<Corner> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Corner& a = in[i];
    const Corner& b = in[(i + 1) % in.size()];
    const double da = -a.p[2] - kNear, db = -b.p[2] - kNear;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const Corner& inside = da >= 0 ? a : b;
      const Corner& outside = da >= 0 ? b : a;
      const double t = (da >= 0 ? da : db) / (da >= 0 ? da - db : db - da);
      Corner c;
      for (int k = 0; k < 3; ++k) c.p[k] = inside.p[k] + t * (outside.p[k] - inside.p[k]);
      c.p[2] = -kNear;
      c.shade = inside.shade + t * (outside.shade - inside.shade);
      out.push_back(c);
    }
  }
  return out;
}

// The edge a->b claims a centre exactly on it when it is a left edge (down the screen in
// corner order) or a top edge (leftwards): the engine's top-left rule.
bool owns_ties(const ScreenCorner& a, const ScreenCorner& b) {
  return b.y > a.y || (b.y == a.y && b.x < a.x);
}

}  // namespace

Vec3d reference_rotate(double yaw, double pitch, double roll, const Vec3d& v) {
  const double r = roll * kPi / 180, y = yaw * kPi / 180, p = pitch * kPi / 180;
  const double cr = std::cos(r), sr = std::sin(r);
  const double cy = std::cos(y), sy = std::sin(y);
  const double cp = std::cos(p), sp = std::sin(p);
  const Vec3d a = {v[0] * cr - v[1] * sr, v[0] * sr + v[1] * cr, v[2]};
  const Vec3d b = {a[0] * cy + a[2] * sy, a[1], -a[0] * sy + a[2] * cy};
  return {b[0], b[1] * cp - b[2] * sp, b[1] * sp + b[2] * cp};
}

ReferenceFrame render_reference(const ReferenceScene& scene) {
  if (scene.mesh == nullptr) throw std::invalid_argument("render_reference: no mesh");
  const MeshData& mesh = *scene.mesh;
  const bool gouraud = scene.shading == Shading::Gouraud;
  const bool sun = scene.light_kind == ReferenceLight::Sun;
  if (sun && !(length(scene.light) > 0))
    throw std::invalid_argument("render_reference: zero sun direction");
  const Vec3d sun_direction = sun ? scaled(scene.light, 1 / length(scene.light)) : Vec3d{};
  auto turn = [&](const Vec3d& v) { return reference_rotate(scene.yaw, scene.pitch, scene.roll, v); };
  auto light_at = [&](const Vec3d& view_point) {
    return sun ? sun_direction : unit_or(sub(scene.light, view_point), {0, 0, 1});
  };

  ReferenceFrame out;
  const size_t count = mesh.positions.size();
  std::vector<Vec3d> view(count);
  out.screen.assign(count, {0, 0});
  out.in_front.assign(count, 0);
  for (size_t i = 0; i < count; ++i) {
    view[i] = turn(mesh.positions[i]);
    view[i][2] -= scene.distance;
    if (-view[i][2] >= kNear) {
      out.in_front[i] = 1;
      out.screen[i] = {160 + kFocalX * view[i][0] / -view[i][2],
                       100 - kFocalY * view[i][1] / -view[i][2]};
    }
  }
  for (const PolygonData& polygon : mesh.polygons) out.face_normals.push_back(face_normal(mesh, polygon));
  std::vector<Vec3d> sum(count, Vec3d{0, 0, 0});
  for (size_t k = 0; k < mesh.polygons.size(); ++k)
    for (uint32_t c : mesh.polygons[k].corners)
      for (int i = 0; i < 3; ++i) sum[c][i] += out.face_normals[k][i];
  for (const Vec3d& s : sum) {
    out.vertex_normals.push_back(length(s) < 1e-9 ? Vec3d{0, 0, 1} : scaled(s, 1 / length(s)));
    out.vertex_normals_view.push_back(turn(out.vertex_normals.back()));
  }
  for (const Vec3d& n : out.face_normals) out.face_normals_view.push_back(turn(n));
  std::vector<double> vertex_shade(count, 0);
  if (gouraud)
    for (size_t i = 0; i < count; ++i)
      vertex_shade[i] = lit(scene.ambient, out.vertex_normals_view[i], light_at(view[i]));

  ShadeImage& image = out.image;
  image.shade.assign(kFramePixels, 0);
  image.covered.assign(kFramePixels, 0);
  image.ramp.assign(kFramePixels, 0);
  std::vector<double> nearest(kFramePixels, std::numeric_limits<double>::infinity());

  for (size_t k = 0; k < mesh.polygons.size(); ++k) {
    const PolygonData& polygon = mesh.polygons[k];
    std::vector<Corner> corners;
    Vec3d centroid{0, 0, 0};
    for (uint32_t c : polygon.corners) {
      corners.push_back({view[c], vertex_shade[c]});
      for (int i = 0; i < 3; ++i) centroid[i] += view[c][i] / polygon.corners.size();
    }
    const double flat = lit(scene.ambient, out.face_normals_view[k], light_at(centroid));
    corners = clip_near(corners);
    if (corners.size() < 3) continue;
    std::vector<ScreenCorner> s;
    std::vector<Vec3d> clipped;
    for (const Corner& c : corners) {
      s.push_back({160 + kFocalX * c.p[0] / -c.p[2], 100 - kFocalY * c.p[1] / -c.p[2], c.shade});
      clipped.push_back(c.p);
    }
    const size_t n = s.size();
    double area2 = 0;
    for (size_t i = 0, j = n - 1; i < n; j = i++) area2 += s[i].x * s[j].y - s[j].x * s[i].y;
    if (!(area2 > 0)) continue;  // a back face, or seen edge-on

    // The polygon's plane in view space, for the exact depth along each pixel's ray.
    const Vec3d plane = newell(clipped);
    const double plane_d = dot(plane, clipped[0]);

    double top = s[0].y, bottom = s[0].y, left = s[0].x, right = s[0].x;
    for (const ScreenCorner& c : s) {
      top = std::min(top, c.y);
      bottom = std::max(bottom, c.y);
      left = std::min(left, c.x);
      right = std::max(right, c.x);
    }
    const int row_begin = std::max(0, static_cast<int>(std::floor(top - 0.5)));
    const int row_end = std::min(kFrameHeight, static_cast<int>(std::ceil(bottom + 0.5)));
    const int col_begin = std::max(0, static_cast<int>(std::floor(left - 0.5)));
    const int col_end = std::min(kFrameWidth, static_cast<int>(std::ceil(right + 0.5)));
    for (int row = row_begin; row < row_end; ++row) {
      const double yc = row + 0.5;
      // docs/design.md's Gouraud: the shade along the left and right edges at this row's centre.
      double xl = 0, sl = 0, xr = 0, sr = 0;
      bool have_left = false, have_right = false;
      if (gouraud) {
        for (size_t i = 0; i < n; ++i) {
          const ScreenCorner& a = s[i];
          const ScreenCorner& b = s[(i + 1) % n];
          if (a.y == b.y || yc < std::min(a.y, b.y) || yc > std::max(a.y, b.y)) continue;
          const double t = (yc - a.y) / (b.y - a.y);
          const double x = a.x + t * (b.x - a.x), shade = a.shade + t * (b.shade - a.shade);
          if (b.y > a.y && !have_left) {
            xl = x, sl = shade, have_left = true;
          } else if (b.y < a.y && !have_right) {
            xr = x, sr = shade, have_right = true;
          }
        }
      }
      for (int col = col_begin; col < col_end; ++col) {
        const double xc = col + 0.5;
        bool inside = true;
        for (size_t i = 0; i < n && inside; ++i) {
          const ScreenCorner& a = s[i];
          const ScreenCorner& b = s[(i + 1) % n];
          if (a.x == b.x && a.y == b.y) continue;
          const double f = (b.y - a.y) * (xc - a.x) - (b.x - a.x) * (yc - a.y);
          inside = f > 0 || (f == 0 && owns_ties(a, b));
        }
        if (!inside) continue;
        const Vec3d ray = {(xc - 160) / kFocalX, -(yc - 100) / kFocalY, -1};
        const double distance = plane_d / dot(plane, ray);
        const int index = row * kFrameWidth + col;
        if (!(distance < nearest[index])) continue;
        nearest[index] = distance;
        double shade = flat;
        if (gouraud && scene.fan && n > 3) {
          // The fan triangle (0, i, i + 1) holding the centre (the one it is deepest in), by
          // its barycentric weights.
          double best = -std::numeric_limits<double>::infinity();
          for (size_t i = 1; i + 1 < n; ++i) {
            const ScreenCorner &a = s[0], &b = s[i], &c = s[i + 1];
            const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
            if (det == 0) continue;
            const double wb = ((xc - a.x) * (c.y - a.y) - (c.x - a.x) * (yc - a.y)) / det;
            const double wc = ((b.x - a.x) * (yc - a.y) - (xc - a.x) * (b.y - a.y)) / det;
            const double wa = 1 - wb - wc;
            const double least = std::min(wa, std::min(wb, wc));
            if (least > best) {
              best = least;
              shade = wa * a.shade + wb * b.shade + wc * c.shade;
            }
          }
        } else if (gouraud) {
          const double width = xr - xl;
          const double t = width > 0 ? std::clamp((xc - xl) / width, 0.0, 1.0) : 0.0;
          shade = sl + t * (sr - sl);
        }
        image.shade[index] = shade;
        image.covered[index] = 1;
        image.ramp[index] = polygon.ramp == kObjectRamp ? static_cast<uint8_t>(scene.ramp) : polygon.ramp;
      }
    }
  }
  return out;
}

}  // namespace mode13
