// The convex polygon filler: two edge chains walked down from the top corner, one span per
// pixel row between them. Coverage is exact (rational edge stepping); shade is stepped in
// fixed point along the edges and across each span; depth, which is affine across a planar
// polygon (frame.hpp), comes from the polygon's plane.
#include "mode13/raster.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cassert>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "mode13/fixed.hpp"
#include "mode13/quality.hpp"

namespace mode13 {
namespace {

// The span loop's lanes (GCC and Clang vector extensions): four, on SSE2 or in plain code,
// or eight in the copy compiled for AVX2, which fill_convex picks at run time. The plain
// copy (no intrinsics) is what runs without SSE2 (i686, AArch64); set_span_plain forces it
// on x86-64 too, so that one machine can hold all three copies equal (tools/cross).
template <int kLanes>
struct LaneTypes {
  typedef int32_t I32 __attribute__((vector_size(4 * kLanes)));
  typedef uint32_t U32 __attribute__((vector_size(4 * kLanes)));
  typedef uint8_t U8 __attribute__((vector_size(kLanes)));
};
template <int kLanes>
using I32v = typename LaneTypes<kLanes>::I32;
template <int kLanes>
using U32v = typename LaneTypes<kLanes>::U32;

// kLanes pixels of a row widened to lanes, and lanes narrowed back to pixels, each kept to
// 0..255 (lanes hold 0..255 for any valid input; keeping to it makes every copy agree
// whatever they hold). The vectors go by reference: a 32-byte vector passed by value to or
// from code compiled without AVX would change the calling convention (Clang refuses it).
template <int kLanes>
[[gnu::always_inline]] inline void load_pixels_plain(const uint8_t* p, I32v<kLanes>& out) {
  typename LaneTypes<kLanes>::U8 bytes;
  std::memcpy(&bytes, p, sizeof bytes);
  out = __builtin_convertvector(bytes, I32v<kLanes>);
}
template <int kLanes>
[[gnu::always_inline]] inline void store_pixels_plain(uint8_t* p, const I32v<kLanes>& v) {
  I32v<kLanes> kept = v < 0 ? 0 : v;
  kept = kept > 255 ? 255 : kept;
  const auto bytes = __builtin_convertvector(kept, typename LaneTypes<kLanes>::U8);
  std::memcpy(p, &bytes, sizeof bytes);
}
// (load_pixels, store_pixels and negative_lanes are not always_inline: Clang gives that to
// their AVX2 specialisations, then refuses to inline those into the generic templates; the
// copies' flatten inlines them.)
template <int kLanes>
inline void load_pixels(const uint8_t* p, I32v<kLanes>& out) {
  load_pixels_plain<kLanes>(p, out);
}
template <int kLanes>
inline void store_pixels(uint8_t* p, const I32v<kLanes>& v) {
  store_pixels_plain<kLanes>(p, v);
}
#if defined(__SSE2__)
// SSE2 unpacks and packs (signed to 16 bits, then unsigned to 8: 0..255), where a vector
// conversion would go lane by lane.
template <>
[[gnu::always_inline]] inline void load_pixels<4>(const uint8_t* p, I32v<4>& out) {
  int32_t word;
  std::memcpy(&word, p, sizeof word);
  const __m128i zero = _mm_setzero_si128();
  out = reinterpret_cast<I32v<4>>(_mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(word), zero), zero));
}
template <>
[[gnu::always_inline]] inline void store_pixels<4>(uint8_t* p, const I32v<4>& v) {
  const __m128i halves = _mm_packs_epi32(reinterpret_cast<__m128i>(v), reinterpret_cast<__m128i>(v));
  const int32_t word = _mm_cvtsi128_si32(_mm_packus_epi16(halves, halves));
  std::memcpy(p, &word, sizeof word);
}
#endif
#if defined(__x86_64__)
// Eight lanes, for the AVX2 copy: one widening load; the same two packs as SSE2's.
template <>
__attribute__((target("avx2"))) inline void load_pixels<8>(const uint8_t* p, I32v<8>& out) {
  int64_t word;
  std::memcpy(&word, p, sizeof word);
  out = reinterpret_cast<I32v<8>>(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(word)));
}
template <>
__attribute__((target("avx2"))) inline void store_pixels<8>(uint8_t* p, const I32v<8>& v) {
  const __m256i w = reinterpret_cast<__m256i>(v);
  const __m128i halves = _mm_packs_epi32(_mm256_castsi256_si128(w), _mm256_extracti128_si256(w, 1));
  const int64_t word = _mm_cvtsi128_si64(_mm_packus_epi16(halves, halves));
  std::memcpy(p, &word, sizeof word);
}
#endif

// kLanes pixels from p on: color where draw is set, what they held elsewhere. kPlain: by the
// plain copy's loads and stores, without intrinsics.
template <int kLanes, bool kPlain>
[[gnu::always_inline]] inline void blend_pixels(uint8_t* p, const I32v<kLanes>& draw, const I32v<kLanes>& color) {
  I32v<kLanes> old;
  if constexpr (kPlain) {
    load_pixels_plain<kLanes>(p, old);
    store_pixels_plain<kLanes>(p, draw ? color : old);
  } else {
    load_pixels<kLanes>(p, old);
    store_pixels<kLanes>(p, draw ? color : old);
  }
}

