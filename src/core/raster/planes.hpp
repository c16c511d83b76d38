#pragma once
// src/core/raster/planes.hpp — the fill's set-up, scalar and written once: what the kernels
// (kernels/fill.hpp) and the reference fill (reference.cpp) step or evaluate per pixel.
//
// CONVENTIONS
//   Corner       a ScreenVertex as four int32 lanes: the corners' box and the cull's quad
//                test (front_face) in a few vector operations.
//   SpanValue    a value at a span's first pixel centre and its truncated step per pixel.
//   Thresholds   the dither's (2 k + 1) / 32 of a shade per Bayer entry.
//   DepthPlane   the depth key over a polygon's plane, kept to its corners' range.
//   BoxPlanes    a convex triangle or quad within kBoxPixels each way (the box path): its
//                edge functions, the fan triangles' shade planes, the diagonal between them
//                and the depth plane, each at the bounding box's first pixel centre with
//                steps per column and per row, all int32 and taken modulo 2^32.
//   FanCorners   corners 1..3 from corner 0 and the fan triangles' areas (box and tiny paths).
//   kTinyLanes   the layout of a tiny polygon's box (at most kTinyCentres centres) in lanes.
//
// Internal linkage (an unnamed namespace): the kernels include this, each compiled for its
// own instruction set (kernels/lanes.hpp says why).
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "mode13/fixed.hpp"
#include "mode13/quality.hpp"
#include "mode13/raster.hpp"
#include "raster/edge.hpp"

