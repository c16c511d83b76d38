// rocket.cpp — parse_rocket (timeline.hpp): the XML that GNU Rocket's editor saves,
//
//   <sync rows="N">
//     <tracks>
//       <track name="GROUP:NAME" …><key row="R" value="V" interpolation="0..3"/>…</track>
//     </tracks>
//     <bookmarks>…</bookmarks>
//   </sync>
//
// read by hand, no more of XML than that needs: a declaration, comments, elements and their
// attributes (in double or single quotes, with the five named entities and numeric ones).
// Interpolation 0..3 is step, linear, smooth, ramp; other attributes of a track (folded,
// colour, …) are ignored. Anything else is a LoadError naming its line.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/timeline.hpp"
#include "shown.hpp"
#include "toml_support.hpp"  // shortest_text

namespace mode13 {
namespace {

struct Tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  bool closing = false;      // </name>
  bool self_closing = false; // <name … />
  int line = 0;
};

class XmlReader {
 public:
  XmlReader(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw LoadError(name_ + ":" + std::to_string(line) + ": " + what + " (expected a GNU Rocket project: <sync><tracks>"
                    "<track name=…><key row=… value=… interpolation=…/>)");
  }

  // The next tag, past text, comments and declarations; false at the end.
  bool next(Tag& tag) {
    while (true) {
      while (i_ < text_.size() && text_[i_] != '<') {
        if (text_[i_] == '\n') ++line_;
        ++i_;
      }
      if (i_ >= text_.size()) return false;
      if (text_.substr(i_, 4) == "<!--") {
        skip_past("-->");
      } else if (text_.substr(i_, 2) == "<?" || text_.substr(i_, 2) == "<!") {
        skip_past(">");
      } else {
        break;
      }
    }
    tag = Tag{};
    tag.line = line_;
    ++i_;
    if (peek() == '/') {
      tag.closing = true;
      ++i_;
    }
    tag.name = word();
    if (tag.name.empty()) fail(line_, "a tag without a name");
    while (true) {
      skip_space();
      if (i_ >= text_.size()) fail(tag.line, "<" + shown(tag.name) + "> does not end");
      if (peek() == '>') {
        ++i_;
        return true;
      }
      if (text_.substr(i_, 2) == "/>") {
        tag.self_closing = true;
        i_ += 2;
        return true;
      }
      const std::string key = word();
      if (key.empty()) fail(line_, "unexpected '" + std::string(1, peek()) + "' in <" + shown(tag.name) + ">");
      skip_space();
      if (peek() != '=') fail(line_, "attribute " + shown(key) + " without a value");
      ++i_;
      skip_space();
      const char quote = peek();
      if (quote != '"' && quote != '\'') fail(line_, "attribute " + shown(key) + " not quoted");
      const size_t end = text_.find(quote, i_ + 1);
      if (end == std::string_view::npos) fail(line_, "attribute " + shown(key) + " does not end");
      const std::string_view raw = text_.substr(i_ + 1, end - i_ - 1);
      for (char c : raw) line_ += c == '\n';
      tag.attributes[key] = decode(raw);
      i_ = end + 1;
    }
  }

