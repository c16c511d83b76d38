#pragma once
// mode13/angle.hpp — binary angles and the one sine table.
//
// CONVENTIONS
//   Angle   unsigned 32-bit binary angle: 2^32 units per turn, so adding and subtracting
//           wrap for free. Degrees become an Angle at the scene boundary
//           (angle_from_degrees in scene.hpp); the pipeline never sees a degree.
//   Table   kSineTable holds round(4096 * sin(2*pi*k / kSineEntries)) for one full turn,
//           computed at compile time. Its size is declared here and nowhere else.
//           sin() looks up the entry nearest to the angle; cos(a) = sin(a + quarter turn).
//           Error bound against std::sin: the half-step of the angle (pi / kSineEntries
//           of a radian, at most 0.79 Q12 units) plus the table's own rounding (0.5 units):
//           |sin - 4096 sin(x)| <= 1.3 Q12 units. tests/test_angle.cpp holds it to that.
#include <array>
#include <cstdint>

#include "mode13/fixed.hpp"

namespace mode13 {

inline constexpr int kSineTableBits = 14;
inline constexpr int kSineEntries = 1 << kSineTableBits;

struct Angle {
  uint32_t raw = 0;

  static constexpr Angle quarter_turn() { return Angle{uint32_t{1} << 30}; }
  friend constexpr Angle operator+(Angle a, Angle b) { return Angle{a.raw + b.raw}; }
  friend constexpr Angle operator-(Angle a, Angle b) { return Angle{a.raw - b.raw}; }
  friend constexpr bool operator==(Angle, Angle) = default;
};

extern const std::array<int16_t, kSineEntries> kSineTable;

// sin of a binary angle, Q12, from the entry nearest to it.
inline Q12 sin(Angle a) {
  constexpr int shift = 32 - kSineTableBits;
  uint32_t index = ((a.raw >> (shift - 1)) + 1) >> 1;  // round to the nearest entry
  return Q12::from_raw(kSineTable[index & (kSineEntries - 1)]);
}

// cos(a) = sin(a + a quarter turn): the same table.
inline Q12 cos(Angle a) { return sin(a + Angle::quarter_turn()); }

}  // namespace mode13