// f.template operator()<kShading, kDepthTest>() for the style's shading and whether there is
// a depth buffer: every copy of the fill is a template over both.
template <typename F>
[[gnu::always_inline]] inline auto for_style(bool gouraud, bool depth_test, F&& f) {
  if (depth_test)
    return gouraud ? f.template operator()<Shading::Gouraud, true>() : f.template operator()<Shading::Flat, true>();
  return gouraud ? f.template operator()<Shading::Gouraud, false>() : f.template operator()<Shading::Flat, false>();
}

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

// Interpolation across one span: the value at the first drawn pixel centre and the step
// per pixel. Spans narrower than a pixel use the pixel width instead, so the step never
// exceeds the difference of the ends and no value leaves their range.
struct SpanValue {
  int32_t start, step;
};

SpanValue span_value(int64_t left, int64_t right, int64_t width, int64_t prestep) {
  const int64_t step = ((right - left) << kXFracBits) / std::max(width, kXOne);
  return {static_cast<int32_t>(left + step * prestep / kXOne), static_cast<int32_t>(step)};
}

// Dither thresholds (FillStyle): (2 k + 1) / 32 of a shade, with shade_bits of fraction, for
// each Bayer entry k (without dithering the threshold is a half: rounding to nearest).
struct Thresholds {
  int32_t t[4][4];
};

Thresholds thresholds(int shade_bits) {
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

// kShading picks the per-pixel work at compile time; kDither makes Flat take the Gouraud
// path with a constant shade, and both add the pixel's threshold before the shift. kLanes
// pixels go at a time; the loop is inlined into each copy below, compiled for its lanes.
// False when a chain ran out of edges before row_end (a polygon made slightly non-convex
// by rounding), and the rows below were left undrawn. kPlain: the pixels loaded and stored
// without intrinsics (the plain copy).
template <Shading kShading, bool kDepthTest, bool kDither, int kLanes, bool kPlain = false>
[[gnu::always_inline]] inline bool fill_rows(Chain& left, Chain& right, int row, int row_end,
                                             const FillStyle& style, Frame& frame, DepthBuffer* depth,
                                             const DepthPlane& plane) {
  constexpr bool kPerPixelShade = kShading == Shading::Gouraud || kDither;
  const int shade_bits = style.shade_bits;
  const int32_t shade_one = int32_t{1} << shade_bits;
  const int64_t one = int64_t{1} << style.subpixel_bits;
  Thresholds dither{};
  if constexpr (kDither) dither = thresholds(shade_bits);
  using I32 = I32v<kLanes>;
  using U32 = U32v<kLanes>;
  U32 ramp;
  for (int k = 0; k < kLanes; ++k) ramp[k] = static_cast<uint32_t>(k);
  // The depth key along this row's centre line, and the lanes of a group of the plane's step.
  int64_t z_row = 0;
  if constexpr (kDepthTest) z_row = plane.start_row(row * one + one / 2, one / 2);
  const int64_t z_row_step = plane.gy * one, z_column_step = plane.gx * one;
  const U32 z_lanes = ramp * static_cast<uint32_t>(plane.step);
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
      U32 s_group = static_cast<uint32_t>(shade.start) + (ramp - (x_begin - x0)) * static_cast<uint32_t>(shade.step);
      // (lane - (x_begin - x0)) step + start, with the plane's lanes unless span_key shortened it.
      U32 z_group = (z.step == plane.step ? z_lanes : ramp * static_cast<uint32_t>(z.step)) +
                 (static_cast<uint32_t>(z.start) - static_cast<uint32_t>(x_begin - x0) * static_cast<uint32_t>(z.step));
      I32 add = I32{} + shade_one / 2;
      if constexpr (kDither)
        for (int k = 0; k < kLanes; ++k) add[k] = threshold[k & 3];
      // Which lanes are pixels of the span: lane - x_begin < width as unsigned numbers, one
      // signed compare after adding 2^31 to both sides (SSE2 compares signed only).
      constexpr uint32_t kBias = 0x80000000u;
      const I32 width_lanes = reinterpret_cast<I32>(U32{} + (static_cast<uint32_t>(x_end - x_begin) + kBias));
      U32 offset = ramp - static_cast<uint32_t>(x_begin - x0) + kBias;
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
          blend_pixels<kLanes, kPlain>(pixels + x, draw, color);
        }
      }
    }
    l.step();
    r.step();
    if constexpr (kDepthTest) z_row += z_row_step;
  }
  return true;
}

// A small polygon (fill_convex takes this path for a convex triangle or quad whose corners
// span at most kSmallPixels pixels each way, without dithering): coverage by integer edge
// functions over its bounding box of pixel centres, kLanes pixels of a row at a time, and
// shade and depth as planes with constant steps per pixel and per row (no division per
// row). Coverage is the edge-and-span fill's, pixel for pixel: F(P) = dY (Px - ax) - dX
// (Py - ay) of each edge a -> b at the pixel centre P is the same exact number whose sign
// the edge walker finds by its rational column (raster.hpp's fill rule), with a centre on a
// left edge (dY > 0) or a top edge (dY = 0, dX < 0) inside (F >= 0) and on any other
// outside (F > 0, kept as F - 1 >= 0); a repeated corner is no edge (F = 0 everywhere).
// Ranges: every pixel centre a group reaches is within (kSmallPixels + 9) pixels of every
// corner, and every edge within kSmallPixels pixels, so |F| < 2 (73 2^8)^2 < 2^30 at any
// sub-pixel bits up to 8: int32 lanes hold it exactly.
constexpr int kSmallPixels = 64;
static_assert(2 * int64_t{(kSmallPixels + 9) << kMaxSubpixelBits} * (kSmallPixels << kMaxSubpixelBits) < (int64_t{1} << 31));

