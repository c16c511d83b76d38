// The lighting stage. In: the light (view space), R, the object's position, the Quality and
// the mesh's normals. Out: a Lighting for the frame (one light vector, or a point light to be
// taken per position or polygon centroid) and the shades, shade = ambient + 15 max(0, n.l)
// rounded to nearest and clamped to 15: flat per polygon (a whole shade), Gouraud per
// position (Quality::shade_bits of fraction), cached across frames where nothing they read
// has changed. Guarantees: LightMode::Auto's one vector per object is within half a shade of
// the per-position one (the proof below).
#include <array>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)
#include "stages.hpp"

namespace mode13 {
namespace {

// R^T d, rounded: a vector of view space (the mesh's pos_bits) turned into object space.
void to_object_space(const Mat3& r, const int64_t d[3], int64_t out[3]) {
  for (int c = 0; c < 3; ++c)
    out[c] = shift_round(r.m[0][c].raw() * d[0] + r.m[1][c].raw() * d[1] + r.m[2][c].raw() * d[2], kQ12Bits);
}

using detail::Lighting;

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

// LightMode::Auto: whether one vector for the whole object is within half a shade of the
// vector taken at each position (Gouraud) or centroid (flat), proven from the light's
// distance P (relative to the object's centre, in the normals' space) and a radius rho
// of the object. Both are in the mesh's format.
//
// Proof. Let q (|q| <= rho) be a position or centroid relative to the centre, u = P/|P| the
// per-object vector and w = (P - q)/|P - q| the per-position one, theta the angle between
// them: the angle at the light of the triangle centre, light, q. By the sine rule
// sin theta = |q| sin(angle at q) / |P| <= rho/|P| =: s, and theta < 90 degrees since
// (P - q).P >= |P|^2 - rho |P| > 0. The test asks |P| >= 32 rho, so s <= 1/32, and
//   |u - w| = 2 sin(theta/2) = sin theta / cos(theta/2)
//           <= s / sqrt((1 + sqrt(1 - s^2)) / 2) <= 1.000123 s <= 1.000123 / 32.
// max(0, .), the ambient added and the clamp at 15 move no difference up, so the shades
// differ by at most 15 |n| |u - w| <= 15 (1 + 2^-10) 1.000123 / 32 < 0.4693 shade (|n| is
// 4096 within a unit per component, turned by R in the view-space normal modes). Rounding
// adds, at most: the per-object vector's three roundings of 0.87 unit (normalise, turn by
// R^T, normalise: 2.7 / 4096) and the per-position vector's normalisation (0.87 / 4096):
// 15 x 3.6 / 4096 < 0.014 shade; the matrix entries'
// 0.51 / 4096 against an exact rotation, 15 x 3 x 0.51 / 4096 < 0.006 shade; a turned
// normal's rounding (view-space normal modes), 15 x 0.87 / 4096 < 0.0032 shade; the shade's
// fraction, 2^-17. In all < 0.493: within half a shade of the per-position vector, the
// engine's (PerVertex) as well as an exact one. (tests/test_light_skips.cpp checks it on
// random meshes, poses and lights.)
// rho: the mesh's radius, widened by 1/1024 for the rotation of the positions (view-space
// normal modes: positions as turned, within radius (1 + 3.7e-4) + 1), and by 8 units for
// the centroid's rounding (0.87) and the light's rounding into the mesh's format and by
// R^T (1.75, which moves the direction as a position 1.75 (32/31) further out would, by
// the superadditivity of asin). A light inside the object or near it fails the test and is
// taken per position.
static_assert(kAutoLightRatio >= 32, "the proof above needs s <= 1/32");
int64_t auto_radius(const Mesh& mesh) {
  return int64_t{mesh.radius} + mesh.radius / 1024 + 8;
}

// |p|^2 >= (kAutoLightRatio rho)^2: components below 2^32, rho below 2^31, in 128 bits.
bool auto_per_object(const int64_t p[3], const Mesh& mesh) {
  const Int128 d2 = Int128{p[0]} * p[0] + Int128{p[1]} * p[1] + Int128{p[2]} * p[2];
  const Int128 least = Int128{kAutoLightRatio} * auto_radius(mesh);
  return d2 >= least * least;
}

#if defined(__x86_64__)
static_assert(sizeof(Vec3Q12) == 3 * sizeof(int32_t));

// GouraudRule on four 64-bit lanes of n.l: max(0, .) (then 15 x, plus half, shifted: not
// negative, so the logical shift is the arithmetic one), plus base, at most top.
__attribute__((target("avx2"))) inline __m256i gouraud_lanes(__m256i n_dot_l, __m128i shift,
                                                             __m256i half, __m256i base,
                                                             __m256i top) {
  const __m256i negative = _mm256_cmpgt_epi64(_mm256_setzero_si256(), n_dot_l);
  const __m256i lit = _mm256_andnot_si256(negative, n_dot_l);
  const __m256i scaled = _mm256_add_epi64(_mm256_sub_epi64(_mm256_slli_epi64(lit, 4), lit), half);
  static_assert(kMaxShade == 15);
  const __m256i shade = _mm256_add_epi64(base, _mm256_srl_epi64(scaled, shift));
  return _mm256_blendv_epi8(shade, top, _mm256_cmpgt_epi64(shade, top));
}

// out[i] = gouraud(dot_q24(normals[i], l)) for the first count - count % 8 positions, eight
// at a time in AVX2: three loads of eight components each, sorted into x, y and z lanes
// (two blends and a permutation each), the products in 64 bits (vpmuldq: the even
// positions, then the odd ones shifted down), the sums and GouraudRule exact as the scalar
// loop's. Returns the positions done.
__attribute__((target("avx2"))) size_t shade_normals_avx2(const Vec3Q12* normals, size_t count,
                                                          Vec3Q12 l,
                                                          const detail::GouraudRule& gouraud,
                                                          int32_t* out) {
  const __m256i lx = _mm256_set1_epi64x(l.x.raw()), ly = _mm256_set1_epi64x(l.y.raw()),
                lz = _mm256_set1_epi64x(l.z.raw());
  const __m128i shift = _mm_cvtsi32_si128(gouraud.shift);
  const __m256i half = _mm256_set1_epi64x(gouraud.half), base = _mm256_set1_epi64x(gouraud.base),
                top = _mm256_set1_epi64x(gouraud.top);
  const size_t whole = count - count % 8;
  for (size_t i = 0; i < whole; i += 8) {
    __m256i x, y, z;
    detail::load_triples(normals + i, x, y, z);
    const __m256i even =
        _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(x, lx), _mm256_mul_epi32(y, ly)),
                         _mm256_mul_epi32(z, lz));
    const __m256i odd = _mm256_add_epi64(
        _mm256_add_epi64(_mm256_mul_epi32(_mm256_srli_epi64(x, 32), lx),
                         _mm256_mul_epi32(_mm256_srli_epi64(y, 32), ly)),
        _mm256_mul_epi32(_mm256_srli_epi64(z, 32), lz));
    // Each shade fits 32 bits (at most top): the odd ones into the even ones' high halves.
    const __m256i shades =
        _mm256_blend_epi32(gouraud_lanes(even, shift, half, base, top),
                           _mm256_slli_epi64(gouraud_lanes(odd, shift, half, base, top), 32), 0xaa);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), shades);
  }
  return whole;
}

