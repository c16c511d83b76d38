#pragma once
// mode13/frame.hpp — the 320x200 palette-indexed frame and its depth buffer.
//
// CONVENTIONS
//   Frame    320 x 200 bytes, row-major, row 0 at the top; a raw dump is the 64000 bytes
//            in that order. index = ramp * 16 + shade, shade 0 darkest.
//   Depth    one int32 per pixel: kDepthNear * (-z_near / -z) in view space, so larger is
//            nearer, 0 is "nothing drawn", and it is affine across a planar polygon on the
//            screen (it is 1/z, scaled), which makes linear interpolation exact.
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

struct DepthBuffer {
  std::array<int32_t, kFramePixels> depth{};

  int32_t* row(int y) { return depth.data() + y * kFrameWidth; }
  void clear() { depth.fill(0); }
};

}  // namespace mode13
