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

// The fill marks the columns of each row it may have written (mark), so that clear()
// zeroes only those: a small object's frame does not pay for clearing 256000 bytes. The
// buffer's contents are the same as after a full clear. Code that writes `depth` directly
// marks what it writes, or calls clear_all().
struct DepthBuffer {
  std::array<int32_t, kFramePixels> depth{};
  // Row y may hold non-zero keys in columns [dirty_begin[y], dirty_end[y]) only (empty when
  // dirty_end <= dirty_begin).
  std::array<int16_t, kFrameHeight> dirty_begin{}, dirty_end{};

  int32_t* row(int y) { return depth.data() + y * kFrameWidth; }
  void mark(int y, int x_begin, int x_end) {
    if (dirty_end[y] <= dirty_begin[y]) {
      dirty_begin[y] = static_cast<int16_t>(x_begin);
      dirty_end[y] = static_cast<int16_t>(x_end);
    } else {
      dirty_begin[y] = static_cast<int16_t>(x_begin < dirty_begin[y] ? x_begin : dirty_begin[y]);
      dirty_end[y] = static_cast<int16_t>(x_end > dirty_end[y] ? x_end : dirty_end[y]);
    }
  }
  void clear() {
    for (int y = 0; y < kFrameHeight; ++y) {
      if (dirty_end[y] > dirty_begin[y])
        std::fill(row(y) + dirty_begin[y], row(y) + dirty_end[y], 0);
      dirty_begin[y] = dirty_end[y] = 0;
    }
  }
  void clear_all() {
    depth.fill(0);
    dirty_begin.fill(0);
    dirty_end.fill(0);
  }
};

}  // namespace mode13
