#pragma once
// src/core/raster/edge.hpp — the edge walker: which pixel centres of a row lie between two
// edges, exactly.
//
// CONVENTIONS
//   Coordinates    ScreenVertex x, y with `sub` sub-pixel bits (FillStyle::subpixel_bits);
//                  pixel (i, j) is centred at (i + 1/2, j + 1/2).
//   Fill rule      raster.hpp's: a centre on an edge belongs to a left or top edge.
//   EdgeWalker     one edge from its upper corner to its lower one, one pixel row a step:
//                  its column (the first centre at or right of the edge) as a rational
//                  number, quotient and remainder, so coverage involves no rounding; x in
//                  Q16 pixels and the shade for interpolation, each stepped by a truncated
//                  increment.
//   Chain          one side of a front face, from the top corner to the bottom one.
//
// Internal linkage (an unnamed namespace): the kernels include this, each compiled for its
// own instruction set (kernels/lanes.hpp says why).
#include <cassert>
#include <cstdint>

#include "mode13/fixed.hpp"
#include "mode13/quality.hpp"
#include "mode13/raster.hpp"

namespace mode13::raster {
namespace {

constexpr int kXFracBits = 16;                    // x of an edge for interpolation: Q16 pixels
constexpr int64_t kXOne = int64_t{1} << kXFracBits;
static_assert(kMaxSubpixelBits <= kXFracBits);

// The first pixel row (or column) whose centre is at or below (right of) the coordinate c
// of `sub` sub-pixel bits: ceil((c - 1/2 px) / 1 px) (a ceiling is minus the floor, an
// arithmetic shift, of minus the value). Used for rows and columns alike, so that a centre
// exactly on an edge falls to the top and left (the top-left rule).
constexpr int64_t first_centre_at_or_after(int64_t c, int sub) {
  return -(((int64_t{1} << (sub - 1)) - c) >> sub);
}
constexpr int64_t kHalfPixel = int64_t{1} << (kSubpixelBits - 1);
static_assert(first_centre_at_or_after(kHalfPixel, kSubpixelBits) == 0);
static_assert(first_centre_at_or_after(kHalfPixel + 1, kSubpixelBits) == 1);
static_assert(first_centre_at_or_after(-kHalfPixel, kSubpixelBits) == -1);
static_assert(first_centre_at_or_after(-kHalfPixel + 1, kSubpixelBits) == 0);

// One edge from its upper corner a to its lower corner b, stepped one pixel row at a time.
//   Coverage: column = ceil(num / den), num = (Xa - 1/2)(dY) + (Yc - Ya) dX, den = one dY,
//   carried as the column and rem = column * den - num (0 <= rem < den), so each row costs
//   an add and a compare, with no rounding at all.
//   Interpolation: x in Q16 pixels and shade, each stepped by a truncated increment.
struct EdgeWalker {
  int32_t column = 0;
  int64_t rem = 0, den = 1;
  int32_t column_step = 0;
  int64_t rem_step = 0;
  int64_t x = 0, x_step = 0;
  int64_t shade = 0, shade_step = 0;

  // Starts the walker at pixel row `row` (which may lie above the edge's first row when the
  // top of the polygon is above the frame); coordinates have `sub` sub-pixel bits.
  void start(const ScreenVertex& a, const ScreenVertex& b, int row, int sub) {
    const int64_t one = int64_t{1} << sub, half = one / 2;
    const int64_t dx = int64_t{b.x} - a.x, dy = int64_t{b.y} - a.y;
    assert(dy > 0);
    const int64_t y_offset = row * one + half - a.y;
    den = one * dy;
    const int64_t num = (a.x - half) * dy + y_offset * dx;
    column = static_cast<int32_t>(div_ceil(num, den));
    rem = column * den - num;
    const int64_t num_step = one * dx;
    column_step = static_cast<int32_t>(div_floor(num_step, den));
    rem_step = num_step - column_step * den;

    const int to_x = kXFracBits - sub;
    x = (int64_t{a.x} << to_x) + ((y_offset * dx) << to_x) / dy;
    x_step = ((one * dx) << to_x) / dy;
    shade = a.shade + y_offset * (int64_t{b.shade} - a.shade) / dy;
    shade_step = one * (int64_t{b.shade} - a.shade) / dy;
  }

  void step() {
    column += column_step;
    rem -= rem_step;
    const int64_t borrow = rem >> 63;  // -1 when rem fell below 0: carry into the column
    rem += den & borrow;
    column -= static_cast<int32_t>(borrow);
    x += x_step;
    shade += shade_step;
  }
};

// One side of the polygon: the corners from the top one to the bottom one, walking the
// corner list forwards (the left side of a front face) or backwards (the right side).
struct Chain {
  Chain(const ScreenVertex* corners, int n, int step, int top, int last, int sub_bits)
      : v(corners), count(n), direction(step), corner(top), bottom(last), sub(sub_bits) {}

  const ScreenVertex* v;
  int count;
  int direction;  // +1 or -1
  int corner;     // upper corner of the current edge
  int bottom;
  int sub;        // sub-pixel bits of the corners
  int end_row = 0;  // first row the current edge does not cover
  EdgeWalker edge;

  int next(int i) const {
    const int n = i + direction;
    return n < 0 ? n + count : n >= count ? n - count : n;
  }

  // Moves to the edge that covers `row` and starts it there. False when the chain has no
  // such edge (only possible for a polygon made slightly non-convex by rounding).
  bool seek(int row) {
    for (int guard = 0; guard < count; ++guard) {
      const ScreenVertex& a = v[corner];
      const ScreenVertex& b = v[next(corner)];
      end_row = static_cast<int>(first_centre_at_or_after(b.y, sub));
      if (end_row > row && b.y > a.y) {
        edge.start(a, b, row, sub);
        return true;
      }
      if (next(corner) == bottom) return false;
      corner = next(corner);
    }
    return false;
  }
};


}  // namespace
}  // namespace mode13::raster
