// The user's units to the pipeline's fixed point (units.hpp): the same roundings as the
// command line's scene options (scene.cpp), so that the frames agree.
#include "mode13/units.hpp"

#include <cmath>
#include <string>

#include "mode13/scene.hpp"  // angle_from_degrees

namespace mode13 {

Angle to_angle(Degrees angle) { return angle_from_degrees(angle.value()); }

int32_t to_fixed(Units length, const char* what) {
  const double units = length.value();
  if (!(std::abs(units) < kMaxUnits))
    throw std::invalid_argument(std::string(what) + " " + std::to_string(units) +
                                " units is beyond the limit of ±16384");
  return static_cast<int32_t>(std::lround(units * kPosOne));
}

Vec3Pos to_fixed(const Position& p, const char* what) {
  const std::string name = what;
  return {to_fixed(p.x, (name + ".x").c_str()), to_fixed(p.y, (name + ".y").c_str()),
          to_fixed(p.z, (name + ".z").c_str())};
}

Vec3Q12 unit_direction(double x, double y, double z, const char* what) {
  const double length = std::sqrt(x * x + y * y + z * z);
  if (!(length > 0) || !std::isfinite(length))
    throw std::invalid_argument(std::string(what) + " (" + std::to_string(x) + ", " +
                                std::to_string(y) + ", " + std::to_string(z) +
                                ") must be a non-zero finite vector");
  auto unit = [&](double c) {
    return Q12::from_raw(static_cast<int32_t>(std::lround(c / length * kQ12One)));
  };
  return {unit(x), unit(y), unit(z)};
}

}  // namespace mode13
