// The sine table: its error against std::sin, the cosine by a quarter turn, wrapping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mode13/angle.hpp"
#include "mode13/scene.hpp"

using namespace mode13;

namespace {
constexpr double kTurn = 4294967296.0;
constexpr double kTwoPi = 6.283185307179586;
double radians(Angle a) { return a.raw / kTurn * kTwoPi; }
}  // namespace

TEST(Angle, EveryEntryIsTheRoundedSine) {
  constexpr double kFine = 1 << kSineFineBits;
  for (int k = 0; k <= kSineEntries; ++k) {
    const double exact = std::sin(kTwoPi * k / kSineEntries) * kFine;
    ASSERT_LE(std::abs(kSineTable[k] - exact), 0.5 + 1e-6) << k;
  }
}

TEST(Angle, SineErrorIsBoundedEverywhere) {
  // Bounds from angle.hpp: fine values within 2^-20 + 2.9e-7 of sin, Q12 values within 0.51.
  constexpr double kFine = 1 << kSineFineBits;
  std::mt19937 rng(1);
  double worst_fine = 0, worst_sin = 0, worst_cos = 0;
  auto check = [&](Angle a) {
    const double x = radians(a);
    worst_fine = std::max(worst_fine, std::abs(sin_fine(a) / kFine - std::sin(x)));
    worst_sin = std::max(worst_sin, std::abs(sin(a).raw() - std::sin(x) * kQ12One));
    worst_cos = std::max(worst_cos, std::abs(cos(a).raw() - std::cos(x) * kQ12One));
  };
  for (int i = 0; i < 2000000; ++i) check(Angle{static_cast<uint32_t>(rng())});
  // Midway between two entries is where interpolation is worst: test every one of those.
  for (uint32_t k = 0; k < kSineEntries; ++k)
    check(Angle{(k << (32 - kSineTableBits)) + (1u << (31 - kSineTableBits))});
  EXPECT_LE(worst_fine, 1.0 / kFine + 2.9e-7);
  EXPECT_LE(worst_sin, 0.51);
  EXPECT_LE(worst_cos, 0.51);
  EXPECT_GT(worst_sin, 0.45);  // the Q12 rounding itself is still there: not a vacuous bound
}

TEST(Angle, CosineIsTheSineAQuarterTurnOn) {
  for (uint32_t raw = 0; raw < 0xFFFF0000u; raw += 0x10001u) {
    const Angle a{raw};
    ASSERT_EQ(cos(a), sin(a + Angle::quarter_turn()));
  }
  EXPECT_EQ(cos(Angle{0}).raw(), kQ12One);
  EXPECT_EQ(sin(Angle::quarter_turn()).raw(), kQ12One);
  EXPECT_EQ(sin(Angle{2u << 30}).raw(), 0);
  EXPECT_EQ(sin(Angle{3u << 30}).raw(), -kQ12One);
}

TEST(Angle, AnglesWrapAroundTheTurn) {
  const Angle almost{0xFFFFFFFFu};
  EXPECT_EQ((almost + Angle{1}).raw, 0u);
  EXPECT_EQ(sin(almost).raw(), 0);  // nearest entry is entry 0 again
  EXPECT_EQ(angle_from_degrees(450.0), Angle::quarter_turn());
  EXPECT_EQ(angle_from_degrees(-270.0), Angle::quarter_turn());
  EXPECT_EQ(angle_from_degrees(-90.0).raw, 3u << 30);
  EXPECT_EQ(angle_from_degrees(720.0).raw, 0u);
}
