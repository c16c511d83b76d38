// One object's polygons through the stages (stages.hpp): the positions transformed and
// projected (transform.cpp), the light made and the shades taken (light.cpp), each polygon
// wholly outside a plane dropped, one with a corner outside clipped (clip.cpp), back faces
// culled, and each visible polygon handed to the fill (raster.cpp) with its ramp and shades.
// In: a Mesh and DrawParams that pass check_draw_params. Out: the frame (and depth buffer)
// drawn over, and DrawStats.
//
// Ranges (why nothing overflows). scene_in_range: mesh radius + |distance| <= kMaxCoord =
// 2^30 (Q16, 16384 units), enforced where scenes are built. A rotation-matrix row has
// length 4096 (1 + 2^-11) at most (entries within 0.51 of exact), so a rotated position
// is below 2^30 (1 + 2^-11) in every component and, translated, below 2^30 (1 + 2^-10) <
// 2^31: int32 holds view space. Rotation sums three Q12 x Q16 products (< 2^43 each) in 64
// bits. Clip-plane distances are below kGuardScale 2^31 + kFocalX 2^31 < 2^61, and the clip
// interpolation multiplies them by a coordinate difference (< 2^32) in 128 bits. Only
// positions inside every plane are projected, and the clips leave every corner inside
// (crossings are rounded, so within a unit), hence within the guard band: |x|, |y| below
// (8192 + 160) 64 + 1 < kMaxScreenCoord sub-pixels, and the depth key is in
// [kDepthNear kNearZ / 2^31, kDepthNear] = [819, 2^29], never 0.
#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "stages.hpp"

