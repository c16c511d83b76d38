#pragma once
// mode13/angle.hpp — binary angles and the one sine table.
//
// CONVENTIONS
//   Angle   unsigned 32-bit binary angle: 2^32 units per turn, so adding and subtracting
//           wrap for free. Degrees become an Angle at the scene boundary
//           (angle_from_degrees in scene.hpp); the pipeline never sees a degree.
//   Table   kSineTable holds round(2^20 sin(2 pi k / kSineEntries)) for one full turn and
//           one entry more (k = kSineEntries, for interpolation), computed at compile time.
//           Its size is declared here and nowhere else. A lookup interpolates linearly
//           between the two entries around the angle; cos(a) = sin(a + quarter turn).
//   Error   sin_fine: table rounding 2^-21, interpolation (2 pi / 4096)^2 / 8 = 2.9e-7 and
//           the lookup's own rounding 2^-21: |error| <= 1.25e-6 (0.005 Q12 units). sin
//           (Q12) adds its rounding: |error| <= 0.51 Q12 units against 4096 sin(x).
//           The test suite holds both bounds (docs/development.md).
#include <array>
#include <cstdint>

#include "mode13/fixed.hpp"

namespace mode13 {

inline constexpr int kSineTableBits = 12;
inline constexpr int kSineEntries = 1 << kSineTableBits;
inline constexpr int kSineFineBits = 20;  // the table's fraction bits

struct Angle {
  uint32_t raw = 0;

  static constexpr Angle quarter_turn() { return Angle{uint32_t{1} << 30}; }
  friend constexpr Angle operator+(Angle a, Angle b) { return Angle{a.raw + b.raw}; }
  friend constexpr Angle operator-(Angle a, Angle b) { return Angle{a.raw - b.raw}; }
  friend constexpr bool operator==(Angle, Angle) = default;
};

extern const std::array<int32_t, kSineEntries + 1> kSineTable;

// sin of a binary angle with kSineFineBits fraction bits, interpolated between entries of
// the table read at 2^table_bits entries per turn (1..kSineTableBits: a stride of
// 2^(kSineTableBits - table_bits) through kSineTable, for Quality::sine_bits).
inline int32_t sin_fine(Angle a, int table_bits) {
  const int frac_bits = 32 - table_bits;
  const int stride_bits = kSineTableBits - table_bits;
  const uint32_t index = a.raw >> frac_bits;
  const int64_t frac = a.raw & ((uint32_t{1} << frac_bits) - 1);
  const int64_t lo = kSineTable[index << stride_bits];
  const int64_t hi = kSineTable[(index + 1) << stride_bits];
  return static_cast<int32_t>(lo + shift_round((hi - lo) * frac, frac_bits));
}
inline int32_t sin_fine(Angle a) { return sin_fine(a, kSineTableBits); }

// cos(a) = sin(a + a quarter turn): the same table.
inline int32_t cos_fine(Angle a, int table_bits) {
  return sin_fine(a + Angle::quarter_turn(), table_bits);
}
inline int32_t cos_fine(Angle a) { return sin_fine(a + Angle::quarter_turn()); }

// sin and cos in Q12, rounded from the fine values.
inline Q12 sin(Angle a) {
  return Q12::from_raw(static_cast<int32_t>(shift_round(sin_fine(a), kSineFineBits - kQ12Bits)));
}
inline Q12 cos(Angle a) { return sin(a + Angle::quarter_turn()); }

}  // namespace mode13
