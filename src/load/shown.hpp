#pragma once
// shown.hpp — text from a file or the command line as mode13_load's messages quote it, so
// that no message carries a 900 KB token or a list of 20 000 names. Internal to src/load.
#include <span>
#include <string>
#include <string_view>

namespace mode13 {

inline constexpr size_t kShownBytes = 40;  // of one token or name
inline constexpr size_t kShownNames = 8;   // of a list

// At most kShownBytes bytes of `text`, cut before a UTF-8 character's continuation bytes,
// then "..." where it was cut.
inline std::string shown(std::string_view text) {
  if (text.size() <= kShownBytes) return std::string(text);
  size_t end = kShownBytes;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end)) + "...";
}

// "a, b, c": the first kShownNames names, each shown(), then "and N more".
inline std::string listed(std::span<const std::string> names) {
  std::string out;
  for (size_t k = 0; k < names.size() && k < kShownNames; ++k) out += (k ? ", " : "") + shown(names[k]);
  if (names.size() > kShownNames) out += " and " + std::to_string(names.size() - kShownNames) + " more";
  return out;
}

}  // namespace mode13
