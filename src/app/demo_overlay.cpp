// The demo windows' overlay pieces (demo_overlay.hpp).
#include "demo_overlay.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "mode13/platform/overlay.hpp"

namespace mode13::app {

std::string wrap_to_frame(const std::string& text) {
  constexpr int kColumns = kFrameWidth / platform::kGlyphWidth;
  std::string out, line;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    while (static_cast<int>(word.size()) > kColumns) {  // a long path: cut it
      if (!line.empty()) out += line + '\n', line.clear();
      out += word.substr(0, kColumns) + '\n';
      word.erase(0, kColumns);
    }
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > kColumns)
      out += line + '\n', line.clear();
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

void draw_message(Frame& frame, const std::string& text) {
  const std::string lines = wrap_to_frame(text);
  const int count = 1 + static_cast<int>(std::count(lines.begin(), lines.end(), '\n'));
  platform::draw_text(frame, 0, kFrameHeight - count * platform::kTextLineHeight, lines, kInk, kShadow);
}

void draw_ramp_editor(Frame& frame, const LivePalette& live, int ramp, RampEnd end, int top) {
  constexpr int kCell = 8;                                  // a shade's cell
  constexpr int kLeft = kFrameWidth - kShadesPerRamp * kCell - 2;
  auto hex = [](Rgb c) {
    char s[8];
    std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
    return std::string(s);
  };
  const int line = platform::kTextLineHeight;
  const Rgb lit = live.end_colour(ramp, RampEnd::Lit), dark = live.end_colour(ramp, RampEnd::Dark);
  char gamma[32];
  std::snprintf(gamma, sizeof gamma, "gamma %.2f", live.gamma(ramp));
  const bool on_lit = end == RampEnd::Lit;
  std::string name = "edit " + std::to_string(ramp) + " " + live.palette().ramp_names[ramp];
  name.resize(std::min<size_t>(name.size(), 16));
  platform::draw_text(frame, kLeft, top, name, kInk, kShadow);
  for (int s = 0; s < kShadesPerRamp; ++s)
    for (int y = 0; y < line - 1; ++y)
      std::fill_n(frame.row(top + line + y) + kLeft + s * kCell, kCell - 1, palette_index(ramp, s));
  platform::draw_text(frame, kLeft, top + 2 * line,
                      std::string(on_lit ? ">" : " ") + "lit  " + hex(lit) + "\n" + (on_lit ? " " : ">") +
                          "dark " + hex(dark) + "\n " + gamma,
                      kInk, kShadow);
}

}  // namespace mode13::app
