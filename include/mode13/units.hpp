#pragma once
// mode13/units.hpp — the user's units as types: lengths in units, angles in degrees, places
// in view space. A raw number does not convert to them silently (the constructors are
// explicit), so `place.z = 3` or `yaw = 30` does not compile where `Units(3)` or `30_deg` is
// meant, and no fixed-point integer can pass for a length.
//
// CONVENTIONS
//   Units     a length in the mesh's own units: a fitted mesh has radius 1 (docs/design.md).
//             Finite, and at most kMaxUnits (16384) from 0 where it becomes a position.
//   Degrees   an angle in degrees, finite; any value, wrapped to one turn when converted.
//   Position  a point in view space: the camera at the origin looking down -z, x right,
//             y up. An object at (0, 0, -3) is 3 units in front of the camera.
//   A non-finite value is std::invalid_argument at construction. Conversions to the fixed
//   point underneath (to_angle, to_fixed) round to nearest, as the command line does, so a
//   scene in units draws the frames `mode13 render` draws for the same numbers.
#include <compare>
#include <cstdint>
#include <stdexcept>

#include "mode13/angle.hpp"
#include "mode13/vec.hpp"

namespace mode13 {

// The farthest a position may lie from the origin in any axis (kMaxCoord in units).
inline constexpr double kMaxUnits = 16384;

namespace detail {
// x - x is 0 for every finite x, and NaN for infinities and NaN (constexpr, unlike isfinite).
constexpr double require_finite(double value, const char* message) {
  if (!(value - value == 0)) throw std::invalid_argument(message);
  return value;
}
}  // namespace detail

class Units {
 public:
  constexpr Units() = default;
  constexpr explicit Units(double value)
      : value_(detail::require_finite(value, "Units: not a finite number")) {}
  constexpr double value() const { return value_; }

  friend constexpr Units operator+(Units a, Units b) { return Units(a.value_ + b.value_); }
  friend constexpr Units operator-(Units a, Units b) { return Units(a.value_ - b.value_); }
  friend constexpr Units operator-(Units a) { return Units(-a.value_); }
  friend constexpr Units operator*(Units a, double k) { return Units(a.value_ * k); }
  friend constexpr Units operator*(double k, Units a) { return Units(a.value_ * k); }
  friend constexpr Units operator/(Units a, double k) { return Units(a.value_ / k); }
  friend constexpr auto operator<=>(Units, Units) = default;

 private:
  double value_ = 0;
};

class Degrees {
 public:
  constexpr Degrees() = default;
  constexpr explicit Degrees(double value)
      : value_(detail::require_finite(value, "Degrees: not a finite number")) {}
  constexpr double value() const { return value_; }

  friend constexpr Degrees operator+(Degrees a, Degrees b) { return Degrees(a.value_ + b.value_); }
  friend constexpr Degrees operator-(Degrees a, Degrees b) { return Degrees(a.value_ - b.value_); }
  friend constexpr Degrees operator-(Degrees a) { return Degrees(-a.value_); }
  friend constexpr Degrees operator*(Degrees a, double k) { return Degrees(a.value_ * k); }
  friend constexpr Degrees operator*(double k, Degrees a) { return Degrees(a.value_ * k); }
  friend constexpr auto operator<=>(Degrees, Degrees) = default;

 private:
  double value_ = 0;
};

struct Position {
  Units x, y, z;
  friend constexpr bool operator==(const Position&, const Position&) = default;
};

// 2.5_units, -3_units (unary minus on Units), 30_deg.
namespace literals {
constexpr Units operator""_units(long double v) { return Units(static_cast<double>(v)); }
constexpr Units operator""_units(unsigned long long v) { return Units(static_cast<double>(v)); }
constexpr Degrees operator""_deg(long double v) { return Degrees(static_cast<double>(v)); }
constexpr Degrees operator""_deg(unsigned long long v) { return Degrees(static_cast<double>(v)); }
}  // namespace literals

// Degrees to a binary angle, rounded to nearest, wrapped to one turn (angle_from_degrees).
Angle to_angle(Degrees angle);

// A length to kPosBits fixed point, rounded to nearest; std::invalid_argument naming `what`
// beyond ±kMaxUnits.
int32_t to_fixed(Units length, const char* what = "length");
Vec3Pos to_fixed(const Position& p, const char* what = "position");

// A direction (x, y, z) of any non-zero finite length, normalised to a Q12 unit vector
// (each component rounded to nearest); std::invalid_argument naming `what` for a zero or
// non-finite one.
Vec3Q12 unit_direction(double x, double y, double z, const char* what = "direction");

}  // namespace mode13
