// The AVX-512 kernels (compiled for AVX-512 F, VL, DQ, CD and BW): the vertex stage of an
// object inside every plane and a point light's shades, eight positions at a time in 64-bit
// lanes, with no division; every lane is checked, and a group whose check fails is done by
// the scalar rule. The fill and the rest are the AVX2 set's (dispatch.cpp builds the table).
// Why copies beside the scalar rules (project; normalize_q12 and gouraud_lanes' inputs):
// the scalar ones divide (three 64-bit divisions a position to project, three more to
// normalise), one after another on the one divider; here there are none. Against the
// scalar code of the AVX2 set, whole-process A/B times on the heavy torus with its point
// light: the vertex stage 0.94, the shades 0.81 (docs/performance.md, round three).
// (GCC 12 warns of its AVX-512 headers' own _mm512_undefined_epi32: -Wmaybe-uninitialized
// is off for this file, CMakeLists.txt.)
#include <algorithm>
#include <array>
#include <bit>

#include "kernels/kernels.hpp"
#include "kernels/vertices.hpp"
#include "kernels/x86.hpp"

#if !defined(__AVX512F__) || !defined(__AVX512VL__) || !defined(__AVX512DQ__) || !defined(__AVX512CD__) || \
    !defined(__AVX512BW__)
#error "avx512.cpp is compiled with -mavx512f -mavx512vl -mavx512dq -mavx512cd -mavx512bw (CMakeLists.txt)"
#endif

