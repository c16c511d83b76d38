#pragma once
// src/core/stages.hpp — internal (not installed): what the core's stages hand one another,
// and the scalar rules more than one of them applies (each written once, here).
//
//   transform.cpp  positions -> view space, clip-plane flags, screen (project)
//   light.cpp      the light in the normals' space -> shades (flat, Gouraud)
//   cull.cpp       an object's bounding sphere against the view; back faces, before the
//                  light where it lights only the positions front faces use
//   clip.cpp       a polygon against the planes its corners are outside of
//   pipeline.cpp   one object's polygons through the stages, into the fill (raster/fill.cpp)
//   scene.cpp      several objects into one frame
//   kernels/       the loops over many positions or pixels, one copy per instruction set,
//                  chosen once (kernels/kernels.hpp); the stages call them through kernels()
//
// The rules the kernels apply too (project, gouraud_lanes) have internal linkage (an unnamed
// namespace): each kernel file is compiled for its own instruction set, and a copy compiled
// there must never stand in for the one the other stages call (kernels/lanes.hpp).
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <span>

#include "mode13/pipeline.hpp"

namespace mode13::detail {

// The view-space clip planes, one bit each; a distance >= 0 is inside.
enum ClipPlane : uint8_t {
  kClipNear = 1 << 0,
  kClipLeft = 1 << 1,
  kClipRight = 1 << 2,
  kClipTop = 1 << 3,
  kClipBottom = 1 << 4,
};
inline constexpr int kClipPlanes = 5;
// Each clip adds at most one corner to a convex polygon.
static_assert(kMaxPolygonCorners + kClipPlanes <= kMaxFillCorners);
static_assert((kGuardPixels + kFrameWidth / 2) * kSubpixelOne + 1 < kMaxScreenCoord);

// The guard band's half-width, in the units of focal * coordinate (kFocalBits pixels x
// position units: the guard planes do not depend on the position format).
inline constexpr int64_t kGuardScale = kGuardPixels << kFocalBits;

// The quality settings as the front end uses them (quality.hpp), fixed for one frame.
struct Camera {
  int32_t near_z = kNearZ;  // the near plane, the mesh's pos_bits
  int subpixel_bits = kSubpixelBits;
};

// A length of kPosBits in the mesh's pos_bits, rounded to nearest.
inline int64_t to_pos_bits(int64_t v, int pos_bits) {
  return pos_bits == kPosBits ? v : shift_round(v, kPosBits - pos_bits);
}

// The planes the polygon at index[0..n) has a corner outside of (any), and those it lies
// wholly outside of (all: not 0, nothing of it is drawn), from the vertex stage's flags.
struct PolygonOutside {
  uint8_t any = 0, all = 0xff;
};
inline PolygonOutside polygon_outside(const uint8_t* outside, const uint32_t* index, int n) {
  PolygonOutside o;
  for (int k = 0; k < n; ++k) {
    o.any |= outside[index[k]];
    o.all &= outside[index[k]];
  }
  return o;
}

// --- transform.cpp

// The object's centre in the mesh's format, rounded symmetrically about the camera.
Vec3Pos mesh_origin(const Mesh& mesh, const DrawParams& params);

// The vertex stage: every position into work.view (R p + origin) when keep_view (which
// only all_inside may leave out: nothing then reads them but a light in view space), the
// planes it is outside of into work.outside (all 0 when all_inside), and, when inside all
// of them, its screen position into work.screen, with shades[i] as its shade when shades
// is not null.
void transform_positions(const Mesh& mesh, const Mat3& rotation, Vec3Pos origin, Camera camera,
                         bool all_inside, bool keep_view, const int32_t* shades,
                         Workspace& work);

// The signed distance of p from a clip plane (one ClipPlane bit), in focal * position units
// (the near plane: position units); >= 0 inside.
int64_t plane_distance(int plane, Vec3Pos p, const Camera& camera);

namespace {

// Screen position (sub-pixel) and depth key of a point in front of the near plane. x/z is
// the same number in any position format, so only the sub-pixel bits enter.
// The components are taken as int64 (int32 values), as the vertex stage has them.
inline ScreenVertex project(int64_t x, int64_t y, int64_t z, const Camera& camera) {
  const int64_t depth = -z;
  assert(depth >= camera.near_z);
  const int sub = camera.subpixel_bits;
  const int64_t per_subpixel = depth << (kFocalBits - sub);
  // div_round(focal * c, per_subpixel) as a truncating division: a point inside the guard
  // band (or, clipped, within a unit of it) has focal * c > -kGuardScale depth - 2^30, and
  // kGuardScale depth > 2^30 (depth >= near_z >= 13 in every position format), so adding
  // 2 kGuardScale depth, a whole 2^(14 + sub) sub-pixels, makes the numerator positive
  // (and below 2^62), where truncation is the floor.
  const int64_t lift = 2 * kGuardScale * depth + (per_subpixel >> 1);
  const int64_t lift_subpixels = (2 * kGuardPixels) << sub;
  assert(kFocalX * x + lift > 0 && kFocalY * y + lift > 0);
  ScreenVertex s;
  s.x = static_cast<int32_t>((int64_t{kFrameWidth / 2} << sub) - lift_subpixels +
                             (kFocalX * x + lift) / per_subpixel);
  s.y = static_cast<int32_t>((int64_t{kFrameHeight / 2} << sub) + lift_subpixels -
                             (kFocalY * y + lift) / per_subpixel);
  s.depth = static_cast<int32_t>(int64_t{kDepthNear} * camera.near_z / depth);
  return s;
}

inline ScreenVertex project(Vec3Pos p, const Camera& camera) {
  return project(p.x, p.y, p.z, camera);
}

}  // namespace

// --- light.cpp

// shade = ambient + 15 max(0, n.l), from n.l in Q24: rounded to a whole shade (flat) or to
// shade_bits of fraction (Gouraud, and flat when dithered), clamped to 15 either way.
inline int flat_shade(int64_t n_dot_l, int ambient) {
  const int64_t lit = shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits);
  return static_cast<int>(std::min<int64_t>(ambient + lit, kMaxShade));
}