namespace mode13::raster {
namespace {

// A ScreenVertex as four int32 lanes (x, y, shade, depth): the corners' least and greatest
// of each in two vector operations a corner, and the box of pixel centres from them.
typedef int32_t Corner __attribute__((vector_size(16)));
typedef uint32_t CornerU __attribute__((vector_size(16)));
static_assert(sizeof(ScreenVertex) == sizeof(Corner) && offsetof(ScreenVertex, y) == 4);

// (Vectors go by reference: returned by value they would change the ABI where the target
// has no vector registers, i686, which GCC warns of.)
[[gnu::always_inline]] inline void load_corner(const ScreenVertex& v, Corner& c) { std::memcpy(&c, &v, sizeof c); }

[[gnu::always_inline]] inline void store_corner(ScreenVertex& to, const Corner& c) {
  std::memcpy(static_cast<void*>(&to), &c, sizeof c);
}

// Whether the polygon at index[0..n) of screen is a front face, signed_area2 > 0: the
// cull's one test (cull.cpp, and the polygon loop's, pipeline.cpp). A quad, the common
// case, in its diagonal form (c - a) x (d - b) on its corners as loaded: the differences in
// 32-bit lanes (exact: the corners are inside the guard band, below 2^22 sub-pixels), the
// two products in 64 bits.
[[gnu::always_inline]] inline bool quad_is_front(const Corner& a, const Corner& b, const Corner& c, const Corner& d) {
  const Corner e = c - a, f = d - b;  // (x, y, ...) each
  return int64_t{e[1]} * f[0] - int64_t{e[0]} * f[1] > 0;
}
[[gnu::always_inline]] inline bool front_face(const ScreenVertex* screen, const uint32_t* index, int n) {
  if (n != 4) return signed_area2(screen, index, n) > 0;
  Corner a, b, c, d;
  load_corner(screen[index[0]], a), load_corner(screen[index[1]], b);
  load_corner(screen[index[2]], c), load_corner(screen[index[3]], d);
  return quad_is_front(a, b, c, d);
}

// The least and greatest of each field over corners v[0..count), count >= 1 (locals: the
// outputs could alias the corners): the first four as a tree (a shorter polygon's corner 0
// in place of those it lacks), the rest one by one. A triangle or quad, what the box and
// tiny paths ask of every polygon, takes no loop where the caller says so (choose_box_path):
// a loop over its corners costs 3 % of the heavy torus's instructions.
[[gnu::always_inline]] inline void corners_box(const ScreenVertex* v, size_t count, Corner& low, Corner& high) {
  Corner c0, c1, c2, c3;
  load_corner(v[0], c0), load_corner(v[count > 1 ? 1 : 0], c1);
  load_corner(v[count > 2 ? 2 : 0], c2), load_corner(v[count > 3 ? 3 : 0], c3);
  const Corner low01 = c0 < c1 ? c0 : c1, low23 = c2 < c3 ? c2 : c3;
  const Corner high01 = c0 > c1 ? c0 : c1, high23 = c2 > c3 ? c2 : c3;
  Corner least = low01 < low23 ? low01 : low23, most = high01 > high23 ? high01 : high23;
  for (size_t i = 4; i < count; ++i) {
    Corner c;
    load_corner(v[i], c);
    least = c < least ? c : least;
    most = c > most ? c : most;
  }
  low = least, high = most;
}

// The pixel centres a polygon with corners in [low, high] (x and y of `sub` sub-pixel bits)
// can cover, kept to the frame: first_centre_at_or_after each way, so that a centre on the
// bottom or rightmost corner is outside. Empty when begin >= end either way.
struct CentreBox {
  int column_begin, column_end, row_begin, row_end;
};
[[gnu::always_inline]] inline CentreBox centre_box(const Corner& low, const Corner& high, int sub) {
  const int32_t half = int32_t{1} << (sub - 1);
  Corner begin = -((half - low) >> sub), end = -((half - high) >> sub);  // first_centre_at_or_after
  begin = begin < 0 ? 0 : begin;
  end = end > Corner{kFrameWidth, kFrameHeight} ? Corner{kFrameWidth, kFrameHeight} : end;
  return {begin[0], end[0], begin[1], end[1]};
}

// Interpolation across one span: the value at the first drawn pixel centre and the step
// per pixel. Spans narrower than a pixel use the pixel width instead, so the step never
// exceeds the difference of the ends and no value leaves their range.
struct SpanValue {
  int32_t start, step;
};

inline SpanValue span_value(int64_t left, int64_t right, int64_t width, int64_t prestep) {
  const int64_t step = ((right - left) << kXFracBits) / std::max(width, kXOne);
  return {static_cast<int32_t>(left + step * prestep / kXOne), static_cast<int32_t>(step)};
}

// Dither thresholds (FillStyle): (2 k + 1) / 32 of a shade, with shade_bits of fraction, for
// each Bayer entry k (without dithering the threshold is a half: rounding to nearest).
struct Thresholds {
  int32_t t[4][4];
};

inline Thresholds thresholds(int shade_bits) {
  Thresholds out;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) out.t[y][x] = ((2 * kBayer4[y][x] + 1) << shade_bits) >> 5;
  return out;
}

// The depth key over the polygon's plane: key(X, Y) = key0 + (gx (X - x0) + gy (Y - y0)) /
// 2^bits at sub-pixel point (X, Y), through corner 0 and the fan triangle (0, i, i+1) of
// largest area (the corners' keys are rounded, so any three define the plane to within that
// rounding; the largest triangle is the best conditioned). Ranges: keys are in [0, 2^29]
// and corner differences below 2^(15 + sub) (|x|, |y| < kMaxScreenPixels 2^sub), so with
// bits = 17 - sub fraction bits on the gradients the numerators stay below
// 2 2^29 2^(15 + sub) 2^(17 - sub) = 2^62. Gradients below kMaxGradient keep each product
// gx dX below 2^39 2^23 = 2^62 (|dX| < 2^(15 + sub) <= 2^23), so their sum fits; a steeper one, which
// crosses the corners' whole key range within a sub-pixel, belongs to a sliver whose plane
// means nothing, which takes its nearest corner's key throughout. The key at a point is
// kept to the corners' range, [low, high], and so is each span from its first pixel to its
// last (span_key): interpolated keys never leave the corners' range, as with stepping
// along the edges.
constexpr int64_t kMaxGradient = int64_t{1} << 39;
struct DepthPlane {
  int bits = 1;  // (a default plane, no depth test: never read, but its shifts stay defined)
  int64_t x0 = 0, y0 = 0, key0 = 0;
  int64_t gx = 0, gy = 0;
  int64_t low = 0, high = 0;
  int32_t step = 0;  // per pixel, truncated, within +-(high - low)

