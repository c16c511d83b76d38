// ramp_spec.cpp — ramp specs (TOML, read with toml++) to palettes, and back to text.
// Load time only: floating point is allowed here.
#include "mode13/ramp_spec.hpp"


#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "mode13/files.hpp"
#include "mode13/frame.hpp"
#include "mode13_generated/default_palette_spec.hpp"  // kDefaultPaletteSpec
#include "shown.hpp"
#include "toml_support.hpp"

namespace mode13 {
namespace {

constexpr int kDac6Max = 63;  // the VGA DAC's 6-bit channel range 0..63

struct Resolved {
  Interpolation interpolation = Interpolation::Linear;
  double gamma = 1, contrast = 1, highlight = 0;
  int highlight_shades = 4;
  bool dac6 = false;
};

Resolved resolve(const RampOptions& global, const RampOptions& own) {
  Resolved r;
  r.interpolation = own.interpolation.value_or(global.interpolation.value_or(r.interpolation));
  r.gamma = own.gamma.value_or(global.gamma.value_or(r.gamma));
  r.contrast = own.contrast.value_or(global.contrast.value_or(r.contrast));
  r.highlight = own.highlight.value_or(global.highlight.value_or(r.highlight));
  r.highlight_shades = own.highlight_shades.value_or(global.highlight_shades.value_or(r.highlight_shades));
  r.dac6 = own.dac6.value_or(global.dac6.value_or(r.dac6));
  return r;
}

// ---- Building ------------------------------------------------------------------------

// Shade position 0..15 along the ramp after the contrast and gamma curves. With neither
// it is the shade itself, exactly, so that the arithmetic below is the one the built-in
// palette always used (default_palette() must stay byte-identical).
double curved_shade(int shade, const Resolved& o) {
  if (o.contrast == 1 && o.gamma == 1) return shade;
  double w = static_cast<double>(shade) / kMaxShade;
  if (o.contrast != 1) {
    const double a = std::pow(w, o.contrast), b = std::pow(1 - w, o.contrast);
    w = a / (a + b);
  }
  if (o.gamma != 1) w = std::pow(w, o.gamma);
  return w * kMaxShade;
}

// Moves v (0..1) towards 1 on the top n = highlight_shades shades: shade 15 by
// `highlight`, shade 15 - i by highlight * (n - i) / n, shades below 16 - n not at all.
double highlighted(double v, int shade, const Resolved& o) {
  const int above = shade - (kMaxShade - o.highlight_shades);  // 1..n on tinted shades
  if (o.highlight <= 0 || above <= 0) return v;
  return v + (1 - v) * o.highlight * above / o.highlight_shades;
}

// An sRGB component 0..1 to a byte, through the 6-bit DAC when asked.
uint8_t to_byte(double srgb, bool dac6) {
  const double c = std::clamp(srgb, 0.0, 1.0);
  if (dac6) {
    const long v6 = std::lround(c * kDac6Max);
    return static_cast<uint8_t>(std::lround(v6 * 255.0 / kDac6Max));
  }
  return static_cast<uint8_t>(std::lround(std::clamp(255.0 * c, 0.0, 255.0)));
}

// One channel of one shade of an `ends` or `base` ramp.
//   linear:  lin = D + (L - D) * p / 15   (D, L decoded; base: D = floor * L, so
//            lin = L * (k + (1 - k) * p / 15), written so to keep the old arithmetic)
//   srgb:    out = d + (l - d) * p / 15   (base: d = encode(floor * L))
// with p the curved shade, then the highlight, then encoding.
uint8_t ramp_channel(const RampDef& ramp, int channel, int shade, const Resolved& o) {
  auto pick = [channel](Rgb c) { return channel == 0 ? c.r : channel == 1 ? c.g : c.b; };
  const double p = curved_shade(shade, o);
  const double lit = pick(ramp.lit) / 255.0;
  const double big_l = srgb_to_linear(lit);
  if (o.interpolation == Interpolation::Linear) {
    double lin;
    if (ramp.form == RampForm::Base) {
      const double k = ramp.floor;
      lin = (k + (1.0 - k) * p / kMaxShade) * big_l;
    } else {
      const double big_d = srgb_to_linear(pick(ramp.dark) / 255.0);
      lin = big_d + (big_l - big_d) * p / kMaxShade;
    }
    return to_byte(linear_to_srgb(highlighted(lin, shade, o)), o.dac6);
  }
  const double dark = ramp.form == RampForm::Base ? linear_to_srgb(ramp.floor * big_l)
                                                  : pick(ramp.dark) / 255.0;
  return to_byte(highlighted(dark + (lit - dark) * p / kMaxShade, shade, o), o.dac6);
}

// ---- Parsing -------------------------------------------------------------------------

using toml_support::count_lines;
using toml_support::fail;
using toml_support::line_of;
using toml_support::type_name;

struct Reader {
  const std::string& file;  // for messages

