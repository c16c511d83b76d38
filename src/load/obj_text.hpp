#pragma once
// src/load/obj_text.hpp — internal to obj.cpp: the OBJ and MTL files' text, read without an
// allocation per line: each byte's class, a line's tokens, its numbers (a fast path for
// plain decimals, and how finely each is written), the lines themselves, and the refusal
// of binary data. Internal linkage (an unnamed namespace): one reader includes it.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

#include "mode13/files.hpp"

namespace mode13 {
namespace {

std::string where(const std::string& name, int line) {
  return name + ":" + std::to_string(line) + ": ";
}

// Each byte's class, looked up once per byte: the parser's inner loops.
enum : uint8_t { kSpace = 1, kBinary = 2 };
constexpr std::array<uint8_t, 256> kByteClass = [] {
  std::array<uint8_t, 256> t{};
  for (int c : {' ', '\t', '\v', '\f'}) t[static_cast<size_t>(c)] = kSpace;
  // Bytes that never occur in a text file: NUL and the other control characters (tab, line
  // feed, vertical tab, form feed and carriage return are text).
  for (int c = 0; c < 0x20; ++c) {
    if (c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r') t[static_cast<size_t>(c)] = kBinary;
  }
  t[0x7f] = kBinary;
  return t;
}();

bool is_space(char c) { return kByteClass[static_cast<unsigned char>(c)] & kSpace; }
bool is_binary_byte(char c) { return kByteClass[static_cast<unsigned char>(c)] & kBinary; }

// One line's whitespace-separated tokens, taken one at a time; a `#` ends the line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {
    if (const void* hash = std::memchr(line.data(), '#', line.size())) {
      rest_ = line.substr(0, static_cast<size_t>(static_cast<const char*>(hash) - line.data()));
    }
  }
  // The next token, or "" at the end of the line.
  std::string_view next() {
    size_t i = 0;
    while (i < rest_.size() && is_space(rest_[i])) ++i;
    const size_t start = i;
    while (i < rest_.size() && !is_space(rest_[i])) ++i;
    const std::string_view token = rest_.substr(start, i - start);
    rest_.remove_prefix(i);
    return token;
  }
  // What is left of the line, without the spaces around it: a name that may hold spaces.
  std::string_view rest() {
    while (!rest_.empty() && is_space(rest_.front())) rest_.remove_prefix(1);
    while (!rest_.empty() && is_space(rest_.back())) rest_.remove_suffix(1);
    return rest_;
  }

