#pragma once
// mode13/vec.hpp — vectors, the rotation matrix, and the position format.
//
// CONVENTIONS
//   Positions  Vec3Pos: signed 32-bit components with kPosBits = 16 fraction bits
//              (kPosOne = 1.0), object and view space alike. View space: x right, y up,
//              camera at the origin looking down -z (docs/design.md). A mesh of radius 1 at
//              distance 2..10 keeps 16 bits below a unit: 1/65536 of a unit is 1/600 of a
//              pixel at distance 2. |component| <= kMaxCoord (enforced at the scene
//              boundary) keeps every product of the pipeline inside 64 bits and every
//              screen coordinate inside 31 bits (docs/limits.md).
//   Unit       Vec3Q12: Q12 components, length 4096 (1.0) within a few units.
//   Mat3       Q12 entries, row-major: v' = M v.
#include <cstdint>

#include "mode13/angle.hpp"
#include "mode13/fixed.hpp"

namespace mode13 {

inline constexpr int kPosBits = 16;
inline constexpr int32_t kPosOne = int32_t{1} << kPosBits;
inline constexpr int32_t kMaxCoord = int32_t{1} << (kPosBits + 14);  // 16384 units

struct Vec3Pos {
  int32_t x = 0, y = 0, z = 0;
  friend constexpr bool operator==(Vec3Pos, Vec3Pos) = default;
};

struct Vec3Q12 {
  Q12 x, y, z;
  friend constexpr bool operator==(Vec3Q12, Vec3Q12) = default;
};

// a . b of two Q12 vectors, in Q24 (not rounded).
constexpr int64_t dot_q24(Vec3Q12 a, Vec3Q12 b) {
  return int64_t{a.x.raw()} * b.x.raw() + int64_t{a.y.raw()} * b.y.raw() +
         int64_t{a.z.raw()} * b.z.raw();
}

struct Mat3 {
  Q12 m[3][3];
};

// R = Rx(pitch) * Ry(yaw) * Rz(roll), right-hand rule about each axis (glRotate's order in
// docs/design.md). Each entry is one product of table sines and cosines rounded once.
// sine_bits reads the sine table at that many bits of entries per turn (Quality).
Mat3 rotation(Angle pitch, Angle yaw, Angle roll, int sine_bits = kSineTableBits);

// Row k of M times (x, y, z), and column k (row k of M^T), in 64 bits, not rounded: Q12 times
// the vector's units. Every product of a matrix and a vector in the core is one of these sums,
// rounded to the vector's units (shift_round by kQ12Bits), or a vectorised copy of it.
constexpr int64_t row_times(const Mat3& m, int k, int64_t x, int64_t y, int64_t z) {
  return m.m[k][0].raw() * x + m.m[k][1].raw() * y + m.m[k][2].raw() * z;
}
constexpr int64_t column_times(const Mat3& m, int k, int64_t x, int64_t y, int64_t z) {
  return m.m[0][k].raw() * x + m.m[1][k].raw() * y + m.m[2][k].raw() * z;
}

// M v for a position (Q12 x Q16 products in 64 bits, rounded to Q16).
inline Vec3Pos rotate(const Mat3& m, Vec3Pos v) {
  auto row = [&](int k) { return static_cast<int32_t>(shift_round(row_times(m, k, v.x, v.y, v.z), kQ12Bits)); };
  return {row(0), row(1), row(2)};
}
// M v for a unit vector, rounded to Q12.
Vec3Q12 rotate(const Mat3& m, Vec3Q12 v);
// M^T v: the inverse rotation, which carries a view-space direction into object space.
Vec3Q12 rotate_inverse(const Mat3& m, Vec3Q12 v);
// M^T v for a position (a view-space point relative to the object's origin).
Vec3Pos rotate_inverse(const Mat3& m, Vec3Pos v);

// v scaled to length 4096 (Q12), rounded per component. v must not be zero. Any integer
// vector with |components| < 2^31 is accepted (its squares are summed in 64 bits).
Vec3Q12 normalize_q12(int64_t x, int64_t y, int64_t z);

}  // namespace mode13
