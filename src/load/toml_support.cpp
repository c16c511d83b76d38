// toml_support.cpp — toml_depth, colour and shortest_text (toml_support.hpp). toml_depth measures a
// TOML document's nesting in one pass over its characters, without recursion, before toml++.
//
// What nests: a key's dotted parts (`a.b.c = 1` puts the value 3 deep), a header's parts
// (`[a.b]` puts its keys 2 deep; `[[a.b]]`, an element of an array of tables, 3), and every
// array or inline table a value opens. The reader knows just enough TOML to find these: where
// a key or a header begins, strings of all four kinds (whose dots and brackets are text),
// comments and line ends. Valid TOML is measured exactly; anything else is measured as far as
// it reads like TOML, and toml++ refuses it at or before the point where the two part.
#include "toml_support.hpp"

#include "shown.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace mode13::toml_support {
namespace {

class DepthReader {
 public:
  explicit DepthReader(std::string_view text) : text_(text) {}

  TomlDepth read() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
        if (open_.empty()) mode_ = Mode::LineStart;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
      } else if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') ++i_;
      } else if (c == '"' || c == '\'') {
        skip_string(c);
      } else {
        step(c);
      }
    }
    return deepest_;
  }

 private:
  enum class Mode { LineStart, Key, Header, Value };

  struct Open {
    char bracket;  // '[' an array, '{' an inline table
    int depth;     // its own: its keys' values lie deeper by their parts, its elements by 1
  };

  void reach(int depth) {
    if (depth > deepest_.depth) deepest_ = {depth, line_};
  }

  // One character outside strings and comments.
  void step(char c) {
    switch (mode_) {
      case Mode::LineStart:
        if (c == '[') {  // a header: [table] or [[array of tables]]
          const bool array = i_ + 1 < text_.size() && text_[i_ + 1] == '[';
          i_ += array ? 2 : 1;
          parts_ = array ? 2 : 1;
          mode_ = Mode::Header;
        } else {
          parts_ = 1;
          mode_ = Mode::Key;  // and c is read again, as the key's first
        }
        return;
      case Mode::Key:
        if (c == '.') ++parts_;
        if (c == '}' && !open_.empty()) {  // an empty inline table, {}
          open_.pop_back();
          mode_ = Mode::Value;
        }
        if (c == '=') {
          value_depth_ = (open_.empty() ? header_ : open_.back().depth) + parts_;
          reach(value_depth_);
          mode_ = Mode::Value;
        }
        ++i_;
        return;
      case Mode::Header:
        if (c == '.') ++parts_;
        if (c == ']') {
          header_ = parts_;
          reach(header_);
          mode_ = Mode::Value;  // what follows on the line is toml++'s to judge
        }
        ++i_;
        return;
      case Mode::Value:
        if (c == '[' || c == '{') {
          // A key's value lies as deep as its key, an array's elements one deeper than it.
          const bool element = !open_.empty() && open_.back().bracket == '[';
          const int depth = element ? open_.back().depth + 1 : value_depth_;
          open_.push_back({c, depth});
          reach(depth);
          if (c == '{') start_key();
        } else if ((c == ']' || c == '}') && !open_.empty()) {
          open_.pop_back();
        } else if (c == ',' && !open_.empty() && open_.back().bracket == '{') {
          start_key();
        }
        ++i_;
        return;
    }
  }

  void start_key() {
    parts_ = 1;
    mode_ = Mode::Key;
  }

  // A basic ("…", escapes) or literal ('…') string, or its multi-line form of three quotes;
  // i_ is at the opening quote and ends past the closing one. A one-line string that meets
  // the end of its line stops there: toml++ says what is wrong with it.
  void skip_string(char quote) {
    if (mode_ == Mode::LineStart) start_key();  // a quoted key
    const std::string_view triple = quote == '"' ? "\"\"\"" : "'''";
    const bool multi = mode_ == Mode::Value && text_.substr(i_, 3) == triple;
    i_ += multi ? 3 : 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        if (!multi) return;
        ++line_;
      } else if (c == '\\' && quote == '"') {
        if (i_ + 1 < text_.size() && text_[i_ + 1] == '\n') ++line_;
        ++i_;
      } else if (c == quote && (!multi || text_.substr(i_, 3) == triple)) {
        i_ += multi ? 3 : 1;
        return;
      }
      ++i_;
    }
  }

  std::string_view text_;
  size_t i_ = 0;
  int line_ = 1;
  Mode mode_ = Mode::LineStart;
  int parts_ = 1;        // of the key or header being read
  int header_ = 0;       // the depth of the current [table]'s keys
  int value_depth_ = 0;  // the depth of the value after the last '='
  std::vector<Open> open_;
  TomlDepth deepest_;
};

}  // namespace

TomlDepth toml_depth(std::string_view text) { return DepthReader(text).read(); }

Rgb colour(const toml::node& node, const std::string& file, std::string_view key) {
  const std::string what = std::string(key) + " colour";
  const std::string expected = " (expected \"#rrggbb\" or [r, g, b] with integers 0..255)";
  const auto hex_digit = [](char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  if (const auto* s = node.as_string()) {
    const std::string& t = s->get();
    bool ok = t.size() == 7 && t[0] == '#';
    for (size_t i = 1; ok && i < 7; ++i) ok = hex_digit(t[i]) >= 0;
    if (!ok) fail(file, line_of(node), "bad " + what + " \"" + shown(t) + "\"" + expected);
    const auto byte = [&](size_t i) { return static_cast<uint8_t>(hex_digit(t[i]) * 16 + hex_digit(t[i + 1])); };
    return Rgb{byte(1), byte(3), byte(5)};
  }
  if (const auto* a = node.as_array()) {
    if (a->size() != 3) fail(file, line_of(node), what + " has " + std::to_string(a->size()) + " values" + expected);
    uint8_t c[3];
    for (size_t i = 0; i < 3; ++i) {
      const toml::node& v = *a->get(i);
      if (!v.is_integer()) fail(file, line_of(v), what + " channel is " + type_name(v) + expected);
      const int64_t x = v.as_integer()->get();
      if (x < 0 || x > 255) fail(file, line_of(v), what + " channel " + std::to_string(x) + " is out of range" + expected);
      c[i] = static_cast<uint8_t>(x);
    }
    return Rgb{c[0], c[1], c[2]};
  }
  fail(file, line_of(node), what + " is " + type_name(node) + expected);
}

std::string shortest_text(double v) {
  char s[32];
#if !defined(__cpp_lib_to_chars)
  // libc++ 14 (the browser build's) has no floating-point to_chars: the fewest %g digits
  // that read back as v.
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(s, sizeof s, "%.*g", digits, v);
    if (std::strtod(s, nullptr) == v) break;
  }
  return s;
#else
  return std::string(s, std::to_chars(s, s + sizeof s, v).ptr);
#endif
}

}  // namespace mode13::toml_support
