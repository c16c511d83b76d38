// The sine table, computed by the compiler: no code runs to build it, and no floating-point
// instruction reaches the library (the double arithmetic below is constant-evaluated only).
#include "mode13/angle.hpp"

namespace mode13 {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sin(x) for |x| <= pi/4 by its Taylor series (terms to x^21: error far below 1e-15).
constexpr double sin_series(double x) {
  double term = x, sum = x;
  for (int n = 1; n <= 10; ++n) {
    term *= -x * x / ((2 * n) * (2 * n + 1));
    sum += term;
  }
  return sum;
}

constexpr double cos_series(double x) {
  double term = 1, sum = 1;
  for (int n = 1; n <= 10; ++n) {
    term *= -x * x / ((2 * n - 1) * (2 * n));
    sum += term;
  }
  return sum;
}

// sin(2*pi*k/N) folded into the first octant, where the series converge fast.
constexpr double sin_of_entry(int k) {
  constexpr int kOctant = kSineEntries / 8;
  int octant = k / kOctant;
  double r = 2 * kPi * (k % kOctant) / kSineEntries;  // 0 <= r < pi/4
  switch (octant) {
    case 0: return sin_series(r);
    case 1: return cos_series(kPi / 4 - r);
    case 2: return cos_series(r);
    case 3: return sin_series(kPi / 4 - r);
    case 4: return -sin_series(r);
    case 5: return -cos_series(kPi / 4 - r);
    case 6: return -cos_series(r);
    default: return -sin_series(kPi / 4 - r);
  }
}

constexpr int64_t floor_to_int(double v) {
  int64_t t = static_cast<int64_t>(v);
  return static_cast<double>(t) > v ? t - 1 : t;
}

// Entries rounded to nearest, ties up: the rule of fixed.hpp.
constexpr std::array<int32_t, kSineEntries + 1> make_sine_table() {
  std::array<int32_t, kSineEntries + 1> table{};
  for (int k = 0; k <= kSineEntries; ++k) {
    table[k] = static_cast<int32_t>(floor_to_int(sin_of_entry(k % kSineEntries) * (1 << kSineFineBits) + 0.5));
  }
  return table;
}

}  // namespace

constexpr std::array<int32_t, kSineEntries + 1> kSineTable = make_sine_table();

}  // namespace mode13
