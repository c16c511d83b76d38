#pragma once
// mode13/palette_effects.hpp — effects done by changing only the palette, the frame's indices
// untouched (VGA's DAC tricks): fades, blends, cycling a ramp. Integer arithmetic only, so a
// demo may call them every frame.
//
// CONVENTIONS
//   Weights are in 1/kBlendOne: 0 gives the first palette, kBlendOne the second; each channel
//   is a * (kBlendOne - w) + b * w over kBlendOne, rounded to nearest (halves up). A weight
//   outside 0..kBlendOne, or a ramp outside 0..15, throws std::invalid_argument.
//   Ramp names are the first palette's.
#include "mode13/palette.hpp"

namespace mode13 {

inline constexpr int kBlendOne = 256;

// a blended towards b by weight / kBlendOne.
Palette blend_palettes(const Palette& a, const Palette& b, int weight);

// Every colour blended towards one colour: fade from black (weight kBlendOne down to 0), fade
// to white ({255, 255, 255}, weight 0 up to kBlendOne).
Palette fade_palette(const Palette& palette, Rgb to, int weight);

// Ramp `ramp` with its shades first..15 rotated by `steps` (any integer, negative too): shade
// s shows the colour shade first + ((s - first - steps) mod n) had, n = 16 - first. Cycling
// with first = 1 keeps the darkest shade, the usual base of the ramp, where it is.
Palette cycle_ramp(const Palette& palette, int ramp, int steps, int first = 0);

}  // namespace mode13
