#include "swatch.hpp"

#include <cstdio>

#include "font8x8.hpp"
#include "mode13/frame.hpp"
#include "mode13/image_io.hpp"

namespace mode13::platform {
namespace {

constexpr int kMargin = 4;
constexpr int kLabelChars = 12;                         // "15 magenta.." cut to fit
constexpr int kLabelWidth = kLabelChars * kGlyphSize + kMargin;
constexpr int kHeaderHeight = kGlyphSize + 4;
constexpr Rgb kGround{32, 32, 32}, kInk{224, 224, 224};

void put(RgbImage& image, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  uint8_t* p = &image.rgb[(static_cast<size_t>(y) * image.width + x) * 3];
  p[0] = c.r, p[1] = c.g, p[2] = c.b;
}

void text(RgbImage& image, int x, int y, const std::string& s, Rgb ink) {
  for (const char ch : s) {
    int code = static_cast<unsigned char>(ch);
    if (code < kFontFirst || code > kFontLast) code = '?';
    const auto& glyph = kFont8x8[code - kFontFirst];
    for (int row = 0; row < kGlyphSize; ++row)
      for (int col = 0; col < kGlyphSize; ++col)
        if (glyph[row] & (0x80 >> col)) put(image, x + col, y + row, ink);
    x += kGlyphSize;
  }
}

}  // namespace

RgbImage render_swatch(const Palette& palette) {
  RgbImage image;
  image.width = kMargin + kLabelWidth + kShadesPerRamp * kSwatchCell + kMargin;
  image.height = kMargin + kHeaderHeight + kRamps * kSwatchRow + kMargin;
  image.rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) put(image, x, y, kGround);
  const int x0 = kMargin + kLabelWidth, y0 = kMargin + kHeaderHeight;
  for (int s = 0; s < kShadesPerRamp; ++s) {
    const std::string number = std::to_string(s);
    text(image, x0 + s * kSwatchCell + (kSwatchCell - kGlyphSize * static_cast<int>(number.size())) / 2,
         kMargin, number, kInk);
  }
  for (int r = 0; r < kRamps; ++r) {
    char label[64];
    std::snprintf(label, sizeof label, "%2d %s", r, palette.ramp_names[r].c_str());
    std::string cut = label;
    if (cut.size() > kLabelChars) cut.resize(kLabelChars);
    const int y = y0 + r * kSwatchRow;
    text(image, kMargin, y + (kSwatchRow - kGlyphSize) / 2, cut, kInk);
    for (int s = 0; s < kShadesPerRamp; ++s) {
      const Rgb c = palette.colors[palette_index(r, s)];
      for (int dy = 0; dy < kSwatchRow - 1; ++dy)      // a one-pixel seam of ground
        for (int dx = 0; dx < kSwatchCell - 1; ++dx) put(image, x0 + s * kSwatchCell + dx, y + dy, c);
    }
  }
  return image;
}

void write_swatch_png(const std::string& path, const Palette& palette) {
  const RgbImage image = render_swatch(palette);
  write_png_rgb(path, image.rgb.data(), image.width, image.height);
}

}  // namespace mode13::platform