 private:
  char peek() const { return i_ < text_.size() ? text_[i_] : '\0'; }
  void skip_space() {
    while (i_ < text_.size() && (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\r' || text_[i_] == '\n')) {
      if (text_[i_] == '\n') ++line_;
      ++i_;
    }
  }
  void skip_past(std::string_view end) {
    const size_t at = text_.find(end, i_);
    if (at == std::string_view::npos) fail(line_, "a comment or declaration does not end");
    for (size_t k = i_; k < at; ++k) line_ += text_[k] == '\n';
    i_ = at + end.size();
  }
  std::string word() {
    const size_t start = i_;
    while (i_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[i_])) || text_[i_] == '_' ||
                                 text_[i_] == '-' || text_[i_] == ':' || text_[i_] == '.'))
      ++i_;
    return std::string(text_.substr(start, i_ - start));
  }
  std::string decode(std::string_view raw) const {
    std::string out;
    for (size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const size_t semi = raw.find(';', k);
      if (semi == std::string_view::npos || semi - k > 10) fail(line_, "a stray '&' in an attribute");
      const std::string_view entity = raw.substr(k + 1, semi - k - 1);
      static const std::map<std::string_view, char> kNamed = {
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      if (const auto it = kNamed.find(entity); it != kNamed.end()) {
        out += it->second;
      } else if (entity.size() > 1 && entity[0] == '#') {
        const bool hex = entity[1] == 'x';
        const std::string digits(entity.substr(hex ? 2 : 1));
        char* stop = nullptr;
        const long code = std::strtol(digits.c_str(), &stop, hex ? 16 : 10);
        if (digits.empty() || *stop || code <= 0 || code > 0x7f) fail(line_, "entity &" + shown(entity) + "; is not ASCII");
        out += static_cast<char>(code);
      } else {
        fail(line_, "unknown entity &" + shown(entity) + ";");
      }
      k = semi;
    }
    return out;
  }

  std::string_view text_;
  const std::string& name_;
  size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<DemoTrack> parse_rocket(std::string_view text, const std::string& name) {
  XmlReader xml(text, name);
  Tag tag;
  if (!xml.next(tag) || tag.closing || tag.name != "sync") xml.fail(tag.line ? tag.line : 1, "no <sync> element");
  std::vector<DemoTrack> tracks;
  enum class In { Sync, Tracks, Track, Other } in = In::Sync;
  int other_depth = 0;  // inside <bookmarks> or another element the player does not read
  bool ended = tag.self_closing;
  while (!ended && xml.next(tag)) {
    if (in == In::Other) {
      if (!tag.self_closing) other_depth += tag.closing ? -1 : 1;
      if (other_depth == 0) in = In::Sync;
      continue;
    }
    if (tag.closing) {
      const char* expected = in == In::Track ? "track" : in == In::Tracks ? "tracks" : "sync";
      if (tag.name != expected) xml.fail(tag.line, "</" + shown(tag.name) + "> where </" + expected + "> was due");
      if (in == In::Sync) ended = true;
      in = in == In::Track ? In::Tracks : In::Sync;
      continue;
    }
    if (in == In::Sync) {
      if (tag.name == "tracks") {
        if (!tag.self_closing) in = In::Tracks;
      } else if (!tag.self_closing) {
        in = In::Other;
        other_depth = 1;
      }
    } else if (in == In::Tracks) {
      if (tag.name != "track") xml.fail(tag.line, "<" + shown(tag.name) + "> inside <tracks>");
      if (!tag.attributes.count("name")) xml.fail(tag.line, "a <track> without a name");
      if (tracks.size() == static_cast<size_t>(kMaxDemoTracks))
        xml.fail(tag.line, "more than " + std::to_string(kMaxDemoTracks) + " tracks");
      tracks.push_back({tag.attributes["name"], {}, tag.line});
      if (!tag.self_closing) in = In::Track;
    } else {
      if (tag.name != "key" || !tag.self_closing) xml.fail(tag.line, "<" + shown(tag.name) + "> inside <track>");
      DemoTrack& track = tracks.back();
      if (track.keys.size() == static_cast<size_t>(kMaxTrackKeys))
        xml.fail(tag.line, track.name + " has more than " + std::to_string(kMaxTrackKeys) + " keys");
      const auto attribute = [&](const char* key) {
        const auto it = tag.attributes.find(key);
        if (it == tag.attributes.end()) xml.fail(tag.line, std::string("a <key> without ") + key);
        return it->second;
      };
      const std::string row = attribute("row"), value = attribute("value"), kind = attribute("interpolation");
      char* stop = nullptr;
      const long long r = std::strtoll(row.c_str(), &stop, 10);
      if (row.empty() || *stop || r < 0 || r > kMaxDemoFrames) xml.fail(tag.line, "key row \"" + shown(row) + "\" is not a row");
      const double v = std::strtod(value.c_str(), &stop);
      if (value.empty() || *stop || !std::isfinite(v) || std::abs(v) > 1e9)
        xml.fail(tag.line, "key value \"" + shown(value) + "\" is not a number of at most 1e9");
      if (kind.size() != 1 || kind[0] < '0' || kind[0] > '3')
        xml.fail(tag.line, "key interpolation \"" + shown(kind) + "\" is not 0, 1, 2 or 3");
      track.keys.push_back({static_cast<int32_t>(r), static_cast<TrackValue>(std::llround(v * kTrackOne)),
                            static_cast<KeyInterpolation>(kind[0] - '0')});
    }
  }
  if (!ended) xml.fail(toml_support::count_lines(text), "the file ends inside <sync>");
  return tracks;
}

}  // namespace mode13
