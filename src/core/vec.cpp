// The vector maths vec.hpp declares. In: angles (Angle), Q12 matrices and vectors, positions.
// Out: the rotation Rx(pitch) Ry(yaw) Rz(roll) with each entry one product of the sine
// table's values rounded once; M v and M^T v as vec.hpp's row_times / column_times rounded to
// the vector's units; normalize_q12, each component 4096 c / length rounded to nearest (the
// vector scaled to 29 bits, length its integer square root), by one square root and one
// reciprocal. Shared with the loader and the reference renderer.
#include "mode13/vec.hpp"

#include <cassert>
#include <algorithm>
#include <bit>
#include <cstdlib>

namespace mode13 {
namespace {

// Products of two or three fine sines (kSineFineBits each), rounded once to Q12.
constexpr int kFine = kSineFineBits;
int32_t round2(int64_t product) { return static_cast<int32_t>(shift_round(product, 2 * kFine - kQ12Bits)); }
int32_t round3(int64_t product) { return static_cast<int32_t>(shift_round(product, 3 * kFine - kQ12Bits)); }

}  // namespace

Mat3 rotation(Angle pitch, Angle yaw, Angle roll, int sine_bits) {
  assert(sine_bits >= 1 && sine_bits <= kSineTableBits);
  const int64_t sa = sin_fine(pitch, sine_bits), ca = cos_fine(pitch, sine_bits);
  const int64_t sb = sin_fine(yaw, sine_bits), cb = cos_fine(yaw, sine_bits);
  const int64_t sg = sin_fine(roll, sine_bits), cg = cos_fine(roll, sine_bits);
  // Rx(a) Ry(b) Rz(g), multiplied out. A sum of a two- and a three-factor product is taken
  // at three factors' precision (< 2^61), so that each entry is rounded only once.
  const int64_t one = int64_t{1} << kFine;
  Mat3 m;
  m.m[0][0] = Q12::from_raw(round2(cb * cg));
  m.m[0][1] = Q12::from_raw(round2(-cb * sg));
  m.m[0][2] = Q12::from_raw(round2(sb * one));
  m.m[1][0] = Q12::from_raw(round3(ca * sg * one + sa * sb * cg));
  m.m[1][1] = Q12::from_raw(round3(ca * cg * one - sa * sb * sg));
  m.m[1][2] = Q12::from_raw(round2(-sa * cb));
  m.m[2][0] = Q12::from_raw(round3(sa * sg * one - ca * sb * cg));
  m.m[2][1] = Q12::from_raw(round3(sa * cg * one + ca * sb * sg));
  m.m[2][2] = Q12::from_raw(round2(ca * cb));
  return m;
}

Vec3Q12 rotate(const Mat3& m, Vec3Q12 v) {
  auto row = [&](int k) {
    return Q12::from_raw(static_cast<int32_t>(shift_round(row_times(m, k, v.x.raw(), v.y.raw(), v.z.raw()), kQ12Bits)));
  };
  return {row(0), row(1), row(2)};
}

Vec3Q12 rotate_inverse(const Mat3& m, Vec3Q12 v) {
  auto column = [&](int k) {
    return Q12::from_raw(
        static_cast<int32_t>(shift_round(column_times(m, k, v.x.raw(), v.y.raw(), v.z.raw()), kQ12Bits)));
  };
  return {column(0), column(1), column(2)};
}

Vec3Pos rotate_inverse(const Mat3& m, Vec3Pos v) {
  auto column = [&](int k) { return static_cast<int32_t>(shift_round(column_times(m, k, v.x, v.y, v.z), kQ12Bits)); };
  return {column(0), column(1), column(2)};
}

Vec3Q12 normalize_q12(int64_t x, int64_t y, int64_t z) {
  assert(x != 0 || y != 0 || z != 0);
  // Bring the largest component into [2^28, 2^29]: large enough that the floor of the
  // integer square root costs at most 2^-28 of the length, small enough that the sum of
  // squares (< 3 * 2^58) and the scaled numerators (< 2^42) stay inside 64 bits.
  // In one shift, by the largest component's bit width: halving k times (each truncating
  // toward zero) is one truncating division by 2^k, which is a shift after raising a
  // negative number by 2^k - 1.
  const uint64_t largest = static_cast<uint64_t>(std::max({std::llabs(x), std::llabs(y), std::llabs(z)}));
  const int width = std::bit_width(largest);
  if (width > 29) {
    const int k = width - 29;
    const int64_t low = (int64_t{1} << k) - 1;
    x = (x + ((x >> 63) & low)) >> k;
    y = (y + ((y >> 63) & low)) >> k;
    z = (z + ((z >> 63) & low)) >> k;
  } else if (width < 29) {
    const int up = 29 - width;
    x *= int64_t{1} << up;
    y *= int64_t{1} << up;
    z *= int64_t{1} << up;
  }
  const int64_t length = isqrt(static_cast<uint64_t>(x * x + y * y + z * z));  // [2^28, 2^30)
  // div_round(c 4096, length) for each component, by one reciprocal: m = floor(2^49 /
  // length) makes floor(a m / 2^49) floor(a / length) or one less, for the numerators' a <
  // 2^42 (a m < 2^42 2^21 fits), and the remainder tells which.
  constexpr int kReciprocalBits = 49;
  const uint64_t m = (uint64_t{1} << kReciprocalBits) / static_cast<uint64_t>(length);
  auto unit = [&](int64_t c) {
    const int64_t a = c * kQ12One + length / 2;
    const uint64_t magnitude = static_cast<uint64_t>(a < 0 ? -a : a);
    uint64_t q = (magnitude * m) >> kReciprocalBits;
    uint64_t r = magnitude - q * static_cast<uint64_t>(length);
    if (r >= static_cast<uint64_t>(length)) ++q, r -= static_cast<uint64_t>(length);
    return static_cast<int32_t>(a < 0 ? -static_cast<int64_t>(q) - (r != 0) : static_cast<int64_t>(q));
  };
  const int32_t ux = unit(x), uy = unit(y), uz = unit(z);
  return {Q12::from_raw(ux), Q12::from_raw(uy), Q12::from_raw(uz)};
}

}  // namespace mode13