namespace mode13::kernels {

extern const Kernels kAvx2Kernels;

namespace {

// floor(2^40 / (t + 1/2)) for t = 512..1023 (entry t - 512): 2^61 / D within 2^-10 for D in
// [t 2^21, (t + 1) 2^21), the seed of the reciprocal below.
constexpr auto kReciprocalSeeds = [] {
  std::array<uint32_t, 512> seeds{};
  for (uint32_t t = 512; t < 1024; ++t)
    seeds[t - 512] = static_cast<uint32_t>((uint64_t{1} << 41) / (2 * t + 1));
  return seeds;
}();

// floor(n / d) in eight 64-bit lanes, for the projection's quotients (a lifted x or y below
// 2^(15 + sub), a key at most kDepthNear = 2^29, so n < 2^(29 + b)) and d in [4, 2^31), where
// `bad` gets the lanes that were not settled. With b = bit_width(d) and r ~
// 2^61 / (d 2^(31 - b)) to 2^-30 or so, n / d = n r / 2^(30 + b); n >> (b - 3) is below
// 2^32 and loses less than a quarter of the quotient, so (n >> (b - 3)) r / 2^33 is within
// one of it, and the remainder settles which.
[[gnu::always_inline]] inline __m512i quotient_lanes(__m512i n, __m512i d, __m512i b,
                                                                  __m512i r, __mmask8& bad) {
  const __m512i top = _mm512_srlv_epi64(n, _mm512_sub_epi64(b, _mm512_set1_epi64(3)));
  const __m512i q = _mm512_srli_epi64(_mm512_mul_epu32(top, r), 33);
  return settle_quotient(q, _mm512_sub_epi64(n, _mm512_mul_epu32(q, d)), d, bad);
}

// transform_inside_avx2 (without the view-space positions) in AVX-512, eight positions at a
// time: the rotation's sums in 64-bit lanes, the same numerators, and the three quotients by
// one reciprocal of the depth by Newton's iteration (no division); a group whose check fails,
// and the last count % 8, by project. Returns nothing: every screen[i] is written.
template <bool kShades, int kSub>
void transform_inside_avx512(const Vec3Pos* in, size_t count, const Mat3& r,
                                           Vec3Pos origin, Camera camera, const int32_t* shades,
                                           ScreenVertex* screen) {
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  const int sub = camera.subpixel_bits;
  const PlainRotation plain(r, origin);
  auto one_by_one = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) {
      int64_t x, y, z;
      plain(in[i], x, y, z);
      ScreenVertex s = project(x, y, z, camera);
      s.shade = kShades ? shades[i] : 0;
      screen[i] = s;
    }
  };
  __m512i m[3][3], bias[3];
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) m[row][c] = _mm512_set1_epi64(r.m[row][c].raw());
    bias[row] = _mm512_set1_epi64(plain.bias[row]);
  }
  const InsideProjection projection(camera);
  const __m512i x0 = _mm512_set1_epi64(projection.x0), y0 = _mm512_set1_epi64(projection.y0);
  const __m512i focal_x = _mm512_set1_epi64(kFocalX), focal_y = _mm512_set1_epi64(kFocalY);
  const __m512i lift = _mm512_set1_epi64(projection.lift_per_depth);
  const __m512i key_numerator = _mm512_set1_epi64(static_cast<int64_t>(projection.key_numerator));
  const __m128i down = _mm_cvtsi32_si128(kFocalBits - sub);
  const __m512i two = _mm512_set1_epi64(int64_t{1} << 62);
  const size_t whole = count - count % 8;
  for (size_t i = 0; i < whole; i += 8) {
    // x, y and z of eight positions, sign-extended.
    __m256i x32, y32, z32;
    load_triples(in + i, x32, y32, z32);
    const __m512i px = _mm512_cvtepi32_epi64(x32), py = _mm512_cvtepi32_epi64(y32),
                  pz = _mm512_cvtepi32_epi64(z32);
    __m512i v[3];
    for (int row = 0; row < 3; ++row)
      v[row] = _mm512_srai_epi64(
          _mm512_add_epi64(_mm512_add_epi64(_mm512_mul_epi32(m[row][0], px), _mm512_mul_epi32(m[row][1], py)),
                           _mm512_add_epi64(_mm512_mul_epi32(m[row][2], pz), bias[row])),
          kQ12Bits);
    const __m512i depth = _mm512_sub_epi64(_mm512_setzero_si512(), v[2]);
    // project's numerators, lifted positive, shifted down by kFocalBits - sub (a floor).
    const __m512i lifted = _mm512_mul_epi32(depth, lift);
    const __m512i nx = _mm512_srl_epi64(_mm512_add_epi64(_mm512_mul_epi32(v[0], focal_x), lifted), down);
    const __m512i ny = _mm512_srl_epi64(_mm512_add_epi64(_mm512_mul_epi32(v[1], focal_y), lifted), down);
    // r ~ 2^61 / D, D = depth 2^(31 - b) in [2^30, 2^31): a seed and two Newton steps r (2 -
    // D r / 2^61), each product of two 32-bit numbers.
    const __m512i bits = _mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_lzcnt_epi64(depth));
    __mmask8 bad = _mm512_cmplt_epi64_mask(bits, _mm512_set1_epi64(4)) |
                   _mm512_cmpgt_epi64_mask(bits, _mm512_set1_epi64(31));
    const __m512i normal = _mm512_sllv_epi64(depth, _mm512_sub_epi64(_mm512_set1_epi64(31), bits));
    const __m512i seed = _mm512_min_epi64(
        _mm512_max_epi64(_mm512_sub_epi64(_mm512_srli_epi64(normal, 21), _mm512_set1_epi64(512)),
                         _mm512_setzero_si512()),
        _mm512_set1_epi64(kReciprocalSeeds.size() - 1));
    __m512i recip = _mm512_cvtepu32_epi64(
        _mm512_i64gather_epi32(seed, reinterpret_cast<const int*>(kReciprocalSeeds.data()), 4));
    for (int step = 0; step < 2; ++step) {
      const __m512i e = _mm512_sub_epi64(two, _mm512_mul_epu32(normal, recip));  // ~2^61
      recip = _mm512_srli_epi64(_mm512_mul_epu32(recip, _mm512_srli_epi64(e, 30)), 31);
    }
    const __m512i qx = quotient_lanes(nx, depth, bits, recip, bad);
    const __m512i qy = quotient_lanes(ny, depth, bits, recip, bad);
    const __m512i qk = quotient_lanes(key_numerator, depth, bits, recip, bad);
    const __m256i sx = _mm512_cvtepi64_epi32(_mm512_add_epi64(x0, qx));
    const __m256i sy = _mm512_cvtepi64_epi32(_mm512_sub_epi64(y0, qy));
    const __m256i sk = _mm512_cvtepi64_epi32(qk);
    const __m256i ss = kShades ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(shades + i))
                               : _mm256_setzero_si256();
    // Eight ScreenVertex (x, y, shade, depth): a 4 x 8 transpose.
    const __m256i xy_low = _mm256_unpacklo_epi32(sx, sy), xy_high = _mm256_unpackhi_epi32(sx, sy);
    const __m256i sk_low = _mm256_unpacklo_epi32(ss, sk), sk_high = _mm256_unpackhi_epi32(ss, sk);
    const __m256i v0 = _mm256_unpacklo_epi64(xy_low, sk_low), v1 = _mm256_unpackhi_epi64(xy_low, sk_low);
    const __m256i v2 = _mm256_unpacklo_epi64(xy_high, sk_high), v3 = _mm256_unpackhi_epi64(xy_high, sk_high);
    auto* to = reinterpret_cast<__m256i*>(screen + i);
    _mm256_storeu_si256(to, _mm256_permute2x128_si256(v0, v1, 0x20));
    _mm256_storeu_si256(to + 1, _mm256_permute2x128_si256(v2, v3, 0x20));
    _mm256_storeu_si256(to + 2, _mm256_permute2x128_si256(v0, v1, 0x31));
    _mm256_storeu_si256(to + 3, _mm256_permute2x128_si256(v2, v3, 0x31));
    if (bad != 0) one_by_one(i, i + 8);
    for (size_t k = i; k < i + 8; ++k) assert(projects_as_plain(in[k], r, origin, camera, screen[k]));
  }
  one_by_one(whole, count);
}