 private:
  std::string_view rest_;
};

// The whole token as a double, or false. from_chars rejects a leading '+'; OBJ writers
// occasionally emit one, so it is skipped here.
bool parse_double_slow(std::string_view token, double& value) {
  std::string_view t = token;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
#if !defined(__cpp_lib_to_chars)
  // libc++ 14 (Emscripten 3.1.6's, the browser build) has no floating-point from_chars:
  // strtod reads the same tokens, less the hex floats that the general format refuses.
  if (t.empty() || t.find_first_of("xX") != std::string_view::npos) return false;
  const std::string text(t);
  char* stop = nullptr;
  value = std::strtod(text.c_str(), &stop);
  return stop == text.c_str() + text.size();
#else
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    // Well-formed but beyond a double: strtod gives +-inf for an overflow (reported as not
    // finite by the caller) and 0 or a denormal for an underflow (accepted).
    value = std::strtod(std::string(t).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == end;
#endif
}

// How finely a decimal number is written: `decimals`, the digits after the point less the
// exponent (so that 1.5e-3 has 4), and `significant`, the digits from the first non-zero one.
struct Digits {
  int decimals = 0;
  int significant = 0;
};

bool at_boundary(const char* p, const char* end) { return p == end || *p == ' ' || *p == '\t'; }

// [-]digits[.digits] of at most 15 digits, then a boundary (a blank or the end): the
// digits as an integer m < 10^15 and 10^k are exact doubles for k <= 22, so that m / 10^k,
// one division, is correctly rounded, as from_chars is (Clinger's fast path).
bool fast_decimal(const char*& p, const char* end, double& value, Digits& d) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* q = p;  // a local cursor, kept in a register
  const bool negative = q < end && *q == '-';
  q += negative;
  uint64_t m = 0;
  const char* first = q;
  while (q < end && static_cast<unsigned char>(*q - '0') < 10) m = m * 10 + static_cast<unsigned>(*q++ - '0');
  int digits = static_cast<int>(q - first), decimals = 0;
  if (q < end && *q == '.') {
    const char* fraction = ++q;
    while (q < end && static_cast<unsigned char>(*q - '0') < 10) m = m * 10 + static_cast<unsigned>(*q++ - '0');
    decimals = static_cast<int>(q - fraction);
    digits += decimals;
  }
  if (digits == 0 || digits > 15 || !at_boundary(q, end)) return false;
  // The significant digits: all but the zeros before the first other digit.
  int significant = digits;
  for (const char* z = first; z < q && (*z == '0' || *z == '.'); ++z) significant -= *z == '0';
  const double v = static_cast<double>(m) / kPow10[decimals];
  value = negative ? -v : v;
  d = {decimals, significant};
  p = q;
  return true;
}

// parse_double_slow, with fast_decimal first.
bool parse_double(std::string_view t, double& value) {
  const char* p = t.data();
  Digits ignored;
  if (fast_decimal(p, t.data() + t.size(), value, ignored) && p == t.data() + t.size()) return true;
  return parse_double_slow(t, value);
}

bool parse_int(std::string_view t, long long& value) {
  // The common case, a plain index of up to 9 digits, without from_chars.
  if (!t.empty() && t.size() <= 9) {
    long long v = 0;
    size_t i = 0;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') v = v * 10 + (t[i++] - '0');
    if (i == t.size()) {
      value = v;
      return true;
    }
  }
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, value);
  return ec == std::errc() && ptr == end && !t.empty();
}

// Calls `each(row, line)` for every line of `text` (1-based, \r\n taken as \n), after a
// UTF-8 byte order mark if the text starts with one (as some Windows editors write).
template <class Each>
void for_each_line(std::string_view text, Each each) {
  int line = 0;
  size_t pos = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  while (pos < text.size()) {
    const void* nl = std::memchr(text.data() + pos, '\n', text.size() - pos);
    const size_t eol = nl ? static_cast<size_t>(static_cast<const char*>(nl) - text.data()) : text.size();
    std::string_view row = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    each(row, line);
  }
}

// Refuses binary data: LoadError "NAME:LINE: binary data (...) (expected a text KIND file)".
void check_text(std::string_view row, const std::string& name, int line, const char* kind) {
  for (char c : row) {
    if (is_binary_byte(c)) {
      throw LoadError(where(name, line) + "binary data (" +
                      (c == 0 ? std::string("a NUL byte")
                              : "control character " + std::to_string(static_cast<unsigned char>(c))) +
                      ") (expected a text " + kind + " file)");
    }
  }
}

Digits digits_of(std::string_view t) {
  Digits d;
  size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  bool point = false, leading = true;
  int after_point = 0;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '.') {
      point = true;
    } else if (c >= '0' && c <= '9') {
      if (point) ++after_point;
      if (c != '0') leading = false;
      if (!leading) ++d.significant;
    } else {
      break;
    }
  }
  int exponent = 0;
  if (i + 1 < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    std::string_view e = t.substr(i + 1);
    if (!e.empty() && e[0] == '+') e.remove_prefix(1);
    long long value = 0;
    if (std::from_chars(e.data(), e.data() + e.size(), value).ec == std::errc()) {
      exponent = static_cast<int>(std::clamp(value, -400LL, 400LL));
    }
  }
  d.decimals = after_point - exponent;
  return d;
}

}  // namespace
}  // namespace mode13