// A point light per position in AVX-512 (F, VL, DQ, CD, BW), eight positions at a time in
// 64-bit lanes: normalize_q12 and the shade, exact, by multiplications where the scalar
// code divides (a square root and a reciprocal by Newton's iteration, each quotient by the
// reciprocal and its remainder), with every lane's result checked and a group of eight
// done by the scalar code should any check fail (use_avx512, stages.hpp: so that
// set_span_lanes(4) and plain compare it with the scalar code).
MODE13_AVX512_BEGIN

// floor(2^35 / sqrt(t + 1/2)) for t = 256..1023 (entry t - 256): 2^46 / sqrt(m) within
// 2^-9.9 for m in [t 2^22, (t + 1) 2^22), the seed of the reciprocal square root below.
constexpr auto kRsqrtSeeds = [] {
  std::array<uint32_t, 768> seeds{};
  __extension__ typedef unsigned __int128 U128;  // (x86-64 only)
  for (uint32_t t = 256; t < 1024; ++t)
    seeds[t - 256] = isqrt_bitwise(static_cast<uint64_t>((U128{1} << 71) / (2 * t + 1)));
  return seeds;
}();

// floor((c 2^12 + floor(root / 2)) / root), normalize_q12's unit component, from recip ~
// 2^49 / root: the product's floor is within one of the quotient, the remainder settles it,
// and `bad` gets the lanes where it did not.
[[gnu::always_inline]] MODE13_AVX512 inline __m512i unit_lanes(__m512i c, __m512i root,
                                                              __m512i recip, __mmask8& bad) {
  const __m512i half_root = _mm512_srli_epi64(root, 1);
  const __m512i a = _mm512_add_epi64(_mm512_slli_epi64(c, kQ12Bits), half_root);
  // a recip < 2^62: |c| < 2^29, recip <= 2^21
  const __m512i product = _mm512_add_epi64(_mm512_slli_epi64(_mm512_mul_epi32(c, recip), kQ12Bits),
                                           _mm512_mul_epu32(half_root, recip));
  const __m512i q = _mm512_srai_epi64(product, 49);
  return detail::settle_quotient(q, _mm512_sub_epi64(a, _mm512_mul_epi32(q, root)), root, bad);
}

