// The vertex stage. In: the mesh's positions (object space, Mesh::pos_bits), the rotation R
// (vec.cpp) and the object's origin in view space. Out: each position in view space
// (R p + origin, int32: pipeline.cpp's ranges) where anything reads it, the clip planes it
// is outside of, and, for a position inside them all, its screen position (sub-pixel),
// depth key (project, stages.hpp) and Gouraud shade when given. Guarantees: only positions
// inside the guard band are projected, so every screen coordinate is below kMaxScreenCoord
// and every depth key is above 0. The rotation takes the three rows at once in AVX2 where
// the processor has it (chosen at run time), with the same sums: the frame is the same.
#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "stages.hpp"

namespace mode13 {
namespace {

using detail::Camera;

// The near plane's z with 30 fraction bits: round(0.05 2^30); every format is rounded from it.
constexpr int64_t kNearZFine = 53687091;
constexpr int kNearZFineBits = 30;
static_assert(shift_round(kNearZFine, kNearZFineBits - kPosBits) == kNearZ);

// The planes a view-space position (x, y, z) is outside of: plane_distance < 0 for each,
// written out for the vertex stage, which asks it of every position.
uint8_t outside_planes(int64_t x, int64_t y, int64_t z, const Camera& camera) {
  using namespace detail;
  const int64_t depth = -z;
  const int64_t fx = kFocalX * x, fy = kFocalY * y, guard = kGuardScale * depth;
  return static_cast<uint8_t>((depth - camera.near_z < 0 ? kClipNear : 0) |
                              (fx + guard < 0 ? kClipLeft : 0) | (guard - fx < 0 ? kClipRight : 0) |
                              (guard - fy < 0 ? kClipTop : 0) | (fy + guard < 0 ? kClipBottom : 0));
}

}  // namespace

Vec3Pos object_position(const DrawParams& params) {
  return params.position ? *params.position : Vec3Pos{0, 0, -params.distance};
}

int32_t near_plane_z(int pos_bits) {
  return static_cast<int32_t>(shift_round(kNearZFine, kNearZFineBits - pos_bits));
}

namespace detail {

bool use_avx2() {
#if defined(__x86_64__)
  return span_lanes() == 8 && !span_plain();
#else
  return false;
#endif
}

bool use_avx512() {
#if defined(__x86_64__)
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd") &&
           __builtin_cpu_supports("avx512bw");
  }();
  return use_avx2() && has;
#else
  return false;
#endif
}

Vec3Pos mesh_origin(const Mesh& mesh, const DrawParams& params) {
  const Vec3Pos position = object_position(params);  // kPosBits
  auto origin_of = [&](int32_t c) { return static_cast<int32_t>(-to_pos_bits(-int64_t{c}, mesh.pos_bits)); };
  return {origin_of(position.x), origin_of(position.y), origin_of(position.z)};
}

int64_t plane_distance(int plane, Vec3Pos p, const Camera& camera) {
  const int64_t depth = -int64_t{p.z};  // > 0 in front of the camera
  switch (plane) {
    case kClipNear: return depth - camera.near_z;
    case kClipLeft: return kFocalX * p.x + kGuardScale * depth;
    case kClipRight: return kGuardScale * depth - kFocalX * p.x;
    case kClipTop: return kGuardScale * depth - kFocalY * p.y;
    default: return kFocalY * p.y + kGuardScale * depth;  // kClipBottom
  }
}

namespace {

// R p + origin as rotate rounds it, row by row in 64 bits: the origin, a whole number of
// Q16 units, added before the shift (as origin 2^12) moves the floor by exactly the origin.
int64_t rotation_bias(int32_t o) {
  return (int64_t{o} << kQ12Bits) + (int64_t{1} << (kQ12Bits - 1));
}

struct PlainRotation {
  PlainRotation(const Mat3& r, Vec3Pos origin)
      : r(r), bias{rotation_bias(origin.x), rotation_bias(origin.y), rotation_bias(origin.z)} {}
  void operator()(const Vec3Pos& p, int64_t& x, int64_t& y, int64_t& z) const {
    auto row = [&](int k) {
      return (int64_t{r.m[k][0].raw()} * p.x + int64_t{r.m[k][1].raw()} * p.y +
              int64_t{r.m[k][2].raw()} * p.z + bias[k]) >> kQ12Bits;
    };
    x = row(0);
    y = row(1);
    z = row(2);
  }
  // A copy of our own: the stores to work (int32, as the entries are) could otherwise
  // alias the matrix, and its entries would be read again for every position.
  Mat3 r;
  int64_t bias[3];
};

#if defined(__x86_64__)
// The same sums, the three rows at once in the 64-bit lanes of an AVX2 register (x, y, z,
// and z again, which the projection below takes as a fourth row): one signed 32 x 32 -> 64
// product per column. The shift is logical (AVX2 has no 64-bit arithmetic one), which
// leaves the low 32 bits of each lane as the arithmetic shift's: the rotated components fit
// int32 (pipeline.cpp's ranges).
struct Avx2Rotation {
  // (No lambdas: they would not be compiled for AVX2.)
  __attribute__((target("avx2"))) Avx2Rotation(const Mat3& r, Vec3Pos origin) {
    c0 = _mm256_setr_epi64x(r.m[0][0].raw(), r.m[1][0].raw(), r.m[2][0].raw(), r.m[2][0].raw());
    c1 = _mm256_setr_epi64x(r.m[0][1].raw(), r.m[1][1].raw(), r.m[2][1].raw(), r.m[2][1].raw());
    c2 = _mm256_setr_epi64x(r.m[0][2].raw(), r.m[1][2].raw(), r.m[2][2].raw(), r.m[2][2].raw());
    const int64_t bias_z = rotation_bias(origin.z);
    bias = _mm256_setr_epi64x(rotation_bias(origin.x), rotation_bias(origin.y), bias_z, bias_z);
  }
  // R p + origin in the lanes (x, y, z, z), each lane's low 32 bits the component.
  __attribute__((target("avx2"))) __m256i lanes(const Vec3Pos& p) const {
    const __m256i sum = _mm256_add_epi64(
        _mm256_add_epi64(_mm256_mul_epi32(c0, _mm256_set1_epi32(p.x)),
                         _mm256_mul_epi32(c1, _mm256_set1_epi32(p.y))),
        _mm256_add_epi64(_mm256_mul_epi32(c2, _mm256_set1_epi32(p.z)), bias));
    return _mm256_srli_epi64(sum, kQ12Bits);
  }
  __attribute__((target("avx2"))) void operator()(const Vec3Pos& p, int64_t& x, int64_t& y,
                                                  int64_t& z) const {
    const __m256i shifted = lanes(p);
    const __m128i low = _mm256_castsi256_si128(shifted);
    x = static_cast<int32_t>(_mm_cvtsi128_si32(low));
    y = static_cast<int32_t>(_mm_extract_epi32(low, 2));
    z = static_cast<int32_t>(_mm_cvtsi128_si32(_mm256_extracti128_si256(shifted, 1)));
  }
  __m256i c0, c1, c2, bias;
};
#endif

// The loop of transform_positions, with its per-object choices made outside it. The
// Workspace's arrays are raw pointers of our own: a store through the uint8_t flags may
// alias anything, and would otherwise make every vector's data pointer be read again.
// kSub, when not 0, is camera.subpixel_bits made a constant (the default's shifts and
// screen centre as immediates).
template <bool kAllInside, bool kView, bool kShades, int kSub, class Rotation>
inline void transform_loop(const Vec3Pos* in, size_t count, const Rotation& rotate, Camera camera,
                           const int32_t* shades, Vec3Pos* view, ScreenVertex* screen,
                           uint8_t* outside) {
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  for (size_t i = 0; i < count; ++i) {
    int64_t x, y, z;
    rotate(in[i], x, y, z);
    if constexpr (kView) {
      view[i].x = static_cast<int32_t>(x);
      view[i].y = static_cast<int32_t>(y);
      view[i].z = static_cast<int32_t>(z);
    }
    uint8_t out = 0;
    if constexpr (kAllInside) {
      assert(outside_planes(x, y, z, camera) == 0);
    } else {
      out = outside_planes(x, y, z, camera);
      outside[i] = out;
    }
    // Only positions inside the guard band are projected: beyond it x_s would not fit
    // int32 near the camera, and those positions reach the fill through the clips only.
    if (out == 0) {
      const ScreenVertex s = project(x, y, z, camera);
      ScreenVertex& to = screen[i];
      to.x = s.x;
      to.y = s.y;
      to.shade = kShades ? shades[i] : 0;
      to.depth = s.depth;
    }
  }
}

template <bool kAllInside, bool kView, bool kShades, int kSub>
void transform_plain(const Vec3Pos* in, size_t count, const Mat3& r, Vec3Pos origin, Camera camera,
                     const int32_t* shades, Vec3Pos* view, ScreenVertex* screen, uint8_t* outside) {
  const PlainRotation rotate(r, origin);
  transform_loop<kAllInside, kView, kShades, kSub>(in, count, rotate, camera, shades, view, screen,
                                                   outside);
}

#if defined(__x86_64__)
// Whether the screen vertex the AVX2 loop below made for position p is project's, x and
// y and depth (for assert).
[[maybe_unused]] bool projects_as_plain(const Vec3Pos& p, const Mat3& r, Vec3Pos origin,
                                        const Camera& camera, const ScreenVertex& made) {
  int64_t x, y, z;
  PlainRotation(r, origin)(p, x, y, z);
  const ScreenVertex s = detail::project(x, y, z, camera);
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

// transform_loop for an object inside every plane, in AVX2 with the projection's products
// in the lanes too. The rotation's lanes are x, y, z, z (Avx2Rotation); one more signed
// product per lane makes focal x, focal y and lift (project, stages.hpp: lift is depth times
// a constant below 2^31, -z times its negative), lift is added to the first two. project
// divides by per_subpixel = depth 2^(kFocalBits - sub): here the numerators (positive) are
// shifted right by kFocalBits - sub, a floor, and divided by depth, the same quotient; the
// key is kDepthNear near_z / depth. The three quotients share one Reciprocal.
template <bool kView, bool kShades, int kSub>
[[gnu::flatten]] __attribute__((target("avx2"))) void transform_inside_avx2(
    const Vec3Pos* in, size_t count, const Mat3& r, Vec3Pos origin, Camera camera,
    const int32_t* shades, Vec3Pos* view, ScreenVertex* screen) {
  using detail::kGuardScale;
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  const int sub = camera.subpixel_bits;
  const Avx2Rotation rotate(r, origin);
  const InsideProjection projection(camera);
  static_assert(2 * kGuardScale + (int64_t{1} << (kFocalBits - 1)) < (int64_t{1} << 31) &&
                kFocalX < (int64_t{1} << 31) && kFocalY < (int64_t{1} << 31));
  const __m256i scale =
      _mm256_setr_epi64x(kFocalX, kFocalY, -projection.lift_per_depth, 0);
  const int64_t x0 = projection.x0, y0 = projection.y0;
  const uint64_t key_numerator = projection.key_numerator;
  for (size_t i = 0; i < count; ++i) {
    const Vec3Pos& p = in[i];
    const __m256i rotated = rotate.lanes(p);
    if constexpr (kView) {
      const __m128i low = _mm256_castsi256_si128(rotated);
      view[i].x = _mm_cvtsi128_si32(low);
      view[i].y = _mm_extract_epi32(low, 2);
      view[i].z = _mm_cvtsi128_si32(_mm256_extracti128_si256(rotated, 1));
    }
    const __m256i scaled = _mm256_mul_epi32(rotated, scale);
    const __m256i numerators = _mm256_srli_epi64(
        _mm256_add_epi64(scaled, _mm256_permute4x64_epi64(scaled, 0xaa)), kFocalBits - sub);
    const __m128i low = _mm256_castsi256_si128(numerators);
    const uint32_t depth = static_cast<uint32_t>(-_mm_cvtsi128_si32(_mm256_extracti128_si256(rotated, 1)));
    const Reciprocal divide(depth);
    ScreenVertex& to = screen[i];
    to.x = static_cast<int32_t>(x0 + divide(static_cast<uint64_t>(_mm_cvtsi128_si64(low))));
    to.y = static_cast<int32_t>(y0 - divide(static_cast<uint64_t>(_mm_extract_epi64(low, 1))));
    to.shade = kShades ? shades[i] : 0;
    to.depth = static_cast<int32_t>(divide(key_numerator));
    assert(projects_as_plain(p, r, origin, camera, to));
  }
}

MODE13_AVX512_BEGIN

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
[[gnu::always_inline]] MODE13_AVX512 inline __m512i quotient_lanes(__m512i n, __m512i d, __m512i b,
                                                                  __m512i r, __mmask8& bad) {
  const __m512i top = _mm512_srlv_epi64(n, _mm512_sub_epi64(b, _mm512_set1_epi64(3)));
  const __m512i q = _mm512_srli_epi64(_mm512_mul_epu32(top, r), 33);
  return detail::settle_quotient(q, _mm512_sub_epi64(n, _mm512_mul_epu32(q, d)), d, bad);
}

// transform_inside_avx2 (without the view-space positions) in AVX-512, eight positions at a
// time: the rotation's sums in 64-bit lanes, the same numerators, and the three quotients by
// one reciprocal of the depth by Newton's iteration (no division); a group whose check fails,
// and the last count % 8, by project. Returns nothing: every screen[i] is written.
// (Not inlined: Clang's flatten would take it into transform_avx2, compiled for AVX2 only.)
template <bool kShades, int kSub>
[[gnu::noinline]] MODE13_AVX512 void transform_inside_avx512(const Vec3Pos* in, size_t count, const Mat3& r,
                                           Vec3Pos origin, Camera camera, const int32_t* shades,
                                           ScreenVertex* screen) {
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  const int sub = camera.subpixel_bits;
  const PlainRotation plain(r, origin);
  auto one_by_one = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) {
      int64_t x, y, z;
      plain(in[i], x, y, z);
      ScreenVertex s = detail::project(x, y, z, camera);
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
    detail::load_triples(in + i, x32, y32, z32);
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

MODE13_AVX512_END

// Compiled for AVX2 as a whole (flatten: the loop and the rotation inlined into it).
template <bool kAllInside, bool kView, bool kShades, int kSub>
[[gnu::flatten]] __attribute__((target("avx2"))) void transform_avx2(
    const Vec3Pos* in, size_t count, const Mat3& r, Vec3Pos origin, Camera camera,
    const int32_t* shades, Vec3Pos* view, ScreenVertex* screen, uint8_t* outside) {
  if constexpr (kAllInside) {
    transform_inside_avx2<kView, kShades, kSub>(in, count, r, origin, camera, shades, view, screen);
  } else {
    const Avx2Rotation rotate(r, origin);
    transform_loop<kAllInside, kView, kShades, kSub>(in, count, rotate, camera, shades, view,
                                                     screen, outside);
  }
}
#endif

}  // namespace

void transform_positions(const Mesh& mesh, const Mat3& rotation, Vec3Pos origin, Camera camera,
                         bool all_inside, bool keep_view, const int32_t* shades,
                         Workspace& work) {
  assert(keep_view || all_inside);  // the clips start from the view-space corners
  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  const Vec3Pos* in = mesh.positions.data();
  Vec3Pos* view = work.view.data();
  ScreenVertex* screen = work.screen.data();
  uint8_t* outside = work.outside.data();
  if (all_inside) std::fill(outside, outside + count, uint8_t{0});
  auto run = [&](auto all_inside_c, auto view_c, auto shades_c) {
    constexpr bool kAllInside = decltype(all_inside_c)::value, kView = decltype(view_c)::value,
                   kShades = decltype(shades_c)::value;
    auto with_sub = [&](auto sub_c) {
      constexpr int kSub = decltype(sub_c)::value;
#if defined(__x86_64__)
      if constexpr (kAllInside && !kView) {
        if (use_avx512())
          return transform_inside_avx512<kShades, kSub>(in, count, rotation, origin, camera,
                                                        shades, screen);
      }
      if (use_avx2())
        return transform_avx2<kAllInside, kView, kShades, kSub>(in, count, rotation, origin,
                                                                camera, shades, view, screen,
                                                                outside);
#endif
      transform_plain<kAllInside, kView, kShades, kSub>(in, count, rotation, origin, camera,
                                                        shades, view, screen, outside);
    };
    if (camera.subpixel_bits == kSubpixelBits)
      with_sub(std::integral_constant<int, kSubpixelBits>{});
    else
      with_sub(std::integral_constant<int, 0>{});
  };
  auto run_shades = [&](auto all_inside_c, auto view_c) {
    if (shades != nullptr) run(all_inside_c, view_c, std::true_type{});
    else run(all_inside_c, view_c, std::false_type{});
  };
  if (!all_inside) run_shades(std::false_type{}, std::true_type{});
  else if (keep_view) run_shades(std::true_type{}, std::true_type{});
  else run_shades(std::true_type{}, std::false_type{});
}

}  // namespace detail
}  // namespace mode13
