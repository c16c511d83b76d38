#pragma once
// Text drawn into the index frame itself (the demo's overlay), with the 8x8 font.
//   Units: frame pixels; (x, y) is the top-left corner of the first glyph. Each glyph
//   advances 8 pixels; '\n' starts a new line 9 pixels down at x. A character outside
//   printable ASCII draws as '?'. Pixels outside the frame are skipped.
#include <cstdint>
#include <string_view>

#include "mode13/frame.hpp"

namespace mode13::platform {

inline constexpr int kGlyphWidth = 8;
inline constexpr int kTextLineHeight = 9;

// Draws `ink` where the glyphs have pixels and, when shadow >= 0, `shadow` one pixel to the
// right and below each of them first, so the text reads over any picture.
void draw_text(Frame& frame, int x, int y, std::string_view text, uint8_t ink, int shadow = -1);

}  // namespace mode13::platform
