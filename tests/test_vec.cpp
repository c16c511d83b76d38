// The rotation matrix against double precision, and lengths of turned unit vectors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mode13/vec.hpp"

using namespace mode13;

namespace {
constexpr double kTwoPi = 6.283185307179586;
double radians(Angle a) { return a.raw / 4294967296.0 * kTwoPi; }

// Rx(a) Ry(b) Rz(g) in double: the composition glRotate(a,1,0,0) glRotate(b,0,1,0)
// glRotate(g,0,0,1) applies.
void reference_rotation(double a, double b, double g, double out[3][3]) {
  const double rx[3][3] = {{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}};
  const double ry[3][3] = {{std::cos(b), 0, std::sin(b)}, {0, 1, 0}, {-std::sin(b), 0, std::cos(b)}};
  const double rz[3][3] = {{std::cos(g), -std::sin(g), 0}, {std::sin(g), std::cos(g), 0}, {0, 0, 1}};
  double t[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) t[i][j] += ry[i][k] * rz[k][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      out[i][j] = 0;
      for (int k = 0; k < 3; ++k) out[i][j] += rx[i][k] * t[k][j];
    }
}

double length(Vec3Q12 v) {
  return std::sqrt(static_cast<double>(dot_q24(v, v)));
}

Vec3Q12 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  double x = g(rng), y = g(rng), z = g(rng);
  const double n = std::sqrt(x * x + y * y + z * z);
  return normalize_q12(std::llround(x / n * (1 << 24)), std::llround(y / n * (1 << 24)),
                       std::llround(z / n * (1 << 24)));
}
}  // namespace

TEST(Rotation, MatchesTheComposedGlRotations) {
  std::mt19937 rng(3);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Angle a{static_cast<uint32_t>(rng())}, b{static_cast<uint32_t>(rng())},
        g{static_cast<uint32_t>(rng())};
    const Mat3 m = rotation(a, b, g);
    double ref[3][3];
    reference_rotation(radians(a), radians(b), radians(g), ref);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(m.m[r][c].raw() - ref[r][c] * kQ12One));
  }
  EXPECT_LE(worst, 0.52);  // one rounding, plus the fine table's error
}

TEST(Rotation, QuarterTurnsMoveAxesTheRightHandedWay) {
  const Angle q = Angle::quarter_turn(), zero{0};
  const Vec3Pos y{0, kPosOne, 0}, x{kPosOne, 0, 0};
  EXPECT_EQ(rotate(rotation(q, zero, zero), y), (Vec3Pos{0, 0, kPosOne}));   // pitch: y -> z
  EXPECT_EQ(rotate(rotation(zero, q, zero), x), (Vec3Pos{0, 0, -kPosOne}));  // yaw: x -> -z
  EXPECT_EQ(rotate(rotation(zero, zero, q), x), (Vec3Pos{0, kPosOne, 0}));   // roll: x -> y
}

TEST(Rotation, TurnedNormalsKeepTheirLengthAndDirection) {
  // A unit vector turned by the Q12 matrix keeps its length within 2.5 units: its own
  // rounding (<= 0.87), the matrix's (each entry within 0.51) and the result's rounding
  // (<= 0.87). Renormalised, as the pipeline does with the one vector it turns per frame
  // (the light), it is within 1 unit, and its direction within 0.04 degrees of exact.
  std::mt19937 rng(5);
  double worst_raw = 0, worst_unit = 0, worst_degrees = 0;
  for (int i = 0; i < 200000; ++i) {
    const Angle a{static_cast<uint32_t>(rng())}, b{static_cast<uint32_t>(rng())},
        g{static_cast<uint32_t>(rng())};
    const Mat3 m = rotation(a, b, g);
    const Vec3Q12 n = random_unit(rng);
    const Vec3Q12 turned = rotate(m, n);
    const Vec3Q12 unit = normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
    worst_raw = std::max(worst_raw, std::abs(length(turned) - kQ12One));
    worst_raw = std::max(worst_raw, std::abs(length(rotate_inverse(m, n)) - kQ12One));
    worst_unit = std::max(worst_unit, std::abs(length(unit) - kQ12One));
    double ref[3][3];
    reference_rotation(radians(a), radians(b), radians(g), ref);
    const double in[3] = {n.x.raw() * 1.0, n.y.raw() * 1.0, n.z.raw() * 1.0};
    double exact[3] = {}, cosine = 0, norm = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) exact[r] += ref[r][c] * in[c];
    const double out[3] = {unit.x.raw() * 1.0, unit.y.raw() * 1.0, unit.z.raw() * 1.0};
    for (int r = 0; r < 3; ++r) {
      cosine += exact[r] * out[r];
      norm += exact[r] * exact[r];
    }
    cosine /= std::sqrt(norm) * length(unit);
    worst_degrees = std::max(worst_degrees, std::acos(std::min(1.0, cosine)) * 57.29577951308232);
  }
  EXPECT_LE(worst_raw, 2.5);
  EXPECT_LE(worst_unit, 1.0);
  EXPECT_LE(worst_degrees, 0.04);  // one Q12 step is 1/4096 rad = 0.014 degrees
}

