// The front end: rotate and translate the positions, light, clip, project, cull, and hand
// each visible polygon to the fill.
//
// Ranges (why nothing overflows): view-space components are below kMaxCoord = 2^30 (Q16,
// 16384 units), enforced where meshes and scenes are built. Rotation sums three Q12 x Q16
// products (< 2^44 each) in 64 bits. Clip-plane distances are below 2^60, and the clip
// interpolation multiplies them by a coordinate difference (< 2^31) in 128 bits. After the
// clips every projected coordinate lies within the guard band, well below kMaxScreenCoord.
#include "mode13/pipeline.hpp"

#include <algorithm>
#include <array>
#include <cassert>

namespace mode13 {
namespace {

__extension__ typedef __int128 Int128;

// The view-space clip planes, one bit each; a distance >= 0 is inside.
enum ClipPlane : uint8_t {
  kClipNear = 1 << 0,
  kClipLeft = 1 << 1,
  kClipRight = 1 << 2,
  kClipTop = 1 << 3,
  kClipBottom = 1 << 4,
};
constexpr int kClipPlanes = 5;

// The guard band's half-width, in the units of focal * coordinate (Q16 pixels * Q16).
constexpr int64_t kGuardScale = kGuardPixels << kPosBits;

int64_t plane_distance(int plane, Vec3Pos p) {
  const int64_t depth = -int64_t{p.z};  // > 0 in front of the camera
  switch (plane) {
    case kClipNear: return depth - kNearZ;
    case kClipLeft: return kFocalX * p.x + kGuardScale * depth;
    case kClipRight: return kGuardScale * depth - kFocalX * p.x;
    case kClipTop: return kGuardScale * depth - kFocalY * p.y;
    default: return kFocalY * p.y + kGuardScale * depth;  // kClipBottom
  }
}

uint8_t outside_planes(Vec3Pos p) {
  uint8_t code = 0;
  for (int i = 0; i < kClipPlanes; ++i)
    if (plane_distance(1 << i, p) < 0) code |= static_cast<uint8_t>(1 << i);
  return code;
}

// Screen position (sub-pixel) and depth key of a point in front of the near plane.
ScreenVertex project(Vec3Pos p) {
  const int64_t depth = -int64_t{p.z};
  assert(depth >= kNearZ);
  const int64_t per_subpixel = depth << (kPosBits - kSubpixelBits);
  ScreenVertex s;
  s.x = static_cast<int32_t>(kFrameWidth / 2 * kSubpixelOne + div_round(kFocalX * p.x, per_subpixel));
  s.y = static_cast<int32_t>(kFrameHeight / 2 * kSubpixelOne - div_round(kFocalY * p.y, per_subpixel));
  s.depth = static_cast<int32_t>(int64_t{kDepthNear} * kNearZ / depth);
  return s;
}

// shade = ambient + 15 max(0, n.l), from n.l in Q24: rounded to a whole shade (flat) or to
// kShadeBits of fraction (Gouraud), clamped to 15 either way.
int flat_shade(int64_t n_dot_l, int ambient) {
  const int64_t lit = shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits);
  return static_cast<int>(std::min<int64_t>(ambient + lit, kMaxShade));
}

int32_t gouraud_shade(int64_t n_dot_l, int ambient) {
  const int64_t lit =
      shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits - kShadeBits);
  return static_cast<int32_t>(
      std::min<int64_t>((int64_t{ambient} << kShadeBits) + lit, int64_t{kMaxShade} << kShadeBits));
}

// The light vector in object space, unit length: the seed's "move the light source into
// object space", one vector for the whole object.
Vec3Q12 object_light(const Light& light, const Mat3& r, Vec3Pos object_position) {
  Vec3Q12 view = light.direction;
  if (light.kind == LightKind::Point) {
    view = normalize_q12(int64_t{light.position.x} - object_position.x,
                         int64_t{light.position.y} - object_position.y,
                         int64_t{light.position.z} - object_position.z);
  }
  const Vec3Q12 turned = rotate_inverse(r, view);
  return normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
}

struct ClipVertex {
  Vec3Pos p;
  int32_t shade = 0;
};

// a + (b - a) * num / den, rounded to nearest, in 128 bits.
int32_t lerp(int32_t a, int32_t b, Int128 num, Int128 den) {
  Int128 scaled = Int128{b - int64_t{a}} * num;
  Int128 q = scaled / den, r = scaled % den;
  if (r < 0) { --q; r += den; }      // floor
  if (2 * r >= den) ++q;             // then round half up
  return static_cast<int32_t>(a + q);
}

