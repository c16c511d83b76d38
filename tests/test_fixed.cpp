// Q12 arithmetic, the rounding rule (on negative values too) and the integer square root.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mode13/fixed.hpp"
#include "mode13/int128.hpp"

using namespace mode13;

namespace {
// The rule, worked in exact rationals: floor(a/b + 1/2) = floor((2a + b) / 2b).
int64_t reference_round(int64_t a, int64_t b) {
  const int64_t n = 2 * a + b, d = 2 * b;
  return n >= 0 ? n / d : -((-n + d - 1) / d);
}
}  // namespace

TEST(Fixed, DivisionsFollowTheirRulesOnBothSigns) {
  for (int64_t a = -300; a <= 300; ++a) {
    for (int64_t b = 1; b <= 17; ++b) {
      const double exact = static_cast<double>(a) / static_cast<double>(b);
      EXPECT_EQ(div_floor(a, b), static_cast<int64_t>(std::floor(exact))) << a << "/" << b;
      EXPECT_EQ(div_ceil(a, b), static_cast<int64_t>(std::ceil(exact))) << a << "/" << b;
      EXPECT_EQ(div_round(a, b), reference_round(a, b)) << a << "/" << b;
    }
  }
}

TEST(Fixed, RoundingTiesGoUpOnNegativesToo) {
  EXPECT_EQ(div_round(5, 2), 3);     //  2.5 -> 3
  EXPECT_EQ(div_round(-5, 2), -2);   // -2.5 -> -2
  EXPECT_EQ(div_round(-13, 5), -3);  // -2.6 -> -3
  EXPECT_EQ(shift_round(-10, 2), -2);  // -2.5
  EXPECT_EQ(shift_round(-11, 2), -3);  // -2.75
  EXPECT_EQ(shift_round(10, 2), 3);    //  2.5
  EXPECT_EQ(-1 >> 1, -1);  // the arithmetic shift floors
}

TEST(Fixed, Q12ProductIsTheRoundedExactProduct) {
  std::mt19937 rng(12);
  std::uniform_int_distribution<int32_t> value(-(1 << 20), 1 << 20);
  for (int i = 0; i < 200000; ++i) {
    const int32_t a = value(rng), b = value(rng);
    const int64_t expected = reference_round(int64_t{a} * b, kQ12One);
    EXPECT_EQ((Q12::from_raw(a) * Q12::from_raw(b)).raw(), expected) << a << " * " << b;
  }
  EXPECT_EQ((Q12::one() * Q12::one()).raw(), kQ12One);
  EXPECT_EQ((Q12::from_raw(-kQ12One) * Q12::from_raw(kQ12One / 2)).raw(), -kQ12One / 2);
  // -0.5 * 2^-12 rounds up to 0, -1.5 * 2^-12 to -1.
  EXPECT_EQ((Q12::from_raw(-1) * Q12::from_raw(kQ12One / 2)).raw(), 0);
  EXPECT_EQ((Q12::from_raw(-3) * Q12::from_raw(kQ12One / 2)).raw(), -1);
}

TEST(Fixed, Q12AddsAndComparesAsIntegers) {
  Q12 a = Q12::from_int(3), b = Q12::from_raw(-kQ12One / 4);
  EXPECT_EQ((a + b).raw(), 3 * kQ12One - kQ12One / 4);
  EXPECT_EQ((a - b).raw(), 3 * kQ12One + kQ12One / 4);
  EXPECT_EQ((-a).raw(), -3 * kQ12One);
  EXPECT_LT(b, a);
}

TEST(Fixed, IsqrtIsExactForEverySmallNumber) {
  uint32_t root = 0;
  for (uint64_t n = 0; n < (uint64_t{1} << 22); ++n) {
    if (uint64_t{root + 1} * (root + 1) <= n) ++root;
    ASSERT_EQ(isqrt(n), root) << n;
  }
}

