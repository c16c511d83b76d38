#include "mode13/platform/overlay.hpp"

#include "font8x8.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace mode13::platform {
namespace {

// Positions in 64 bits: text may start anywhere an int reaches and run on past it.
void draw_glyphs(Frame& frame, int64_t x0, int64_t y0, std::string_view text, uint8_t ink) {
  int64_t x = x0, y = y0;
  for (const char ch : text) {
    if (y >= kFrameHeight) return;  // every later line lies lower still
    if (ch == '\n') {
      x = x0;
      y += kTextLineHeight;
      continue;
    }
    int code = static_cast<unsigned char>(ch);
    if (code < kFontFirst || code > kFontLast) code = '?';
    const auto& glyph = kFont8x8[code - kFontFirst];
    for (int row = 0; row < kGlyphSize; ++row) {
      const int64_t py = y + row;
      if (py < 0 || py >= kFrameHeight || glyph[row] == 0) continue;
      uint8_t* line = frame.row(static_cast<int>(py));
      for (int col = 0; col < kGlyphSize; ++col) {
        const int64_t px = x + col;
        if ((glyph[row] & (0x80 >> col)) && px >= 0 && px < kFrameWidth) line[px] = ink;
      }
    }
    x += kGlyphSize;
  }
}

}  // namespace

void draw_text(Frame& frame, int x, int y, std::string_view text, uint8_t ink, int shadow) {
  if (shadow > 255)
    throw std::invalid_argument("draw_text: shadow " + std::to_string(shadow) +
                                " is no palette index (0..255, or negative for none)");
  if (shadow >= 0)
    draw_glyphs(frame, int64_t{x} + 1, int64_t{y} + 1, text, static_cast<uint8_t>(shadow));
  draw_glyphs(frame, x, y, text, ink);
}

void draw_palette_chart(Frame& frame, int x, int y, const std::array<std::string, 16>& ramp_names,
                        int selected, uint8_t ink, unsigned marked) {
  // Wholly off the frame, nothing of it shows (and no sum below can overflow).
  if (x <= -kChartWidth || x >= kFrameWidth || y <= -kChartHeight || y >= kFrameHeight) return;
  auto fill = [&](int x0, int y0, int w, int h, uint8_t index) {
    for (int py = std::max(y0, 0); py < std::min(y0 + h, kFrameHeight); ++py)
      for (int px = std::max(x0, 0); px < std::min(x0 + w, kFrameWidth); ++px) frame.row(py)[px] = index;
  };
  fill(x, y, kChartWidth, kChartHeight, 0);
  const int cells = x + (kChartNameChars + 1) * kGlyphWidth;
  draw_text(frame, cells, y + 1, "0", ink);
  draw_text(frame, cells + 16 * kChartCell - 2 * kGlyphWidth, y + 1, "15", ink);
  for (int r = 0; r < kRamps; ++r) {
    const int row = y + (r + 1) * kTextLineHeight;
    std::string label = (r == selected ? ">" : (marked >> r) & 1 ? "*" : " ") + ramp_names[r];
    if (label.size() > kChartNameChars + 1) label.resize(kChartNameChars + 1);
    draw_text(frame, x, row, label, ink);
    for (int s = 0; s < kShadesPerRamp; ++s)
      fill(cells + s * kChartCell, row, kChartCell - 1, kTextLineHeight - 1, palette_index(r, s));
  }
}

}  // namespace mode13::platform
