#pragma once
// src/core/kernels/x86.hpp — helpers of the AVX2 and AVX-512 kernel files: x, y and z of
// eight positions or normals in lanes, a quotient settled by its remainder, the projection's
// constants and reciprocal. Each part exists only where the including file is compiled for
// its instruction set.
//
// Internal linkage (an unnamed namespace): see lanes.hpp.
#include <cassert>
#include <cstdint>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "kernels/vertices.hpp"
#include "stages.hpp"

namespace mode13::kernels {
namespace {

#if defined(__AVX2__)
// x, y and z of eight int32 triples (Vec3Pos, Vec3Q12) in lanes, from three loads: two blends
// and a permutation each.
static_assert(sizeof(Vec3Pos) == 3 * sizeof(int32_t) && sizeof(Vec3Q12) == 3 * sizeof(int32_t));
[[gnu::always_inline]] inline void load_triples(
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

#endif

#if defined(__AVX512F__)
// floor(n / d) in eight 64-bit lanes (d > 0) from an estimate q within one of it either way
// and its remainder rem = n - q d: moved by one where rem is below 0 or at least d; `bad`
// gets the lanes whose remainder is still outside [0, d), where q was further off.
[[gnu::always_inline]] inline __m512i settle_quotient(__m512i q, __m512i rem, __m512i d,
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
#endif

#if defined(__x86_64__)
// Whether the screen vertex the AVX2 loop below made for position p is project's, x and
// y and depth (for assert).
[[maybe_unused]] inline bool projects_as_plain(const Vec3Pos& p, const Mat3& r, Vec3Pos origin,
                                        const Camera& camera, const ScreenVertex& made) {
  int64_t x, y, z;
  PlainRotation(r, origin)(p, x, y, z);
  const ScreenVertex s = project(x, y, z, camera);
  return s.x == made.x && s.y == made.y && s.depth == made.depth;
}

// floor(n / d) for the projection's quotients, by one division a position instead of three:
// m = floor(2^64 / d) (d >= near_z > 1, so m < 2^64) falls short of 2^64 / d by less than
// 1, so n m / 2^64 falls short of n / d by less than n / 2^64 < 1: its floor is the quotient
// or one less, and the remainder tells which. The shift of the 128-bit product is by 64,
// its high word: a shift by any other count cost more than the two divisions it saved.
struct Reciprocal {
  explicit Reciprocal(uint64_t divisor) : d(divisor) {
    assert(divisor > 1);
    uint64_t high = 1, low = 0;  // 2^64 / d in one divq (the compiler would call a library)
    asm("{divq %2|div %2}" : "+a"(low), "+d"(high) : "r"(divisor) : "cc");
    m = low;
  }
  uint64_t operator()(uint64_t n) const {
    __extension__ typedef unsigned __int128 U128;  // (x86-64 only)
    uint64_t q = static_cast<uint64_t>((static_cast<U128>(n) * m) >> 64);
    q += n - q * d >= d;
    return q;
  }
  uint64_t d, m;
};

// project's constants for an object inside every plane, for the copies below: the lift per
// unit of depth (twice the guard band, plus half a sub-pixel, in per_subpixel units), the
// screen origin less the lift, and the depth key's numerator (kDepthNear near_z).
struct InsideProjection {
  explicit InsideProjection(const Camera& camera) {
    const int sub = camera.subpixel_bits;
    lift_per_depth = 2 * detail::kGuardScale + ((int64_t{1} << (kFocalBits - sub)) >> 1);
    const int64_t lift_subpixels = (2 * kGuardPixels) << sub;
    x0 = (int64_t{kFrameWidth / 2} << sub) - lift_subpixels;
    y0 = (int64_t{kFrameHeight / 2} << sub) + lift_subpixels;
    key_numerator = uint64_t{kDepthNear} * static_cast<uint32_t>(camera.near_z);
  }
  int64_t lift_per_depth, x0, y0;
  uint64_t key_numerator;
};

#endif

}  // namespace
}  // namespace mode13::kernels
