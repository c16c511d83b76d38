// palette.cpp — the built-in palette (built from its ramp spec, ramp_spec.cpp) and the
// .gpl / JASC-PAL readers and writers; ramp specs are read wherever a palette is.
// Load time only: floating point is allowed here.
#include "mode13/palette.hpp"

#include "mode13/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/ramp_spec.hpp"
#include "shown.hpp"

namespace mode13 {
namespace {

constexpr int kColors = kRamps * kShadesPerRamp;

// ---- Parsing -------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw LoadError(name + ":" + std::to_string(line) + ": " + what);
}

// Splits text into lines, dropping a trailing '\r' and a UTF-8 byte-order mark.
std::vector<std::string_view> split_lines(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (line.ends_with('\r')) line.remove_suffix(1);
    lines.push_back(line);
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Removes and returns the next whitespace-separated token of s (empty at the end).
std::string_view next_token(std::string_view& s) {
  s = trim(s);
  size_t n = 0;
  while (n < s.size() && !is_space(s[n])) ++n;
  std::string_view token = s.substr(0, n);
  s.remove_prefix(n);
  return token;
}

// Parses a colour line "R G B rest": returns the colour and leaves the rest in `line`.
Rgb parse_rgb(std::string_view& line, const std::string& name, int line_no) {
  uint8_t channel[3];
  static constexpr const char* kChannel[3] = {"red", "green", "blue"};
  for (int i = 0; i < 3; ++i) {
    const std::string_view token = next_token(line);
    if (token.empty()) {
      fail(name, line_no, std::string("missing ") + kChannel[i] +
                              " value (expected three integers R G B, each 0..255)");
    }
    long value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec == std::errc::invalid_argument || end != token.data() + token.size()) {
      fail(name, line_no, std::string("bad number '") + shown(token) + "' for " +
                              kChannel[i] + " (expected an integer 0..255)");
    }
    if (ec == std::errc::result_out_of_range || value < 0 || value > 255) {
      fail(name, line_no, std::string(kChannel[i]) + " value " + shown(token) +
                              " is out of range (expected 0..255)");
    }
    channel[i] = static_cast<uint8_t>(value);
  }
  return Rgb{channel[0], channel[1], channel[2]};
}

std::string default_ramp_name(int ramp) { return "ramp " + std::to_string(ramp); }

// GIMP palette: "GIMP Palette", then optional "Name:" / "Columns:" headers, '#' comments,
// blank lines, and colour lines "R G B [name]". The ramp name is shade 0's colour name,
// less a trailing " 0" (format_gpl writes "<ramp> <shade>"), or "ramp N" when absent.
Palette parse_gpl(const std::vector<std::string_view>& lines, const std::string& name) {
  Palette palette;
  std::array<std::string, kRamps> shade0_names;
  int count = 0;
  for (size_t i = 1; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    if (count == 0 && (line.starts_with("Name:") || line.starts_with("Columns:"))) continue;
    if (count == kColors) {
      fail(name, line_no, "more than 256 colours (expected exactly 256)");
    }
    palette.colors[count] = parse_rgb(line, name, line_no);
    if (count % kShadesPerRamp == 0) shade0_names[count / kShadesPerRamp] = trim(line);
    ++count;
  }
  if (count != kColors) {
    fail(name, static_cast<int>(lines.size()) + 1,
         "file ends after " + std::to_string(count) + " colours (expected exactly 256)");
  }
  for (int r = 0; r < kRamps; ++r) {
    std::string ramp = shade0_names[r];
    if (ramp.ends_with(" 0") || ramp.ends_with("\t0")) {
      ramp = std::string(trim(std::string_view(ramp).substr(0, ramp.size() - 2)));
    }
    palette.ramp_names[r] = ramp.empty() ? default_ramp_name(r) : ramp;
  }
  return palette;
}

// JASC-PAL: "JASC-PAL", "0100", the colour count (must be 256), then one "R G B" per
// line. Ramp names are not stored, so they come back as "ramp N".
Palette parse_jasc(const std::vector<std::string_view>& lines, const std::string& name) {
  if (lines.size() < 2) {
    fail(name, 2, "file ends after the header (expected version line \"0100\")");
  }
  if (trim(lines[1]) != "0100") {
    fail(name, 2, "bad JASC-PAL version '" + std::string(trim(lines[1])) +
                      "' (expected \"0100\")");
  }
  if (lines.size() < 3) fail(name, 3, "file ends after the version (expected colour count 256)");
  const std::string_view count_text = trim(lines[2]);
  if (count_text != "256") {
    fail(name, 3, "colour count '" + std::string(count_text) + "' (expected exactly 256)");
  }
  Palette palette;
  for (int c = 0; c < kColors; ++c) {
    const size_t i = 3 + static_cast<size_t>(c);
    const int line_no = static_cast<int>(i) + 1;
    if (i >= lines.size()) {
      fail(name, line_no,
           "file ends after " + std::to_string(c) + " colours (expected exactly 256)");
    }
    std::string_view line = lines[i];
    palette.colors[c] = parse_rgb(line, name, line_no);
    if (!trim(line).empty()) {
      fail(name, line_no, "unexpected '" + shown(trim(line)) +
                              "' after the colour (expected just R G B)");
    }
  }
  for (size_t i = 3 + kColors; i < lines.size(); ++i) {
    if (!trim(lines[i]).empty()) {
      fail(name, static_cast<int>(i) + 1, "more than 256 colours (expected exactly 256)");
    }
  }
  for (int r = 0; r < kRamps; ++r) palette.ramp_names[r] = default_ramp_name(r);
  return palette;
}

// ---- Writing -------------------------------------------------------------------------

std::string ramp_label(const Palette& palette, int ramp) {
  const std::string& name = palette.ramp_names[ramp];
  return name.empty() ? default_ramp_name(ramp) : name;
}

}  // namespace

