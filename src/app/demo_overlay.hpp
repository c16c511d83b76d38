#pragma once
// src/app/demo_overlay.hpp — what the demo windows (demo_command.cpp, demo_play.cpp) draw
// over their frame, in the frame's own indices with the 8x8 font (mode13/platform/overlay.hpp):
// the ink and shadow, a message wrapped to the frame's width at its foot, and the ramp
// editor's panel.
#include <cstdint>
#include <string>

#include "mode13/frame.hpp"
#include "mode13/live_palette.hpp"

namespace mode13::app {

inline constexpr uint8_t kInk = palette_index(0, kMaxShade);  // the grey ramp's brightest shade
inline constexpr int kShadow = palette_index(0, 0);

// `text` broken into lines of the frame's width in glyphs, at spaces where it can (a longer
// word, a path, is cut).
std::string wrap_to_frame(const std::string& text);

// `text`, wrapped, on the frame's last lines.
void draw_message(Frame& frame, const std::string& text);

// The ramp editor's panel, right, at row `top`: ramp `ramp`'s name and 16 shades, its ends
// as sRGB (> marks `end`, the one the keys move) and its gamma.
void draw_ramp_editor(Frame& frame, const LivePalette& live, int ramp, RampEnd end, int top);

}  // namespace mode13::app