namespace mode13 {

static_assert(Quality{}.subpixel_bits == kSubpixelBits && Quality{}.shade_bits == kShadeBits &&
              Quality{}.sine_bits == kSineTableBits);
static_assert(kMaxSubpixelBits <= kFocalBits && kMaxPosBits <= kPosBits);

void check_draw_params(const Mesh& mesh, const DrawParams& params) {
  require_checked_mesh(mesh);
  auto fail = [](const std::string& what) { throw std::invalid_argument("DrawParams: " + what); };
  auto in_range = [&fail](const char* field, int value, int low, int high) {
    if (value < low || value > high)
      fail(std::string(field) + " " + std::to_string(value) + " is outside " + std::to_string(low) +
           ".." + std::to_string(high));
  };
  in_range("shading", static_cast<int>(params.shading), 0, static_cast<int>(Shading::Gouraud));
  in_range("depth_test", static_cast<int>(params.depth_test), 0, static_cast<int>(DepthTest::Off));
  in_range("light.kind", static_cast<int>(params.light.kind), 0, static_cast<int>(LightKind::Sun));
  if (params.ambient < 0 || params.ambient > kMaxShade)
    fail("ambient " + std::to_string(params.ambient) + " is outside 0..15");
  if (params.ramp < 0 || params.ramp >= kRamps)
    fail("ramp " + std::to_string(params.ramp) + " is outside 0..15");
  const Light& light = params.light;
  if (light.kind == LightKind::Sun) {
    // |d|^2 within (4096 (1 +- 1/64))^2: a zero or tiny direction would be divided by, and
    // the view-space normal modes dot with it as it is.
    const Vec3Q12 d = light.direction;
    const int64_t length2 = dot_q24(d, d);
    constexpr int64_t kLow = (kQ12One - kQ12One / 64) * (kQ12One - kQ12One / 64);
    constexpr int64_t kHigh = (kQ12One + kQ12One / 64) * (kQ12One + kQ12One / 64);
    if (length2 < kLow || length2 > kHigh)
      fail("the sun's direction must be a unit vector (Q12, length 4096)");
  } else if (light.position == object_position(params)) {
    fail("the point light sits at the object's centre");
  }
  if (params.shading == Shading::Gouraud && mesh.vertex_normals.size() != mesh.positions.size())
    fail("a mesh drawn Gouraud needs one vertex normal per position "
         "(PrepareOptions::vertex_normals)");
  const Quality& q = params.quality;
  in_range("Quality::subpixel_bits", q.subpixel_bits, kMinSubpixelBits, kMaxSubpixelBits);
  in_range("Quality::shade_bits", q.shade_bits, kMinShadeBits, kMaxShadeBits);
  in_range("Quality::sine_bits", q.sine_bits, kMinSineBits, kSineTableBits);
  in_range("Quality::light_mode", static_cast<int>(q.light_mode), 0, static_cast<int>(LightMode::Auto));
  in_range("Quality::normal_mode", static_cast<int>(q.normal_mode), 0,
           static_cast<int>(NormalMode::RotateAndRenormalize));
  in_range("Quality::gouraud_rule", static_cast<int>(q.gouraud_rule), 0,
           static_cast<int>(GouraudRule::EdgeAndSpan));
  if (mesh.pos_bits < kMinPosBits || mesh.pos_bits > kMaxPosBits)
    fail("Mesh::pos_bits " + std::to_string(mesh.pos_bits) + " is outside 8..16");
  if (!scene_in_range(mesh, params))
    fail("the object lies beyond the scene's range (scene_in_range: radius + |position| <= 16384)");
}

bool scene_in_range(const Mesh& mesh, const DrawParams& params) {
  if (mesh.radius < 0) return false;
  if (!params.position) {
    const int64_t distance = params.distance < 0 ? -int64_t{params.distance} : params.distance;
    return mesh.radius + distance <= kMaxCoord;
  }
  const Vec3Pos p = *params.position;
  for (const int64_t c : {int64_t{p.x}, int64_t{p.y}, int64_t{p.z}})
    if (mesh.radius + (c < 0 ? -c : c) > kMaxCoord) return false;
  return true;
}

bool uses_depth_test(const Mesh& mesh, const DrawParams& params) {
  switch (params.depth_test) {
    case DepthTest::On: return true;
    case DepthTest::Off: return false;
    default: return !mesh.closed_convex;
  }
}

DrawStats draw_mesh(const Mesh& mesh, const DrawParams& params, Frame& frame,
                    DepthBuffer& depth, Workspace& work) {
  work.thread.claim("draw_mesh");
  // check_draw_params: in object_bounds.
  // An object whose bounding sphere is inside every clip plane needs no clip test (the
  // standard torus, most objects); the frame and the stats are the same either way.
  const bool inside = object_bounds(mesh, params) == Bounds::Inside;
  return detail::draw_mesh_checked(mesh, params, frame, depth, work, inside, nullptr);
}

namespace detail {
namespace {

// The cull and copy of a quad in the loop below: whether signed_area2 > 0 (a front face),
// and then its corners copied into corners[0..4), and `unknown` whether one of their shades
// is kShadeUnknown (negative).
struct PlainQuad {
  bool operator()(const ScreenVertex* screen, const uint32_t* index, ScreenVertex* corners,
                  bool& unknown) const {
    const ScreenVertex &a = screen[index[0]], &b = screen[index[1]], &c = screen[index[2]],
                       &d = screen[index[3]];
    if (signed_area2(screen, index, 4) <= 0) return false;
    corners[0] = a;
    corners[1] = b;
    corners[2] = c;
    corners[3] = d;
    unknown = (a.shade | b.shade | c.shade | d.shade) < 0;
    return true;
  }
};

#if defined(__x86_64__)
// The same, each corner one 16-byte register: signed_area2's diagonal form (c - a) x (d - b)
// with the differences in 32-bit lanes (exact: the corners are inside the guard band, below
// 2^22 sub-pixels) and the two products in 64 bits, as in raster.hpp.
struct Avx2Quad {
  __attribute__((target("avx2"))) bool operator()(const ScreenVertex* screen,
                                                  const uint32_t* index, ScreenVertex* corners,
                                                  bool& unknown) const {
    auto* to = reinterpret_cast<__m128i*>(corners);
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(screen + index[0]));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(screen + index[1]));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(screen + index[2]));
    const __m128i d = _mm_loadu_si128(reinterpret_cast<const __m128i*>(screen + index[3]));
    const __m128i e = _mm_sub_epi32(c, a), f = _mm_sub_epi32(d, b);  // (x, y, ...) each
    const __m128i ey_fx = _mm_mul_epi32(_mm_srli_epi64(e, 32), f);
    const __m128i ex_fy = _mm_mul_epi32(e, _mm_srli_epi64(f, 32));
    if (_mm_cvtsi128_si64(_mm_sub_epi64(ey_fx, ex_fy)) <= 0) return false;
    _mm_storeu_si128(to, a);
    _mm_storeu_si128(to + 1, b);
    _mm_storeu_si128(to + 2, c);
    _mm_storeu_si128(to + 3, d);
    const __m128i any = _mm_or_si128(_mm_or_si128(a, b), _mm_or_si128(c, d));
    unknown = (_mm_movemask_ps(_mm_castsi128_ps(any)) & 4) != 0;  // the shade lane's sign
    return true;
  }
};
#endif