// gouraud_shade's numbers for one ambient and shade_bits, worked out once for the loops that
// take it position by position (shade_rule below).
struct ShadeRule {
  int shift;
  int64_t half, base, top;
};

namespace {

inline ShadeRule shade_rule(int ambient, int shade_bits) {
  const int shift = 2 * kQ12Bits - shade_bits;
  return {shift, int64_t{1} << (shift - 1), int64_t{ambient} << shade_bits, int64_t{kMaxShade} << shade_bits};
}

// shade = ambient + 15 max(0, n.l) with the rule's shade_bits of fraction, clamped to 15, for
// one n.l (V int64_t, U uint64_t) or for each lane of a vector of them (the kernels: their
// registers are vectors of int64 to the compiler, U the unsigned type of the same size). The
// sum shifted is not negative, so its shift is taken unsigned (the AVX2 set has no
// arithmetic one of 64 bits).
template <class V, class U>
inline V gouraud_lanes(const ShadeRule& rule, V n_dot_l) {
  static_assert(kMaxShade == 15);
  const V zero = n_dot_l - n_dot_l, top = zero + rule.top;
  const V lit = n_dot_l > zero ? n_dot_l : zero;
  const V shade = rule.base + V(U((lit << 4) - lit + rule.half) >> rule.shift);  // shift_round
  return shade < top ? shade : top;
}

inline int32_t gouraud_shade(const ShadeRule& rule, int64_t n_dot_l) {
  return static_cast<int32_t>(gouraud_lanes<int64_t, uint64_t>(rule, n_dot_l));
}

inline int32_t gouraud_shade(int64_t n_dot_l, int ambient, int shade_bits) {
  return gouraud_shade(shade_rule(ambient, shade_bits), n_dot_l);
}

}  // namespace

// The light as the shading sees it (Quality::light_mode and normal_mode): in object space,
// where the normals are as loaded, or in view space, where they are turned by R.
struct Lighting {
  Vec3Q12 uniform;           // the one light vector: a sun, or a point light per object
  bool per_polygon = false;  // a point light taken at each polygon's centroid
  bool per_vertex = false;   // a point light taken at each position (Gouraud)
  int64_t point[3] = {};     // the point light in the normals' space, the mesh's pos_bits
};

// The Lighting of one object for one frame (LightMode::Auto decided: light.cpp).
Lighting make_lighting(const Light& light, const Mat3& r, Vec3Pos object_position,
                       const Quality& quality, const Mesh& mesh, bool gouraud);

// The unit vector from p (the normals' space, the mesh's pos_bits) towards the point light;
// the per-object vector should p be the light itself.
inline Vec3Q12 light_from(const Lighting& lighting, int64_t x, int64_t y, int64_t z) {
  const int64_t dx = lighting.point[0] - x, dy = lighting.point[1] - y, dz = lighting.point[2] - z;
  if (dx == 0 && dy == 0 && dz == 0) return lighting.uniform;
  return normalize_q12(dx, dy, dz);
}

