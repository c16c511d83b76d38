// live_palette.cpp — the demo's live palette: reload on change, ramp edits, write back.
#include "mode13/live_palette.hpp"

#include <algorithm>
#include <cmath>

#include "mode13/files.hpp"
#include "mode13/frame.hpp"

namespace mode13 {
namespace {

constexpr double kMinGamma = 0.1, kMaxGamma = 10;

uint8_t& channel_of(Rgb& c, int channel) { return channel == 0 ? c.r : channel == 1 ? c.g : c.b; }

// The sRGB colour with `fraction` of `base`'s light (a `base` ramp's dark end).
Rgb dark_of_base(Rgb base, double fraction) {
  auto f = [&](uint8_t v) {
    const double s = linear_to_srgb(fraction * srgb_to_linear(v / 255.0));
    return static_cast<uint8_t>(std::lround(std::clamp(255.0 * s, 0.0, 255.0)));
  };
  return Rgb{f(base.r), f(base.g), f(base.b)};
}

struct FileState {
  std::filesystem::file_time_type time{};
  uintmax_t size = 0;
};

FileState state_of(const std::string& path) {
  std::error_code e;
  FileState s;
  s.time = std::filesystem::last_write_time(path, e);
  s.size = std::filesystem::file_size(path, e);
  if (e) s.size = 0;
  return s;
}

}  // namespace

LivePalette::LivePalette(std::string path) : path_(std::move(path)) {
  if (path_.empty()) {
    spec_ = default_ramp_spec();
    palette_ = build_palette(spec_);
    return;
  }
  const FileState s = state_of(path_);
  text_ = read_file(path_);
  time_ = s.time;
  size_ = s.size;
  is_spec_ = is_ramp_spec(text_, path_);
  if (is_spec_) {
    spec_ = parse_ramp_spec(text_, path_);
    palette_ = build_palette(spec_);
  } else {
    palette_ = parse_palette(text_, path_);
    spec_ = spec_from_palette(palette_);
  }
}

std::optional<LivePalette::Change> LivePalette::poll() {
  if (path_.empty()) return std::nullopt;
  const FileState s = state_of(path_);
  if (s.time == time_ && s.size == size_) return std::nullopt;
  time_ = s.time;
  size_ = s.size;
  std::string text;
  try {
    text = read_file(path_);
  } catch (const LoadError& e) {
    return Change{true, std::string(e.what()) + " (keeping the old palette)"};
  }
  if (text == text_) return std::nullopt;
  text_ = text;
  try {
    const bool spec = is_ramp_spec(text, path_);
    RampSpec new_spec = spec ? parse_ramp_spec(text, path_) : RampSpec{};
    const Palette new_palette = spec ? build_palette(new_spec) : parse_palette(text, path_);
    if (!spec) new_spec = spec_from_palette(new_palette);
    // Everything loaded: only now does anything change.
    spec_ = std::move(new_spec);
    palette_ = new_palette;
    is_spec_ = spec;
  } catch (const LoadError& e) {
    return Change{true, std::string(e.what()) + " (keeping the old palette)"};
  }
  return Change{false, "palette reloaded from " + path_};
}

RampDef& LivePalette::editable(int ramp, bool at_dark_end) {
  RampDef& r = spec_.ramps.at(static_cast<size_t>(ramp));
  if (r.form == RampForm::Shades) {
    r.form = RampForm::Ends;
    r.dark = r.shades[0];
    r.lit = r.shades[kMaxShade];
    RampOptions kept;  // a `shades` ramp has no curve options, only dac6
    kept.dac6 = r.options.dac6;
    r.options = kept;
  } else if (r.form == RampForm::Base && at_dark_end) {
    r.form = RampForm::Ends;
    r.dark = dark_of_base(r.lit, r.floor);
  }
  return r;
}

Rgb LivePalette::end_colour(int ramp, RampEnd end) const {
  const RampDef& r = spec_.ramps.at(static_cast<size_t>(ramp));
  switch (r.form) {
    case RampForm::Shades: return r.shades[end == RampEnd::Dark ? 0 : kMaxShade];
    case RampForm::Base: return end == RampEnd::Dark ? dark_of_base(r.lit, r.floor) : r.lit;
    case RampForm::Ends: break;
  }
  return end == RampEnd::Dark ? r.dark : r.lit;
}

double LivePalette::gamma(int ramp) const {
  const RampDef& r = spec_.ramps.at(static_cast<size_t>(ramp));
  return r.options.gamma.value_or(spec_.global.gamma.value_or(1.0));
}

void LivePalette::nudge(int ramp, RampEnd end, int channel, int delta) {
  RampDef& r = editable(ramp, end == RampEnd::Dark);
  uint8_t& v = channel_of(end == RampEnd::Dark ? r.dark : r.lit, channel);
  v = static_cast<uint8_t>(std::clamp(v + delta, 0, 255));
  rebuild();
}

void LivePalette::nudge_gamma(int ramp, double factor) {
  const double g = std::clamp(std::round(gamma(ramp) * factor * 100) / 100, kMinGamma, kMaxGamma);
  editable(ramp, false).options.gamma = g;
  rebuild();
}

void LivePalette::rebuild() { palette_ = build_palette(spec_); }

std::string LivePalette::write_spec() {
  const std::string target = is_spec_ ? path_ : spec_path_for(path_);
  const std::string text = format_ramp_spec(spec_);
  write_file_atomically(target, text);
  path_ = target;
  is_spec_ = true;
  text_ = text;
  const FileState s = state_of(path_);
  time_ = s.time;
  size_ = s.size;
  return target;
}

std::string spec_path_for(const std::string& path) {
  if (path.ends_with(".toml")) return path;
  std::filesystem::path p = path.empty() ? std::filesystem::path("mode13-palette.toml") : std::filesystem::path(path);
  p.replace_extension(".toml");
  const std::filesystem::path stem = p.parent_path() / p.stem();
  std::error_code error;  // a name that cannot be looked up is taken: the write says why
  for (int i = 1; std::filesystem::exists(p, error) && !error; ++i)
    p = stem.string() + "-" + std::to_string(i) + ".toml";
  return p.string();
}

}  // namespace mode13