// Whether the polygon at index is a front face (the cull: signed_area2 > 0), and then its
// corners copied into corners[0..n) and `unknown` whether one of their shades is
// kShadeUnknown; a quad's by quad, which reads each corner once.
template <class Quad>
inline bool copy_front_face(const Quad& quad, const ScreenVertex* screen, const uint32_t* index,
                            int n, ScreenVertex* corners, bool& unknown) {
  if (n == 4) return quad(screen, index, corners, unknown);
  if (signed_area2(screen, index, n) <= 0) return false;
  int32_t shades = 0;
  for (int k = 0; k < n; ++k) {
    corners[k] = screen[index[k]];
    shades |= corners[k].shade;
  }
  unknown = shades < 0;
  return true;
}

// Lazy shade i: lit now (kObjectSpace: shader.object_space_shade) unless it already is.
template <bool kObjectSpace = false>
inline int32_t lazy_shade(int32_t* shade, uint32_t i, const PositionShader& shader) {
  int32_t s = shade[i];
  if (s == kShadeUnknown) shade[i] = s = kObjectSpace ? shader.object_space_shade(i) : shader(i);
  return s;
}

// The polygon loop for an object inside every clip plane drawn Gouraud with a shade per
// position: eager (carried in screen), or kLazy (shade[i], lit as first asked for). With
// kObjectSpace, shade_position.lit_in_object_space(): a shade is lit inline, and eager
// shades may be kShadeUnknown (vertex_shades' AVX-512 kernel), lit as asked for. The
// general loop's per-object choices made once, its counts kept in registers; the same
// polygons reach the fill in the same order, with the same corners.
template <bool kLazy, bool kObjectSpace, class Quad>
inline void inside_gouraud_loop(const Mesh& mesh, const ScreenVertex* screen, int32_t* shade,
                                const PositionShader& shade_position, FillStyle& style,
                                uint8_t object_base, Frame& frame, DepthBuffer* depth,
                                DrawStats& stats) {
  const Quad front_quad;
  const uint32_t* const mesh_corners = mesh.corners.data();
  const Polygon* const end = mesh.polygons.data() + mesh.polygons.size();
  std::array<ScreenVertex, kMaxFillCorners> corners;
  uint8_t style_ramp = kObjectRamp;  // the ramp of style.base
  style.base = object_base;
  int culled = 0;  // every other polygon is drawn
  bool covered = false;
  for (const Polygon* polygon = mesh.polygons.data(); polygon != end; ++polygon) {
    const uint32_t* index = mesh_corners + polygon->first;
    const int n = static_cast<int>(polygon->count);
    bool unknown = false;
    if (!copy_front_face(front_quad, screen, index, n, corners.data(), unknown)) {
      ++culled;
      continue;
    }
    if constexpr (!kLazy && kObjectSpace) {
      // The shades the kernel left for positions facing away from the eye (vertex_shades),
      // lit now for the few front faces that have one.
      if (unknown) [[unlikely]] {
        for (int k = 0; k < n; ++k)
          if (corners[k].shade == kShadeUnknown)
            corners[k].shade = lazy_shade<kObjectSpace>(shade, index[k], shade_position);
      }
    }
    if constexpr (kLazy) {
      auto light = [&](int k) {
        corners[k].shade = lazy_shade<kObjectSpace>(shade, index[k], shade_position);
      };
      if (n == 4) {  // unrolled for the common quad
        light(0);
        light(1);
        light(2);
        light(3);
      } else {
        for (int k = 0; k < n; ++k) light(k);
      }
    }
    assert(polygon->ramp == kObjectRamp || polygon->ramp < kRamps);
    if (polygon->ramp != style_ramp) {  // most polygons share their neighbour's ramp
      style_ramp = polygon->ramp;
      style.base = style_ramp == kObjectRamp ? object_base : palette_index(style_ramp, 0);
    }
    covered |= fill_convex(corners.data(), n, style, frame, depth);
  }
  stats.drawn += static_cast<int>(mesh.polygons.size()) - culled;
  stats.culled += culled;
  stats.covered = stats.covered || covered;
}