  [[noreturn]] void bad(const toml::node& node, const std::string& what) const {
    fail(file, line_of(node), what);
  }

  Rgb colour(const toml::node& node, std::string_view key) const { return toml_support::colour(node, file, key); }

  double number(const toml::node& node, std::string_view key, double lo, double hi, bool open_lo) const {
    char range[96];
    std::snprintf(range, sizeof range, " (expected a number %s %g and at most %g)",
                  open_lo ? "above" : "at least", lo, hi);
    if (!node.is_number()) bad(node, std::string(key) + " is " + type_name(node) + range);
    const double v = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                       : node.as_floating_point()->get();
    if (!std::isfinite(v) || v > hi || v < lo || (open_lo && v == lo))
      bad(node, std::string(key) + " " + toml_support::shortest_text(v) + " is out of range" + range);
    return v;
  }

  // Reads `key` into `o` when it is an option; false when it is not an option's name.
  bool option(std::string_view key, const toml::node& node, RampOptions& o) const {
    if (key == "interpolation") {
      const auto* s = node.as_string();
      if (!s || (s->get() != "linear" && s->get() != "srgb"))
        bad(node, "bad interpolation (expected \"linear\" or \"srgb\")");
      o.interpolation = s->get() == "linear" ? Interpolation::Linear : Interpolation::Srgb;
    } else if (key == "gamma") {
      o.gamma = number(node, key, 0, 10, true);
    } else if (key == "contrast") {
      o.contrast = number(node, key, 0, 10, true);
    } else if (key == "highlight") {
      o.highlight = number(node, key, 0, 1, false);
    } else if (key == "highlight_shades") {
      if (!node.is_integer()) bad(node, "highlight_shades is " + type_name(node) + " (expected an integer 1..15)");
      const int64_t n = node.as_integer()->get();
      if (n < 1 || n > kMaxShade)
        bad(node, "highlight_shades " + std::to_string(n) + " is out of range (expected an integer 1..15)");
      o.highlight_shades = static_cast<int>(n);
    } else if (key == "dac6") {
      if (!node.is_boolean()) bad(node, "dac6 is " + type_name(node) + " (expected true or false)");
      o.dac6 = node.as_boolean()->get();
    } else {
      return false;
    }
    return true;
  }