// The normalize_q12 scale of one component: truncated by 2^k, or times 2^up.
[[gnu::always_inline]] MODE13_AVX512 inline __m512i scale_lanes(__m512i c, __m512i k, __m512i low,
                                                               __m512i up) {
  c = _mm512_srav_epi64(_mm512_add_epi64(c, _mm512_and_si512(_mm512_srai_epi64(c, 63), low)), k);
  return _mm512_sllv_epi64(c, up);
}

// n c, n sign-extended from int32 lanes.
[[gnu::always_inline]] MODE13_AVX512 inline __m512i times_lanes(__m256i n, __m512i c) {
  return _mm512_mullo_epi64(_mm512_cvtepi32_epi64(n), c);
}

// out[i] = shade(i) (a PositionShader's object_space_shade) for every position, eight at a
// time where the lanes' checks hold; a group of eight in the dark is the ambient's shade
// without its square roots. With the eye's position in object space, a lane whose normal
// faces away from it (n . (eye - p) <= 0) is left at kShadeUnknown where its group has none
// to light (on a smooth mesh, about two groups in five, which only back faces use).
MODE13_AVX512 void shade_points_avx512(const Vec3Pos* positions, const Vec3Q12* normals,
                                       size_t count, const detail::PositionShader& shade,
                                       const int64_t* eye, int32_t* out) {
  const int64_t* point = shade.lighting.point;
  const __m512i lx = _mm512_set1_epi64(point[0]), ly = _mm512_set1_epi64(point[1]),
                lz = _mm512_set1_epi64(point[2]);
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1);
  const detail::GouraudRule& rule = shade.gouraud;
  const __m512i half = _mm512_set1_epi64(rule.half), base = _mm512_set1_epi64(rule.base),
                top = _mm512_set1_epi64(rule.top);
  const __m128i shift = _mm_cvtsi32_si128(rule.shift);
  const __m512i three = _mm512_set1_epi64(int64_t{3} << 61);
  const __m512i ex = _mm512_set1_epi64(eye ? eye[0] : 0), ey = _mm512_set1_epi64(eye ? eye[1] : 0),
                ez = _mm512_set1_epi64(eye ? eye[2] : 0);
  const __m256i unknown = _mm256_set1_epi32(detail::kShadeUnknown), ambient = _mm256_set1_epi32(rule(0));
  const size_t whole = count - count % 8;
  for (size_t i = 0; i < whole; i += 8) {
    __m256i px, py, pz, nx, ny, nz;
    detail::load_triples(positions + i, px, py, pz);
    detail::load_triples(normals + i, nx, ny, nz);
    const __m512i qx = _mm512_cvtepi32_epi64(px), qy = _mm512_cvtepi32_epi64(py),
                  qz = _mm512_cvtepi32_epi64(pz);
    const __m512i dx = _mm512_sub_epi64(lx, qx), dy = _mm512_sub_epi64(ly, qy), dz = _mm512_sub_epi64(lz, qz);
    // The lanes in the dark: for a normal within the unit's range (|n| <= 4097 a component),
    // n . d + 6 |d|_1 < 0 (d = l - p, |d| < 2^35, so within 2^49) makes the dot below
    // negative, and the shade the ambient's. (normalize_q12's unit vector is 4096 d / |d|
    // to within one a component, so the dot is within 3 4097 of 4096 n . d / |d|, which is
    // at most 4096 n . d / |d|_1 < -24576.)
    const __m512i dark_sum = _mm512_add_epi64(
        _mm512_add_epi64(_mm512_add_epi64(times_lanes(nx, dx), times_lanes(ny, dy)), times_lanes(nz, dz)),
        _mm512_mullo_epi64(_mm512_set1_epi64(6),
                           _mm512_add_epi64(_mm512_add_epi64(_mm512_abs_epi64(dx), _mm512_abs_epi64(dy)),
                                            _mm512_abs_epi64(dz))));
    const __m256i n_max = _mm256_max_epu32(_mm256_max_epu32(_mm256_abs_epi32(nx), _mm256_abs_epi32(ny)),
                                           _mm256_abs_epi32(nz));
    const __mmask8 dark = _mm512_cmplt_epi64_mask(dark_sum, zero) &
                          _mm256_cmple_epu32_mask(n_max, _mm256_set1_epi32(kQ12One + 1));
    __mmask8 to_light = static_cast<__mmask8>(~dark);
    if (eye != nullptr) {  // and those facing away from the eye (|eye - p| < 2^34: within 2^48)
      const __m512i facing = _mm512_add_epi64(
          _mm512_add_epi64(times_lanes(nx, _mm512_sub_epi64(ex, qx)), times_lanes(ny, _mm512_sub_epi64(ey, qy))),
          times_lanes(nz, _mm512_sub_epi64(ez, qz)));
      to_light &= _mm512_cmpgt_epi64_mask(facing, zero);
    }
    if (to_light == 0) {  // none to light: each lane the ambient's shade or unknown
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm256_mask_blend_epi32(dark, unknown, ambient));
      continue;
    }
    // normalize_q12's scale: the largest component brought to 29 bits.
    const __m512i largest = _mm512_max_epu64(
        _mm512_max_epu64(_mm512_abs_epi64(dx), _mm512_abs_epi64(dy)), _mm512_abs_epi64(dz));
    __mmask8 bad = _mm512_cmpeq_epi64_mask(largest, zero);  // at the light: light_from's case
    const __m512i width = _mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_lzcnt_epi64(largest));
    const __m512i k = _mm512_max_epi64(_mm512_sub_epi64(width, _mm512_set1_epi64(29)), zero);
    const __m512i up = _mm512_max_epi64(_mm512_sub_epi64(_mm512_set1_epi64(29), width), zero);
    const __m512i low = _mm512_sub_epi64(_mm512_sllv_epi64(one, k), one);
    const __m512i cx = scale_lanes(dx, k, low, up), cy = scale_lanes(dy, k, low, up),
                  cz = scale_lanes(dz, k, low, up);
    // s = |c|^2 in [2^56, 3 2^58); m = s / 2^26 or, where s >= 2^58 (odd), s / 2^28: [2^30, 2^32).
    const __m512i s = _mm512_add_epi64(
        _mm512_add_epi64(_mm512_mul_epi32(cx, cx), _mm512_mul_epi32(cy, cy)), _mm512_mul_epi32(cz, cz));
    const __mmask8 odd = _mm512_cmpgt_epu64_mask(s, _mm512_set1_epi64((int64_t{1} << 58) - 1));
    const __m512i m = _mm512_mask_srli_epi64(_mm512_srli_epi64(s, 26), odd, s, 28);
    // y ~ 2^46 / sqrt(m) in (2^30, 2^31]: the seed, then two Newton steps y (3 - m y^2 / 2^92)
    // / 2, each product of two 32-bit numbers (2^-10 -> 2^-19 -> 2^-30 or so).
    // (The index is kept inside the table for a lane at the light, whose s is 0.)
    const __m512i seed = _mm512_min_epi64(
        _mm512_max_epi64(_mm512_sub_epi64(_mm512_srli_epi64(m, 22), _mm512_set1_epi64(256)), zero),
        _mm512_set1_epi64(kRsqrtSeeds.size() - 1));
    __m512i y = _mm512_cvtepu32_epi64(
        _mm512_i64gather_epi32(seed, reinterpret_cast<const int*>(kRsqrtSeeds.data()), 4));
    for (int step = 0; step < 2; ++step) {
      const __m512i t = _mm512_mul_epu32(m, _mm512_srli_epi64(_mm512_mul_epu32(y, y), 31));  // ~2^61
      y = _mm512_srli_epi64(_mm512_mul_epu32(y, _mm512_srli_epi64(_mm512_sub_epi64(three, t), 31)), 31);
    }
    // The length floor(sqrt(s)): m y / 2^33 (2^32 where odd), rounded, is within one of it;
    // e = s - root^2 in [0, 2 root] says it is, else which way to move.
    const __m512i my = _mm512_mul_epu32(m, y);
    __m512i root = _mm512_mask_srli_epi64(
        _mm512_srli_epi64(_mm512_add_epi64(my, _mm512_set1_epi64(int64_t{1} << 32)), 33), odd,
        _mm512_add_epi64(my, _mm512_set1_epi64(int64_t{1} << 31)), 32);
    __m512i e = _mm512_sub_epi64(s, _mm512_mul_epu32(root, root));
    const __m512i twice = _mm512_add_epi64(root, root);
    const __mmask8 over = _mm512_cmplt_epi64_mask(e, zero), under = _mm512_cmpgt_epi64_mask(e, twice);
    e = _mm512_mask_add_epi64(e, over, e, _mm512_sub_epi64(twice, one));
    e = _mm512_mask_sub_epi64(e, under, e, _mm512_add_epi64(twice, one));
    root = _mm512_mask_sub_epi64(root, over, root, one);
    root = _mm512_mask_add_epi64(root, under, root, one);
    bad |= _mm512_cmplt_epi64_mask(e, zero) | _mm512_cmpgt_epi64_mask(e, _mm512_add_epi64(root, root));
    // 2^49 / root ~ y / 2^10 (2^11 where odd), to within a few units of 2^20.
    const __m512i recip = _mm512_mask_srli_epi64(_mm512_srli_epi64(y, 10), odd, y, 11);
    const __m512i ux = unit_lanes(cx, root, recip, bad), uy = unit_lanes(cy, root, recip, bad),
                  uz = unit_lanes(cz, root, recip, bad);
    // dot_q24 and GouraudRule: max(0, .) 15, plus half, shifted, plus base, at most top.
    const __m512i dot = _mm512_add_epi64(
        _mm512_add_epi64(_mm512_mul_epi32(_mm512_cvtepi32_epi64(nx), ux),
                         _mm512_mul_epi32(_mm512_cvtepi32_epi64(ny), uy)),
        _mm512_mul_epi32(_mm512_cvtepi32_epi64(nz), uz));
    const __m512i lit = _mm512_max_epi64(dot, zero);
    static_assert(kMaxShade == 15);
    const __m512i scaled = _mm512_add_epi64(_mm512_sub_epi64(_mm512_slli_epi64(lit, 4), lit), half);
    const __m512i shades = _mm512_min_epi64(_mm512_add_epi64(base, _mm512_srl_epi64(scaled, shift)), top);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm512_cvtepi64_epi32(shades));
    if (bad != 0)
      for (size_t j = i; j < i + 8; ++j) out[j] = shade.object_space_shade(j);
  }
  for (size_t j = whole; j < count; ++j) out[j] = shade.object_space_shade(j);
}
MODE13_AVX512_END
#endif