TEST(Rotation, InverseUndoesTheRotation) {
  std::mt19937 rng(9);
  for (int i = 0; i < 10000; ++i) {
    const Mat3 m = rotation(Angle{static_cast<uint32_t>(rng())}, Angle{static_cast<uint32_t>(rng())},
                            Angle{static_cast<uint32_t>(rng())});
    const Vec3Q12 n = random_unit(rng);
    const Vec3Q12 back = rotate_inverse(m, rotate(m, n));
    EXPECT_NEAR(back.x.raw(), n.x.raw(), 6);
    EXPECT_NEAR(back.y.raw(), n.y.raw(), 6);
    EXPECT_NEAR(back.z.raw(), n.z.raw(), 6);
  }
}

// normalize_q12's definition, written plainly: the largest component brought to 29 bits
// (truncating toward zero), then each component times 4096 over the floor of the length,
// rounded to nearest (ties up). The engine's takes shortcuts (a shift, one reciprocal) that
// must give the same numbers.
Vec3Q12 normalize_plainly(int64_t x, int64_t y, int64_t z) {
  const int64_t largest = std::max({std::llabs(x), std::llabs(y), std::llabs(z)});
  int width = 0;
  while (width < 63 && (int64_t{1} << width) <= largest) ++width;
  if (width > 29) {
    const int64_t divisor = int64_t{1} << (width - 29);
    x /= divisor, y /= divisor, z /= divisor;
  } else {
    x *= int64_t{1} << (29 - width), y *= int64_t{1} << (29 - width), z *= int64_t{1} << (29 - width);
  }
  const int64_t length = isqrt(static_cast<uint64_t>(x * x + y * y + z * z));
  auto unit = [&](int64_t c) {
    const int64_t a = c * kQ12One + length / 2;
    return Q12::from_raw(static_cast<int32_t>(a >= 0 ? a / length : -((-a + length - 1) / length)));
  };
  return {unit(x), unit(y), unit(z)};
}

TEST(Normalize, IsItsPlainDefinitionAtEveryMagnitude) {
  std::mt19937_64 rng(23);
  for (int bits = 1; bits <= 62; ++bits) {
    std::uniform_int_distribution<int64_t> c(-(int64_t{1} << bits) + 1, (int64_t{1} << bits) - 1);
    for (int i = 0; i < 20000; ++i) {
      const int64_t x = c(rng), y = i % 5 == 0 ? 0 : c(rng), z = c(rng);
      if (x == 0 && y == 0 && z == 0) continue;
      ASSERT_EQ(normalize_q12(x, y, z), normalize_plainly(x, y, z)) << x << "," << y << "," << z;
    }
  }
}

TEST(Normalize, GivesUnitLengthAtEveryMagnitude) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100000; ++i) {
    const int shift = static_cast<int>(rng() % 31);
    auto c = [&] { return static_cast<int64_t>(static_cast<int32_t>(rng())) >> shift; };
    int64_t x = c(), y = c(), z = c();
    if (x == 0 && y == 0 && z == 0) continue;
    const Vec3Q12 n = normalize_q12(x, y, z);
    ASSERT_LE(std::abs(length(n) - kQ12One), 1.0) << x << "," << y << "," << z;
  }
  EXPECT_EQ(normalize_q12(0, 0, -1), (Vec3Q12{Q12{}, Q12{}, Q12::from_raw(-kQ12One)}));
  EXPECT_EQ(normalize_q12(3, 4, 0), (Vec3Q12{Q12::from_raw(2458), Q12::from_raw(3277), Q12{}}));
}