// The vertex stage: an object inside every plane whose view-space positions nothing reads
// by transform_inside_avx512, any other by the AVX2 kernel.
void transform_avx512(const VertexJob& job) {
  if (!job.all_inside || job.keep_view) return kAvx2Kernels.transform(job);
  if (job.camera.subpixel_bits == kSubpixelBits) {
    if (job.shades != nullptr)
      transform_inside_avx512<true, kSubpixelBits>(job.in, job.count, job.r, job.origin, job.camera, job.shades, job.screen);
    else
      transform_inside_avx512<false, kSubpixelBits>(job.in, job.count, job.r, job.origin, job.camera, job.shades, job.screen);
  } else if (job.shades != nullptr) {
    transform_inside_avx512<true, 0>(job.in, job.count, job.r, job.origin, job.camera, job.shades, job.screen);
  } else {
    transform_inside_avx512<false, 0>(job.in, job.count, job.r, job.origin, job.camera, job.shades, job.screen);
  }
}

// A point light per position eight positions at a time in 64-bit lanes: normalize_q12 and
// the shade, exact, by multiplications where the scalar code divides (a square root and a
// reciprocal by Newton's iteration, each quotient by the reciprocal and its remainder), with
// every lane's result checked and a group of eight done by the scalar code should any check
// fail.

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
[[gnu::always_inline]] inline __m512i unit_lanes(__m512i c, __m512i root,
                                                              __m512i recip, __mmask8& bad) {
  const __m512i half_root = _mm512_srli_epi64(root, 1);
  const __m512i a = _mm512_add_epi64(_mm512_slli_epi64(c, kQ12Bits), half_root);
  // a recip < 2^62: |c| < 2^29, recip <= 2^21
  const __m512i product = _mm512_add_epi64(_mm512_slli_epi64(_mm512_mul_epi32(c, recip), kQ12Bits),
                                           _mm512_mul_epu32(half_root, recip));
  const __m512i q = _mm512_srai_epi64(product, 49);
  return settle_quotient(q, _mm512_sub_epi64(a, _mm512_mul_epi32(q, root)), root, bad);
}