  RampDef ramp(const toml::table& table, int index) const {
    RampDef r;
    const toml::node *name = nullptr, *dark = nullptr, *lit = nullptr, *base = nullptr,
                     *floor = nullptr, *shades = nullptr;
    const toml::node* first_option = nullptr;
    for (auto&& [key, node] : table) {
      const std::string_view k = key.str();
      if (k == "name") name = &node;
      else if (k == "dark") dark = &node;
      else if (k == "lit") lit = &node;
      else if (k == "base") base = &node;
      else if (k == "floor") floor = &node;
      else if (k == "shades") shades = &node;
      else if (option(k, node, r.options)) {
        if (k != "dac6" && !first_option) first_option = &node;  // a curve option
      }
      else
        bad(node, "unknown key '" + std::string(k) + "' in ramp " + std::to_string(index) +
                      " (expected name, dark, lit, base, floor, shades, interpolation, gamma, "
                      "contrast, highlight, highlight_shades or dac6)");
    }
    const int line = line_of(table);
    const std::string forms = " (expected dark and lit, or base [and floor], or shades)";
    if (!name) fail(file, line, "ramp " + std::to_string(index) + " has no name (expected name = \"...\")");
    if (!name->is_string()) bad(*name, "ramp name is " + type_name(*name) + " (expected a string)");
    r.name = name->as_string()->get();
    if (!is_ramp_name(r.name))
      bad(*name, "bad ramp name (expected 1 to 32 bytes on one line, no control characters)");
    const std::string which = "ramp '" + r.name + "'";
    if (shades) {
      if (dark || lit || base || floor) bad(*shades, which + " mixes shades with other colour keys" + forms);
      if (first_option)
        bad(*first_option, which + " lists its shades, so only dac6 applies to it (expected no curve options)");
      const auto* a = shades->as_array();
      if (!a) bad(*shades, which + " shades is " + type_name(*shades) + " (expected an array of 16 colours)");
      if (a->size() != kShadesPerRamp)
        bad(*shades, which + " has " + std::to_string(a->size()) + " shades (expected exactly 16)");
      r.form = RampForm::Shades;
      for (int s = 0; s < kShadesPerRamp; ++s) r.shades[s] = colour(*a->get(s), "shade " + std::to_string(s));
    } else if (base) {
      if (dark || lit) bad(*base, which + " has both base and dark/lit" + forms);
      r.form = RampForm::Base;
      r.lit = colour(*base, "base");
      if (floor) r.floor = number(*floor, "floor", 0, 1, false);
    } else if (dark || lit) {
      if (floor) bad(*floor, which + ": floor goes with base, not with dark and lit" + forms);
      if (!dark || !lit) fail(file, line, which + " has " + (dark ? "dark" : "lit") + " alone" + forms);
      r.form = RampForm::Ends;
      r.dark = colour(*dark, "dark");
      r.lit = colour(*lit, "lit");
    } else {
      fail(file, line, which + " has no colours" + forms);
    }
    return r;
  }
};


std::string hex(Rgb c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
  return s;
}

// A double as TOML text: the shortest that reads back as it, kept a float.
std::string number_text(double v) {
  std::string t = toml_support::shortest_text(v);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

// The length of the UTF-8 character `text` starts with (1..4), or 0 when it does not start
// with one (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF, cut).
size_t utf8_length(std::string_view text) {
  const auto byte = [&](size_t i) { return i < text.size() ? static_cast<unsigned char>(text[i]) : 0u; };
  const unsigned c = byte(0);
  if (c < 0x80) return 1;
  const size_t n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
  if (n == 0 || c > 0xF4) return 0;
  for (size_t i = 1; i < n; ++i)
    if ((byte(i) & 0xC0) != 0x80) return 0;
  const unsigned second = byte(1);
  if ((c == 0xE0 && second < 0xA0) || (c == 0xED && second >= 0xA0) || (c == 0xF0 && second < 0x90) ||
      (c == 0xF4 && second >= 0x90))
    return 0;
  return n;
}

bool same_text_but_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void format_options(const RampOptions& o, std::string& out) {
  if (o.interpolation)
    out += std::string("interpolation = \"") + (*o.interpolation == Interpolation::Linear ? "linear" : "srgb") + "\"\n";
  if (o.gamma) out += "gamma = " + number_text(*o.gamma) + "\n";
  if (o.contrast) out += "contrast = " + number_text(*o.contrast) + "\n";
  if (o.highlight) out += "highlight = " + number_text(*o.highlight) + "\n";
  if (o.highlight_shades) out += "highlight_shades = " + std::to_string(*o.highlight_shades) + "\n";
  if (o.dac6) out += std::string("dac6 = ") + (*o.dac6 ? "true" : "false") + "\n";
}

}  // namespace

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

RampSpec parse_ramp_spec(std::string_view text, const std::string& name) {
  const toml::table root = toml_support::parse(text, name, "a TOML ramp spec");
  const Reader read{name};
  RampSpec spec;
  const toml::array* ramps = nullptr;
  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k == "ramp") {
      ramps = node.as_array();
      if (!ramps || !ramps->is_array_of_tables())
        read.bad(node, "ramp is " + type_name(node) + " (expected [[ramp]] tables)");
    } else if (!read.option(k, node, spec.global)) {
      read.bad(node, "unknown key '" + std::string(k) +
                         "' (expected [[ramp]] or a global option: interpolation, gamma, contrast, "
                         "highlight, highlight_shades, dac6)");
    }
  }
  const int end_line = count_lines(text) + 1;
  if (!ramps) fail(name, end_line, "no [[ramp]] tables (expected exactly 16)");
  std::set<std::string> names;
  for (size_t i = 0; i < ramps->size(); ++i) {
    const toml::table& table = *ramps->get(i)->as_table();
    if (i == kRamps) fail(name, line_of(table), "a 17th ramp (expected exactly 16)");
    RampDef r = read.ramp(table, static_cast<int>(i));
    if (!names.insert(r.name).second)
      fail(name, line_of(*table.get("name")), "duplicate ramp name '" + r.name + "' (expected unique names)");
    spec.ramps.push_back(std::move(r));
  }
  if (spec.ramps.size() != kRamps)
    fail(name, end_line, "file ends after " + std::to_string(spec.ramps.size()) + " ramps (expected exactly 16)");
  return spec;
}

RampSpec load_ramp_spec(const std::string& path) { return parse_ramp_spec(read_file(path), path); }

Palette build_palette(const RampSpec& spec) {
  if (spec.ramps.size() != kRamps)
    throw LoadError("a ramp spec of " + std::to_string(spec.ramps.size()) + " ramps (expected exactly 16)");
  Palette palette;
  for (int r = 0; r < kRamps; ++r) {
    const RampDef& ramp = spec.ramps[r];
    const Resolved o = resolve(spec.global, ramp.options);
    palette.ramp_names[r] = ramp.name;
    for (int s = 0; s < kShadesPerRamp; ++s) {
      Rgb& c = palette.colors[palette_index(r, s)];
      if (ramp.form == RampForm::Shades) {
        const Rgb v = ramp.shades[s];
        c = o.dac6 ? Rgb{to_byte(v.r / 255.0, true), to_byte(v.g / 255.0, true), to_byte(v.b / 255.0, true)} : v;
      } else {
        c = Rgb{ramp_channel(ramp, 0, s, o), ramp_channel(ramp, 1, s, o), ramp_channel(ramp, 2, s, o)};
      }
    }
  }
  return palette;
}

