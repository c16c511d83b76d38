#pragma once
// mode13/raster.hpp — filling one convex polygon into the frame (the back end).
//
// CONVENTIONS
//   ScreenVertex.x, .y   sub-pixel screen coordinates, kSubpixelBits fraction bits, y down,
//                        pixel (i, j) centred at (i + 1/2, j + 1/2).
//   ScreenVertex.shade   Gouraud shade with kShadeBits fraction bits, 0..15 (unused flat).
//   ScreenVertex.depth   the depth key of frame.hpp, 0..kDepthNear (unused without a depth test).
//   Winding              a front face runs clockwise in the screen's frame (x right, y
//                        down): the seed's convention. That frame is the mirror image of
//                        the y-up plane, so a person watching the display, who sees the face
//                        from the front, sees its corners run counter-clockwise, as in the
//                        OBJ file; no indices are reversed. signed_area2 > 0 for a front
//                        face.
//   Fill rule            a pixel is drawn when its centre lies inside the polygon; a centre
//                        exactly on an edge is inside on a left or top edge and outside on a
//                        right or bottom edge (top-left rule), so polygons that share an edge
//                        neither leave a gap nor draw a pixel twice. Which pixels are drawn
//                        is decided in exact integer arithmetic; the screen edges clip
//                        exactly (a span or row outside the frame is cut, not moved).
//   Interpolation        shade runs along each edge to the row's pixel centre and then
//                        across the span, prestepped to the first pixel centre, and is
//                        rounded to nearest at each pixel; the depth key (affine on the
//                        screen) comes from the polygon's plane at each span's first pixel
//                        centre. Interpolated values stay within the range of the corners'
//                        values.
#include <cstddef>
#include <cstdint>

#include "mode13/frame.hpp"
#include "mode13/quality.hpp"

namespace mode13 {

inline constexpr int kSubpixelBits = 6;  // chosen from mode13 bench: docs/accuracy.md
inline constexpr int32_t kSubpixelOne = int32_t{1} << kSubpixelBits;
inline constexpr int kShadeBits = 16;
inline constexpr int32_t kShadeOne = int32_t{1} << kShadeBits;

// |x|, |y| below kMaxScreenPixels pixels (kMaxScreenCoord in sub-pixel units) keep every
// product of the fill's edge and span setup inside 64 bits, at any sub-pixel bits up to
// kMaxSubpixelBits (FillStyle). The pipeline's guard-band clip keeps to it.
inline constexpr int32_t kMaxScreenPixels = int32_t{1} << 14;
inline constexpr int32_t kMaxScreenCoord = kMaxScreenPixels << kSubpixelBits;

enum class Shading { Flat, Gouraud };

struct ScreenVertex {
  int32_t x = 0, y = 0;
  int32_t shade = 0;
  int32_t depth = 0;
};

// Twice the signed area, in sub-pixel units squared, sum of x_i y_(i-1) - x_(i-1) y_i:
// > 0 when clockwise in the screen's frame (a front face). The second form takes the
// corners v[index[0]], ..., v[index[count - 1]] (the cull, before anything is copied).
inline int64_t signed_area2(const ScreenVertex* v, int count) {
  int64_t sum = 0;
  for (int i = 0, j = count - 1; i < count; j = i++)
    sum += int64_t{v[i].x} * v[j].y - int64_t{v[j].x} * v[i].y;
  return sum;
}

inline int64_t signed_area2(const ScreenVertex* v, const uint32_t* index, int count) {
  if (count == 4) {  // the same sum, as the cross product of the diagonals: two products
    const ScreenVertex &a = v[index[0]], &b = v[index[1]], &c = v[index[2]], &d = v[index[3]];
    return (int64_t{c.y} - a.y) * (int64_t{d.x} - b.x) - (int64_t{c.x} - a.x) * (int64_t{d.y} - b.y);
  }
  int64_t sum = 0;
  for (int i = 0, j = count - 1; i < count; j = i++)
    sum += int64_t{v[index[i]].x} * v[index[j]].y - int64_t{v[index[j]].x} * v[index[i]].y;
  return sum;
}

// The run-time quality settings of the fill (quality.hpp) ride along with the style; the
// defaults are the engine's own formats.
struct FillStyle {
  Shading shading = Shading::Flat;
  uint8_t base = 0;       // ramp * 16: the index of the ramp's shade 0
  uint8_t flat_shade = 0; // 0..15, for Flat
  int subpixel_bits = kSubpixelBits;  // of ScreenVertex.x, .y: 2..8
  int shade_bits = kShadeBits;        // of ScreenVertex.shade and flat_value: 4..16
  // Ordered 4x4 Bayer dithering (quality.hpp): a pixel takes floor(shade + threshold), the
  // threshold (2 k + 1) / 32 for the Bayer entry k of the pixel; Flat then dithers
  // flat_value (0..15 with shade_bits of fraction) instead of drawing flat_shade.
  bool dither = false;
  int32_t flat_value = 0;
  // Gouraud on more than three corners (quality.hpp). Fan: convex triangles and quads whose
  // corners lie within 64 pixels of each other (no dithering) take the box paths: integer
  // edge functions over their bounding box, shade and depth as planes; a larger polygon is
  // filled as its fan of triangles, each by the edge walker. EdgeAndSpan: every Gouraud
  // polygon by the edge walker, whole. Flat polygons take the box paths under either rule.
  GouraudRule gouraud_rule = GouraudRule::Fan;
  // Off: every polygon takes the edge walker, none the box paths (for the tests that hold
  // the paths' pixels equal). The pixels drawn are the same either way.
  bool box_paths = true;
  // Set when the caller has marked a rectangle of the depth buffer holding every pixel the
  // polygon can cover (DepthBuffer::mark), so that the fill need not mark its own.
  bool depth_marked = false;
};

// Fills a convex front-facing polygon of 3..kMaxFillCorners corners. With depth != nullptr,
// a pixel is drawn only where its depth key is greater than the buffer's, which it then
// takes.
// Returns whether the polygon covers the whole frame: every pixel centre of the frame lies
// strictly inside each of its edges, its rows were filled to the last, and with a depth
// test no corner's key is 0. Then
// every pixel holds a value drawn in this frame after the fill — the polygon's, or, where
// the depth test failed, a nearer one drawn before it (the buffer held 0, "nothing drawn",
// at the frame's start) — so the frame's background was nowhere needed
// (SceneSkips::background).
bool fill_convex(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                 DepthBuffer* depth);

// Marks (DepthBuffer::mark) the rectangle of pixel centres that any polygon with corners
// among v[0..count), of subpixel_bits sub-pixel bits, can cover, as fill_convex would mark
// it polygon by polygon: what FillStyle::depth_marked asks of a caller. Nothing when no
// centre is inside (or count is 0).
void mark_depth_box(const ScreenVertex* v, size_t count, int subpixel_bits, DepthBuffer& depth);

inline constexpr int kMaxFillCorners = 80;

}  // namespace mode13