// lighting_normal (pipeline.hpp), inline for the loops that take it position by position.
inline Vec3Q12 turn_normal(const Mat3& r, Vec3Q12 n, NormalMode mode) {
  if (mode == NormalMode::LightInObjectSpace) return n;
  const Vec3Q12 turned = rotate(r, n);
  if (mode == NormalMode::RotateNormals) return turned;
  return normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
}

// The Gouraud shade of position i (shade_bits of fraction): the light per object or per
// position, at positions[i] (the normals' space, the mesh's pos_bits). What it reads of
// the mesh, the DrawParams and the Lighting is copied once, for the light stage's loops
// (light.cpp, Kernels::shade_points) that shade one position after another.
struct PositionShader {
  PositionShader(const Mesh& mesh, const DrawParams& params, const Mat3& rotation,
                 const Lighting& light, const Vec3Pos* at)
      : r(rotation), lighting(light), normals(mesh.vertex_normals.data()), positions(at),
        mode(params.quality.normal_mode), gouraud(shade_rule(params.ambient, params.quality.shade_bits)) {}

  // Out of line (light.cpp): the kernels call it too, and an inline copy compiled for
  // their instruction set could stand in for the one the other stages call (lanes.hpp).
  int32_t operator()(size_t i) const;

  // The common case of a light per position: in object space (the normals as loaded),
  // inline for light.cpp's loop (and so for no kernel file).
  bool lit_in_object_space() const {
    return lighting.per_vertex && mode == NormalMode::LightInObjectSpace;
  }
  int32_t object_space_shade(size_t i) const {
    const Vec3Pos p = positions[i];
    return gouraud_shade(gouraud, dot_q24(normals[i], light_from(lighting, p.x, p.y, p.z)));
  }

  Mat3 r;
  Lighting lighting;
  const Vec3Q12* normals;
  const Vec3Pos* positions;  // read only with a light per position
  NormalMode mode;
  ShadeRule gouraud;
};

// Whether the light stage takes a light per position (Gouraud) at every position, before the
// vertex stage, rather than at the positions the cull stage marks used, after it: where the
// kernels light a whole mesh in lanes (Kernels::shade_points), for an object inside every
// plane, whose front faces use about half its positions.
bool lights_every_position(const Lighting& lighting, const Quality& quality, bool all_inside);

// The light stage's Gouraud shades, one per position, returned: in work.vertex_shade, or,
// with a cache and the light in object space, kept in the cache and recomputed only when its
// key changes (reused tells which). With `used` null every shade is known; otherwise (a light
// per position, a square root each, not lights_every_position) those of the positions marked
// used are, and no other is read. Inside the stage, and in a cache between frames, a shade
// not lit yet is kShadeUnknown.
inline constexpr int32_t kShadeUnknown = -1;  // below every shade (ambient and light >= 0)
int32_t* vertex_shades(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                       const Lighting& lighting, const uint8_t* used, Workspace& work,
                       ShadeCache* cache, bool& reused);

// --- cull.cpp

// The back-face cull as a stage of its own, run (for a light per position) between the
// vertex stage and the light stage, so that the light knows which positions to light.
// In: the vertex stage's screen and outside (all inside: outside not read). Out: the
// polygons the polygon loop draws, in order (in work.front's room): each with every corner
// inside that is a front face (front_face), and each with a corner outside and none wholly
// outside one plane (clipped and culled in the loop); work.used[i] != 0 for every position
// they use; the polygons left out counted into stats (culled, clipped_away).
std::span<const uint32_t> cull_back_faces(const Mesh& mesh, bool all_inside, Workspace& work, DrawStats& stats);

// --- clip.cpp

struct ClipVertex {
  Vec3Pos p;
  int32_t shade = 0;
};

// Sutherland-Hodgman against one plane (a ClipPlane bit): in[0..count) clipped into out[];
// returns the corners written (at most count + 1).
int clip_against(int plane, const ClipVertex* in, int count, ClipVertex* out, const Camera& camera);

// --- pipeline.cpp

// draw_mesh; with all_inside (object_bounds is Inside) the per-position clip tests are
// skipped, since every one would find the position inside; with a cache, the Gouraud shades
// are kept there and reused while their key holds (SceneSkips::relight).
DrawStats draw_mesh_checked(const Mesh& mesh, const DrawParams& params, Frame& frame,
                            DepthBuffer& depth, Workspace& work, bool all_inside,
                            ShadeCache* cache);

}  // namespace mode13::detail
