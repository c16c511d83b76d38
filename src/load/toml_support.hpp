#pragma once
// toml_support.hpp — what the TOML readers of mode13_load (ramp specs, scene files) share:
// parsing with toml++ and reporting "file:line: what (expected …)" as a LoadError.
// Internal to src/load.
#include <toml++/toml.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "mode13/mesh_data.hpp"  // LoadError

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

// The number of lines of the text: where a message about something missing points.
inline int count_lines(std::string_view text) {
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return text.empty() || text.back() == '\n' ? lines : lines + 1;
}

// The parsed document; a syntax error is a LoadError naming its line and `what` is expected.
inline toml::table parse(std::string_view text, const std::string& name, std::string_view what) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    fail(name, static_cast<int>(e.source().begin.line),
         std::string(e.description()) + " (expected " + std::string(what) + ")");
  }
}

}  // namespace mode13::toml_support
