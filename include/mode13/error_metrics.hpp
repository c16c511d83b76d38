#pragma once
// mode13/error_metrics.hpp — how far a frame is from the reference (reference.hpp).
//
// CONVENTIONS
//   Coverage mismatch  pixels covered by exactly one of the two, as a percentage of the
//                      pixels covered by either.
//   Shade error        |shade - reference shade| over the pixels both cover: mean, 99th
//                      percentile (the sorted value at ceil(0.99 n)), maximum.
//   Box error          the same after a 4x4 box filter: for every 4x4 window (each pixel
//                      position of its top-left corner) that both cover entirely, |mean of
//                      the 16 shades - mean of the 16 reference shades|. It is the error an
//                      eye sees from a little further away, where dithering helps.
//   Angles             degrees between two directions; positions in pixels.
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/reference.hpp"

namespace mode13 {

struct ErrorStats {
  double mean = 0, p99 = 0, max = 0;
  int count = 0;  // samples (pixels or windows)
};

struct FrameError {
  double coverage_mismatch_percent = 0;
  int covered_either = 0, covered_both = 0;
  int ramp_mismatch = 0;  // pixels both cover whose ramps differ (where both images have ramps)
  ErrorStats shade;  // per pixel
  ErrorStats box;    // after the 4x4 box filter
};

// An engine frame as shades: covered where the index is not the background 0 (so a pixel of
// ramp 0 at shade 0 counts as background), shade = index & 15, ramp = index / 16.
ShadeImage shade_image(const Frame& frame);

FrameError compare_images(const ShadeImage& image, const ShadeImage& reference);

// Mean, p99 and max of samples (any order; empty gives zeros).
ErrorStats error_stats(std::vector<double> samples);

// The angle between two non-zero vectors, degrees (0..180).
double angle_degrees(const Vec3d& a, const Vec3d& b);

}  // namespace mode13