  DepthPlane() = default;
  DepthPlane(const ScreenVertex* v, int count, int sub) : bits(17 - sub) {
    int best = 1;
    int64_t best_area = 0;
    low = high = v[0].depth;
    for (int i = 1; i < count; ++i) {
      assert(v[i].depth >= 0 && v[i].depth <= kDepthNear);
      low = std::min<int64_t>(low, v[i].depth);
      high = std::max<int64_t>(high, v[i].depth);
      if (i + 1 == count) break;
      const int64_t area = (int64_t{v[i].x} - v[0].x) * (int64_t{v[i + 1].y} - v[0].y) -
                           (int64_t{v[i + 1].x} - v[0].x) * (int64_t{v[i].y} - v[0].y);
      if (std::abs(area) > std::abs(best_area)) {
        best_area = area;
        best = i;
      }
    }
    x0 = v[0].x;
    y0 = v[0].y;
    key0 = v[0].depth;
    if (best_area == 0) return;  // no area: a flat key (no pixel centre is inside anyway)
    const ScreenVertex& b = v[best];
    const ScreenVertex& c = v[best + 1];
    const int64_t bx = b.x - x0, by = b.y - y0, bk = b.depth - key0;
    const int64_t cx = c.x - x0, cy = c.y - y0, ck = c.depth - key0;
    gx = ((bk * cy - ck * by) << bits) / best_area;
    gy = ((ck * bx - bk * cx) << bits) / best_area;
    if (std::abs(gx) >= kMaxGradient || std::abs(gy) >= kMaxGradient) {
      gx = gy = 0;
      key0 = high;
      return;
    }
    // Per pixel, truncated toward zero (|gx 2^sub| < 2^47), within +-(high - low).
    step = static_cast<int32_t>(std::clamp((gx * (int64_t{1} << sub)) / (int64_t{1} << bits), low - high, high - low));
  }

  // The key at sub-pixel point (X, Y), rounded to nearest, kept to [low, high], stepped
  // along a row: start_row(Y) is (gx (X - x0) + gy (Y - y0)) 2^bits at X = 0's pixel centre
  // with the rounding's half added, the key at column c is key_at(that + c gx one); each
  // partial sum is a part of one within the bound above.
  int64_t start_row(int64_t y, int64_t half) const {
    return gx * (half - x0) + gy * (y - y0) + (int64_t{1} << (bits - 1));
  }
  int64_t key_at(int64_t offset) const { return std::clamp(key0 + (offset >> bits), low, high); }

