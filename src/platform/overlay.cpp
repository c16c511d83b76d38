#include "mode13/platform/overlay.hpp"

#include "font8x8.hpp"

#include <algorithm>

namespace mode13::platform {
namespace {

void draw_glyphs(Frame& frame, int x0, int y0, std::string_view text, uint8_t ink) {
  int x = x0, y = y0;
  for (const char ch : text) {
    if (ch == '\n') {
      x = x0;
      y += kTextLineHeight;
      continue;
    }
    int code = static_cast<unsigned char>(ch);
    if (code < kFontFirst || code > kFontLast) code = '?';
    const auto& glyph = kFont8x8[code - kFontFirst];
    for (int row = 0; row < kGlyphSize; ++row) {
      const int py = y + row;
      if (py < 0 || py >= kFrameHeight || glyph[row] == 0) continue;
      uint8_t* line = frame.row(py);
      for (int col = 0; col < kGlyphSize; ++col) {
        const int px = x + col;
        if ((glyph[row] & (0x80 >> col)) && px >= 0 && px < kFrameWidth) line[px] = ink;
      }
    }
    x += kGlyphSize;
  }
}

}  // namespace

void draw_text(Frame& frame, int x, int y, std::string_view text, uint8_t ink, int shadow) {
  if (shadow >= 0) draw_glyphs(frame, x + 1, y + 1, text, static_cast<uint8_t>(shadow));
  draw_glyphs(frame, x, y, text, ink);
}

void draw_palette_chart(Frame& frame, int x, int y, const std::array<std::string, 16>& ramp_names,
                        int selected, uint8_t ink, unsigned marked) {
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
