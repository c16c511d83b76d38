#pragma once
// src/core/kernels/fill.hpp — the fill's pixel loops, written once over a lane type L
// (lanes.hpp) and compiled by each kernel file at its own width: the walker's span rows, the
// box path's rows back and forth, the tiny path's centres at once. Their set-up is scalar
// and shared with the reference fill (raster/edge.hpp, raster/planes.hpp); what each loop
// draws, pixel for pixel, is raster/reference.cpp's, which the tests hold every copy to.
//
// Internal linkage (an unnamed namespace): see lanes.hpp.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "kernels/lanes.hpp"
#include "mode13/frame.hpp"
#include "mode13/raster.hpp"
#include "raster/edge.hpp"
#include "raster/planes.hpp"

namespace mode13::kernels {
namespace {

using namespace mode13::raster;

// The walker's rows [row, row_end): one span a row between the two chains, L::kCount pixels
// at a time. kShading picks the per-pixel work at compile time; kDither makes Flat take the
// Gouraud path with a constant shade, and both add the pixel's threshold before the shift.
// False when a chain ran out of edges before row_end (a polygon made slightly non-convex by
// rounding), and the rows below were left undrawn.
template <class L, Shading kShading, bool kDepthTest, bool kDither>
[[gnu::always_inline]] inline bool fill_rows(Chain& left, Chain& right, int row, int row_end,
                                             const FillStyle& style, Frame& frame, DepthBuffer* depth,
                                             const DepthPlane& plane) {
  constexpr bool kPerPixelShade = kShading == Shading::Gouraud || kDither;
  const int shade_bits = style.shade_bits;
  const int32_t shade_one = int32_t{1} << shade_bits;
  const int64_t one = int64_t{1} << style.subpixel_bits;
  Thresholds dither{};
  if constexpr (kDither) dither = thresholds(shade_bits);
  constexpr int kLanes = L::kCount;
  using I32 = typename L::I32;
  using U32 = typename L::U32;
  U32 lane;  // 0, 1, ..., kLanes - 1
  for (int k = 0; k < kLanes; ++k) lane[k] = static_cast<uint32_t>(k);
  // The depth key along this row's centre line, and the lanes of a group of the plane's step.
  int64_t z_row = 0;
  if constexpr (kDepthTest) z_row = plane.start_row(row * one + one / 2, one / 2);
  const int64_t z_row_step = plane.gy * one, z_column_step = plane.gx * one;
  const U32 z_lanes = lane * static_cast<uint32_t>(plane.step);
  // The two edges walked in locals, which no pixel store can alias, so they may stay in
  // registers; a chain's seek (a new edge) starts it in the chain, copied from there.
  EdgeWalker l = left.edge, r = right.edge;
  for (; row < row_end; ++row) {
    if (row >= left.end_row) {
      if (!left.seek(row)) return false;
      l = left.edge;
    }
    if (row >= right.end_row) {
      if (!right.seek(row)) return false;
      r = right.edge;
    }
    const int x_begin = std::max<int32_t>(l.column, 0);
    const int x_end = std::min<int32_t>(r.column, kFrameWidth);
    if (x_begin < x_end) {
      // Distance from the left edge to the first pixel centre drawn, Q16 pixels. The
      // stepped x may sit a hair off the exact edge: never prestep backwards.
      const int64_t prestep =
          std::max<int64_t>(0, (int64_t{x_begin} << kXFracBits) + kXOne / 2 - l.x);
      const int64_t width = r.x - l.x;
      uint8_t* pixels = frame.row(row);
      SpanValue shade{style.flat_value, 0}, z{};
      if constexpr (kShading == Shading::Gouraud)
        shade = span_value(l.shade, r.shade, width, prestep);
      if constexpr (kDepthTest)
        z = plane.span_key(plane.key_at(z_row + z_column_step * x_begin), x_end - x_begin);
      int32_t* zrow = nullptr;
      if constexpr (kDepthTest) zrow = depth->row(row);
      const uint8_t flat = static_cast<uint8_t>(style.base + style.flat_shade);
      const int32_t* threshold = dither.t[row & 3];
      // The span in groups of kLanes pixels aligned to x = 0 mod kLanes (the row's 320 pixels are
      // whole groups, so no group leaves the row); lanes outside [x_begin, x_end) write back
      // what they read. Lane k of a group at x holds value + (x + k - x_begin) step, which is
      // what x + k - x_begin single steps reach (uint32 lanes: wrap-around adds).
      const int x0 = x_begin & ~(kLanes - 1);
      const U32 s_group_step = U32{} + kLanes * static_cast<uint32_t>(shade.step);
      const U32 z_group_step = U32{} + kLanes * static_cast<uint32_t>(z.step);
      U32 s_group = static_cast<uint32_t>(shade.start) + (lane - (x_begin - x0)) * static_cast<uint32_t>(shade.step);
      // (lane - (x_begin - x0)) step + start, with the plane's lanes unless span_key shortened it.
      U32 z_group = (z.step == plane.step ? z_lanes : lane * static_cast<uint32_t>(z.step)) +
                 (static_cast<uint32_t>(z.start) - static_cast<uint32_t>(x_begin - x0) * static_cast<uint32_t>(z.step));
      I32 add = I32{} + shade_one / 2;
      if constexpr (kDither)
        for (int k = 0; k < kLanes; ++k) add[k] = threshold[k & 3];
      // Which lanes are pixels of the span: lane - x_begin < width as unsigned numbers, one
      // signed compare after adding 2^31 to both sides (SSE2 compares signed only).
      constexpr uint32_t kBias = 0x80000000u;
      const I32 width_lanes = reinterpret_cast<I32>(U32{} + (static_cast<uint32_t>(x_end - x_begin) + kBias));
      U32 offset = lane - static_cast<uint32_t>(x_begin - x0) + kBias;
      if constexpr (!kDepthTest && !kPerPixelShade) {
        for (int x = x_begin; x < x_end; ++x) pixels[x] = flat;
      } else {
        for (int x = x0; x < x_end; x += kLanes) {
          I32 draw = width_lanes > reinterpret_cast<I32>(offset);  // -1: a pixel of the span
          offset += kLanes;
          if constexpr (kDepthTest) {
            I32 old;
            std::memcpy(&old, zrow + x, sizeof old);
            const I32 d = reinterpret_cast<I32>(z_group);
            draw &= d > old;
            const I32 kept = draw ? d : old;
            std::memcpy(zrow + x, &kept, sizeof kept);
            z_group += z_group_step;
          }
          I32 color = I32{} + flat;
          if constexpr (kPerPixelShade) {
            // Rounded to nearest (threshold 1/2), or dithered; kept to 0..15 either way.
            // (The add in uint32 lanes, which wrap: the lanes beyond the span's ends hold
            // values stepped past them.)
            I32 level = reinterpret_cast<I32>(s_group + reinterpret_cast<U32>(add)) >> shade_bits;
            if constexpr (kDither) {
              level = level < 0 ? 0 : level;
              level = level > kMaxShade ? kMaxShade : level;
            }
            color = level + style.base;
            s_group += s_group_step;
          }
          blend_pixels<L>(pixels + x, draw, color);
        }
      }
    }
    l.step();
    r.step();
    if constexpr (kDepthTest) z_row += z_row_step;
  }
  return true;
}

// The box path's pixels (its set-up: set_up_box, planes.hpp), L::kCount at a time in groups
// from the bounding box's first column (moved left where the groups would leave the row);
// lanes outside the polygon write back what they read. Each pixel's values are functions of
// the pixel alone (sums modulo 2^32), so every lane width draws the same.
template <class L, Shading kShading, bool kDepthTest>
[[gnu::always_inline]] inline void fill_box(const BoxPlanes& p, const FillStyle& style, Frame& frame,
                                              DepthBuffer* depth) {
  constexpr int kLanes = L::kCount;
  using I32 = typename L::I32;
  using U32 = typename L::U32;
  const int groups = (p.column_end - p.column_begin + kLanes - 1) / kLanes;
  const int x_start = std::min(p.column_begin, kFrameWidth - groups * kLanes);
  U32 lane;
  for (int k = 0; k < kLanes; ++k) lane[k] = static_cast<uint32_t>(k + x_start - p.column_begin);
  // A value's lanes at the first group, and its step from one group to the next (into the
  // vector given: see fill_tiny on vectors by value).
  auto at = [&](int32_t v, int32_t step, U32& out) { out = static_cast<uint32_t>(v) + lane * static_cast<uint32_t>(step); };
  auto group = [](int32_t step, U32& out) { out = U32{} + static_cast<uint32_t>(step) * kLanes; };
  U32 e0, e1, e2, e3, g0, g1, g2, g3;
  at(p.e[0], p.e_x[0], e0), at(p.e[1], p.e_x[1], e1), at(p.e[2], p.e_x[2], e2), at(p.e[3], p.e_x[3], e3);
  group(p.e_x[0], g0), group(p.e_x[1], g1), group(p.e_x[2], g2), group(p.e_x[3], g3);
  U32 diag{}, s0{}, s1{}, z{}, g_diag{}, g_s0{}, g_s1{}, g_z{};
  I32 z_low{}, z_high{};
  if constexpr (kShading == Shading::Gouraud) {
    at(p.d, p.d_x, diag), at(p.s[0], p.s_x[0], s0), at(p.s[1], p.s_x[1], s1);
    group(p.d_x, g_diag), group(p.s_x[0], g_s0), group(p.s_x[1], g_s1);
  }
  if constexpr (kDepthTest) {
    at(p.z, p.z_x, z), group(p.z_x, g_z);
    z_low = I32{} + p.z_low, z_high = I32{} + p.z_high;
  }
  const int shade_bits = style.shade_bits;
  if constexpr (kShading == Shading::Gouraud) {  // rounding's half added once, not per pixel
    const uint32_t half = uint32_t{1} << (shade_bits - 1);
    s0 += half;
    s1 += half;
  }
  const I32 flat = I32{} + (style.base + style.flat_shade);
  const I32 base = I32{} + style.base;
  // The steps per row, as lanes.
  U32 r0 = U32{} + static_cast<uint32_t>(p.e_y[0]), r1 = U32{} + static_cast<uint32_t>(p.e_y[1]);
  U32 r2 = U32{} + static_cast<uint32_t>(p.e_y[2]), r3 = U32{} + static_cast<uint32_t>(p.e_y[3]);
  U32 r_diag{}, r_s0{}, r_s1{}, r_z{};
  if constexpr (kShading == Shading::Gouraud) {
    r_diag = U32{} + static_cast<uint32_t>(p.d_y);
    r_s0 = U32{} + static_cast<uint32_t>(p.s_y[0]), r_s1 = U32{} + static_cast<uint32_t>(p.s_y[1]);
  }
  if constexpr (kDepthTest) r_z = U32{} + static_cast<uint32_t>(p.z_y);
  // The rows back and forth (right, then down, then left, ...), the lanes' values carried
  // from group to group and row to row, so that nothing is kept for a row's start; each
  // pixel's values are the same in any order (sums modulo 2^32).
  uint8_t* pixels = frame.row(p.row_begin) + x_start;
  int32_t* zrow = nullptr;
  if constexpr (kDepthTest) zrow = depth->row(p.row_begin) + x_start;
  U32& a0 = e0; U32& a1 = e1; U32& a2 = e2; U32& a3 = e3;
  U32& a_diag = diag; U32& a_s0 = s0; U32& a_s1 = s1; U32& a_z = z;
  // One group of pixels: drawn where inside every edge (and nearer), by the shade of its
  // fan triangle (the diagonal's side).
  auto group_pixels = [&] {
    I32 draw = reinterpret_cast<I32>(a0 | a1 | a2 | a3) >= 0;  // -1: inside every edge
    if constexpr (kDepthTest) {
      I32 key = reinterpret_cast<I32>(a_z);
      key = key < z_low ? z_low : key;
      key = key > z_high ? z_high : key;
      I32 old;
      std::memcpy(&old, zrow, sizeof old);
      draw &= key > old;
      const I32 kept = draw ? key : old;
      std::memcpy(zrow, &kept, sizeof kept);
    }
    I32 color = flat;
    if constexpr (kShading == Shading::Gouraud) {
      const U32 shade = reinterpret_cast<I32>(a_diag) >= 0 ? a_s0 : a_s1;
      I32 level = reinterpret_cast<I32>(shade) >> shade_bits;
      level = level < 0 ? 0 : level;
      level = level > kMaxShade ? kMaxShade : level;
      color = level + base;
    }
    blend_pixels<L>(pixels, draw, color);
  };
  // The running values moved on by one group or row (add) or back by one group (take).
  auto add = [&](const U32& d0, const U32& d1, const U32& d2, const U32& d3, const U32& d_diag,
                 const U32& d_s0, const U32& d_s1, const U32& d_z) {
    a0 += d0, a1 += d1, a2 += d2, a3 += d3;
    if constexpr (kShading == Shading::Gouraud) a_diag += d_diag, a_s0 += d_s0, a_s1 += d_s1;
    if constexpr (kDepthTest) a_z += d_z;
  };
  auto take = [&](const U32& d0, const U32& d1, const U32& d2, const U32& d3, const U32& d_diag,
                  const U32& d_s0, const U32& d_s1, const U32& d_z) {
    a0 -= d0, a1 -= d1, a2 -= d2, a3 -= d3;
    if constexpr (kShading == Shading::Gouraud) a_diag -= d_diag, a_s0 -= d_s0, a_s1 -= d_s1;
    if constexpr (kDepthTest) a_z -= d_z;
  };
  const int last = groups - 1;
  for (int row = p.row_begin;;) {
    for (int g = 0;; ++g) {  // rightwards
      group_pixels();
      if (g == last) break;
      add(g0, g1, g2, g3, g_diag, g_s0, g_s1, g_z);
      pixels += kLanes;
      if constexpr (kDepthTest) zrow += kLanes;
    }
    if (++row == p.row_end) break;
    add(r0, r1, r2, r3, r_diag, r_s0, r_s1, r_z);
    pixels += kFrameWidth;
    if constexpr (kDepthTest) zrow += kFrameWidth;
    for (int g = 0;; ++g) {  // leftwards
      group_pixels();
      if (g == last) break;
      take(g0, g1, g2, g3, g_diag, g_s0, g_s1, g_z);
      pixels -= kLanes;
      if constexpr (kDepthTest) zrow -= kLanes;
    }
    if (++row == p.row_end) break;
    add(r0, r1, r2, r3, r_diag, r_s0, r_s1, r_z);
    pixels += kFrameWidth;
    if constexpr (kDepthTest) zrow += kFrameWidth;
  }
}


template <class L, Shading kShading, bool kDepthTest>
[[gnu::always_inline]] inline void fill_tiny(const ScreenVertex* v, int count, const FanCorners& c,
                                             const FillStyle& style, Frame& frame, DepthBuffer* depth,
                                             int column_begin, int columns, int row_begin, int rows,
                                             int32_t z_low, int32_t z_high) {
  constexpr int kLanes = L::kCount;
  using I32 = typename L::I32;
  using U32 = typename L::U32;
  const int sub = style.subpixel_bits;
  const int32_t one = int32_t{1} << sub;
  // The box's first centre from corner 0; corners 1..3 from corner 0 (a triangle's corner 3
  // is corner 0: its edge 2 -> 3 is 2 -> 0, and 3 -> 0 no edge, inside everywhere).
  const int32_t ox = static_cast<int32_t>((int64_t{column_begin} << sub) + one / 2 - v[0].x);
  const int32_t oy = static_cast<int32_t>((int64_t{row_begin} << sub) + one / 2 - v[0].y);
  const int32_t x1 = static_cast<int32_t>(c.x1), y1 = static_cast<int32_t>(c.y1);
  const int32_t x2 = static_cast<int32_t>(c.x2), y2 = static_cast<int32_t>(c.y2);
  const int32_t x3 = static_cast<int32_t>(c.x3), y3 = static_cast<int32_t>(c.y3);
  // Edge a -> b at centre P (from corner 0) is dY Px - dX Py + (bx ay - ax by), biased by
  // the top-left rule so that inside is >= 0: the bias is 0 on a left or top edge (or no
  // edge: dY = dX = 0), -1 on the others, the sign of dY 2^32 - dX. The constants are 0 on
  // the edges from and to corner 0, minus the fan triangles' areas on the others.
  // (By compares, not as ((dY << 32) - dX) >> 63: GCC reads an int32 spilled by a 4-byte
  // store back with an 8-byte load for that shift, which no store forwards: a stall of some
  // 15 cycles a polygon, a third of a tiny one's time.)
  auto bias = [](int32_t dx, int32_t dy) { return -static_cast<int32_t>((dy < 0) | ((dy == 0) & (dx > 0))); };
  const int32_t dx1 = x2 - x1, dy1 = y2 - y1, dx2 = x3 - x2, dy2 = y3 - y2;
  const int32_t b0 = bias(x1, y1), b3 = bias(-x3, -y3);
  const int32_t k1 = bias(dx1, dy1) - static_cast<int32_t>(c.area1);
  const int32_t k2 = bias(dx2, dy2) - static_cast<int32_t>(c.area2);
  // The centres inside every edge, lane by lane (uint32 lanes: the sums wrap, and each edge's
  // value, exact by the bound above, is read as int32).
  const int32_t* lane_column = kTinyLanes.column[columns];
  const int32_t* lane_row = kTinyLanes.row[columns];
  const int32_t* lane_offset = kTinyLanes.offset[columns];
  const int centres = columns * rows;
  uint32_t outside = 0, second = 0;  // second: the centres whose values come from (0, 2, 3)
  // Which fan triangle a centre's values come from: (0, 2, 3) where E_20 < 0, (0, 1, 2)
  // elsewhere, unless one of them has no area (then the other everywhere); in lanes, all
  // ones for (0, 2, 3).
  const U32 to_second = U32{} - static_cast<uint32_t>(c.area1 == 0);
  const U32 to_first = U32{} - static_cast<uint32_t>(c.area2 != 0);
  // The barycentric weights of each centre's corners b and c in its triangle (0, b, c):
  // E_20 and E_01 in (0, 1, 2), E_30 and -E_20 in (0, 2, 3), unbiased. (Picked in lanes,
  // not a branch a pixel, which half the pixels of a quad would mispredict.)
  int32_t weight_b[kTinyCentres], weight_c[kTinyCentres];
  for (int j = 0; j * kLanes < centres; ++j) {
    U32 col, row;
    std::memcpy(&col, lane_column + j * kLanes, sizeof col);
    std::memcpy(&row, lane_row + j * kLanes, sizeof row);
    const U32 px = (col << sub) + static_cast<uint32_t>(ox), py = (row << sub) + static_cast<uint32_t>(oy);
    // (Vectors go by reference: returned by value they would change the ABI on a target
    // without vector registers, i686, which GCC warns of.)
    auto edge = [&](int32_t dx, int32_t dy, U32& e) { e = px * static_cast<uint32_t>(dy) - py * static_cast<uint32_t>(dx); };
    U32 e01, e12, e23, e30, e20;
    edge(x1, y1, e01), edge(dx1, dy1, e12), edge(dx2, dy2, e23), edge(-x3, -y3, e30), edge(-x2, -y2, e20);
    const U32 any = (e01 + static_cast<uint32_t>(b0)) | (e12 + static_cast<uint32_t>(k1)) |
                    (e23 + static_cast<uint32_t>(k2)) | (e30 + static_cast<uint32_t>(b3));
    const U32 in_second = (reinterpret_cast<U32>(reinterpret_cast<I32>(e20) < 0) | to_second) & to_first;
    const U32 wb = (e30 & in_second) | (e20 & ~in_second), wc = ((U32{} - e20) & in_second) | (e01 & ~in_second);
    std::memcpy(weight_b + j * kLanes, &wb, sizeof wb);
    std::memcpy(weight_c + j * kLanes, &wc, sizeof wc);
    outside |= L::sign_mask(reinterpret_cast<I32>(any)) << (j * kLanes);
    second |= L::sign_mask(reinterpret_cast<I32>(in_second)) << (j * kLanes);
  }
  uint32_t inside = ~outside & ((uint32_t{1} << centres) - 1);
  if (inside == 0) return;

  const ScreenVertex& v3 = v[count == 4 ? 3 : 0];
  // Each fan triangle's area and its corners' values from corner 0's (in locals: a pixel
  // store may alias the corners); the shade's rounding half added to corner 0's.
  struct Triangle {
    int64_t area, dz_b, dz_c, ds_b, ds_c;
  };
  const int64_t z0 = v[0].depth, dz1 = v[1].depth - z0, dz2 = v[2].depth - z0, dz3 = v3.depth - z0;
  const int64_t shade0 = v[0].shade, ds1 = v[1].shade - shade0, ds2 = v[2].shade - shade0, ds3 = v3.shade - shade0;
  const Triangle triangles[2] = {{-c.area1, dz1, dz2, ds1, ds2}, {-c.area2, dz2, dz3, ds2, ds3}};
  const int shade_bits = style.shade_bits, base = style.base;
  const int64_t s0 = shade0 + (int64_t{1} << (shade_bits - 1));
  const uint8_t flat = static_cast<uint8_t>(style.base + style.flat_shade);
  uint8_t* const pixels = frame.row(row_begin) + column_begin;
  int32_t* const keys = kDepthTest ? depth->row(row_begin) + column_begin : nullptr;
  do {
    const int k = __builtin_ctz(inside);
    inside &= inside - 1;
    const int offset = lane_offset[k];
    // The centre's fan triangle (0, b, c) and its weights for b and c.
    const Triangle& t = triangles[(second >> k) & 1];
    const int64_t wb = weight_b[k], wc = weight_c[k];
    if constexpr (kDepthTest) {
      const int64_t z = z0 + (t.dz_b * wb + t.dz_c * wc) / t.area;
      const int32_t key = static_cast<int32_t>(std::clamp<int64_t>(z, z_low, z_high));
      if (key <= keys[offset]) continue;
      keys[offset] = key;
    }
    uint8_t color = flat;
    if constexpr (kShading == Shading::Gouraud) {
      const int64_t shade = s0 + (t.ds_b * wb + t.ds_c * wc) / t.area;
      color = static_cast<uint8_t>(base + std::clamp<int64_t>(shade >> shade_bits, 0, kMaxShade));
    }
    pixels[offset] = color;
  } while (inside != 0);
}

// A triangle or quad by the box or tiny path (choose_box_path, planes.hpp): false, with
// nothing drawn, for a polygon neither takes, which the caller walks (fill.cpp).
template <class L, Shading kShading, bool kDepthTest>
[[gnu::always_inline]] inline bool fill_box_or_tiny(const ScreenVertex* v, int count, const FillStyle& style,
                                                    Frame& frame, DepthBuffer* depth) {
  BoxChoice choice;
  switch (choose_box_path<kDepthTest>(v, count, style, depth, choice)) {
    case BoxPath::Walker: return false;
    case BoxPath::Empty: return true;
    case BoxPath::Tiny:
      fill_tiny<L, kShading, kDepthTest>(v, count, choice.c, style, frame, depth, choice.box.column_begin,
                                         choice.box.column_end - choice.box.column_begin, choice.box.row_begin,
                                         choice.box.row_end - choice.box.row_begin, choice.p.z_low, choice.p.z_high);
      return true;
    case BoxPath::Box:
      fill_box<L, kShading, kDepthTest>(choice.p, style, frame, depth);
      return true;
  }
  return true;
}

// The edge walker over rows [row_begin, row_end) of a polygon from its top corner to its
// bottom one: the chains down either side, the depth plane, the rows. False when a chain ran
// out of edges first (fill_rows).
template <class L, Shading kShading, bool kDepthTest, bool kDither>
[[gnu::always_inline]] inline bool walk(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                                        DepthBuffer* depth, int top, int bottom, int row_begin, int row_end) {
  const int sub = style.subpixel_bits;
  // Clockwise in a y-down frame: from the top corner, the corner list runs down the left.
  Chain left{v, count, +1, top, bottom, sub};
  Chain right{v, count, -1, top, bottom, sub};
  if (!left.seek(row_begin) || !right.seek(row_begin)) return false;
  const DepthPlane plane = kDepthTest ? DepthPlane(v, count, sub) : DepthPlane();
  return fill_rows<L, kShading, kDepthTest, kDither>(left, right, row_begin, row_end, style, frame, depth, plane);
}

}  // namespace
}  // namespace mode13::kernels
