#pragma once
// mode13/track.hpp — GNU Rocket's tracks in integers: keys of (row, value, interpolation) and
// a track's value at any frame of a demo's clock. Evaluated per frame, so integer only (it is
// part of mode13_core, which holds no floating-point instruction).
//
// CONVENTIONS
//   Value   TrackValue: 16 fraction bits in 64 (kTrackOne = 1.0), converted from the file's
//           number once, at load (timeline.hpp). |value| <= kMaxTrackValue.
//   Clock   frames at `rate` a second; rows at rows_per_second = rows / seconds (a fraction
//           in lowest terms). The row at frame f is f * rows / (rate * seconds), exactly: it
//           need not be whole.
//   Rules   as Rocket's player (lib/track.c, sync_get_val): no keys, 0; before the first key,
//           the first key's value; at or after the last, the last key's; from key k to k + 1,
//           k's interpolation of t = (row - row_k) / (row_k+1 - row_k), 0 <= t < 1:
//             step    v_k
//             linear  v_k + (v_k+1 - v_k) t
//             smooth  v_k + (v_k+1 - v_k) t^2 (3 - 2t)
//             ramp    v_k + (v_k+1 - v_k) t^2
//           Keys are sorted by row, one a row (timeline.hpp refuses anything else).
//   Rounding  t in kTrackCurveBits fraction bits, floored; its curve worked out exactly
//           and floored; the value rounded to nearest, halves up. So a track's value differs
//           from Rocket's double by at most |v_k+1 - v_k| 2^-28 + 2^-17 (the curves' slopes are
//           at most 2; the tests hold every interpolation to it, docs/demos.md).
#include <cstdint>
#include <span>

#include "mode13/angle.hpp"

namespace mode13 {

using TrackValue = int64_t;
inline constexpr int kTrackBits = 16;
inline constexpr TrackValue kTrackOne = TrackValue{1} << kTrackBits;
// Values up to 2^47 / 2^16 = 2^31: room for 10^6 degrees and every difference between two of
// them, times a curve of kTrackCurveBits, in 128 bits.
inline constexpr TrackValue kMaxTrackValue = TrackValue{1} << 47;
inline constexpr int kTrackCurveBits = 30;

enum class KeyInterpolation : uint8_t { Step, Linear, Smooth, Ramp };

struct TrackKey {
  int32_t row = 0;
  TrackValue value = 0;
  KeyInterpolation interpolation = KeyInterpolation::Step;
  friend constexpr bool operator==(const TrackKey&, const TrackKey&) = default;
};

// Rows per second as a fraction (rows / seconds), and frames a second.
struct DemoClock {
  int64_t rows = 8;
  int64_t seconds = 1;
  int32_t rate = 70;
  friend constexpr bool operator==(const DemoClock&, const DemoClock&) = default;
};

// The most frames a demo may have (at 70 a second, 66 hours): keeps frame * rows and every
// product of the evaluation inside its integers.
inline constexpr int64_t kMaxDemoFrames = int64_t{1} << 24;

// The whole row at `frame` (floored).
int64_t row_at(const DemoClock& clock, int64_t frame);
// The first frame at or after `row`.
int64_t frame_at(const DemoClock& clock, int64_t row);

// The track's value at `frame` (0 <= frame <= kMaxDemoFrames), by the rules above.
TrackValue track_value(std::span<const TrackKey> keys, const DemoClock& clock, int64_t frame);

// A track's value in degrees as a binary angle, rounded to nearest, wrapped to one turn.
Angle angle_from_track(TrackValue degrees);

}  // namespace mode13