  // A span of `pixels` pixels from `first`: the start and the step per pixel, the step
  // shortened (rarely: only where the plane leaves the corners' range) so that the last
  // pixel's key stays in [low, high] too.
  SpanValue span_key(int64_t first, int pixels) const {
    const int64_t last = first + int64_t{step} * (pixels - 1);
    if (pixels < 2 || (last >= low && last <= high)) return {static_cast<int32_t>(first), step};
    const int64_t kept = std::clamp(last, low, high);
    return {static_cast<int32_t>(first), static_cast<int32_t>((kept - first) / (pixels - 1))};
  }
};

// The box path (fill_convex takes it for a convex triangle or quad whose corners span less
// than kBoxPixels pixels each way, without dithering): coverage by integer edge functions
// over its bounding box of pixel centres, a group of lanes of a row at a time, and shade and
// depth as planes with constant steps per pixel and per row (no division per
// row). Coverage is the edge-and-span fill's, pixel for pixel: F(P) = dY (Px - ax) - dX
// (Py - ay) of each edge a -> b at the pixel centre P is the same exact number whose sign
// the edge walker finds by its rational column (raster.hpp's fill rule), with a centre on a
// left edge (dY > 0) or a top edge (dY = 0, dX < 0) inside (F >= 0) and on any other
// outside (F > 0, kept as F - 1 >= 0); a repeated corner is no edge (F = 0 everywhere).
// Ranges: every pixel centre a group reaches is within (kBoxPixels + 9) pixels of every
// corner, and every edge within kBoxPixels pixels, so |F| < 2 (73 2^8)^2 < 2^30 at any
// sub-pixel bits up to 8: int32 lanes hold it exactly.
constexpr int kBoxPixels = 64;
static_assert(2 * int64_t{(kBoxPixels + 9) << kMaxSubpixelBits} * (kBoxPixels << kMaxSubpixelBits) < (int64_t{1} << 31));

constexpr int64_t kMaxShadeStep = int64_t{1} << 45;
constexpr int64_t kMaxKeyStep = (int64_t{1} << 29) / (kBoxPixels + 16);

// (No member initialisers: set_up_box sets every member the fill reads, so none is
// written twice.)
struct BoxPlanes {
  int column_begin, column_end, row_begin, row_end;
  // At the bounding box's first pixel centre, and the steps per column and per row (all
  // taken modulo 2^32 in the lanes: every lane copy reaches the same value at a pixel).
  int32_t e[4], e_x[4], e_y[4];  // edges (a triangle's fourth: always inside)
  int32_t d, d_x, d_y;           // the fan's diagonal 2 -> 0: >= 0 in (0, 1, 2) (Gouraud)
  int32_t s[2], s_x[2], s_y[2];  // shade planes of the fan's triangles (Gouraud)
  int32_t z, z_x, z_y, z_low, z_high;  // depth plane and its range (depth test)
};

// A triangle's or quad's corners 1..3 from corner 0, and its fan triangles' areas, x y' - x' y
// (< 0 for a front face): area1 of (0, 1, 2), area2 of (0, 2, 3) (0 for a triangle). False
// unless it is convex and clockwise: a quad is convex exactly when each diagonal has the
// other two corners on its two sides (or on it), the areas (0, 1, 2), (0, 2, 3) and
// (1, 2, 3), (1, 3, 0) all <= 0 and not all zero.
struct FanCorners {
  int64_t x1, y1, x2, y2, x3, y3, area1, area2;
};
[[gnu::always_inline]] inline bool fan_corners(const ScreenVertex* v, int count, FanCorners& c) {
  const ScreenVertex &v0 = v[0], &v1 = v[1], &v2 = v[2], &v3 = v[count == 4 ? 3 : 0];
  c.x1 = int64_t{v1.x} - v0.x, c.y1 = int64_t{v1.y} - v0.y;
  c.x2 = int64_t{v2.x} - v0.x, c.y2 = int64_t{v2.y} - v0.y;
  c.x3 = int64_t{v3.x} - v0.x, c.y3 = int64_t{v3.y} - v0.y;
  c.area1 = c.x1 * c.y2 - c.x2 * c.y1;
  c.area2 = 0;
  if (count == 3) return c.area1 < 0;
  c.area2 = c.x2 * c.y3 - c.x3 * c.y2;
  // (1, 3, 0)'s area is the whole's, area1 + area2, less (1, 2, 3)'s.
  const int64_t whole = c.area1 + c.area2;
  const int64_t area3 = (c.x2 - c.x1) * (c.y3 - c.y1) - (c.x3 - c.x1) * (c.y2 - c.y1);
  return c.area1 <= 0 && c.area2 <= 0 && area3 <= 0 && whole <= area3 && whole != 0;
}

// The set-up of a BoxPlanes from corners whose extent is below kBoxPixels each way and
// whose bounding box of pixel centres (clipped to the frame) is [column_begin, column_end)
// x [row_begin, row_end). False, and the fill is left to the edge walker, for a polygon
// that is not convex and clockwise (rounding can bend a nearly straight run of corners the
// wrong way; the walker's rule for those is its own), and for slivers whose shade or depth
// planes are too steep for the ranges below.
//   Convex: fan_corners.
//   Planes: shade (Gouraud) per fan triangle (DESIGN.md: GL's fan from corner 0), depth
//   through the larger triangle (as the walker's DepthPlane); per pixel and per row steps
//   truncated toward zero, the value at the box's first centre exact to the step's
//   truncation. Keys are kept to the corners' range at each pixel.
inline bool set_up_box(const ScreenVertex* v, int count, const FanCorners& c, const FillStyle& style,
                   bool depth_test, BoxPlanes& p) {
  const int sub = style.subpixel_bits;
  const int64_t one = int64_t{1} << sub, half = one / 2;
  const int64_t px = int64_t{p.column_begin} * one + half, py = int64_t{p.row_begin} * one + half;
  const ScreenVertex &v0 = v[0], &v1 = v[1], &v2 = v[2], &v3 = v[count == 4 ? 3 : 0];
  const int64_t x1 = c.x1, y1 = c.y1, x2 = c.x2, y2 = c.y2, x3 = c.x3, y3 = c.y3;
  const int64_t area1 = c.area1, area2 = c.area2;
  const int64_t ox = px - v0.x, oy = py - v0.y;  // the box's first centre from corner 0
  // Edge a -> b, its corners at (ax, ay), (bx, by) from corner 0. In int32: corners within
  // kBoxPixels of each other and the centre within a pixel of the box (the bound above).
  auto edge = [&](int k, int64_t ax, int64_t ay, int64_t bx, int64_t by) {
    const int32_t dx = static_cast<int32_t>(bx - ax), dy = static_cast<int32_t>(by - ay);
    const int32_t inclusive = dy > 0 || (dy == 0 && dx <= 0);  // left, top, or no edge
    p.e[k] = dy * static_cast<int32_t>(ox - ax) - dx * static_cast<int32_t>(oy - ay) + inclusive - 1;
    p.e_x[k] = dy * (int32_t{1} << sub);
    p.e_y[k] = -dx * (int32_t{1} << sub);
  };
  edge(0, 0, 0, x1, y1);
  edge(1, x1, y1, x2, y2);
  if (count == 4) {
    edge(2, x2, y2, x3, y3);
    edge(3, x3, y3, 0, 0);
  } else {
    edge(2, x2, y2, 0, 0);
    p.e[3] = p.e_x[3] = p.e_y[3] = 0;  // no edge: inside everywhere
  }
  // The plane of values (f1 - f0, f2 - f0) at corners 1, 2 of a fan triangle (0, 1, 2) of
  // the given area (corners 1 and 2 at (bx, by), (cx, cy) from corner 0): steps per pixel
  // and per row, and the value at the box's first centre from f0, or false when too steep.
  auto plane = [&](int64_t bx, int64_t by, int64_t cx, int64_t cy, int64_t area, int64_t f0,
                   int64_t fb, int64_t fc, int64_t limit, int32_t& at, int32_t& step_x, int32_t& step_y) {
    const int64_t sx = (fb * cy - fc * by) * one / area, sy = (fc * bx - fb * cx) * one / area;
    if (std::abs(sx) >= limit || std::abs(sy) >= limit) return false;
    step_x = static_cast<int32_t>(sx);
    step_y = static_cast<int32_t>(sy);
    at = static_cast<int32_t>(f0 + (sx * ox + sy * oy) / one);
    return true;
  };
  if (style.shading == Shading::Gouraud) {
    // Shades within +-2^30 and corners within kBoxPixels: numerators below 2^31 2^15 2^8,
    // steps below kMaxShadeStep keep the value at the first centre within 2^62. A fan
    // triangle without area takes the other's plane; the diagonal's centres go to (0, 1, 2).
    const int64_t s1 = int64_t{v1.shade} - v0.shade, s2 = int64_t{v2.shade} - v0.shade;
    const int64_t s3 = int64_t{v3.shade} - v0.shade;
    // (area1 and area2 are not both 0: the checks above.)
    if (area1 != 0 && !plane(x1, y1, x2, y2, area1, v0.shade, s1, s2, kMaxShadeStep, p.s[0], p.s_x[0], p.s_y[0]))
      return false;
    if (area2 != 0 && !plane(x2, y2, x3, y3, area2, v0.shade, s2, s3, kMaxShadeStep, p.s[1], p.s_x[1], p.s_y[1]))
      return false;
    if (area1 == 0) p.s[0] = p.s[1], p.s_x[0] = p.s_x[1], p.s_y[0] = p.s_y[1];
    if (area2 == 0) p.s[1] = p.s[0], p.s_x[1] = p.s_x[0], p.s_y[1] = p.s_y[0];
    if (count == 4) {  // edge 2 -> 0
      p.d = static_cast<int32_t>(x2 * oy - y2 * ox);
      p.d_x = static_cast<int32_t>(-y2 * one);
      p.d_y = static_cast<int32_t>(x2 * one);
    } else {
      p.d = p.d_x = p.d_y = 0;
    }
  }
  if (depth_test) {
    // Keys within [0, 2^29]: numerators below 2^30 2^15 2^8; steps below 2^31 / (2
    // (kBoxPixels + 16)) keep every key a lane reaches within int32 (by the reach test).
    const bool second = area2 < area1;  // the larger (more negative) area
    const int64_t k0 = v0.depth;
    bool ok = second ? plane(x2, y2, x3, y3, area2, k0, v2.depth - k0, v3.depth - k0, kMaxKeyStep, p.z, p.z_x, p.z_y)
                     : plane(x1, y1, x2, y2, area1, k0, v1.depth - k0, v2.depth - k0, kMaxKeyStep, p.z, p.z_x, p.z_y);
    if (!ok) return false;
    const int64_t z = p.z;  // (p.z_low, p.z_high: the caller's)
    if (z < -(int64_t{1} << 30) || z > (int64_t{1} << 30)) return false;
  }
  return true;
}

// Tiny polygons, whose bounding box holds at most kTinyCentres pixel centres (the heavy
// meshes' usual one to four pixels): there the planes' set-up would cost more than the
// pixels. The box path's edge functions at every centre of the box at once, the box's
// centres laid out row after row in kTinyCentres lanes (a group of lanes at a time), which gives the
// centres inside as a bit mask; then each drawn pixel's shade and depth from its barycentric
// weights, which are those edge functions: value = v0 + ((v1 - v0) E_20 + (v2 - v0) E_01) /
// -area1 in the fan triangle (0, 1, 2), and (v2 - v0) E_30 - (v3 - v0) E_20 over -area2 in
// (0, 2, 3); the diagonal's centres (E_20 = 0) go to (0, 1, 2), as on the box path. The
// weights are exact, so the value is the plane's at the centre truncated once. Ranges as the
// box path's (every lane's centre lies within kTinyCentres pixels of the box): |E| < 2^30,
// shades and keys within 2^30, numerators below 2^62. Coverage is exact integer arithmetic,
// so every copy draws the same.
constexpr int kTinyCentres = 16;

// Lane k of a box `columns` wide holds the centre at column k % columns, row k / columns,
// offset row kFrameWidth + column from the box's first pixel.
struct TinyLanes {
  int32_t column[kTinyCentres + 1][kTinyCentres];
  int32_t row[kTinyCentres + 1][kTinyCentres];
  int32_t offset[kTinyCentres + 1][kTinyCentres];
};
constexpr TinyLanes make_tiny_lanes() {
  TinyLanes t{};
  for (int w = 1; w <= kTinyCentres; ++w) {
    for (int k = 0; k < kTinyCentres; ++k) {
      t.column[w][k] = k % w, t.row[w][k] = k / w;
      t.offset[w][k] = k / w * kFrameWidth + k % w;
    }
  }
  return t;
}
constexpr TinyLanes kTinyLanes = make_tiny_lanes();

// Which path a triangle or quad takes under the box paths (FillStyle::box_paths, no
// dithering; fill_convex): Empty when its box holds no pixel centre; Walker when its
// corners span kBoxPixels or more either way, when it is not convex and clockwise
// (fan_corners), or when its planes are too steep (set_up_box); else Tiny where its box holds
// at most kTinyCentres centres, Box otherwise. Fills `choice` for the path taken (the box
// and the fan's corners for Tiny, with p.z_low and p.z_high; all of p for Box), and marks the
// box in the depth buffer for either (unless the style says the caller did).
enum class BoxPath { Empty, Walker, Tiny, Box };
struct BoxChoice {
  CentreBox box;
  FanCorners c;
  BoxPlanes p;
};
template <bool kDepthTest>
[[gnu::always_inline]] inline BoxPath choose_box_path(const ScreenVertex* v, int count, const FillStyle& style,
                                                      DepthBuffer* depth, BoxChoice& choice) {
  const int sub = style.subpixel_bits;
  assert(count == 3 || count == 4);
  if (count != 3 && count != 4) __builtin_unreachable();  // (corners_box's tree alone)
  Corner low, high;
  corners_box(v, static_cast<size_t>(count), low, high);
  const CentreBox box = centre_box(low, high, sub);
  if (box.row_begin >= box.row_end || box.column_begin >= box.column_end) return BoxPath::Empty;
  // (Unsigned: the shade lanes, unused here, may hold any int32.)
  const CornerU extent = reinterpret_cast<const CornerU&>(high) - reinterpret_cast<const CornerU&>(low);
  if (extent[0] >= uint32_t{kBoxPixels} << sub || extent[1] >= uint32_t{kBoxPixels} << sub) return BoxPath::Walker;
  if (!fan_corners(v, count, choice.c)) return BoxPath::Walker;
  choice.box = box;
  BoxPlanes& p = choice.p;
  p.z_low = low[3], p.z_high = high[3];
  const bool tiny = (box.column_end - box.column_begin) * (box.row_end - box.row_begin) <= kTinyCentres;
  if (!tiny) {
    p.column_begin = box.column_begin, p.column_end = box.column_end;
    p.row_begin = box.row_begin, p.row_end = box.row_end;
    if (!set_up_box(v, count, choice.c, style, kDepthTest, p)) return BoxPath::Walker;
  }
  if (kDepthTest && !style.depth_marked) depth->mark(box.column_begin, box.column_end, box.row_begin, box.row_end);
  return tiny ? BoxPath::Tiny : BoxPath::Box;
}

}  // namespace
}  // namespace mode13::raster