// The Gouraud shade of every position into out[] (PositionShader); positions are read only
// for a light per position, and may be null otherwise.
void shade_positions(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                     const Lighting& lighting, const Vec3Pos* positions, int32_t* out,
                     const int64_t* eye = nullptr) {
  const Quality& quality = params.quality;
  const size_t count = mesh.positions.size();
  if (!lighting.per_vertex) {  // one light vector: the normals alone, no position read
    // Copies of our own, which the stores to out[] cannot alias.
    const Vec3Q12 l = lighting.uniform;
    const detail::GouraudRule gouraud(params.ambient, quality.shade_bits);
    const Vec3Q12* normals = mesh.vertex_normals.data();
    if (quality.normal_mode == NormalMode::LightInObjectSpace) {
      size_t done = 0;
#if defined(__x86_64__)
      if (detail::use_avx2()) done = shade_normals_avx2(normals, count, l, gouraud, out);
#endif
      for (size_t i = done; i < count; ++i) out[i] = gouraud(dot_q24(normals[i], l));
    } else {
      const Mat3 turn = r;
      const NormalMode mode = quality.normal_mode;
      for (size_t i = 0; i < count; ++i)
        out[i] = gouraud(dot_q24(detail::turn_normal(turn, normals[i], mode), l));
    }
    return;
  }
  const detail::PositionShader shade(mesh, params, r, lighting, positions);
#if defined(__x86_64__)
  if (shade.lit_in_object_space() && detail::use_avx512()) {
    shade_points_avx512(positions, mesh.vertex_normals.data(), count, shade, eye, out);
    return;
  }
#endif
  for (size_t i = 0; i < count; ++i) out[i] = shade(i);
}

