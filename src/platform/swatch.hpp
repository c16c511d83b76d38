#pragma once
// Palette pictures, with the overlay's 8x8 font: the swatch PNG of `mode13 palette show`.
//   The swatch is 16 rows (ramps, 0 at the top) of 16 cells (shades, 0 at the left), each
//   kSwatchCell pixels wide and kSwatchRow tall, with "N name" to the left of each row and
//   the shade numbers above; RGB, a dark grey ground.
#include <cstdint>
#include <string>
#include <vector>

#include "mode13/palette.hpp"

namespace mode13::platform {

inline constexpr int kSwatchCell = 20;
inline constexpr int kSwatchRow = 16;

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row 0 at the top
};

RgbImage render_swatch(const Palette& palette);

// render_swatch as a PNG, written atomically (IoError).
void write_swatch_png(const std::string& path, const Palette& palette);

}  // namespace mode13::platform