template <bool kLazy, bool kObjectSpace>
void draw_inside_gouraud(const Mesh& mesh, const ScreenVertex* screen, int32_t* shade,
                         const PositionShader& shade_position, FillStyle& style,
                         uint8_t object_base, Frame& frame, DepthBuffer* depth,
                         DrawStats& stats) {
  inside_gouraud_loop<kLazy, kObjectSpace, PlainQuad>(mesh, screen, shade, shade_position, style,
                                                      object_base, frame, depth, stats);
}

#if defined(__x86_64__)
// Compiled for AVX2 as a whole (flatten: the loop and the quad's cull inlined into it).
template <bool kLazy, bool kObjectSpace>
[[gnu::flatten]] __attribute__((target("avx2"))) void draw_inside_gouraud_avx2(
    const Mesh& mesh, const ScreenVertex* screen, int32_t* shade,
    const PositionShader& shade_position, FillStyle& style, uint8_t object_base, Frame& frame,
    DepthBuffer* depth, DrawStats& stats) {
  inside_gouraud_loop<kLazy, kObjectSpace, Avx2Quad>(mesh, screen, shade, shade_position, style,
                                                     object_base, frame, depth, stats);
}
#endif

}  // namespace

DrawStats draw_mesh_checked(const Mesh& mesh, const DrawParams& params, Frame& frame,
                            DepthBuffer& depth, Workspace& work, bool all_inside,
                            ShadeCache* cache) {
  assert(params.ambient >= 0 && params.ambient <= kMaxShade);
  assert(params.ramp >= 0 && params.ramp < kRamps);
  const bool gouraud = params.shading == Shading::Gouraud;
  assert(!gouraud || mesh.vertex_normals.size() == mesh.positions.size());
  assert(scene_in_range(mesh, params));
  const Quality& quality = params.quality;
  assert(quality.sine_bits >= kMinSineBits && quality.sine_bits <= kSineTableBits);
  assert(mesh.pos_bits >= kMinPosBits && mesh.pos_bits <= kMaxPosBits);
  const Camera camera{near_plane_z(mesh.pos_bits), quality.subpixel_bits};

  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, quality.sine_bits);
  const Vec3Pos position = object_position(params);  // kPosBits
  const Vec3Pos origin = mesh_origin(mesh, params);
  const Lighting lighting = make_lighting(params.light, r, position, quality, mesh, gouraud);
  const bool object_space = quality.normal_mode == NormalMode::LightInObjectSpace;

  // Gouraud shades per position, unless the light is taken per polygon (then per corner).
  // Computed all at once (not lazy), they are taken before the positions, which
  // carry them into work.screen and so into each polygon's corners.
  const bool shade_per_corner = gouraud && lighting.per_polygon;
  VertexShades shades;
  bool reused = false;
  if (gouraud && !shade_per_corner)
    shades = vertex_shades(mesh, params, r, lighting, all_inside, work, cache, reused);
  const bool lazy = shades.lazy;
  const bool eager = gouraud && !shade_per_corner && !lazy;
  // The view-space positions are read by the clips and by a light in view space only.
  const bool keep_view = !all_inside || !object_space;
  transform_positions(mesh, r, origin, camera, all_inside, keep_view,
                      eager ? shades.shade : nullptr, work);
  // Where a point light is taken, in the normals' space.
  auto position_of = [&](uint32_t i) { return object_space ? mesh.positions[i] : work.view[i]; };
  auto centroid_light = [&](const uint32_t* index, int n) {
    int64_t sum[3] = {0, 0, 0};
    for (int k = 0; k < n; ++k) {
      const Vec3Pos p = position_of(index[k]);
      sum[0] += p.x;
      sum[1] += p.y;
      sum[2] += p.z;
    }
    return light_from(lighting, div_round(sum[0], n), div_round(sum[1], n), div_round(sum[2], n));
  };
  const Vec3Pos* light_positions = object_space ? mesh.positions.data() : work.view.data();
  // The shade of position i, lit now if lazy and not yet lit.
  const PositionShader shade_position(mesh, params, r, lighting, light_positions);
  int32_t* const shade = shades.shade;
  auto vertex_shade = [&](uint32_t i) { return lazy ? lazy_shade(shade, i, shade_position) : shade[i]; };
  std::array<int32_t, kMaxPolygonCorners> shade_of{};
  auto corner_shades = [&](const uint32_t* index, int n) {
    if (!shade_per_corner) {
      for (int k = 0; k < n; ++k) shade_of[k] = vertex_shade(index[k]);
      return;
    }
    const Vec3Q12 l = centroid_light(index, n);
    for (int k = 0; k < n; ++k) {
      const Vec3Q12 normal = lighting_normal(r, mesh.vertex_normals[index[k]], quality.normal_mode);
      shade_of[k] = gouraud_shade(dot_q24(normal, l), params.ambient, quality.shade_bits);
    }
  };

  DepthBuffer* depth_buffer = uses_depth_test(mesh, params) ? &depth : nullptr;
  FillStyle style;
  style.shading = params.shading;
  const uint8_t object_base = palette_index(params.ramp, 0);
  style.base = object_base;
  uint8_t style_ramp = kObjectRamp;  // the ramp of style.base
  style.subpixel_bits = quality.subpixel_bits;
  style.shade_bits = quality.shade_bits;
  style.dither = quality.dither;
  style.gouraud_rule = quality.gouraud_rule;
  // With every position projected (all inside), one box over them all holds every polygon's.
  if (depth_buffer != nullptr && all_inside) {
    mark_depth_box(work.screen.data(), work.screen.size(), camera.subpixel_bits, depth);
    style.depth_marked = true;
  }

  DrawStats stats;
  if (all_inside && gouraud && !shade_per_corner) {
    const ScreenVertex* const screen = work.screen.data();
    auto draw = [&](auto lazy_c, auto object_space_c) {
      constexpr bool kLazy = decltype(lazy_c)::value;
      constexpr bool kObjectSpace = decltype(object_space_c)::value;
#if defined(__x86_64__)
      if (use_avx2())
        return draw_inside_gouraud_avx2<kLazy, kObjectSpace>(
            mesh, screen, shade, shade_position, style, object_base, frame, depth_buffer, stats);
#endif
      draw_inside_gouraud<kLazy, kObjectSpace>(mesh, screen, shade, shade_position, style,
                                               object_base, frame, depth_buffer, stats);
    };
    if (!lazy && shade_position.lit_in_object_space()) draw(std::false_type{}, std::true_type{});
    else if (!lazy) draw(std::false_type{}, std::false_type{});
    else if (shade_position.lit_in_object_space()) draw(std::true_type{}, std::true_type{});
    else draw(std::true_type{}, std::false_type{});
    stats.shades_reused = reused ? 1 : 0;
    return stats;
  }
  std::array<ScreenVertex, kMaxFillCorners> corners;
  std::array<ClipVertex, kMaxFillCorners> clip_a, clip_b;
  // Copies of the arrays' addresses: fill_convex, opaque here, could otherwise have changed
  // the vectors, which would be read again for every polygon.
  const uint32_t* const mesh_corners = mesh.corners.data();
  const ScreenVertex* const screen = work.screen.data();
  const uint8_t* const outside = work.outside.data();
  // Whether the corners need shades beyond those work.screen carries (none flat, or the
  // eager Gouraud shades): the lazy ones, or those taken per corner.
  const bool shade_corners = lazy || shade_per_corner;
  for (const Polygon& polygon : mesh.polygons) {
    const uint32_t* index = mesh_corners + polygon.first;
    const int n_in = static_cast<int>(polygon.count);
    uint8_t any_out = 0;
    if (!all_inside) {
      uint8_t all_out = 0xff;
      for (int k = 0; k < n_in; ++k) {
        any_out |= outside[index[k]];
        all_out &= outside[index[k]];
      }
      if (all_out != 0) {  // wholly outside one plane
        ++stats.clipped_away;
        continue;
      }
    }
    int n = n_in;
    if (any_out == 0) {
      bool unknown = false;  // (the kernel leaves shades unknown for the loop above only)
      if (!copy_front_face(PlainQuad{}, screen, index, n, corners.data(), unknown)) {
        ++stats.culled;
        continue;
      }
      if (shade_corners) {
        if (lazy) {
          for (int k = 0; k < n; ++k) corners[k].shade = lazy_shade(shade, index[k], shade_position);
        } else {
          corner_shades(index, n);
          for (int k = 0; k < n; ++k) corners[k].shade = shade_of[k];
        }
      }
    } else {
      if (gouraud) corner_shades(index, n);
      for (int k = 0; k < n; ++k) clip_a[k] = {work.view[index[k]], gouraud ? shade_of[k] : 0};
      ClipVertex* in = clip_a.data();
      ClipVertex* out = clip_b.data();
      for (int i = 0; i < kClipPlanes && n >= 3; ++i) {
        if (!(any_out & (1 << i))) continue;
        n = clip_against(1 << i, in, n, out, camera);
        std::swap(in, out);
      }
      if (n < 3) {
        ++stats.clipped_away;
        continue;
      }
      for (int k = 0; k < n; ++k) {
        corners[k] = project(in[k].p, camera);
        corners[k].shade = in[k].shade;
      }
      if (signed_area2(corners.data(), n) <= 0) {
        ++stats.culled;
        continue;
      }
    }
    if (!gouraud) {
      const Vec3Q12 l = lighting.per_polygon || lighting.per_vertex ? centroid_light(index, n_in)
                                                                    : lighting.uniform;
      const int64_t n_dot_l = dot_q24(lighting_normal(r, polygon.normal, quality.normal_mode), l);
      style.flat_shade = static_cast<uint8_t>(flat_shade(n_dot_l, params.ambient));
      if (quality.dither) style.flat_value = gouraud_shade(n_dot_l, params.ambient, quality.shade_bits);
    }
    assert(polygon.ramp == kObjectRamp || polygon.ramp < kRamps);
    if (polygon.ramp != style_ramp) {  // most polygons share their neighbour's ramp
      style_ramp = polygon.ramp;
      style.base = style_ramp == kObjectRamp ? object_base : palette_index(style_ramp, 0);
    }
    if (fill_convex(corners.data(), n, style, frame, depth_buffer)) stats.covered = true;
    ++stats.drawn;
  }
  stats.shades_reused = reused ? 1 : 0;
  return stats;
}

}  // namespace detail

DrawStats render_frame(const Mesh& mesh, const DrawParams& params, uint8_t background,
                       Frame& frame, DepthBuffer& depth, Workspace& work) {
  frame.clear(background);
  if (uses_depth_test(mesh, params)) depth.clear();
  return draw_mesh(mesh, params, frame, depth, work);
}

}  // namespace mode13
