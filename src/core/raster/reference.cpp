// The reference fill: what every kernel's pixel loop draws, one pixel at a time, in the
// plainest form (tinyrenderer's rasterize(): a box, a test per centre, a depth test). It
// shares the path choice and the set-up with the kernels (fill.cpp, edge.hpp, planes.hpp),
// and evaluates at each pixel what their lanes step to: every value a function of the pixel
// alone, sums taken modulo 2^32 as the lanes take them. The tests hold every kernel set to
// it (Raster.EveryKernelSetDrawsTheReferenceFill).
#include "raster/reference.hpp"

#include <algorithm>
#include <cstdint>

#include "raster/edge.hpp"
#include "raster/planes.hpp"

namespace mode13::raster {
namespace {

uint32_t u32(int64_t v) { return static_cast<uint32_t>(v); }
int32_t i32(uint32_t v) { return static_cast<int32_t>(v); }
uint8_t pixel(int32_t color) { return static_cast<uint8_t>(std::clamp(color, 0, 255)); }  // as stored

// The walker's rows: the span between the chains, each pixel's shade and key from the span's
// first value and step, (x - x_begin) steps on.
bool reference_walk(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth,
                    int top, int bottom, int row_begin, int row_end) {
  const int sub = style.subpixel_bits, shade_bits = style.shade_bits;
  const int64_t one = int64_t{1} << sub;
  const bool gouraud = style.shading == Shading::Gouraud, per_pixel = gouraud || style.dither;
  Chain left{v, count, +1, top, bottom, sub}, right{v, count, -1, top, bottom, sub};
  if (!left.seek(row_begin) || !right.seek(row_begin)) return false;
  const DepthPlane plane = depth != nullptr ? DepthPlane(v, count, sub) : DepthPlane();
  const Thresholds dither = thresholds(shade_bits);
  for (int row = row_begin; row < row_end; ++row) {
    if ((row >= left.end_row && !left.seek(row)) || (row >= right.end_row && !right.seek(row))) return false;
    const EdgeWalker &l = left.edge, &r = right.edge;
    const int x_begin = std::max<int32_t>(l.column, 0), x_end = std::min<int32_t>(r.column, kFrameWidth);
    if (x_begin < x_end) {
      const int64_t prestep = std::max<int64_t>(0, (int64_t{x_begin} << kXFracBits) + kXOne / 2 - l.x);
      const SpanValue shade = gouraud ? span_value(l.shade, r.shade, r.x - l.x, prestep) : SpanValue{style.flat_value, 0};
      SpanValue key{};
      if (depth != nullptr) {
        const int64_t z_row = plane.start_row(row * one + one / 2, one / 2) + plane.gx * one * x_begin;
        key = plane.span_key(plane.key_at(z_row), x_end - x_begin);
      }
      for (int x = x_begin; x < x_end; ++x) {
        const uint32_t steps = u32(x - x_begin);
        if (depth != nullptr) {
          const int32_t k = i32(u32(key.start) + steps * u32(key.step));
          if (k <= depth->row(row)[x]) continue;
          depth->row(row)[x] = k;
        }
        int32_t color = style.base + style.flat_shade;
        if (per_pixel) {
          const int32_t add = style.dither ? dither.t[row & 3][x & 3] : int32_t{1} << (shade_bits - 1);
          int32_t level = i32(u32(shade.start) + steps * u32(shade.step) + u32(add)) >> shade_bits;
          if (style.dither) level = std::clamp(level, 0, kMaxShade);
          color = level + style.base;
        }
        frame.row(row)[x] = pixel(color);
      }
    }
    left.edge.step();
    right.edge.step();
  }
  return true;
}

// The box path: at each centre of the box, (column, row) steps from its first centre, the
// four edge functions (inside where none is negative), the depth plane kept to the corners'
// range, and the shade plane of the centre's fan triangle (the diagonal's side).
void reference_box(const BoxPlanes& p, const FillStyle& style, Frame& frame, DepthBuffer* depth) {
  const bool gouraud = style.shading == Shading::Gouraud;
  for (int row = p.row_begin; row < p.row_end; ++row) {
    for (int column = p.column_begin; column < p.column_end; ++column) {
      const uint32_t dx = u32(column - p.column_begin), dy = u32(row - p.row_begin);
      auto at = [&](int32_t v, int32_t step_x, int32_t step_y) { return i32(u32(v) + dx * u32(step_x) + dy * u32(step_y)); };
      bool inside = true;
      for (int k = 0; k < 4; ++k) inside = inside && at(p.e[k], p.e_x[k], p.e_y[k]) >= 0;
      if (!inside) continue;
      if (depth != nullptr) {
        const int32_t key = std::clamp(at(p.z, p.z_x, p.z_y), p.z_low, p.z_high);
        if (key <= depth->row(row)[column]) continue;
        depth->row(row)[column] = key;
      }
      int32_t color = style.base + style.flat_shade;
      if (gouraud) {
        const int t = at(p.d, p.d_x, p.d_y) >= 0 ? 0 : 1;
        const uint32_t half = uint32_t{1} << (style.shade_bits - 1);
        const int32_t shade = i32(u32(at(p.s[t], p.s_x[t], p.s_y[t])) + half);
        color = std::clamp(shade >> style.shade_bits, 0, kMaxShade) + style.base;
      }
      frame.row(row)[column] = pixel(color);
    }
  }
}

// The tiny path: at each centre of the box, the edge functions from corner 0 with the
// top-left rule's bias, the centre's fan triangle and its barycentric weights, and the
// shade and key of that triangle's plane, truncated once.
void reference_tiny(const ScreenVertex* v, int count, const FanCorners& c, const FillStyle& style, Frame& frame,
                    DepthBuffer* depth, const CentreBox& box, int32_t z_low, int32_t z_high) {
  const int sub = style.subpixel_bits;
  const ScreenVertex& v3 = v[count == 4 ? 3 : 0];
  auto bias = [](int64_t dx, int64_t dy) { return ((dy << 32) - dx) >> 63; };  // -1: a right or bottom edge
  const int64_t x1 = c.x1, y1 = c.y1, x2 = c.x2, y2 = c.y2, x3 = c.x3, y3 = c.y3;
  for (int row = box.row_begin; row < box.row_end; ++row) {
    for (int column = box.column_begin; column < box.column_end; ++column) {
      const int64_t px = (int64_t{column} << sub) + (int64_t{1} << (sub - 1)) - v[0].x;
      const int64_t py = (int64_t{row} << sub) + (int64_t{1} << (sub - 1)) - v[0].y;
      auto edge = [&](int64_t dx, int64_t dy) { return dy * px - dx * py; };  // from corner 0
      const int64_t e01 = edge(x1, y1), e30 = edge(-x3, -y3), e20 = edge(-x2, -y2);
      const int64_t e12 = edge(x2 - x1, y2 - y1) - c.area1, e23 = edge(x3 - x2, y3 - y2) - c.area2;
      if (e01 + bias(x1, y1) < 0 || e12 + bias(x2 - x1, y2 - y1) < 0 || e23 + bias(x3 - x2, y3 - y2) < 0 ||
          e30 + bias(-x3, -y3) < 0)
        continue;
      const bool second = (e20 < 0 || c.area1 == 0) && c.area2 != 0;  // (0, 2, 3), else (0, 1, 2)
      const int64_t wb = second ? e30 : e20, wc = second ? -e20 : e01, area = second ? -c.area2 : -c.area1;
      const ScreenVertex &b = second ? v[2] : v[1], &cc = second ? v3 : v[2];
      if (depth != nullptr) {
        const int64_t z = v[0].depth + ((int64_t{b.depth} - v[0].depth) * wb + (int64_t{cc.depth} - v[0].depth) * wc) / area;
        const int32_t key = static_cast<int32_t>(std::clamp<int64_t>(z, z_low, z_high));
        if (key <= depth->row(row)[column]) continue;
        depth->row(row)[column] = key;
      }
      int32_t color = style.base + style.flat_shade;
      if (style.shading == Shading::Gouraud) {
        const int64_t s0 = v[0].shade + (int64_t{1} << (style.shade_bits - 1));
        const int64_t shade = s0 + ((int64_t{b.shade} - v[0].shade) * wb + (int64_t{cc.shade} - v[0].shade) * wc) / area;
        color = style.base + static_cast<int32_t>(std::clamp<int64_t>(shade >> style.shade_bits, 0, kMaxShade));
      }
      frame.row(row)[column] = pixel(color);
    }
  }
}

bool reference_box_or_tiny(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                           DepthBuffer* depth, kernels::FillFunction otherwise) {
  BoxChoice choice;
  const BoxPath path = depth != nullptr ? choose_box_path<true>(v, count, style, depth, choice)
                                        : choose_box_path<false>(v, count, style, depth, choice);
  if (path == BoxPath::Tiny) reference_tiny(v, count, choice.c, style, frame, depth, choice.box, choice.p.z_low, choice.p.z_high);
  if (path == BoxPath::Box) reference_box(choice.p, style, frame, depth);
  return path == BoxPath::Walker ? otherwise(v, count, style, frame, depth) : false;
}

kernels::Kernels make_reference() {
  kernels::Kernels k = kernels::kPortable;
  k.name = "reference";
  k.lanes = 1;
  for (auto& by_depth : k.walk)
    for (auto& by_dither : by_depth)
      for (auto& walk : by_dither) walk = reference_walk;
  for (auto& by_depth : k.box)
    for (auto& box : by_depth) box = reference_box_or_tiny;
  return k;
}

}  // namespace

const kernels::Kernels& reference_kernels() {
  static const kernels::Kernels k = make_reference();
  return k;
}

namespace {
bool walk_reference(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth) {
  return fill_walked_with(reference_kernels(), v, count, style, frame, depth);
}
}  // namespace

bool fill_convex_reference(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                           DepthBuffer* depth) {
  return fill_convex_with(reference_kernels(), walk_reference, v, count, style, frame, depth);
}

}  // namespace mode13::raster