// Above 2^32 the root comes from a finer seed and two Newton steps settled by squares: check
// it where that settling matters, at perfect squares and their neighbours, up to 2^64 - 1.
TEST(Fixed, IsqrtIsExactAtAndBesideSquares) {
  std::mt19937_64 rng(17);
  for (int i = 0; i < 300000; ++i) {
    const uint64_t r = rng() >> (32 + rng() % 17);  // roots of 16 to 32 bits
    const uint64_t square = r * r;
    ASSERT_EQ(isqrt(square), r) << square;
    if (r > 0) ASSERT_EQ(isqrt(square - 1), r - 1) << square - 1;
    if (r < 0xFFFFFFFFu) ASSERT_EQ(isqrt(square + 2 * r), r) << square + 2 * r;  // (r + 1)^2 - 1
  }
}

TEST(Fixed, IsqrtBracketsLargeNumbers) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const uint64_t n = rng() >> (rng() % 64);
    const unsigned __int128 r = isqrt(n);
    ASSERT_LE(r * r, n);
    ASSERT_GT((r + 1) * (r + 1), n);
  }
  EXPECT_EQ(isqrt(~uint64_t{0}), 0xFFFFFFFFu);
  EXPECT_EQ(isqrt(uint64_t{0xFFFFFFFF} * 0xFFFFFFFF), 0xFFFFFFFFu);
  EXPECT_EQ(isqrt(uint64_t{0xFFFFFFFF} * 0xFFFFFFFF - 1), 0xFFFFFFFEu);
}

// PortableInt128, what 32-bit targets use for Int128, against the compiler's __int128 word
// for word: sums, differences, products, truncating quotients and remainders, comparisons,
// on operands of every magnitude and both signs (products of two int64 and more).
TEST(Fixed, PortableInt128IsInt128WordForWord) {
  __extension__ typedef __int128 Native;
  __extension__ typedef unsigned __int128 NativeU;
  auto words = [](Native n) {
    const auto u = static_cast<NativeU>(n);
    return std::pair{static_cast<uint64_t>(u >> 64), static_cast<uint64_t>(u)};
  };
  auto words_of = [](PortableInt128 p) { return std::pair{p.high_word(), p.low_word()}; };
  auto portable = [&](Native n) { return PortableInt128::from_words(words(n).first, words(n).second); };
  std::mt19937_64 rng(15);
  auto operand = [&] {  // a product of up to two int64 of random magnitude, either sign
    const auto a = static_cast<int64_t>(rng()) >> (rng() % 64);
    const auto b = static_cast<int64_t>(rng()) >> (rng() % 64);
    return rng() % 3 == 0 ? Native{a} : Native{a} * b;
  };
  for (int i = 0; i < 200000; ++i) {
    const Native a = operand(), b = operand();
    const PortableInt128 pa = portable(a), pb = portable(b);
    ASSERT_EQ(words_of(pa + pb), words(a + b));
    ASSERT_EQ(words_of(pa - pb), words(a - b));
    ASSERT_EQ(words_of(-pa), words(-a));
    const auto ua = static_cast<NativeU>(a), ub = static_cast<NativeU>(b);
    ASSERT_EQ(words_of(pa * pb), words(static_cast<Native>(ua * ub)));  // modulo 2^128
    ASSERT_EQ(pa < pb, a < b);
    ASSERT_EQ(pa == pb, a == b);
    ASSERT_EQ(pa <= 0, a <= 0);
    if (b != 0) {
      ASSERT_EQ(words_of(pa / pb), words(a / b)) << static_cast<int64_t>(a) << " / " << static_cast<int64_t>(b);
      ASSERT_EQ(words_of(pa % pb), words(a % b));
    }
  }
  // From int64 and back, the extremes included.
  for (const int64_t v : {int64_t{0}, int64_t{-1}, INT64_MIN, INT64_MAX}) {
    ASSERT_EQ(words_of(PortableInt128(v)), words(Native{v}));
    ASSERT_EQ(static_cast<int64_t>(PortableInt128(v)), v);
  }
  EXPECT_EQ(static_cast<int32_t>(PortableInt128(-7) / 2), -3);  // truncates toward zero
  EXPECT_EQ(static_cast<int32_t>(PortableInt128(-7) % 2), -1);
}
