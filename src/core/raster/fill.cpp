// The fill's front: which path takes a polygon, and the whole-frame report. A triangle or
// quad within kBoxPixels each way goes to the box or tiny path, any other polygon (or one
// those paths refuse) to the edge walker, whole or, under the fan rule, as its fan's
// triangles. The pixel loops are the kernels' (kernels/fill.hpp), through kernels(); this
// file holds no vector code.
#include "mode13/raster.hpp"

#include <algorithm>
#include <cassert>
#include <cstdint>

#include "kernels/kernels.hpp"
#include "mode13/fixed.hpp"
#include "mode13/quality.hpp"
#include "raster/edge.hpp"
#include "raster/planes.hpp"
#include "raster/reference.hpp"

namespace mode13 {
namespace {

using raster::first_centre_at_or_after;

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

// The edge walker's rows of a polygon through the kernels k.
bool walk(const kernels::Kernels& k, const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
          DepthBuffer* depth, int top, int bottom, int row_begin, int row_end) {
  const auto rows = k.walk[style.shading == Shading::Gouraud][depth != nullptr][style.dither];
  return rows(v, count, style, frame, depth, top, bottom, row_begin, row_end);
}

// One fan triangle by the walker: true when its rows were filled to the last (or it has
// none).
bool walk_triangle(const kernels::Kernels& k, const ScreenVertex* v, const FillStyle& style, Frame& frame,
                   DepthBuffer* depth) {
  const int sub = style.subpixel_bits;
  int top = 0, bottom = 0;
  for (int i = 1; i < 3; ++i) {
    if (v[i].y < v[top].y) top = i;
    if (v[i].y > v[bottom].y) bottom = i;
  }
  const int row_begin = static_cast<int>(std::max<int64_t>(first_centre_at_or_after(v[top].y, sub), 0));
  const int row_end = static_cast<int>(std::min<int64_t>(first_centre_at_or_after(v[bottom].y, sub), kFrameHeight));
  if (row_begin >= row_end) return true;
  return walk(k, v, 3, style, frame, depth, top, bottom, row_begin, row_end);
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

// fill_convex by the edge walker: every polygon the box and tiny paths do not take.
}  // namespace

namespace raster {

bool fill_walked_with(const kernels::Kernels& k, const ScreenVertex* v, int count, const FillStyle& style,
                      Frame& frame, DepthBuffer* depth) {
  int top = 0, bottom = 0;
  const int sub = style.subpixel_bits;
  assert(sub >= kMinSubpixelBits && sub <= kMaxSubpixelBits);
  assert(style.shade_bits >= kMinShadeBits && style.shade_bits <= kMaxShadeBits);
  [[maybe_unused]] const int64_t limit = int64_t{kMaxScreenPixels} << sub;
  for (int i = 1; i < count; ++i) {
    assert(v[i].x > -limit && v[i].x < limit);
    assert(v[i].y > -limit && v[i].y < limit);
    if (v[i].y < v[top].y) top = i;
    if (v[i].y > v[bottom].y) bottom = i;
  }
  // The box of pixel centres; none inside when it is empty either way (small polygons often
  // fall between pixel centres).
  raster::Corner low, high;
  raster::corners_box(v, static_cast<size_t>(count), low, high);
  const raster::CentreBox box = raster::centre_box(low, high, sub);
  const int row_begin = box.row_begin, row_end = box.row_end;
  const int column_begin = box.column_begin, column_end = box.column_end;
  if (row_begin >= row_end || column_begin >= column_end) return false;
  const bool whole_frame = row_begin == 0 && row_end == kFrameHeight && column_begin == 0 &&
                           column_end == kFrameWidth && covers_frame(v, count, sub, depth != nullptr);
  if (depth != nullptr && !style.depth_marked)
    depth->mark(column_begin, column_end, row_begin, row_end);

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
      finished = walk_triangle(k, triangle, style, frame, depth) && finished;
    }
    return whole_frame && finished;
  }
  const bool finished = walk(k, v, count, style, frame, depth, top, bottom, row_begin, row_end);
  return whole_frame && finished;
}

bool fill_convex_with(const kernels::Kernels& k, kernels::FillFunction walked, const ScreenVertex* v, int count,
                      const FillStyle& style, Frame& frame, DepthBuffer* depth) {
  assert(count >= 3 && count <= kMaxFillCorners);
  if (count <= 4 && style.box_paths && !style.dither &&
      (style.shading == Shading::Flat || style.gouraud_rule == GouraudRule::Fan))
    return k.box[style.shading == Shading::Gouraud][depth != nullptr](v, count, style, frame, depth, walked);
  return walked(v, count, style, frame, depth);
}

}  // namespace raster

namespace {
// The walker's path with the chosen kernels' rows.
[[gnu::noinline]] bool walk_chosen(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                                  DepthBuffer* depth) {
  return raster::fill_walked_with(kernels::kernels(), v, count, style, frame, depth);
}
}  // namespace

bool fill_convex(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                 DepthBuffer* depth) {
  return raster::fill_convex_with(kernels::kernels(), walk_chosen, v, count, style, frame, depth);
}

void mark_depth_box(const ScreenVertex* v, size_t count, int subpixel_bits, DepthBuffer& depth) {
  if (count == 0) return;
  raster::Corner low, high;
  kernels::kernels().corners_box(v, count, reinterpret_cast<int32_t*>(&low), reinterpret_cast<int32_t*>(&high));
  // Each polygon's box, [first centre at or after its least corner, ... its greatest) and
  // kept to the frame, lies within this one.
  const raster::CentreBox box = raster::centre_box(low, high, subpixel_bits);
  if (box.column_begin < box.column_end && box.row_begin < box.row_end)
    depth.mark(box.column_begin, box.column_end, box.row_begin, box.row_end);
}

}  // namespace mode13
