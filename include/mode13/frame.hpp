#pragma once
// mode13/frame.hpp — the 320x200 palette-indexed frame and its depth buffer.
//
// CONVENTIONS
//   Frame    320 x 200 bytes, row-major, row 0 at the top; a raw dump is the 64000 bytes
//            in that order. index = ramp * 16 + shade, shade 0 darkest.
//   Depth    one int32 per pixel: kDepthNear * (-z_near / -z) in view space, so larger is
//            nearer, 0 is "nothing drawn", and it is affine across a planar polygon on the
//            screen (it is 1/z, scaled), which makes linear interpolation exact.
#include <algorithm>
#include <array>
#include <cstdint>

namespace mode13 {

inline constexpr int kFrameWidth = 320;
inline constexpr int kFrameHeight = 200;
inline constexpr int kFramePixels = kFrameWidth * kFrameHeight;
inline constexpr int kShadesPerRamp = 16;
inline constexpr int kRamps = 16;
inline constexpr int kMaxShade = kShadesPerRamp - 1;
inline constexpr int32_t kDepthNear = int32_t{1} << 29;

constexpr uint8_t palette_index(int ramp, int shade) {
  return static_cast<uint8_t>(ramp * kShadesPerRamp + shade);
}

struct Frame {
  std::array<uint8_t, kFramePixels> pixels{};

  uint8_t* row(int y) { return pixels.data() + y * kFrameWidth; }
  const uint8_t* row(int y) const { return pixels.data() + y * kFrameWidth; }
  uint8_t at(int x, int y) const { return pixels[y * kFrameWidth + x]; }
  void clear(uint8_t index) { pixels.fill(index); }
};

// The fill marks the rectangle each polygon may write (mark), and clear() zeroes only the
// union of those rectangles: a small object's frame does not pay for clearing 256000 bytes,
// and a polygon marks once, not once per row. The buffer's contents are the same as after a
// full clear. Code that writes `depth` directly marks what it writes, or calls clear_all().
struct DepthBuffer {
  std::array<int32_t, kFramePixels> depth{};
  // Keys may be non-zero only in columns [x_begin, x_end) of rows [y_begin, y_end) (none
  // when the rectangle is empty).
  int x_begin = 0, x_end = 0, y_begin = 0, y_end = 0;

  int32_t* row(int y) { return depth.data() + y * kFrameWidth; }
  void mark(int x0, int x1, int y0, int y1) {
    if (x_end <= x_begin || y_end <= y_begin) {
      x_begin = x0, x_end = x1, y_begin = y0, y_end = y1;
      return;
    }
    x_begin = std::min(x_begin, x0), x_end = std::max(x_end, x1);
    y_begin = std::min(y_begin, y0), y_end = std::max(y_end, y1);
  }
  void clear() {
    if (x_begin < x_end)
      for (int y = y_begin; y < y_end; ++y) std::fill(row(y) + x_begin, row(y) + x_end, 0);
    x_begin = x_end = y_begin = y_end = 0;
  }
  void clear_all() {
    depth.fill(0);
    x_begin = x_end = y_begin = y_end = 0;
  }
};

}  // namespace mode13
