#pragma once
// mode13/ramp_spec.hpp — ramp specs: a palette described as 16 named ramps (TOML), built
// into the 256 colours of palette.hpp. Load time only: floating point is allowed.
//
// CONVENTIONS
//   A spec holds exactly 16 ramps; ramp r fills indices r*16 .. r*16+15, shade 0 darkest.
//   A ramp is one of three forms:
//     ends    dark and lit colours: shade 0 is `dark`, shade 15 is `lit`
//     base    a base colour (shade 15) and a `floor`: shade 0 has floor x base's light,
//             in linear light (0.02 unless given; 0 runs from pure black)
//     shades  all 16 colours listed (what a .gpl/.pal becomes as a spec; taken as is)
//   Colours are sRGB, "#rrggbb" or [r, g, b] with integers 0..255.
//   Between the ends, shade s sits at w = curve(s/15) of the way, where the curve is
//   contrast c (an S-curve w^c / (w^c + (1-w)^c), 1 = none) then gamma g (w^g, 1 = none),
//   in linear light ("linear", gamma-correct: light adds up the way Lambert shading adds
//   it) or in sRGB ("srgb", the naive way). A highlight h tints the top n shades
//   (highlight_shades) towards white, shade 15 by h, in the same space. dac6 rounds
//   each channel to the VGA DAC's 6 bits (0..63) and back to 8 (v6 * 255 / 63, rounded).
//   Options are global (top-level keys) and may be overridden per ramp, except for
//   `shades` ramps, which only dac6 affects.
//   Errors are LoadError "file:line: what (expected what)"; unknown keys are errors.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/palette.hpp"

namespace mode13 {

enum class Interpolation { Linear, Srgb };

// Options as written: unset ones inherit (per ramp: from the global ones; global: the
// defaults of RampOptions::resolved).
struct RampOptions {
  std::optional<Interpolation> interpolation;  // default: linear
  std::optional<double> gamma;                 // > 0, default 1
  std::optional<double> contrast;              // > 0, default 1
  std::optional<double> highlight;             // 0..1, default 0
  std::optional<int> highlight_shades;         // 1..15, default 4
  std::optional<bool> dac6;                    // default false
  friend bool operator==(const RampOptions&, const RampOptions&) = default;
};

enum class RampForm { Ends, Base, Shades };

struct RampDef {
  std::string name;
  RampForm form = RampForm::Ends;
  Rgb dark{}, lit{};                  // Ends; Base uses lit as the base colour
  double floor = 0.02;                // Base
  std::array<Rgb, 16> shades{};       // Shades
  RampOptions options;
  friend bool operator==(const RampDef&, const RampDef&) = default;
};

struct RampSpec {
  RampOptions global;
  std::vector<RampDef> ramps;  // exactly 16 once parsed
  friend bool operator==(const RampSpec&, const RampSpec&) = default;
};

// Parses spec text; `name` is the file name used in messages. LoadError on any fault.
RampSpec parse_ramp_spec(std::string_view text, const std::string& name);
RampSpec load_ramp_spec(const std::string& path);

// The 256 colours and ramp names of a spec (validated as parse_ramp_spec validates).
Palette build_palette(const RampSpec& spec);

// TOML text that parse_ramp_spec reads back as the same spec (comments are not kept).
std::string format_ramp_spec(const RampSpec& spec);

// A spec of `shades` ramps that builds exactly `palette`.
RampSpec spec_from_palette(const Palette& palette);

// A ramp's name: 1 to kMaxRampNameBytes bytes of UTF-8, no control character (so one line).
inline constexpr size_t kMaxRampNameBytes = 32;
bool is_ramp_name(std::string_view name);

// A ramp name made from any text (a .gpl colour's name, a material's): bytes that are not
// UTF-8 read as Latin-1, control characters as spaces, cut to kMaxRampNameBytes at the end of
// a character; `fallback` (itself made so) when nothing is left; while it equals one of
// `taken` but for case, " 2", " 3" … in place of its last characters. is_ramp_name holds.
std::string ramp_name_from(std::string_view text, std::span<const std::string> taken,
                           std::string_view fallback);

// True for a name ending in ".toml", or text that is not a .gpl or JASC-PAL (by its first
// line) and declares a [[ramp]] table.
bool is_ramp_spec(std::string_view text, const std::string& name);

// assets/palettes/default.toml as built in (embedded at build time), and its spec.
std::string_view default_ramp_spec_text();
const RampSpec& default_ramp_spec();

// sRGB transfer functions (IEC 61966-2-1), components 0..1.
double srgb_to_linear(double c);
double linear_to_srgb(double l);

}  // namespace mode13
