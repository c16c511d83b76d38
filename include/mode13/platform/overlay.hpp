#pragma once
// mode13/platform/overlay.hpp (mode13::platform)
// Text drawn into the index frame itself (the demo's overlay), with the 8x8 font.
//   Units: frame pixels; (x, y) is the top-left corner of the first glyph. Each glyph
//   advances 8 pixels; '\n' starts a new line 9 pixels down at x. A character outside
//   printable ASCII draws as '?'. Pixels outside the frame are skipped.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "mode13/frame.hpp"

namespace mode13::platform {

inline constexpr int kGlyphWidth = 8;
inline constexpr int kTextLineHeight = 9;

// Draws `ink` where the glyphs have pixels and, when shadow >= 0, `shadow` one pixel to the
// right and below each of them first, so the text reads over any picture.
void draw_text(Frame& frame, int x, int y, std::string_view text, uint8_t ink, int shadow = -1);

// The palette as a chart in the frame's own indices, (x, y) its top-left corner: 16 rows
// (ramps) of 16 cells (shades), each kChartCell pixels wide and a text line tall, each
// ramp's name on its left, shade numbers above; ramp `selected` (-1: none) is marked '>',
// the others of `marked` (bit r for ramp r: the ramps the object uses) '*'.
// The chart is kChartWidth x kChartHeight pixels on a `ground` of index 0.
inline constexpr int kChartNameChars = 7;
inline constexpr int kChartCell = 6;
inline constexpr int kChartWidth = (kChartNameChars + 1) * kGlyphWidth + 16 * kChartCell;
inline constexpr int kChartHeight = 17 * kTextLineHeight;
void draw_palette_chart(Frame& frame, int x, int y, const std::array<std::string, 16>& ramp_names,
                        int selected, uint8_t ink, unsigned marked = 0);

}  // namespace mode13::platform