// The normalize_q12 scale of one component: truncated by 2^k, or times 2^up.
[[gnu::always_inline]] inline __m512i scale_lanes(__m512i c, __m512i k, __m512i low,
                                                               __m512i up) {
  c = _mm512_srav_epi64(_mm512_add_epi64(c, _mm512_and_si512(_mm512_srai_epi64(c, 63), low)), k);
  return _mm512_sllv_epi64(c, up);
}

// n c, n sign-extended from int32 lanes.
[[gnu::always_inline]] inline __m512i times_lanes(__m256i n, __m512i c) {
  return _mm512_mullo_epi64(_mm512_cvtepi32_epi64(n), c);
}

// PointShadeJob eight positions at a time where the lanes' checks hold: a group with no
// position to light is left, and one whose positions to light are all in the dark gets the
// ambient's shade there, without its square roots; any other is lit whole.
void shade_points_avx512(const PointShadeJob& job) {
  const Vec3Pos* const positions = job.positions;
  const Vec3Q12* const normals = job.normals;
  const size_t count = job.count;
  const detail::PositionShader& shade = *job.shader;
  const uint8_t* const used = job.used;
  int32_t* const out = job.out;
  const int64_t* point = shade.lighting.point;
  const __m512i lx = _mm512_set1_epi64(point[0]), ly = _mm512_set1_epi64(point[1]),
                lz = _mm512_set1_epi64(point[2]);
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1);
  const detail::ShadeRule& rule = shade.gouraud;
  const __m512i three = _mm512_set1_epi64(int64_t{3} << 61);
  const __m256i unknown = _mm256_set1_epi32(detail::kShadeUnknown),
                ambient = _mm256_set1_epi32(static_cast<int32_t>(std::min(rule.base, rule.top)));
  auto needed = [&](size_t j) { return used == nullptr || (used[j] != 0 && out[j] == detail::kShadeUnknown); };
  const size_t whole = count - count % 8;
  for (size_t i = 0; i < whole; i += 8) {
    __mmask8 to_light = 0xff;
    if (used != nullptr) {  // the lanes marked used and not lit yet
      const __mmask8 marked = _mm_cmpneq_epi8_mask(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(used + i)),
                                                   _mm_setzero_si128());
      to_light = marked & _mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(out + i)), unknown);
      if (to_light == 0) continue;
    }
    __m256i px, py, pz, nx, ny, nz;
    load_triples(positions + i, px, py, pz);
    load_triples(normals + i, nx, ny, nz);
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
    if ((to_light & ~dark) == 0) {  // each to light in the dark: the ambient's shade
      _mm256_mask_storeu_epi32(out + i, to_light, ambient);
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
    // dot_q24, then gouraud_shade's rule.
    const __m512i dot = _mm512_add_epi64(
        _mm512_add_epi64(_mm512_mul_epi32(_mm512_cvtepi32_epi64(nx), ux),
                         _mm512_mul_epi32(_mm512_cvtepi32_epi64(ny), uy)),
        _mm512_mul_epi32(_mm512_cvtepi32_epi64(nz), uz));
    const __m512i shades = detail::gouraud_lanes<__m512i, __v8du>(rule, dot);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm512_cvtepi64_epi32(shades));
    if (bad != 0)
      for (size_t j = i; j < i + 8; ++j) out[j] = shade(j);
  }
  for (size_t j = whole; j < count; ++j)
    if (needed(j)) out[j] = shade(j);
}

}  // namespace

// The table's entries of this set (dispatch.cpp adds them to the AVX2 set's).
void transform_eight_at_once(const VertexJob& job) { transform_avx512(job); }
void shade_points_eight_at_once(const PointShadeJob& job) { shade_points_avx512(job); }

}  // namespace mode13::kernels