std::string format_ramp_spec(const RampSpec& spec) {
  std::string out = "# mode13 ramp spec: 16 ramps, shade 0 darkest (docs/palettes.md)\n";
  format_options(spec.global, out);
  for (const RampDef& r : spec.ramps) {
    out += "\n[[ramp]]\nname = " + quoted(r.name) + "\n";
    switch (r.form) {
      case RampForm::Ends: out += "dark = \"" + hex(r.dark) + "\"\nlit = \"" + hex(r.lit) + "\"\n"; break;
      case RampForm::Base: out += "base = \"" + hex(r.lit) + "\"\nfloor = " + number_text(r.floor) + "\n"; break;
      case RampForm::Shades:
        out += "shades = [";
        for (int s = 0; s < kShadesPerRamp; ++s)
          out += std::string(s % 4 == 0 ? "\n  " : " ") + "\"" + hex(r.shades[s]) + "\",";
        out += "\n]\n";
        break;
    }
    format_options(r.options, out);
  }
  return out;
}

RampSpec spec_from_palette(const Palette& palette) {
  RampSpec spec;
  std::vector<std::string> names;
  for (int r = 0; r < kRamps; ++r) {
    RampDef d;
    d.form = RampForm::Shades;
    // Its own name, or where that is taken "ramp R" (made unique too).
    const std::string fallback = "ramp " + std::to_string(r);
    d.name = ramp_name_from(palette.ramp_names[r], {}, fallback);
    if (std::any_of(names.begin(), names.end(), [&](const std::string& t) { return same_text_but_case(t, d.name); }))
      d.name = ramp_name_from(fallback, names, fallback);
    names.push_back(d.name);
    for (int s = 0; s < kShadesPerRamp; ++s) d.shades[s] = palette.colors[palette_index(r, s)];
    spec.ramps.push_back(d);
  }
  return spec;
}

bool is_ramp_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxRampNameBytes) return false;
  for (size_t i = 0; i < name.size();) {
    const size_t n = utf8_length(name.substr(i));
    if (n == 0 || (n == 1 && (static_cast<unsigned char>(name[i]) < 0x20 || name[i] == 0x7f))) return false;
    i += n;
  }
  return true;
}

std::string ramp_name_from(std::string_view text, std::span<const std::string> taken,
                           std::string_view fallback) {
  // As UTF-8, a character at a time; each character's end, to cut at.
  std::string name;
  std::vector<size_t> ends;
  for (size_t i = 0; i < text.size();) {
    size_t n = utf8_length(text.substr(i));
    const unsigned char c = static_cast<unsigned char>(text[i]);
    std::string character;
    if (n == 0) {  // not UTF-8: the byte as Latin-1
      character = {static_cast<char>(0xC0 | (c >> 6)), static_cast<char>(0x80 | (c & 0x3F))};
      n = 1;
    } else if (n == 1 && (c < 0x20 || c == 0x7f)) {
      character = " ";
    } else {
      character = std::string(text.substr(i, n));
    }
    if (name.size() + character.size() > kMaxRampNameBytes) break;
    name += character;
    ends.push_back(name.size());
    i += n;
  }
  if (name.empty()) return fallback.empty() ? "ramp" : ramp_name_from(fallback, taken, {});
  const auto is_taken = [&](const std::string& candidate) {
    return std::any_of(taken.begin(), taken.end(), [&](const std::string& t) { return same_text_but_case(t, candidate); });
  };
  std::string unique = name;
  for (int number = 2; is_taken(unique); ++number) {
    const std::string suffix = " " + std::to_string(number);
    size_t keep = 0;  // the most whole characters that leave room for the suffix
    for (size_t end : ends)
      if (end + suffix.size() <= kMaxRampNameBytes) keep = end;
    unique = name.substr(0, keep) + suffix;
  }
  return unique;
}

bool is_ramp_spec(std::string_view text, const std::string& name) {
  if (name.ends_with(".toml")) return true;
  std::string_view t = text;
  if (t.starts_with("\xEF\xBB\xBF")) t.remove_prefix(3);
  t.remove_prefix(std::min(t.find_first_not_of(" \t\r\n"), t.size()));
  if (t.starts_with("GIMP Palette") || t.starts_with("JASC-PAL")) return false;
  return text.find("[[ramp]]") != std::string_view::npos;
}

std::string_view default_ramp_spec_text() { return kDefaultPaletteSpec; }

const RampSpec& default_ramp_spec() {
  static const RampSpec spec = parse_ramp_spec(kDefaultPaletteSpec, "assets/palettes/default.toml (built in)");
  return spec;
}

}  // namespace mode13
