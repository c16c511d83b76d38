#pragma once
// mode13/aspect.hpp — how a 320x200 frame fills a larger image: the aspect, the letterbox
// and the nearest-neighbour rule shared by the presenter (present.hpp) and the PNG and GIF
// writers (image_io.hpp, platform/gif.hpp). Integers only.
//
// CONVENTIONS
//   Aspect    Display4x3: mode 13h's display, pixels 1.2x taller than wide, the image 4:3.
//             Square: square pixels, the image 16:10 (320x200 at 1:1).
//   Letterbox the image is the largest rectangle of the aspect that fits the target,
//             centred (left and top get the smaller half of any odd margin). Rect is in
//             target pixels, row 0 at the top.
//   Scaling   pixel (x, y) of an image of width x height shows frame pixel
//             (floor((x + 1/2) * 320 / width), floor((y + 1/2) * 200 / height)), which is
//             plain pixel replication at whole multiples.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "mode13/frame.hpp"

namespace mode13 {

enum class Aspect { Display4x3, Square };

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  friend constexpr bool operator==(Rect, Rect) = default;
};

// The largest image of an exact size the writers and the presenter take, a side.
inline constexpr int kMaxImageSide = 16384;

// The image rectangle inside a width x height target (negative sizes count as 0).
constexpr Rect letterbox(int width, int height, Aspect aspect) {
  // The image is k units of (aw x ah) pixels: exactly the aspect, as large as fits.
  const int aw = aspect == Aspect::Display4x3 ? 4 : 16;
  const int ah = aspect == Aspect::Display4x3 ? 3 : 10;
  const int k = std::max(0, std::min(width / aw, height / ah));
  Rect r;
  r.width = k * aw;
  r.height = k * ah;
  r.x = (std::max(width, 0) - r.width) / 2;
  r.y = (std::max(height, 0) - r.height) / 2;
  return r;
}

// The aspect of an image of exactly width x height pixels (4:3 or 16:10, each side
// 1..kMaxImageSide); std::invalid_argument naming `who` and the size otherwise.
inline Aspect image_aspect(int width, int height, const char* who) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    throw std::invalid_argument(std::string(who) + ": an image of " + size +
                                " (each side must be 1.." + std::to_string(kMaxImageSide) + ")");
  const int64_t w = width, h = height;
  if (w * 3 == h * 4) return Aspect::Display4x3;
  if (w * 10 == h * 16) return Aspect::Square;
  throw std::invalid_argument(std::string(who) + ": " + size +
                              " is neither 4:3 (Aspect::Display4x3, e.g. 640x480) nor 16:10 "
                              "(Aspect::Square, e.g. 320x200 or 640x400)");
}

// The frame's indices scaled to width x height by the rule above (image_aspect checks the
// size), top row first.
inline std::vector<uint8_t> scale_frame(const Frame& frame, int width, int height,
                                        const char* who = "scale_frame") {
  image_aspect(width, height, who);
  std::vector<uint8_t> out(static_cast<size_t>(width) * height);
  std::vector<int> column(static_cast<size_t>(width));
  for (int x = 0; x < width; ++x)
    column[x] = static_cast<int>((int64_t{2} * x + 1) * kFrameWidth / (int64_t{2} * width));
  uint8_t* to = out.data();
  for (int y = 0; y < height; ++y) {
    const uint8_t* from =
        frame.row(static_cast<int>((int64_t{2} * y + 1) * kFrameHeight / (int64_t{2} * height)));
    for (int x = 0; x < width; ++x) *to++ = from[column[x]];
  }
  return out;
}

}  // namespace mode13