// Everything shade_positions reads, for the light carried into object space (the normals
// and positions then do not move with the object): the mesh, the light vector (and the
// point light's position when taken per position), the ambient and the shade bits.
ShadeCache::Key shade_key(const Mesh& mesh, const DrawParams& params, const Lighting& lighting,
                          bool lazy) {
  ShadeCache::Key key;
  key.mesh = &mesh;
  key.positions = mesh.positions.data();
  key.normals = mesh.vertex_normals.data();
  key.count = mesh.positions.size();
  key.light = lighting.uniform;
  key.per_vertex = lighting.per_vertex;
  if (lighting.per_vertex)
    for (int c = 0; c < 3; ++c) key.point[c] = lighting.point[c];
  key.ambient = params.ambient;
  key.shade_bits = params.quality.shade_bits;
  key.lazy = lazy;  // (shades lit lazily are not all there for a frame that reads them all)
  return key;
}

}  // namespace

Vec3Q12 lighting_normal(const Mat3& r, Vec3Q12 n, NormalMode mode) {
  return detail::turn_normal(r, n, mode);
}

bool light_per_object(const Mesh& mesh, const DrawParams& params) {
  check_draw_params(mesh, params);
  const Quality& q = params.quality;
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, q.sine_bits);
  const Lighting lighting = detail::make_lighting(params.light, r, object_position(params), q,
                                                  mesh, params.shading == Shading::Gouraud);
  return !lighting.per_vertex && !lighting.per_polygon;
}

