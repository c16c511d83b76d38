// track.cpp — Rocket's interpolations in integers (track.hpp).
#include "mode13/track.hpp"

#include <algorithm>

#include "mode13/int128.hpp"

namespace mode13 {
namespace {

constexpr int64_t kCurveOne = int64_t{1} << kTrackCurveBits;

// a / b rounded down (b > 0), where C++'s division truncates toward zero.
Int128 floor_div(Int128 a, Int128 b) {
  Int128 q = a / b;
  if (a % b != 0 && a < 0) q = q - 1;
  return q;
}

int64_t floor_div(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return a % b != 0 && a < 0 ? q - 1 : q;
}

// The curve of an interpolation at t (both in kTrackCurveBits), worked out exactly and
// floored once.
int64_t curve(KeyInterpolation interpolation, int64_t t) {
  const int64_t t2 = t * t;  // 2^60 at most
  switch (interpolation) {
    case KeyInterpolation::Step: return 0;
    case KeyInterpolation::Linear: return t;
    case KeyInterpolation::Smooth:  // (3 t^2 - 2 t^3) / 2^60, t^3 up to 2^90
      return static_cast<int64_t>((Int128(t2) * (3 * kCurveOne) - Int128(t2) * (2 * t)) / (Int128(kCurveOne) * kCurveOne));
    case KeyInterpolation::Ramp: return t2 >> kTrackCurveBits;
  }
  return 0;
}

}  // namespace

int64_t row_at(const DemoClock& clock, int64_t frame) {
  return floor_div(frame * clock.rows, int64_t{clock.rate} * clock.seconds);
}

int64_t frame_at(const DemoClock& clock, int64_t row) {
  // The least f with f * rows >= row * rate * seconds.
  return -floor_div(-row * clock.rate * clock.seconds, clock.rows);
}

TrackValue track_value(std::span<const TrackKey> keys, const DemoClock& clock, int64_t frame) {
  if (keys.empty()) return 0;
  // The row as a fraction: frame * rows / (rate * seconds).
  const int64_t numerator = frame * clock.rows, denominator = int64_t{clock.rate} * clock.seconds;
  const int64_t row = floor_div(numerator, denominator);
  // The last key at or before the row.
  const auto after = std::upper_bound(keys.begin(), keys.end(), row,
                                      [](int64_t r, const TrackKey& k) { return r < k.row; });
  if (after == keys.begin()) return keys.front().value;
  if (after == keys.end()) return keys.back().value;
  const TrackKey& k0 = *(after - 1);
  const TrackKey& k1 = *after;
  if (k0.interpolation == KeyInterpolation::Step) return k0.value;
  // t = (numerator / denominator - row_0) / (row_1 - row_0), in kTrackCurveBits, floored.
  const Int128 since = Int128(numerator) - Int128(k0.row) * denominator;
  const Int128 span = Int128(int64_t{k1.row} - k0.row) * denominator;
  const int64_t t = static_cast<int64_t>(floor_div(since * Int128(kCurveOne), span));
  const Int128 change = Int128(k1.value - k0.value) * curve(k0.interpolation, t);
  return k0.value + static_cast<int64_t>(floor_div(change + (kCurveOne >> 1), Int128(kCurveOne)));
}

Angle angle_from_track(TrackValue degrees) {
  // 2^32 units a turn: degrees * 2^32 / 360, the degrees in kTrackBits: * 2^(32 - 16).
  constexpr int64_t kTurn = int64_t{360} << kTrackBits;
  const int64_t turns_part = degrees % kTurn;  // |degrees| < 2^47: the product below fits
  const int64_t units = floor_div(turns_part * (int64_t{1} << (32 - kTrackBits)) + 180, 360);
  return Angle{static_cast<uint32_t>(units)};
}

}  // namespace mode13
