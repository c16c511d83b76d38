// warnings.cpp — grouped_warnings (mesh_data.hpp): a file of 474 zero-area polygons warns in
// four lines, not 474.
#include <algorithm>
#include <cctype>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "mode13/mesh_data.hpp"

namespace mode13 {
namespace {

// A warning's parts: "FILE:LINE: TEXT", or no line ("FILE: TEXT", or TEXT alone).
struct Parts {
  std::string_view file;  // with no line: empty
  int line = 0;
  std::string_view text;
};

Parts parts_of(std::string_view w) {
  // The first ":DIGITS: " ends the location (a file name may hold colons of its own).
  for (size_t colon = w.find(':'); colon != std::string_view::npos; colon = w.find(':', colon + 1)) {
    size_t end = colon + 1;
    int line = 0;
    while (end < w.size() && std::isdigit(static_cast<unsigned char>(w[end])) && line < 100'000'000)
      line = line * 10 + (w[end++] - '0');
    if (end > colon + 1 && w.substr(end, 2) == ": ") return {w.substr(0, colon), line, w.substr(end + 2)};
  }
  return {{}, 0, w};
}

// The kind of a warning: its file and its text with numbers and `quoted` names masked.
std::string kind_of(const Parts& p) {
  std::string kind(p.file);
  kind += '\n';
  bool quoted = false;
  for (size_t i = 0; i < p.text.size(); ++i) {
    const char c = p.text[i];
    if (c == '`') {
      quoted = !quoted;
      kind += c;
    } else if (quoted) {
      continue;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      if (kind.back() != '#') kind += '#';
    } else {
      kind += c;
    }
  }
  return kind;
}

}  // namespace

Warnings grouped_warnings(const Warnings& warnings) {
  struct Kind {
    size_t count = 0;
    int first_line = 0, last_line = 0;  // of those not shown
    size_t last_shown = 0;              // index in `out` of its last shown warning
  };
  std::map<std::string, Kind> kinds;
  std::vector<std::string> kind_names;
  Warnings out;
  for (const std::string& w : warnings) {
    const Parts p = parts_of(w);
    if (p.file.empty()) {  // a warning of no file and line is its own kind
      out.push_back(w);
      continue;
    }
    auto [it, added] = kinds.try_emplace(kind_of(p));
    Kind& k = it->second;
    if (added) kind_names.push_back(it->first);
    if (++k.count <= kShownWarnings) {
      out.push_back(w);
      k.last_shown = out.size() - 1;
      continue;
    }
    if (k.count == kShownWarnings + 1) k.first_line = p.line;
    k.last_line = p.line;
  }
  // Each summary after its kind's last shown warning, inserted from the last so that the
  // indices before it hold.
  std::vector<std::pair<size_t, std::string>> summaries;
  for (const std::string& name : kind_names) {
    const Kind& k = kinds[name];
    if (k.count <= kShownWarnings) continue;
    const std::string_view file = std::string_view(name).substr(0, name.find('\n'));
    const size_t more = k.count - kShownWarnings;
    summaries.emplace_back(k.last_shown, std::string(file) + ": " + std::to_string(more) +
                                             (more == 1 ? " more like it, line " : " more like it, lines ") +
                                             std::to_string(k.first_line) +
                                             (more == 1 ? "" : " to " + std::to_string(k.last_line)));
  }
  std::sort(summaries.begin(), summaries.end());
  for (auto s = summaries.rbegin(); s != summaries.rend(); ++s)
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(s->first) + 1, s->second);
  return out;
}

}  // namespace mode13
