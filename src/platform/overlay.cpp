#include "overlay.hpp"

#include "font8x8.hpp"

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

}  // namespace mode13::platform