int64_t auto_light_distance(const Mesh& mesh) { return kAutoLightRatio * auto_radius(mesh); }

std::vector<int32_t> gouraud_vertex_shades(const Mesh& mesh, const DrawParams& params) {
  DrawParams gouraud = params;
  gouraud.shading = Shading::Gouraud;
  check_draw_params(mesh, gouraud);
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, params.quality.sine_bits);
  const Lighting lighting = detail::make_lighting(params.light, r, object_position(params),
                                                  params.quality, mesh, true);
  if (lighting.per_polygon) return {};  // shaded per corner: no shade per position
  std::vector<Vec3Pos> positions = mesh.positions;
  if (params.quality.normal_mode != NormalMode::LightInObjectSpace) {
    const Vec3Pos origin = detail::mesh_origin(mesh, params);
    for (Vec3Pos& p : positions) {
      p = rotate(r, p);
      p.x += origin.x;
      p.y += origin.y;
      p.z += origin.z;
    }
  }
  std::vector<int32_t> out(positions.size());
  shade_positions(mesh, params, r, lighting, positions.data(), out.data());
  return out;
}

namespace detail {

Lighting make_lighting(const Light& light, const Mat3& r, Vec3Pos object_position,
                       const Quality& quality, const Mesh& mesh, bool gouraud) {
  const bool object_space = quality.normal_mode == NormalMode::LightInObjectSpace;
  const int pos_bits = mesh.pos_bits;
  Lighting out;
  if (object_space) {
    out.uniform = object_light(light, r, object_position);
  } else if (light.kind == LightKind::Sun) {
    out.uniform = light.direction;
  } else {
    out.uniform = normalize_q12(int64_t{light.position.x} - object_position.x,
                                int64_t{light.position.y} - object_position.y,
                                int64_t{light.position.z} - object_position.z);
  }
  if (light.kind != LightKind::Point || quality.light_mode == LightMode::PerObject) return out;
  // Relative to the object's origin, in the mesh's format; turned into object space by R^T.
  const int64_t d[3] = {to_pos_bits(int64_t{light.position.x} - object_position.x, pos_bits),
                        to_pos_bits(int64_t{light.position.y} - object_position.y, pos_bits),
                        to_pos_bits(int64_t{light.position.z} - object_position.z, pos_bits)};
  if (object_space) {
    to_object_space(r, d, out.point);
  } else {
    out.point[0] = d[0] - to_pos_bits(-int64_t{object_position.x}, pos_bits);
    out.point[1] = d[1] - to_pos_bits(-int64_t{object_position.y}, pos_bits);
    out.point[2] = d[2] - to_pos_bits(-int64_t{object_position.z}, pos_bits);
  }
  // Auto: the light relative to the centre as the per-position vectors see it (in object
  // space the positions are the mesh's own about 0; in view space they are turned about
  // the origin, from which the light is d).
  if (quality.light_mode == LightMode::Auto && auto_per_object(object_space ? out.point : d, mesh))
    return out;
  const bool vertex_mode = quality.light_mode != LightMode::PerPolygon;  // PerVertex, Auto
  out.per_vertex = gouraud && vertex_mode;
  out.per_polygon = !out.per_vertex;
  return out;
}

int32_t PositionShader::operator()(size_t i) const {
  if (lit_in_object_space()) return object_space_shade(i);  // the lazy shades' case
  Vec3Q12 l = lighting.uniform;
  if (lighting.per_vertex) {
    const Vec3Pos p = positions[i];
    l = light_from(lighting, p.x, p.y, p.z);
  }
  return gouraud(dot_q24(turn_normal(r, normals[i], mode), l));
}

VertexShades vertex_shades(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                           const Lighting& lighting, bool all_inside, Workspace& work,
                           ShadeCache* cache, bool& reused) {
  reused = false;
  const size_t count = mesh.positions.size();
  // A light per position is lit lazily, as front faces ask for it; but in AVX-512 lanes the
  // whole mesh costs less than half of it one position at a time, so an object inside
  // every plane (whose front faces are about half its polygons) is lit all at once.
  bool lazy = lighting.per_vertex;
#if defined(__x86_64__)
  if (lazy && all_inside && params.quality.normal_mode == NormalMode::LightInObjectSpace &&
      use_avx512())
    lazy = false;
#else
  (void)all_inside;
#endif
  std::vector<int32_t>* shades = &work.vertex_shade;
  bool fresh = true;
  if (cache != nullptr && params.quality.normal_mode == NormalMode::LightInObjectSpace) {
    const ShadeCache::Key key = shade_key(mesh, params, lighting, lazy);
    reused = cache->key == key;
    fresh = !reused;
    cache->key = key;
    shades = &cache->shades;
  }
  if (fresh) {
    if (lazy) {
      shades->assign(count, kShadeUnknown);
    } else {
      shades->resize(count);
      // The eye in object space, R^T (0 - origin) as make_lighting turns the light, for the
      // kernel to leave the groups facing away from it.
      const Vec3Pos origin = mesh_origin(mesh, params);
      const int64_t to_eye[3] = {-int64_t{origin.x}, -int64_t{origin.y}, -int64_t{origin.z}};
      int64_t eye[3];
      to_object_space(r, to_eye, eye);
      shade_positions(mesh, params, r, lighting, mesh.positions.data(), shades->data(), eye);
    }
  }
  return {shades->data(), lazy};
}

}  // namespace detail
}  // namespace mode13
