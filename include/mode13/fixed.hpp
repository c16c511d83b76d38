#pragma once
// mode13/fixed.hpp — the fixed-point formats of the per-frame pipeline.
//
// CONVENTIONS
//   Q12     signed 32-bit, kQ12Bits = 12 fraction bits (kQ12One = 1.0): unit normals,
//           light vectors, rotation-matrix entries, intensities. Products go through a
//           64-bit intermediate.
//   Rounding: one rule everywhere a result is rounded — to nearest, ties toward +infinity,
//           i.e. floor(x + 1/2): 2.5 -> 3, -2.5 -> -2, -2.6 -> -3.
//           A plain arithmetic right shift floors (-1 >> 1 == -1, C++20 defines it); C++
//           division truncates toward zero, so quotients that need a rule go through
//           div_floor / div_ceil / div_round below, which hold for negative numerators.
#include <array>
#include <bit>
#include <cstdint>
#include <compare>

namespace mode13 {

inline constexpr int kQ12Bits = 12;
inline constexpr int32_t kQ12One = int32_t{1} << kQ12Bits;

// floor(a / b), b > 0.
constexpr int64_t div_floor(int64_t a, int64_t b) {
  int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// ceil(a / b), b > 0.
constexpr int64_t div_ceil(int64_t a, int64_t b) {
  int64_t q = a / b;
  return (a % b != 0 && a > 0) ? q + 1 : q;
}

// a / b rounded to nearest, ties up (floor(a/b + 1/2)), b > 0.
constexpr int64_t div_round(int64_t a, int64_t b) { return div_floor(a + b / 2, b); }

// a / 2^s rounded to nearest, ties up, s >= 1.
constexpr int64_t shift_round(int64_t a, int s) { return (a + (int64_t{1} << (s - 1))) >> s; }

// Q12: a number with 12 fraction bits. Construction from raw bits is explicit and named;
// it never converts to or from int silently.
class Q12 {
 public:
  constexpr Q12() = default;
  static constexpr Q12 from_raw(int32_t raw) { return Q12(raw); }
  static constexpr Q12 from_int(int32_t whole) { return Q12(whole * kQ12One); }
  static constexpr Q12 one() { return Q12(kQ12One); }
  constexpr int32_t raw() const { return raw_; }

  friend constexpr Q12 operator+(Q12 a, Q12 b) { return Q12(a.raw_ + b.raw_); }
  friend constexpr Q12 operator-(Q12 a, Q12 b) { return Q12(a.raw_ - b.raw_); }
  friend constexpr Q12 operator-(Q12 a) { return Q12(-a.raw_); }
  // Product rounded to nearest (ties up) through a 64-bit intermediate.
  friend constexpr Q12 operator*(Q12 a, Q12 b) {
    return Q12(static_cast<int32_t>(shift_round(int64_t{a.raw_} * b.raw_, kQ12Bits)));
  }
  constexpr Q12& operator+=(Q12 b) { raw_ += b.raw_; return *this; }
  constexpr Q12& operator-=(Q12 b) { raw_ -= b.raw_; return *this; }
  friend constexpr auto operator<=>(Q12, Q12) = default;

 private:
  constexpr explicit Q12(int32_t raw) : raw_(raw) {}
  int32_t raw_ = 0;
};

// Two Q12 values up to 2^31 multiply without overflow in the 64-bit intermediate.
static_assert(sizeof(int64_t) * 8 >= 2 * 31 + 1);

// floor(sqrt(n)) digit by digit (two bits of n per step): exact, and the seed table's source.
constexpr uint32_t isqrt_bitwise(uint64_t n) {
  uint64_t root = 0;
  uint64_t bit = uint64_t{1} << 62;
  while (bit > n) bit >>= 2;
  while (bit != 0) {
    if (n >= root + bit) {
      n -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(root);
}

// ceil(16 sqrt(t + 1)) for t = 0..255: sqrt of n's top eight bits, from above.
inline constexpr auto kSqrtSeeds = [] {
  std::array<uint16_t, 256> seeds{};
  for (uint32_t t = 0; t < 256; ++t) {
    const uint32_t square = (t + 1) * 256;
    const uint32_t root = isqrt_bitwise(square);
    seeds[t] = static_cast<uint16_t>(root * root == square ? root : root + 1);
  }
  return seeds;
}();

// ceil(2^11 sqrt(t + 1)) for t = 0..1023: sqrt of a large n's top ten bits, from above.
inline constexpr auto kSqrtSeedsFine = [] {
  std::array<uint32_t, 1024> seeds{};
  for (uint32_t t = 0; t < 1024; ++t) {
    const uint64_t square = uint64_t{t + 1} << 22;
    const uint32_t root = isqrt_bitwise(square);
    seeds[t] = uint64_t{root} * root == square ? root : root + 1;
  }
  return seeds;
}();

// floor(sqrt(n)) for any 64-bit n, exact, no floating point: Newton's iteration
// x <- (x + n / x) / 2 from a seed at or above the root never falls below floor(sqrt(n)).
// Below 2^32 it runs from a seed of n's top eight bits (within 1.6 % above the root) until
// the first step that does not decrease, which is at floor(sqrt(n)). Above, the seed is of
// n's top ten bits (within 2^-9), two steps bring it within 2^-39 of the root, so to the
// floor or one above, and squares (no division) settle which (the point-light vectors
// normalise one vector per position with it, where each division is a long wait).
constexpr uint32_t isqrt(uint64_t n) {
  if (n < (uint64_t{1} << 16)) return isqrt_bitwise(n);
  if (n < (uint64_t{1} << 32)) {
    const int s = (std::bit_width(n) - 8 + 1) & ~1;  // n >> s has 7 or 8 bits; s >= 10
    // ceil(16 sqrt(top + 1)) 2^(s/2 - 4) >= sqrt((top + 1) 2^s) > sqrt(n)
    uint64_t x = uint64_t{kSqrtSeeds[n >> s]} << (s / 2 - 4);
    for (;;) {
      const uint64_t next = (x + n / x) / 2;
      if (next >= x) return static_cast<uint32_t>(x);
      x = next;
    }
  }
  const int s = (std::bit_width(n) - 10 + 1) & ~1;  // n >> s has 9 or 10 bits; s >= 24
  uint64_t x = uint64_t{kSqrtSeedsFine[n >> s]} << (s / 2 - 11);  // <= 2^32
  x = (x + n / x) / 2;
  x = (x + n / x) / 2;
  while (x > 0xFFFFFFFFu || x * x > n) --x;
  return static_cast<uint32_t>(x);
}

}  // namespace mode13