Palette default_palette() {
  static const Palette palette = build_palette(default_ramp_spec());
  return palette;
}

Palette parse_palette(std::string_view text, const std::string& name) {
  if (name.ends_with(".toml")) return build_palette(parse_ramp_spec(text, name));
  const std::vector<std::string_view> lines = split_lines(text);
  if (std::all_of(lines.begin(), lines.end(), [](std::string_view l) { return trim(l).empty(); })) {
    fail(name, 1, "empty file (expected \"GIMP Palette\" or \"JASC-PAL\")");
  }
  const std::string_view header = trim(lines[0]);
  if (header == "GIMP Palette") return parse_gpl(lines, name);
  if (header == "JASC-PAL") return parse_jasc(lines, name);
  if (is_ramp_spec(text, name)) return build_palette(parse_ramp_spec(text, name));
  fail(name, 1, "unknown palette header '" + shown(header) +
                    "' (expected \"GIMP Palette\", \"JASC-PAL\" or a .toml ramp spec)");
}

Palette load_palette(const std::string& path) { return parse_palette(read_file(path), path); }

std::string format_gpl(const Palette& palette) {
  std::string out = "GIMP Palette\nName: mode13\nColumns: 16\n#\n";
  char line[128];
  for (int r = 0; r < kRamps; ++r) {
    const std::string label = ramp_label(palette, r);
    for (int s = 0; s < kShadesPerRamp; ++s) {
      const Rgb c = palette.colors[palette_index(r, s)];
      std::snprintf(line, sizeof line, "%3d %3d %3d\t", c.r, c.g, c.b);
      out += line;
      out += label + " " + std::to_string(s) + "\n";
    }
  }
  return out;
}

std::string format_jasc(const Palette& palette) {
  // JASC-PAL is a Paint Shop Pro format: CRLF line ends, as PSP writes them.
  std::string out = "JASC-PAL\r\n0100\r\n256\r\n";
  for (const Rgb c : palette.colors) {
    out += std::to_string(c.r) + " " + std::to_string(c.g) + " " + std::to_string(c.b) + "\r\n";
  }
  return out;
}

void write_palette(const Palette& palette, const std::string& path) {
  const bool jasc = path.size() >= 4 && path.compare(path.size() - 4, 4, ".pal") == 0;
  write_file_atomically(path, jasc ? format_jasc(palette) : format_gpl(palette));
}

}  // namespace mode13
