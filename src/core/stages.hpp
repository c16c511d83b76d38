#pragma once
// src/core/stages.hpp — internal (not installed): what the core's stages hand one another.
//
//   transform.cpp  positions -> view space, clip-plane flags, screen (project)
//   light.cpp      the light in the normals' space -> shades (flat, Gouraud)
//   clip.cpp       a polygon against the planes its corners are outside of
//   cull.cpp       an object's bounding sphere against the view (back faces: pipeline.cpp)
//   pipeline.cpp   one object's polygons through the stages, into the fill (raster.cpp)
//   scene.cpp      several objects into one frame
//
// The helpers that the polygon loop inlined when the stages shared one file (project, the
// shades, light_from) are inline here, so that it still does.
#include <algorithm>
#include <cassert>
#include <cstdint>

#include "mode13/pipeline.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

// The target of the AVX-512 copies (use_avx512, below), and what brackets their code: GCC 12
// warns of its AVX-512 headers' own _mm512_undefined_epi32 (-Wmaybe-uninitialized).
#define MODE13_AVX512 __attribute__((target("avx2,avx512f,avx512vl,avx512dq,avx512cd,avx512bw")))
#if defined(__clang__)
#define MODE13_AVX512_BEGIN
#define MODE13_AVX512_END
#else
#define MODE13_AVX512_BEGIN \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define MODE13_AVX512_END _Pragma("GCC diagnostic pop")
#endif

namespace mode13::detail {

#if defined(__x86_64__)
// x, y and z of eight int32 triples (Vec3Pos, Vec3Q12) in lanes, from three loads: two blends
// and a permutation each.
static_assert(sizeof(Vec3Pos) == 3 * sizeof(int32_t) && sizeof(Vec3Q12) == 3 * sizeof(int32_t));
[[gnu::always_inline]] __attribute__((target("avx2"))) inline void load_triples(
    const void* from, __m256i& x, __m256i& y, __m256i& z) {
  // x0 y0 z0 x1 y1 z1 x2 y2 | z2 x3 y3 z3 x4 y4 z4 x5 | y5 z5 x6 y6 z6 x7 y7 z7
  const auto* in = static_cast<const __m256i*>(from);
  const __m256i a = _mm256_loadu_si256(in), b = _mm256_loadu_si256(in + 1),
                c = _mm256_loadu_si256(in + 2);
  x = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x92), c, 0x24),
                                  _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
  y = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x24), c, 0x49),
                                  _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
  z = _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x49), c, 0x92),
                                  _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}

MODE13_AVX512_BEGIN
// floor(n / d) in eight 64-bit lanes (d > 0) from an estimate q within one of it either way
// and its remainder rem = n - q d: moved by one where rem is below 0 or at least d; `bad`
// gets the lanes whose remainder is still outside [0, d), where q was further off.
[[gnu::always_inline]] MODE13_AVX512 inline __m512i settle_quotient(__m512i q, __m512i rem, __m512i d,
                                                                   __mmask8& bad) {
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1);
  const __mmask8 low = _mm512_cmplt_epi64_mask(rem, zero);
  q = _mm512_mask_sub_epi64(q, low, q, one);
  rem = _mm512_mask_add_epi64(rem, low, rem, d);
  const __mmask8 high = _mm512_cmpge_epi64_mask(rem, d);
  q = _mm512_mask_add_epi64(q, high, q, one);
  rem = _mm512_mask_sub_epi64(rem, high, rem, d);
  bad |= _mm512_cmplt_epi64_mask(rem, zero) | _mm512_cmpge_epi64_mask(rem, d);
  return q;
}
MODE13_AVX512_END
#endif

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

// Whether the stages run their AVX2 copies (the rotation, the polygon loop's quads, the
// shades): where the fill runs its eight-lane copy (raster.hpp: the processor has AVX2 and
// neither set_span_lanes(4) nor set_span_plain asked otherwise), so that the settings that
// hold the fill's copies equal hold these too. False off x86-64.
bool use_avx2();
// And the AVX-512 copies (F, VL, DQ, CD, BW: the vertex stage, the point lights' shades):
// where use_avx2() holds and the processor has it (valgrind's has not).
bool use_avx512();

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

// --- light.cpp

// shade = ambient + 15 max(0, n.l), from n.l in Q24: rounded to a whole shade (flat) or to
// shade_bits of fraction (Gouraud, and flat when dithered), clamped to 15 either way.
inline int flat_shade(int64_t n_dot_l, int ambient) {
  const int64_t lit = shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits);
  return static_cast<int>(std::min<int64_t>(ambient + lit, kMaxShade));
}

// gouraud_shade with the numbers of one ambient and shade_bits worked out once, for the
// loops that take it position by position.
struct GouraudRule {
  GouraudRule(int ambient, int shade_bits)
      : shift(2 * kQ12Bits - shade_bits), half(int64_t{1} << (shift - 1)),
        base(int64_t{ambient} << shade_bits), top(int64_t{kMaxShade} << shade_bits) {}
  int32_t operator()(int64_t n_dot_l) const {
    const int64_t lit = (kMaxShade * std::max<int64_t>(n_dot_l, 0) + half) >> shift;  // shift_round
    return static_cast<int32_t>(std::min<int64_t>(base + lit, top));
  }
  int shift;
  int64_t half, base, top;
};

inline int32_t gouraud_shade(int64_t n_dot_l, int ambient, int shade_bits) {
  return GouraudRule(ambient, shade_bits)(n_dot_l);
}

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
// the mesh, the DrawParams and the Lighting is copied once, for the loops that shade one
// position after another.
struct PositionShader {
  PositionShader(const Mesh& mesh, const DrawParams& params, const Mat3& rotation,
                 const Lighting& light, const Vec3Pos* at)
      : r(rotation), lighting(light), normals(mesh.vertex_normals.data()), positions(at),
        mode(params.quality.normal_mode), gouraud(params.ambient, params.quality.shade_bits) {}

  // Out of line (light.cpp): the polygon loop calls it for a lazy shade not yet lit,
  // with a square root, and keeps its own registers.
  int32_t operator()(size_t i) const;

  // The lazy shades' common case, a light per position in object space (the normals as
  // loaded), inline for the polygon loop that has registers to spare.
  bool lit_in_object_space() const {
    return lighting.per_vertex && mode == NormalMode::LightInObjectSpace;
  }
  int32_t object_space_shade(size_t i) const {
    const Vec3Pos p = positions[i];
    return gouraud(dot_q24(normals[i], light_from(lighting, p.x, p.y, p.z)));
  }

  Mat3 r;
  Lighting lighting;
  const Vec3Q12* normals;
  const Vec3Pos* positions;  // read only with a light per position
  NormalMode mode;
  GouraudRule gouraud;
};

// The Gouraud shades of the positions: in work.vertex_shade, or, with a cache and the
// light in object space, kept in the cache and recomputed only when its key changes
// (reused tells which). With a light per position (a square root each) they are computed
// lazily, position by position as drawn polygons ask for them (shade[i] is kShadeUnknown
// until then), so that the positions only culled faces use are never lit; else all at once,
// where the AVX-512 kernel still leaves kShadeUnknown for each group of eight positions whose
// normals all face away from the eye (light.cpp), and the polygon loop lights the few of
// them a front face has.
inline constexpr int32_t kShadeUnknown = -1;  // below every shade (ambient and light >= 0)
struct VertexShades {
  int32_t* shade = nullptr;
  bool lazy = false;
};
VertexShades vertex_shades(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                           const Lighting& lighting, bool all_inside, Workspace& work,
                           ShadeCache* cache, bool& reused);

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
