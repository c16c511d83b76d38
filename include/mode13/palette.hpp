#pragma once
// mode13/palette.hpp — the 256-colour palette: 16 ramps x 16 shades.
//
// CONVENTIONS
//   index = ramp * 16 + shade, shade 0 darkest (the seed: "use the darkest colour as your
//   base and add the light intensity to it"). Ramp 0 is grey; index 0 (black) is the
//   default background.
//   Files: GIMP palette (.gpl) and JASC-PAL (.pal), told apart by their first line, not by
//   their name; and ramp specs (ramp_spec.hpp), by a name ending in .toml or a [[ramp]]
//   table in the text. Exactly 256 colours; anything else is a LoadError naming file:line.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "mode13/mesh_data.hpp"  // LoadError

namespace mode13 {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend constexpr bool operator==(Rgb, Rgb) = default;
};

struct Palette {
  std::array<Rgb, 256> colors{};
  std::array<std::string, 16> ramp_names{};
  friend bool operator==(const Palette&, const Palette&) = default;
};

// The built-in palette: 16 distinct ramps, each from near-black to its lit colour,
// interpolated in linear light — assets/palettes/default.toml, built in at build time.
Palette default_palette();

Palette parse_palette(std::string_view text, const std::string& name);
Palette load_palette(const std::string& path);

std::string format_gpl(const Palette& palette);
std::string format_jasc(const Palette& palette);
// Writes .gpl or, for a name ending in .pal, JASC-PAL; atomically (IoError on failure).
void write_palette(const Palette& palette, const std::string& path);

}  // namespace mode13