// Sutherland-Hodgman against one plane. The crossing point of an edge is always computed
// from its inside corner towards its outside one, so two polygons that share the edge get
// the very same point and stay watertight.
int clip_against(int plane, const ClipVertex* in, int count, ClipVertex* out) {
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % count];
    const int64_t da = plane_distance(plane, a.p), db = plane_distance(plane, b.p);
    if (da >= 0) out[n++] = a;
    if ((da >= 0) != (db >= 0)) {
      const ClipVertex& inside = da >= 0 ? a : b;
      const ClipVertex& outside = da >= 0 ? b : a;
      const Int128 num = da >= 0 ? da : db;   // inside distance, >= 0
      const Int128 den = num - (da >= 0 ? db : da);
      ClipVertex c;
      c.p.x = lerp(inside.p.x, outside.p.x, num, den);
      c.p.y = lerp(inside.p.y, outside.p.y, num, den);
      c.p.z = plane == kClipNear ? -kNearZ : lerp(inside.p.z, outside.p.z, num, den);
      c.shade = lerp(inside.shade, outside.shade, num, den);
      out[n++] = c;
    }
  }
  return n;
}

}  // namespace

bool uses_depth_test(const Mesh& mesh, const DrawParams& params) {
  switch (params.depth_test) {
    case DepthTest::On: return true;
    case DepthTest::Off: return false;
    default: return !mesh.closed_convex;
  }
}

DrawStats draw_mesh(const Mesh& mesh, const DrawParams& params, Frame& frame,
                    DepthBuffer& depth, Workspace& work) {
  assert(params.ambient >= 0 && params.ambient <= kMaxShade);
  assert(params.ramp >= 0 && params.ramp < kRamps);
  const bool gouraud = params.shading == Shading::Gouraud;
  assert(!gouraud || mesh.vertex_normals.size() == mesh.positions.size());

  const Mat3 r = rotation(params.pitch, params.yaw, params.roll);
  const Vec3Pos position{0, 0, -params.distance};
  const Vec3Q12 light = object_light(params.light, r, position);

  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  for (size_t i = 0; i < count; ++i) {
    Vec3Pos v = rotate(r, mesh.positions[i]);
    v.z += position.z;
    work.view[i] = v;
    work.outside[i] = outside_planes(v);
    if (!(work.outside[i] & kClipNear)) work.screen[i] = project(v);
  }
  if (gouraud) {
    work.vertex_shade.resize(count);
    for (size_t i = 0; i < count; ++i)
      work.vertex_shade[i] = gouraud_shade(dot_q24(mesh.vertex_normals[i], light), params.ambient);
  }

  DepthBuffer* depth_buffer = uses_depth_test(mesh, params) ? &depth : nullptr;
  FillStyle style;
  style.shading = params.shading;
  style.base = palette_index(params.ramp, 0);

  DrawStats stats;
  std::array<ScreenVertex, kMaxFillCorners> corners;
  std::array<ClipVertex, kMaxFillCorners> clip_a, clip_b;
  for (const Polygon& polygon : mesh.polygons) {
    const uint32_t* index = mesh.corners.data() + polygon.first;
    const int n_in = static_cast<int>(polygon.count);
    uint8_t any_out = 0, all_out = 0xff;
    for (int k = 0; k < n_in; ++k) {
      any_out |= work.outside[index[k]];
      all_out &= work.outside[index[k]];
    }
    if (all_out != 0) {  // wholly outside one plane
      ++stats.clipped_away;
      continue;
    }
    int n = n_in;
    if (any_out == 0) {
      for (int k = 0; k < n; ++k) {
        corners[k] = work.screen[index[k]];
        if (gouraud) corners[k].shade = work.vertex_shade[index[k]];
      }
    } else {
      for (int k = 0; k < n; ++k)
        clip_a[k] = {work.view[index[k]], gouraud ? work.vertex_shade[index[k]] : 0};
      ClipVertex* in = clip_a.data();
      ClipVertex* out = clip_b.data();
      for (int i = 0; i < kClipPlanes && n >= 3; ++i) {
        if (!(any_out & (1 << i))) continue;
        n = clip_against(1 << i, in, n, out);
        std::swap(in, out);
      }
      if (n < 3) {
        ++stats.clipped_away;
        continue;
      }
      for (int k = 0; k < n; ++k) {
        corners[k] = project(in[k].p);
        corners[k].shade = in[k].shade;
      }
    }
    if (signed_area2(corners.data(), n) <= 0) {
      ++stats.culled;
      continue;
    }
    if (!gouraud)
      style.flat_shade = static_cast<uint8_t>(flat_shade(dot_q24(polygon.normal, light), params.ambient));
    fill_convex(corners.data(), n, style, frame, depth_buffer);
    ++stats.drawn;
  }
  return stats;
}

DrawStats render_frame(const Mesh& mesh, const DrawParams& params, uint8_t background,
                       Frame& frame, DepthBuffer& depth, Workspace& work) {
  frame.clear(background);
  if (uses_depth_test(mesh, params)) depth.clear();
  return draw_mesh(mesh, params, frame, depth, work);
}

}  // namespace mode13