constexpr int64_t kMaxShadeStep = int64_t{1} << 45;
constexpr int64_t kMaxKeyStep = (int64_t{1} << 29) / (kSmallPixels + 16);

// (No member initialisers: small_polygon sets every member the fill reads, so none is
// written twice.)
struct SmallPolygon {
  int column_begin, column_end, row_begin, row_end;
  // At the bounding box's first pixel centre, and the steps per column and per row (all
  // taken modulo 2^32 in the lanes: every lane copy reaches the same value at a pixel).
  int32_t e[4], e_x[4], e_y[4];  // edges (a triangle's fourth: always inside)
  int32_t d, d_x, d_y;           // the fan's diagonal 2 -> 0: >= 0 in (0, 1, 2) (Gouraud)
  int32_t s[2], s_x[2], s_y[2];  // shade planes of the fan's triangles (Gouraud)
  int32_t z, z_x, z_y, z_low, z_high;  // depth plane and its range (depth test)
};

// The fill of a SmallPolygon (its setup: small_polygon below), kLanes pixels at a time in
// groups from the bounding box's first column (moved left where the groups would leave the
// row); lanes outside the polygon write back what they read. Each pixel's values are
// functions of the pixel alone, so the four- and eight-lane copies draw the same.
template <Shading kShading, bool kDepthTest, int kLanes, bool kPlain = false>
[[gnu::always_inline]] inline void fill_small(const SmallPolygon& p, const FillStyle& style, Frame& frame,
                                              DepthBuffer* depth) {
  using I32 = I32v<kLanes>;
  using U32 = U32v<kLanes>;
  const int groups = (p.column_end - p.column_begin + kLanes - 1) / kLanes;
  const int x_start = std::min(p.column_begin, kFrameWidth - groups * kLanes);
  U32 lane;
  for (int k = 0; k < kLanes; ++k) lane[k] = static_cast<uint32_t>(k + x_start - p.column_begin);
  // (Written out, not through a lambda: a vector returned by value from code compiled
  // without AVX would change the calling convention.)
#define MODE13_AT(v, step) (static_cast<uint32_t>(v) + lane * static_cast<uint32_t>(step))
#define MODE13_GROUP(step) (U32{} + static_cast<uint32_t>(step) * kLanes)
  U32 e0 = MODE13_AT(p.e[0], p.e_x[0]), e1 = MODE13_AT(p.e[1], p.e_x[1]);
  U32 e2 = MODE13_AT(p.e[2], p.e_x[2]), e3 = MODE13_AT(p.e[3], p.e_x[3]);
  const U32 g0 = MODE13_GROUP(p.e_x[0]), g1 = MODE13_GROUP(p.e_x[1]);
  const U32 g2 = MODE13_GROUP(p.e_x[2]), g3 = MODE13_GROUP(p.e_x[3]);
  U32 diag{}, s0{}, s1{}, z{}, g_diag{}, g_s0{}, g_s1{}, g_z{};
  I32 z_low{}, z_high{};
  if constexpr (kShading == Shading::Gouraud) {
    diag = MODE13_AT(p.d, p.d_x), s0 = MODE13_AT(p.s[0], p.s_x[0]), s1 = MODE13_AT(p.s[1], p.s_x[1]);
    g_diag = MODE13_GROUP(p.d_x), g_s0 = MODE13_GROUP(p.s_x[0]), g_s1 = MODE13_GROUP(p.s_x[1]);
  }
  if constexpr (kDepthTest) {
    z = MODE13_AT(p.z, p.z_x), g_z = MODE13_GROUP(p.z_x);
    z_low = I32{} + p.z_low, z_high = I32{} + p.z_high;
  }
#undef MODE13_AT
#undef MODE13_GROUP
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
#define MODE13_GROUP_PIXELS()                                                              \
  do {                                                                                     \
    I32 draw = reinterpret_cast<I32>(a0 | a1 | a2 | a3) >= 0; /* -1: inside every edge */ \
    if constexpr (kDepthTest) {                                                            \
      I32 key = reinterpret_cast<I32>(a_z);                                                \
      key = key < z_low ? z_low : key;                                                     \
      key = key > z_high ? z_high : key;                                                   \
      I32 old;                                                                             \
      std::memcpy(&old, zrow, sizeof old);                                                 \
      draw &= key > old;                                                                   \
      const I32 kept = draw ? key : old;                                                   \
      std::memcpy(zrow, &kept, sizeof kept);                                               \
    }                                                                                      \
    I32 color = flat;                                                                      \
    if constexpr (kShading == Shading::Gouraud) {                                          \
      const U32 shade = reinterpret_cast<I32>(a_diag) >= 0 ? a_s0 : a_s1;                  \
      I32 level = reinterpret_cast<I32>(shade) >> shade_bits;                              \
      level = level < 0 ? 0 : level;                                                       \
      level = level > kMaxShade ? kMaxShade : level;                                       \
      color = level + base;                                                                \
    }                                                                                      \
    blend_pixels<kLanes, kPlain>(pixels, draw, color);                                     \
  } while (false)
#define MODE13_STEP(op, g0_, g1_, g2_, g3_, gd, gs0, gs1, gz) \
  do {                                                         \
    a0 op g0_, a1 op g1_, a2 op g2_, a3 op g3_;                \
    if constexpr (kShading == Shading::Gouraud) {              \
      a_diag op gd, a_s0 op gs0, a_s1 op gs1;                  \
    }                                                          \
    if constexpr (kDepthTest) a_z op gz;                       \
  } while (false)
  const int last = groups - 1;
  for (int row = p.row_begin;;) {
    for (int g = 0;; ++g) {  // rightwards
      MODE13_GROUP_PIXELS();
      if (g == last) break;
      MODE13_STEP(+=, g0, g1, g2, g3, g_diag, g_s0, g_s1, g_z);
      pixels += kLanes;
      if constexpr (kDepthTest) zrow += kLanes;
    }
    if (++row == p.row_end) break;
    MODE13_STEP(+=, r0, r1, r2, r3, r_diag, r_s0, r_s1, r_z);
    pixels += kFrameWidth;
    if constexpr (kDepthTest) zrow += kFrameWidth;
    for (int g = 0;; ++g) {  // leftwards
      MODE13_GROUP_PIXELS();
      if (g == last) break;
      MODE13_STEP(-=, g0, g1, g2, g3, g_diag, g_s0, g_s1, g_z);
      pixels -= kLanes;
      if constexpr (kDepthTest) zrow -= kLanes;
    }
    if (++row == p.row_end) break;
    MODE13_STEP(+=, r0, r1, r2, r3, r_diag, r_s0, r_s1, r_z);
    pixels += kFrameWidth;
    if constexpr (kDepthTest) zrow += kFrameWidth;
  }
#undef MODE13_GROUP_PIXELS
#undef MODE13_STEP
}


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

