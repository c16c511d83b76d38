#pragma once
// mode13/live_palette.hpp — a palette that follows its file and can be edited ramp by ramp:
// what `mode13 demo` uses for live reload and its ramp editor, usable without a window.
//
// CONVENTIONS
//   The source is a .gpl, a .pal or a ramp spec (.toml), or the built-in palette (no path).
//   Every source is held as a ramp spec: a .gpl/.pal as `shades` ramps (spec_from_palette),
//   the built-in one as assets/palettes/default.toml.
//   poll() reloads the file when its modification time or size changed and its text is
//   new. A file that does not load whole changes nothing: the old palette stays, and the
//   reason comes back as an error.
//   Edits change one ramp of the spec and rebuild the palette at once. A ramp edited at
//   its dark end, or a `shades` ramp edited at all, becomes an `ends` ramp (dark = shade
//   0, lit = shade 15 as they were). Edits not written are lost when the file reloads.
//   write_spec() writes the spec back to its file. Only a spec can be written: for a
//   .gpl/.pal, or the built-in palette, the first write creates a spec beside it
//   (spec_path_for) and from then on that spec is the file followed.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "mode13/palette.hpp"
#include "mode13/ramp_spec.hpp"

namespace mode13 {

enum class RampEnd { Dark, Lit };

class LivePalette {
 public:
  // Loads `path` (empty: the built-in palette); LoadError as load_palette.
  explicit LivePalette(std::string path = {});

  struct Change {
    bool error = false;
    std::string message;
  };
  // Checks the file; a Change when it was reloaded or failed to load, else nothing.
  std::optional<Change> poll();

  const Palette& palette() const { return palette_; }
  const RampSpec& spec() const { return spec_; }
  const std::string& path() const { return path_; }  // empty: the built-in palette
  bool is_spec() const { return is_spec_; }

  // Moves channel 0..2 (r, g, b) of a ramp's end by `delta` sRGB steps, clamped to 0..255.
  void nudge(int ramp, RampEnd end, int channel, int delta);
  // Multiplies a ramp's gamma by `factor`, kept within 0.1..10 and rounded to 0.01.
  void nudge_gamma(int ramp, double factor);
  // The colour at a ramp's end (its shade 0 or 15 as built, before any highlight or DAC).
  Rgb end_colour(int ramp, RampEnd end) const;
  double gamma(int ramp) const;

  // Writes the spec (atomically; IoError) and returns the path written.
  std::string write_spec();

 private:
  void rebuild();
  RampDef& editable(int ramp, bool at_dark_end);

  std::string path_, text_;
  std::filesystem::file_time_type time_{};
  uintmax_t size_ = 0;
  bool is_spec_ = false;
  RampSpec spec_;
  Palette palette_;
};

// Where a spec for the palette at `path` is written: the path itself for a .toml; else the
// same name with .toml for its extension (mode13-palette.toml in the current folder for the
// built-in palette), numbered "-1", "-2", ... when that file exists already.
std::string spec_path_for(const std::string& path);

}  // namespace mode13
