#pragma once
// mode13/int128.hpp — Int128, the signed 128-bit intermediate of the pipeline's few products
// that can pass 64 bits (clipping, the light and bounds tests): the compiler's __int128
// where it has one (64-bit targets), else PortableInt128, two 64-bit words. Both are exact
// two's-complement integers with C++'s rules (division truncates toward zero), so frames
// are the same either way (tools/cross holds i686, which has no __int128, to x86-64).
#include <compare>
#include <cstdint>

namespace mode13 {

class PortableInt128 {
 public:
  constexpr PortableInt128() = default;
  constexpr PortableInt128(int64_t v)  // NOLINT: converts implicitly, as __int128 does
      : lo_(static_cast<uint64_t>(v)), hi_(v < 0 ? ~uint64_t{0} : 0) {}
  // The low bits, modulo 2^64 or 2^32 (as a conversion of __int128 is).
  explicit constexpr operator int64_t() const { return static_cast<int64_t>(lo_); }
  explicit constexpr operator int32_t() const { return static_cast<int32_t>(static_cast<int64_t>(lo_)); }
  // The two's-complement words (the tests compare them with __int128's).
  static constexpr PortableInt128 from_words(uint64_t high, uint64_t low) { return PortableInt128(low, high); }
  constexpr uint64_t high_word() const { return hi_; }
  constexpr uint64_t low_word() const { return lo_; }

  friend constexpr PortableInt128 operator+(PortableInt128 a, PortableInt128 b) {
    const uint64_t lo = a.lo_ + b.lo_;
    return PortableInt128(lo, a.hi_ + b.hi_ + (lo < a.lo_ ? 1u : 0u));
  }
  friend constexpr PortableInt128 operator-(PortableInt128 a, PortableInt128 b) {
    return PortableInt128(a.lo_ - b.lo_, a.hi_ - b.hi_ - (a.lo_ < b.lo_ ? 1u : 0u));
  }
  friend constexpr PortableInt128 operator-(PortableInt128 a) { return PortableInt128{} - a; }
  // The low 128 bits of the product (two's complement: the same for signed and unsigned).
  friend constexpr PortableInt128 operator*(PortableInt128 a, PortableInt128 b) {
    PortableInt128 p = multiply(a.lo_, b.lo_);
    p.hi_ += a.lo_ * b.hi_ + a.hi_ * b.lo_;
    return p;
  }
  // Quotient truncated toward zero, remainder with the sign of the dividend; b != 0.
  friend constexpr PortableInt128 operator/(PortableInt128 a, PortableInt128 b) {
    PortableInt128 q, r;
    divide(a.magnitude(), b.magnitude(), q, r);
    return a.negative() != b.negative() ? -q : q;
  }
  friend constexpr PortableInt128 operator%(PortableInt128 a, PortableInt128 b) {
    PortableInt128 q, r;
    divide(a.magnitude(), b.magnitude(), q, r);
    return a.negative() ? -r : r;
  }
  constexpr PortableInt128& operator+=(PortableInt128 b) { return *this = *this + b; }
  constexpr PortableInt128& operator++() { return *this = *this + 1; }
  constexpr PortableInt128& operator--() { return *this = *this - 1; }

  friend constexpr bool operator==(PortableInt128, PortableInt128) = default;
  friend constexpr std::strong_ordering operator<=>(PortableInt128 a, PortableInt128 b) {
    if (a.hi_ != b.hi_) return static_cast<int64_t>(a.hi_) <=> static_cast<int64_t>(b.hi_);
    return a.lo_ <=> b.lo_;
  }

 private:
  constexpr PortableInt128(uint64_t lo, uint64_t hi) : lo_(lo), hi_(hi) {}
  constexpr bool negative() const { return static_cast<int64_t>(hi_) < 0; }
  // |value| as an unsigned 128-bit number (-2^127 stays 2^127, which is right unsigned).
  constexpr PortableInt128 magnitude() const { return negative() ? -*this : *this; }

  // The full 128-bit product of two 64-bit words, from 32-bit halves.
  static constexpr PortableInt128 multiply(uint64_t a, uint64_t b) {
    const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    return PortableInt128((p00 & 0xffffffffu) | (mid << 32), p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32));
  }

  // Unsigned long division of n by d (both as unsigned 128-bit numbers, d != 0), one bit at
  // a time: only 32-bit targets run it, and only for the rare clipped edge. The remainder
  // stays below d <= 2^127, so doubling it never overflows.
  static constexpr void divide(PortableInt128 n, PortableInt128 d, PortableInt128& q, PortableInt128& r) {
    q = r = PortableInt128{};
    for (int bit = 127; bit >= 0; --bit) {
      const uint64_t next = bit >= 64 ? (n.hi_ >> (bit - 64)) & 1 : (n.lo_ >> bit) & 1;
      r = PortableInt128((r.lo_ << 1) | next, (r.hi_ << 1) | (r.lo_ >> 63));
      if (r.hi_ != d.hi_ ? r.hi_ > d.hi_ : r.lo_ >= d.lo_) {  // r >= d, unsigned
        r = r - d;
        if (bit >= 64) q.hi_ |= uint64_t{1} << (bit - 64);
        else q.lo_ |= uint64_t{1} << bit;
      }
    }
  }

  uint64_t lo_ = 0, hi_ = 0;
};

#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 Int128;
#else
using Int128 = PortableInt128;
#endif

}  // namespace mode13