// The set-up of a SmallPolygon from corners whose extent is below kSmallPixels each way and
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
bool small_polygon(const ScreenVertex* v, int count, const FanCorners& c, const FillStyle& style,
                   bool depth_test, SmallPolygon& p) {
  const int sub = style.subpixel_bits;
  const int64_t one = int64_t{1} << sub, half = one / 2;
  const int64_t px = int64_t{p.column_begin} * one + half, py = int64_t{p.row_begin} * one + half;
  const ScreenVertex &v0 = v[0], &v1 = v[1], &v2 = v[2], &v3 = v[count == 4 ? 3 : 0];
  const int64_t x1 = c.x1, y1 = c.y1, x2 = c.x2, y2 = c.y2, x3 = c.x3, y3 = c.y3;
  const int64_t area1 = c.area1, area2 = c.area2;
  const int64_t ox = px - v0.x, oy = py - v0.y;  // the box's first centre from corner 0
  // Edge a -> b, its corners at (ax, ay), (bx, by) from corner 0. In int32: corners within
  // kSmallPixels of each other and the centre within a pixel of the box (the bound above).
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
    // Shades within +-2^30 and corners within kSmallPixels: numerators below 2^31 2^15 2^8,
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
    // (kSmallPixels + 16)) keep every key a lane reaches within int32 (by the reach test).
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
// pixels. The small path's edge functions at every centre of the box at once, the box's
// centres laid out row after row in kTinyCentres lanes (kLanes at a time), which gives the
// centres inside as a bit mask; then each drawn pixel's shade and depth from its barycentric
// weights, which are those edge functions: value = v0 + ((v1 - v0) E_20 + (v2 - v0) E_01) /
// -area1 in the fan triangle (0, 1, 2), and (v2 - v0) E_30 - (v3 - v0) E_20 over -area2 in
// (0, 2, 3); the diagonal's centres (E_20 = 0) go to (0, 1, 2), as on the small path. The
// weights are exact, so the value is the plane's at the centre truncated once. Ranges as the
// small path's (every lane's centre lies within kTinyCentres pixels of the box): |E| < 2^30,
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

// Bit k set where lane k is negative.
template <int kLanes, bool kPlain>
inline uint32_t negative_lanes(const I32v<kLanes>& v) {
  uint32_t bits = 0;
  for (int k = 0; k < kLanes; ++k) bits |= static_cast<uint32_t>(v[k] < 0) << k;
  return bits;
}
#if defined(__SSE2__)
template <>
[[gnu::always_inline]] inline uint32_t negative_lanes<4, false>(const I32v<4>& v) {
  return static_cast<uint32_t>(_mm_movemask_ps(reinterpret_cast<__m128>(v)));
}
#endif
#if defined(__x86_64__)
template <>
__attribute__((target("avx2"))) inline uint32_t negative_lanes<8, false>(const I32v<8>& v) {
  return static_cast<uint32_t>(_mm256_movemask_ps(reinterpret_cast<__m256>(v)));
}
#endif

template <Shading kShading, bool kDepthTest, int kLanes, bool kPlain = false>
[[gnu::always_inline]] inline void fill_tiny(const ScreenVertex* v, int count, const FanCorners& c,
                                             const FillStyle& style, Frame& frame, DepthBuffer* depth,
                                             int column_begin, int columns, int row_begin, int rows,
                                             int32_t z_low, int32_t z_high) {
  using I32 = I32v<kLanes>;
  using U32 = U32v<kLanes>;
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
  auto bias = [](int32_t dx, int32_t dy) {
    return static_cast<int32_t>(((int64_t{dy} << 32) - dx) >> 63);
  };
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
    // (Written out, not through a lambda: fill_small's reason.)
#define MODE13_EDGE(dx, dy) (px * static_cast<uint32_t>(dy) - py * static_cast<uint32_t>(dx))
    const U32 e01 = MODE13_EDGE(x1, y1), e30 = MODE13_EDGE(-x3, -y3), e20 = MODE13_EDGE(-x2, -y2);
    const U32 any = (e01 + static_cast<uint32_t>(b0)) | (MODE13_EDGE(dx1, dy1) + static_cast<uint32_t>(k1)) |
                    (MODE13_EDGE(dx2, dy2) + static_cast<uint32_t>(k2)) | (e30 + static_cast<uint32_t>(b3));
#undef MODE13_EDGE
    const U32 in_second = (reinterpret_cast<U32>(reinterpret_cast<I32>(e20) < 0) | to_second) & to_first;
    const U32 wb = (e30 & in_second) | (e20 & ~in_second), wc = ((U32{} - e20) & in_second) | (e01 & ~in_second);
    std::memcpy(weight_b + j * kLanes, &wb, sizeof wb);
    std::memcpy(weight_c + j * kLanes, &wc, sizeof wc);
    outside |= negative_lanes<kLanes, kPlain>(reinterpret_cast<I32>(any)) << (j * kLanes);
    second |= negative_lanes<kLanes, kPlain>(reinterpret_cast<I32>(in_second)) << (j * kLanes);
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

// fill_convex by the edge walker: every polygon the small path below does not take.
[[gnu::noinline]] bool fill_walked(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                                  DepthBuffer* depth);

// fill_convex for a triangle or quad (FillStyle::small, no dithering): the bounding box of
// pixel centres, then, when its corners lie within kSmallPixels of each other, the tiny path
// or the small one; fill_walked when it is larger, not convex and clockwise, or its planes
// are too steep (small_polygon). Everything is inlined into each lane copy below, so that a
// polygon costs one call.
template <Shading kShading, bool kDepthTest, int kLanes, bool kPlain>
[[gnu::always_inline]] inline bool fill_small_polygon(const ScreenVertex* v, int count, const FillStyle& style,
                                                      Frame& frame, DepthBuffer* depth) {
  const int sub = style.subpixel_bits;
  // The corners' least and greatest x and y (and shade and key), four lanes a corner (a
  // ScreenVertex is x, y, shade, depth), and from them the box of pixel centres, as
  // fill_convex finds it (a centre on the bottom or rightmost corner is outside), in int32:
  // coordinates are below kMaxScreenCoord.
  using V4 = I32v<4>;
  static_assert(sizeof(ScreenVertex) == sizeof(V4) && offsetof(ScreenVertex, y) == 4);
  V4 c0, c1, c2, c3;
  std::memcpy(&c0, &v[0], sizeof c0);
  std::memcpy(&c1, &v[1], sizeof c1);
  std::memcpy(&c2, &v[2], sizeof c2);
  std::memcpy(&c3, &v[count == 4 ? 3 : 0], sizeof c3);
  const V4 low01 = c0 < c1 ? c0 : c1, low23 = c2 < c3 ? c2 : c3;
  const V4 high01 = c0 > c1 ? c0 : c1, high23 = c2 > c3 ? c2 : c3;
  const V4 low = low01 < low23 ? low01 : low23, high = high01 > high23 ? high01 : high23;
  const int32_t half = int32_t{1} << (sub - 1);
  V4 begin = -((half - low) >> sub), end = -((half - high) >> sub);  // first_centre_at_or_after
  begin = begin < 0 ? 0 : begin;
  end = end > V4{kFrameWidth, kFrameHeight} ? V4{kFrameWidth, kFrameHeight} : end;
  const int column_begin = begin[0], row_begin = begin[1], column_end = end[0], row_end = end[1];
  if (row_begin >= row_end || column_begin >= column_end) return false;  // no centre inside
  // (Unsigned: the shade lanes, unused here, may hold any int32.)
  const U32v<4> extent = reinterpret_cast<const U32v<4>&>(high) - reinterpret_cast<const U32v<4>&>(low);
  if (extent[0] >= uint32_t{kSmallPixels} << sub || extent[1] >= uint32_t{kSmallPixels} << sub)
    return fill_walked(v, count, style, frame, depth);
  FanCorners c;
  if (!fan_corners(v, count, c)) return fill_walked(v, count, style, frame, depth);
  const int columns = column_end - column_begin, rows = row_end - row_begin;
  if (columns * rows <= kTinyCentres) {
    if (kDepthTest && !style.depth_marked) depth->mark(column_begin, column_end, row_begin, row_end);
    fill_tiny<kShading, kDepthTest, kLanes, kPlain>(v, count, c, style, frame, depth, column_begin, columns,
                                                   row_begin, rows, low[3], high[3]);
    return false;
  }
  SmallPolygon p;
  p.column_begin = column_begin, p.column_end = column_end;
  p.row_begin = row_begin, p.row_end = row_end;
  p.z_low = low[3], p.z_high = high[3];
  if (!small_polygon(v, count, c, style, kDepthTest, p)) return fill_walked(v, count, style, frame, depth);
  if (kDepthTest && !style.depth_marked) depth->mark(column_begin, column_end, row_begin, row_end);
  fill_small<kShading, kDepthTest, kLanes, kPlain>(p, style, frame, depth);
  return false;
}

// One function for each copy, shading and depth test (fill_convex picks it), so that each
// holds one pixel loop and its registers.
#define MODE13_SMALL_ARGS const ScreenVertex *v, int count, const FillStyle &style, Frame &frame, DepthBuffer *depth
template <Shading kShading, bool kDepthTest>
[[gnu::flatten]] bool fill_small_polygon_4(MODE13_SMALL_ARGS) {
  return fill_small_polygon<kShading, kDepthTest, 4, false>(v, count, style, frame, depth);
}
#if defined(__SSE2__)
template <Shading kShading, bool kDepthTest>
[[gnu::flatten]] bool fill_small_polygon_plain(MODE13_SMALL_ARGS) {
  return fill_small_polygon<kShading, kDepthTest, 4, true>(v, count, style, frame, depth);
}
#endif
#if defined(__x86_64__)
template <Shading kShading, bool kDepthTest>
[[gnu::flatten]] __attribute__((target("avx2"))) bool fill_small_polygon_8(MODE13_SMALL_ARGS) {
  return fill_small_polygon<kShading, kDepthTest, 8, false>(v, count, style, frame, depth);
}
#endif
#undef MODE13_SMALL_ARGS

// The rows in groups of four lanes, for any x86-64 (SSE2) or other machine, or of eight
// in a copy compiled for AVX2, which fill_convex takes where the processor has it. Both
// compute the same values lane for lane, so the frames are identical.
template <Shading kShading, bool kDepthTest, bool kDither>
bool fill_rows_4(Chain& left, Chain& right, int row, int row_end, const FillStyle& style, Frame& frame,
                 DepthBuffer* depth, const DepthPlane& plane) {
  return fill_rows<kShading, kDepthTest, kDither, 4>(left, right, row, row_end, style, frame, depth, plane);
}
#if defined(__SSE2__)
template <Shading kShading, bool kDepthTest, bool kDither>
bool fill_rows_plain(Chain& left, Chain& right, int row, int row_end, const FillStyle& style, Frame& frame,
                     DepthBuffer* depth, const DepthPlane& plane) {
  return fill_rows<kShading, kDepthTest, kDither, 4, true>(left, right, row, row_end, style, frame, depth, plane);
}
#endif
#if defined(__x86_64__)
template <Shading kShading, bool kDepthTest, bool kDither>
__attribute__((target("avx2"))) bool fill_rows_8(Chain& left, Chain& right, int row, int row_end,
                                                const FillStyle& style, Frame& frame, DepthBuffer* depth,
                                                const DepthPlane& plane) {
  return fill_rows<kShading, kDepthTest, kDither, 8>(left, right, row, row_end, style, frame, depth, plane);
}
#endif

// Whether the processor runs the AVX2 copy: read once, on first use (libgcc's
// __builtin_cpu_supports also checks that the system saves the AVX registers).
bool processor_has_avx2() {
#if defined(__x86_64__)
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

// The copy set_span_lanes asked for, 0 for the widest (the default). Constant-initialised,
// so no static initialiser elsewhere can see it unset; atomic, so that a fill on another
// thread is no data race (each polygon reads it once).
std::atomic<int> chosen_lanes{0};
std::atomic<bool> chosen_plain{false};  // set_span_plain
// What fill_convex runs, from the two above: 1 for the plain copy, else the lanes; 0 until
// first asked or set.
std::atomic<int> chosen_copy{0};

// fill_convex's whole-frame test (raster.hpp), for a polygon whose extent already reaches
// every edge of the frame: the centres of the frame's four corner pixels strictly inside
// every edge (then so is every pixel centre, in their convex hull: each row's span reaches
// from the left edge of the frame to its right, whatever chain edge bounds it), and, with a
// depth test, every corner's key above 0 (interpolated keys stay within the corners' range,
// so each is above the 0 of a pixel nothing has been drawn on). fill_convex adds that the
// chains reached the last row.
bool covers_frame(const ScreenVertex* v, int count, int sub, bool depth_test) {
  if (depth_test)
    for (int i = 0; i < count; ++i)
      if (v[i].depth <= 0) return false;
  const int64_t half = int64_t{1} << (sub - 1);
  const int64_t xs[2] = {half, (int64_t{kFrameWidth} << sub) - half};
  const int64_t ys[2] = {half, (int64_t{kFrameHeight} << sub) - half};
  for (int i = 0; i < count; ++i) {
    const ScreenVertex &a = v[i], &b = v[(i + 1) % count];
    const int64_t ex = int64_t{b.x} - a.x, ey = int64_t{b.y} - a.y;
    if (ex == 0 && ey == 0) continue;  // a repeated corner is no edge
    for (const int64_t px : xs)
      for (const int64_t py : ys)
        if (ex * (py - a.y) - ey * (px - a.x) >= 0) return false;  // outside, or on the edge
  }
  return true;
}

}  // namespace

namespace {

int fill_copy();

// mark_depth_box's loop: the least and greatest of each of a ScreenVertex's four lanes (x,
// y, shade, depth), compiled for AVX2 too, where it is one min and one max a corner.
using Corner4 = I32v<4>;
static_assert(sizeof(ScreenVertex) == sizeof(Corner4));
[[gnu::always_inline]] inline void corner_bounds(const ScreenVertex* v, size_t count, Corner4& low,
                                                 Corner4& high) {
  Corner4 least, most;  // (locals: the outputs could alias the corners)
  std::memcpy(&least, v, sizeof least);
  most = least;
  for (size_t i = 1; i < count; ++i) {
    Corner4 c;
    std::memcpy(&c, v + i, sizeof c);
    least = c < least ? c : least;
    most = c > most ? c : most;
  }
  low = least, high = most;
}
void corner_bounds_plain(const ScreenVertex* v, size_t count, Corner4& low, Corner4& high) {
  corner_bounds(v, count, low, high);
}
#if defined(__x86_64__)
__attribute__((target("avx2"))) void corner_bounds_avx2(const ScreenVertex* v, size_t count,
                                                        Corner4& low, Corner4& high) {
  corner_bounds(v, count, low, high);
}
#endif

}  // namespace

void mark_depth_box(const ScreenVertex* v, size_t count, int subpixel_bits, DepthBuffer& depth) {
  if (count == 0) return;
  Corner4 low, high;
#if defined(__x86_64__)
  if (fill_copy() == 8) corner_bounds_avx2(v, count, low, high);
  else
#endif
    corner_bounds_plain(v, count, low, high);
  // Each polygon's box, [first centre at or after its least corner, ... its greatest) and
  // kept to the frame, lies within this one.
  const int sub = subpixel_bits;
  const int x0 = static_cast<int>(std::max<int64_t>(first_centre_at_or_after(low[0], sub), 0));
  const int x1 = static_cast<int>(std::min<int64_t>(first_centre_at_or_after(high[0], sub), kFrameWidth));
  const int y0 = static_cast<int>(std::max<int64_t>(first_centre_at_or_after(low[1], sub), 0));
  const int y1 = static_cast<int>(std::min<int64_t>(first_centre_at_or_after(high[1], sub), kFrameHeight));
  if (x0 < x1 && y0 < y1) depth.mark(x0, x1, y0, y1);
}

int widest_span_lanes() { return processor_has_avx2() ? 8 : 4; }
int span_lanes() {
  const int chosen = chosen_lanes.load(std::memory_order_relaxed);
  return chosen != 0 ? chosen : widest_span_lanes();
}
void set_span_lanes(int lanes) {
  assert(lanes == 4 || lanes == widest_span_lanes());
  chosen_lanes.store(lanes == 8 && !processor_has_avx2() ? 4 : lanes, std::memory_order_relaxed);
  chosen_copy.store(span_plain() ? 1 : span_lanes(), std::memory_order_relaxed);
}
bool span_plain() { return chosen_plain.load(std::memory_order_relaxed); }
void set_span_plain(bool plain) {
  chosen_plain.store(plain, std::memory_order_relaxed);
  chosen_copy.store(plain ? 1 : span_lanes(), std::memory_order_relaxed);
}

namespace {

// One load a polygon; the first fill before any setter stores the default (unless a setter
// got there first).
int fill_copy() {
  int copy = chosen_copy.load(std::memory_order_relaxed);
  if (copy != 0) return copy;
  chosen_copy.compare_exchange_strong(copy, widest_span_lanes(), std::memory_order_relaxed);
  return chosen_copy.load(std::memory_order_relaxed);
}

}  // namespace

namespace {

// The edge walker over rows [row_begin, row_end) from the top corner to the bottom one:
// false when a chain ran out of edges first (fill_rows).
bool walk(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth,
          int top, int bottom, int row_begin, int row_end) {
  const int sub = style.subpixel_bits;
  // Clockwise in a y-down frame: from the top corner, the corner list runs down the left.
  Chain left{v, count, +1, top, bottom, sub};
  Chain right{v, count, -1, top, bottom, sub};
  if (!left.seek(row_begin) || !right.seek(row_begin)) return false;
  const bool gouraud = style.shading == Shading::Gouraud;

  const DepthPlane plane = depth != nullptr ? DepthPlane(v, count, sub) : DepthPlane();
  const bool plain = span_plain();
  [[maybe_unused]] const bool eight_lanes = !plain && span_lanes() == 8;  // x86-64 only
  auto rows = [&]<Shading kShading, bool kDepthTest>() {
    auto copy = [&]<bool kDither>() {
#if defined(__SSE2__)
      if (plain) return fill_rows_plain<kShading, kDepthTest, kDither>(left, right, row_begin, row_end, style, frame, depth, plane);
#endif
#if defined(__x86_64__)
      if (eight_lanes) return fill_rows_8<kShading, kDepthTest, kDither>(left, right, row_begin, row_end, style, frame, depth, plane);
#endif
      return fill_rows_4<kShading, kDepthTest, kDither>(left, right, row_begin, row_end, style, frame, depth, plane);
    };
    return style.dither ? copy.template operator()<true>() : copy.template operator()<false>();
  };
  return for_style(gouraud, depth != nullptr, rows);
}

// One fan triangle by the walker: true when its rows were filled to the last (or it has
// none).
bool walk_triangle(const ScreenVertex* v, const FillStyle& style, Frame& frame, DepthBuffer* depth) {
  const int sub = style.subpixel_bits;
  int top = 0, bottom = 0;
  for (int i = 1; i < 3; ++i) {
    if (v[i].y < v[top].y) top = i;
    if (v[i].y > v[bottom].y) bottom = i;
  }
  const int row_begin = static_cast<int>(std::max<int64_t>(first_centre_at_or_after(v[top].y, sub), 0));
  const int row_end = static_cast<int>(std::min<int64_t>(first_centre_at_or_after(v[bottom].y, sub), kFrameHeight));
  if (row_begin >= row_end) return true;
  return walk(v, 3, style, frame, depth, top, bottom, row_begin, row_end);
}

// Whether the corners run clockwise (a front face) around a convex outline: no turn the
// other way, none back along an edge, and y turning down and up once each (a star's
// corners turn one way too). Rounding can bend a nearly straight run of corners the wrong
// way; such a polygon is not cut into a fan.
bool convex_front(const ScreenVertex* v, int count) {
  if (signed_area2(v, count) <= 0) return false;
  int y_turns = 0, last_dy = 0;
  for (int k = 0; k < count; ++k) {
    const ScreenVertex &a = v[k], &b = v[(k + 1) % count], &c = v[(k + 2) % count];
    const int64_t ux = int64_t{b.x} - a.x, uy = int64_t{b.y} - a.y;
    const int64_t wx = int64_t{c.x} - b.x, wy = int64_t{c.y} - b.y;
    const int64_t turn = ux * wy - uy * wx;
    if (turn > 0 || (turn == 0 && ux * wx + uy * wy < 0)) return false;
    const int dy = uy > 0 ? 1 : uy < 0 ? -1 : 0;
    if (dy != 0) {
      if (last_dy != 0 && dy != last_dy) ++y_turns;
      last_dy = dy;
    }
  }
  for (int k = 0; k < count; ++k) {  // the turn from the last edge with a y to the first
    const int64_t uy = int64_t{v[(k + 1) % count].y} - v[k].y;
    if (uy != 0) {
      if ((uy > 0 ? 1 : -1) != last_dy) ++y_turns;
      break;
    }
  }
  return y_turns == 2;
}

}  // namespace

bool fill_convex(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                 DepthBuffer* depth) {
  assert(count >= 3 && count <= kMaxFillCorners);
  if (count <= 4 && style.small && !style.dither &&
      (style.shading == Shading::Flat || style.gouraud_rule == GouraudRule::Fan)) {
    const int copy = fill_copy();
    [[maybe_unused]] const bool plain = copy == 1, eight_lanes = copy == 8;  // (x86-64 only)
    return for_style(style.shading == Shading::Gouraud, depth != nullptr, [&]<Shading kShading, bool kDepthTest>() {
#if defined(__SSE2__)
      if (plain) return fill_small_polygon_plain<kShading, kDepthTest>(v, count, style, frame, depth);
#endif
#if defined(__x86_64__)
      if (eight_lanes) return fill_small_polygon_8<kShading, kDepthTest>(v, count, style, frame, depth);
#endif
      return fill_small_polygon_4<kShading, kDepthTest>(v, count, style, frame, depth);
    });
  }
  return fill_walked(v, count, style, frame, depth);
}

namespace {

bool fill_walked(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth) {
  int top = 0, bottom = 0, leftmost = 0, rightmost = 0;
  const int sub = style.subpixel_bits;
  assert(sub >= kMinSubpixelBits && sub <= kMaxSubpixelBits);
  assert(style.shade_bits >= kMinShadeBits && style.shade_bits <= kMaxShadeBits);
  [[maybe_unused]] const int64_t limit = int64_t{kMaxScreenPixels} << sub;
  for (int i = 1; i < count; ++i) {
    assert(v[i].x > -limit && v[i].x < limit);
    assert(v[i].y > -limit && v[i].y < limit);
    if (v[i].y < v[top].y) top = i;
    if (v[i].y > v[bottom].y) bottom = i;
    if (v[i].x < v[leftmost].x) leftmost = i;
    if (v[i].x > v[rightmost].x) rightmost = i;
  }
  const int row_begin =
      static_cast<int>(std::max<int64_t>(first_centre_at_or_after(v[top].y, sub), 0));
  const int row_end = static_cast<int>(
      std::min<int64_t>(first_centre_at_or_after(v[bottom].y, sub), kFrameHeight));
  if (row_begin >= row_end) return false;
  // Nor a column (small polygons often fall between pixel centres): the same rule sideways,
  // a centre on the rightmost corner or edge being outside as on a right edge.
  const int64_t column_begin = std::max<int64_t>(first_centre_at_or_after(v[leftmost].x, sub), 0);
  const int64_t column_end = std::min<int64_t>(first_centre_at_or_after(v[rightmost].x, sub), kFrameWidth);
  if (column_begin >= column_end) return false;
  const bool whole_frame = row_begin == 0 && row_end == kFrameHeight && column_begin == 0 &&
                           column_end == kFrameWidth && covers_frame(v, count, sub, depth != nullptr);
  if (depth != nullptr && !style.depth_marked)
    depth->mark(static_cast<int>(column_begin), static_cast<int>(column_end), row_begin, row_end);

  const bool gouraud = style.shading == Shading::Gouraud;
  const bool fan = gouraud && style.gouraud_rule == GouraudRule::Fan;
  if (fan && count > 3 && convex_front(v, count)) {
    // GL's fan (DESIGN.md): triangle (0, i, i + 1) by the walker, each shaded by its own
    // corners. They share their diagonals, whose top-left rule gives each centre on one to
    // exactly one triangle, so the pixels drawn are the polygon's.
    bool finished = true;
    for (int i = 1; i + 1 < count; ++i) {
      const ScreenVertex triangle[3] = {v[0], v[i], v[i + 1]};
      if (signed_area2(triangle, 3) <= 0) continue;  // three corners on a line: no inside
      finished = walk_triangle(triangle, style, frame, depth) && finished;
    }
    return whole_frame && finished;
  }
  const bool finished = walk(v, count, style, frame, depth, top, bottom, row_begin, row_end);
  return whole_frame && finished;
}

}  // namespace
}  // namespace mode13
