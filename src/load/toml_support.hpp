#pragma once
// toml_support.hpp — what the TOML readers of mode13_load (ramp specs, scene files) share:
// parsing with toml++ and reporting "file:line: what (expected …)" as a LoadError.
// Internal to src/load.
#include <toml++/toml.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "mode13/mesh_data.hpp"  // LoadError
#include "mode13/palette.hpp"    // Rgb

namespace mode13::toml_support {

[[noreturn]] inline void fail(const std::string& name, int line, const std::string& what) {
  throw LoadError(name + ":" + std::to_string(std::max(line, 1)) + ": " + what);
}

inline int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// "a string", "an integer", … for messages about a value of the wrong type.
inline std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// "#rrggbb" or [r, g, b] with integers 0..255; anything else a LoadError naming `key`.
Rgb colour(const toml::node& node, const std::string& file, std::string_view key);

// The shortest text that reads back as `v`, so that a value just out of range never reads
// as the limit (360.0001, not 360).
std::string shortest_text(double v);

// The number of lines of the text: where a message about something missing points.
inline int count_lines(std::string_view text) {
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return text.empty() || text.back() == '\n' ? lines : lines + 1;
}

// How deeply mode13's TOML files may nest tables and arrays: its own nest at most three
// deep. toml++ recurses once a level, dotted keys and headers included (which its own limit
// on nested values does not count), and a 100 KB file of 50 000 levels overflows the stack.
inline constexpr int kMaxTomlDepth = 64;

struct TomlDepth {
  int depth = 0;  // the root table's values are 1 deep
  int line = 1;   // where that depth is first reached
};

// The deepest nesting of `text` (toml_support.cpp), read without recursion.
TomlDepth toml_depth(std::string_view text);

// The parsed document; a syntax error is a LoadError naming its line and `what` is expected.
// A document nested deeper than kMaxTomlDepth is refused before toml++ sees it.
inline toml::table parse(std::string_view text, const std::string& name, std::string_view what) {
  if (const TomlDepth d = toml_depth(text); d.depth > kMaxTomlDepth) {
    fail(name, d.line, "tables and arrays nested " + std::to_string(d.depth) + " deep (expected " +
                           std::string(what) + " nested at most " + std::to_string(kMaxTomlDepth) + " deep)");
  }
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    fail(name, static_cast<int>(e.source().begin.line),
         std::string(e.description()) + " (expected " + std::string(what) + ")");
  }
}

}  // namespace mode13::toml_support
