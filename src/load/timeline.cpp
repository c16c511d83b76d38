// timeline.cpp — demo files in (timeline.hpp, docs/demos.md), and each frame of a demo out.
// Loading converts every number to the integers of track.hpp once; demo_frame, run every
// frame, is integer arithmetic on them and the palette effects.
#include "mode13/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <numeric>

#include "mode13/files.hpp"
#include "mode13/palette_effects.hpp"
#include "scene_table.hpp"
#include "shown.hpp"
#include "toml_support.hpp"

namespace mode13 {
namespace {

using toml_support::fail;
using toml_support::line_of;
using toml_support::type_name;

// Each property a track may animate: its name after "OBJECT:" (or the group's "light:" …),
// and the range of its values.
struct Property {
  const char* name;
  double lo, hi;
};
constexpr double kMaxPlaceUnits = 10000, kMaxDegrees = 1e6;
constexpr size_t kMaxRocketFileBytes = size_t{16} << 20;  // 65536 keys of a few tracks
constexpr Property kObjectProperties[] = {
    {"x", -kMaxPlaceUnits, kMaxPlaceUnits},          {"y", -kMaxPlaceUnits, kMaxPlaceUnits},
    {"z", -kMaxPlaceUnits, kMaxPlaceUnits},          {"yaw", -kMaxDegrees, kMaxDegrees},
    {"pitch", -kMaxDegrees, kMaxDegrees},  {"roll", -kMaxDegrees, kMaxDegrees},
    {"ramp", 0, 15},                       {"gouraud", 0, 1},
};
constexpr Property kLightProperties[] = {{"x", -kMaxPlaceUnits, kMaxPlaceUnits}, {"y", -kMaxPlaceUnits, kMaxPlaceUnits}, {"z", -kMaxPlaceUnits, kMaxPlaceUnits}};
constexpr Property kCameraProperties[] = {{"x", -kMaxPlaceUnits, kMaxPlaceUnits}, {"y", -kMaxPlaceUnits, kMaxPlaceUnits}, {"z", -kMaxPlaceUnits, kMaxPlaceUnits}};
constexpr Property kSceneProperties[] = {{"ambient", 0, 15}, {"background", 0, 255}};
constexpr Property kPaletteProperties[] = {{"fade", 0, 1}, {"flash", 0, 1}, {"blend", 0, 1}};
constexpr Property kCycleProperty = {"cycle.R", -1e6, 1e6};

TrackValue to_value(double v) { return static_cast<TrackValue>(std::llround(v * kTrackOne)); }

// The property `name` names ("group:property"), against the demo's object names; nullptr
// when it names none.
const Property* property_of(const std::string& name, const std::vector<std::string>& objects) {
  const size_t colon = name.find(':');
  if (colon == std::string::npos) return nullptr;
  const std::string group = name.substr(0, colon), what = name.substr(colon + 1);
  const auto find = [&](std::span<const Property> list) -> const Property* {
    for (const Property& p : list)
      if (what == p.name) return &p;
    return nullptr;
  };
  if (group == "light") return find(kLightProperties);
  if (group == "camera") return find(kCameraProperties);
  if (group == "scene") return find(kSceneProperties);
  if (group == "palette") {
    if (what.starts_with("cycle.")) {
      const std::string ramp = what.substr(6);
      const auto digit = [](char c) { return c >= '0' && c <= '9'; };
      if (!ramp.empty() && ramp.size() <= 2 && std::all_of(ramp.begin(), ramp.end(), digit) && std::stoi(ramp) < kRamps)
        return &kCycleProperty;
      return nullptr;
    }
    return find(kPaletteProperties);
  }
  if (std::find(objects.begin(), objects.end(), group) != objects.end()) return find(kObjectProperties);
  return nullptr;
}

struct Reader {
  const std::string& file;
  std::filesystem::path folder;

  [[noreturn]] void bad(const toml::node& node, const std::string& what) const { fail(file, line_of(node), what); }

  double number(const toml::node& node, const std::string& what, double lo, double hi) const {
    const std::string expected = " (expected a number from " + toml_support::shortest_text(lo) + " to " +
                                 toml_support::shortest_text(hi) + ")";
    if (!node.is_number()) bad(node, what + " is " + type_name(node) + expected);
    const double v = node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
    if (!std::isfinite(v) || v < lo || v > hi)
      bad(node, what + " " + toml_support::shortest_text(v) + " is out of range" + expected);
    return v;
  }

  int64_t integer(const toml::node& node, const std::string& what, int64_t lo, int64_t hi) const {
    const std::string expected = " (expected an integer " + std::to_string(lo) + ".." + std::to_string(hi) + ")";
    if (!node.is_integer()) bad(node, what + " is " + type_name(node) + expected);
    const int64_t v = node.as_integer()->get();
    if (v < lo || v > hi) bad(node, what + " " + std::to_string(v) + " is out of range" + expected);
    return v;
  }

  std::string path(const toml::node& node, const std::string& what) const {
    const auto* s = node.as_string();
    if (!s || s->get().empty()) bad(node, what + " is " + (s ? "empty" : type_name(node)) + " (expected a file name)");
    for (unsigned char c : s->get())
      if (c < 0x20 || c == 0x7f) bad(node, what + " holds control character " + std::to_string(c) + " (expected a file name)");
    const std::filesystem::path p(s->get());
    return p.is_absolute() ? s->get() : (folder / p).string();
  }

  // [row, value] or [row, value, "step" | "linear" | "smooth" | "ramp"].
  TrackKey key(const toml::node& node, const Property& property, const std::string& track) const {
    const std::string expected = " (expected [row, value] or [row, value, \"step\", \"linear\", \"smooth\" or \"ramp\"])";
    const auto* a = node.as_array();
    if (!a || a->size() < 2 || a->size() > 3) bad(node, "a key of " + track + " is not a key" + expected);
    TrackKey k;
    k.row = static_cast<int32_t>(integer(*a->get(0), "key row", 0, kMaxDemoFrames));
    k.value = to_value(number(*a->get(1), track + " value", property.lo, property.hi));
    if (a->size() == 3) {
      const auto* s = a->get(2)->as_string();
      const std::string name = s ? s->get() : "";
      static const std::map<std::string, KeyInterpolation> kNames = {
          {"step", KeyInterpolation::Step}, {"linear", KeyInterpolation::Linear},
          {"smooth", KeyInterpolation::Smooth}, {"ramp", KeyInterpolation::Ramp}};
      const auto it = kNames.find(name);
      if (it == kNames.end()) bad(*a->get(2), "unknown interpolation \"" + shown(name) + "\"" + expected);
      k.interpolation = it->second;
    }
    return k;
  }
};

// Keys in order, one a row: what Rocket's editor holds, and what track_value assumes.
void check_keys(const std::vector<TrackKey>& keys, const std::string& file, int line, const std::string& track) {
  if (keys.size() > static_cast<size_t>(kMaxTrackKeys))
    fail(file, line, track + " has " + std::to_string(keys.size()) + " keys (expected at most " + std::to_string(kMaxTrackKeys) + ")");
  for (size_t k = 1; k < keys.size(); ++k) {
    if (keys[k].row == keys[k - 1].row)
      fail(file, line, track + " has two keys on row " + std::to_string(keys[k].row) + " (expected one a row)");
    if (keys[k].row < keys[k - 1].row)
      fail(file, line, track + " has row " + std::to_string(keys[k].row) + " after row " + std::to_string(keys[k - 1].row) +
                           " (expected keys in order of their rows)");
  }
}

// The fraction closest to `v` with a denominator of at most 1000, in lowest terms.
void as_fraction(double v, int64_t& num, int64_t& den) {
  num = std::llround(v * 1000);
  den = 1000;
  const int64_t g = std::gcd(num, den);
  num /= g;
  den /= g;
}

// Each property's track, or its value from the part's scene, in track units; each part's
// palette.
void resolve(Demo& demo, const std::optional<Palette>& palette) {
  const auto track_of = [&](const std::string& name) {
    for (size_t t = 0; t < demo.tracks.size(); ++t)
      if (demo.tracks[t].name == name) return static_cast<int>(t);
    return -1;
  };
  const auto value = [&](const std::string& name, double fixed) { return DemoValue{track_of(name), to_value(fixed)}; };
  for (int a = 0; a < 3; ++a) demo.camera[a] = track_of(std::string("camera:") + "xyz"[a]);
  demo.fade = track_of("palette:fade");
  demo.flash = track_of("palette:flash");
  demo.blend = track_of("palette:blend");
  for (int r = 0; r < kRamps; ++r) demo.cycle[r] = track_of("palette:cycle." + std::to_string(r));
  for (DemoPart& part : demo.parts) {
    const SceneFile& scene = part.scene;
    part.palette = !scene.palette_path.empty() ? load_palette(scene.palette_path) : palette ? *palette : default_palette();
    for (int a = 0; a < 3; ++a) part.light[a] = value(std::string("light:") + "xyz"[a], scene.light[a]);
    part.ambient = value("scene:ambient", scene.ambient);
    part.background = value("scene:background", scene.background);
    for (const SceneObject& o : scene.objects) {
      const std::string n = o.name + ":";
      DemoObject d{value(n + "x", o.position[0]), value(n + "y", o.position[1]), value(n + "z", o.position[2]),
                   value(n + "yaw", o.angles[0]), value(n + "pitch", o.angles[1]), value(n + "roll", o.angles[2]),
                   value(n + "ramp", o.ramp), value(n + "gouraud", o.shading == Shading::Gouraud ? 1 : 0),
                   {to_value(o.spin[0]), to_value(o.spin[1]), to_value(o.spin[2])}};
      part.objects.push_back(d);
    }
  }
}

}  // namespace

const std::vector<std::string>& demo_track_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Property& p : kObjectProperties) n.push_back(std::string("OBJECT:") + p.name);
    for (const Property& p : kLightProperties) n.push_back(std::string("light:") + p.name);
    for (const Property& p : kCameraProperties) n.push_back(std::string("camera:") + p.name);
    for (const Property& p : kSceneProperties) n.push_back(std::string("scene:") + p.name);
    for (const Property& p : kPaletteProperties) n.push_back(std::string("palette:") + p.name);
    n.push_back("palette:cycle.R");
    return n;
  }();
  return names;
}

bool is_demo_text(std::string_view text) {
  for (size_t at = text.find("[[part]]"); at != std::string_view::npos; at = text.find("[[part]]", at + 1)) {
    size_t start = at;
    while (start > 0 && (text[start - 1] == ' ' || text[start - 1] == '\t')) --start;
    if (start == 0 || text[start - 1] == '\n') return true;
  }
  return false;
}

Demo parse_demo(std::string_view text, const std::string& name, Warnings& warnings) {
  const toml::table root = toml_support::parse(text, name, "a TOML demo file");
  const Reader read{name, std::filesystem::path(name).parent_path()};
  Demo demo;
  demo.source = name;
  std::optional<Palette> palette;  // every part's, unless its scene names its own
  const toml::node *parts = nullptr, *tracks = nullptr, *rocket = nullptr, *rocket_tracks = nullptr,
                   *rows_per_second = nullptr, *bpm = nullptr, *rows_per_beat = nullptr;
  for (auto&& [key, node] : root) {
    const std::string_view k = key.str();
    if (k == "rate") {
      demo.clock.rate = static_cast<int32_t>(read.integer(node, "rate", 1, 1000));
    } else if (k == "rows_per_second") {
      rows_per_second = &node;
    } else if (k == "bpm") {
      bpm = &node;
    } else if (k == "rows_per_beat") {
      rows_per_beat = &node;
    } else if (k == "palette") {
      palette = load_palette(read.path(node, "palette"));
    } else if (k == "blend_palette") {
      demo.blend_palette = load_palette(read.path(node, "blend_palette"));
    } else if (k == "fade_colour") {
      demo.fade_colour = toml_support::colour(node, name, "fade_colour");
    } else if (k == "gaps") {
      if (!node.is_boolean()) read.bad(node, "gaps is " + type_name(node) + " (expected true or false)");
      demo.gaps = node.as_boolean()->get();
    } else if (k == "part") {
      parts = &node;
    } else if (k == "track") {
      tracks = &node;
    } else if (k == "rocket") {
      rocket = &node;
    } else if (k == "rocket_tracks") {
      rocket_tracks = &node;
    } else if (k == "music") {
      demo.music = read.path(node, "music");
      demo.music_line = line_of(node);
    } else {
      read.bad(node, "unknown key '" + shown(k) +
                         "' (expected rate, rows_per_second, bpm, rows_per_beat, palette, blend_palette, "
                         "fade_colour, gaps, music, [[part]], [[track]], rocket or rocket_tracks)");
    }
  }
  // The clock: rows_per_second, or bpm * rows_per_beat / 60.
  if (rows_per_second && (bpm || rows_per_beat))
    read.bad(*rows_per_second, "rows_per_second and bpm both given (expected one of them)");
  if (rows_per_second) {
    as_fraction(read.number(*rows_per_second, "rows_per_second", 0.001, 1000), demo.clock.rows, demo.clock.seconds);
  } else if (bpm) {
    const double beats = read.number(*bpm, "bpm", 1, 1000);
    const int64_t per_beat = rows_per_beat ? read.integer(*rows_per_beat, "rows_per_beat", 1, 64) : 4;
    as_fraction(beats * static_cast<double>(per_beat) / 60, demo.clock.rows, demo.clock.seconds);
  } else if (rows_per_beat) {
    read.bad(*rows_per_beat, "rows_per_beat without bpm (expected bpm too)");
  }
  if (demo.clock.rows == 0) fail(name, 1, "rows_per_second rounds to 0 (expected at least 0.001)");

  // Parts, back to back.
  if (!parts || !parts->is_array_of_tables())
    fail(name, parts ? line_of(*parts) : toml_support::count_lines(text) + 1, "no [[part]] tables (expected at least one)");
  int64_t next = 0;
  std::vector<std::string> object_names;  // of every part
  for (const toml::node& node : *parts->as_array()) {
    const toml::table& t = *node.as_table();
    if (demo.parts.size() == static_cast<size_t>(kMaxDemoParts))
      read.bad(t, "too many parts (expected at most " + std::to_string(kMaxDemoParts) + ")");
    DemoPart part;
    part.line = line_of(t);
    part.name = "part " + std::to_string(demo.parts.size() + 1);
    part.fade_colour = demo.fade_colour;
    const toml::node *scene = nullptr, *inline_scene = nullptr, *start = nullptr, *length = nullptr;
    for (auto&& [key, value] : t) {
      const std::string_view k = key.str();
      if (k == "name") {
        const auto* s = value.as_string();
        if (!s || s->get().empty() || s->get().size() > 32) read.bad(value, "part name is not 1 to 32 characters (expected a name)");
        part.name = s->get();
      } else if (k == "scene") {
        (value.is_table() ? inline_scene : scene) = &value;
      } else if (k == "start") {
        start = &value;
      } else if (k == "length") {
        length = &value;
      } else if (k == "fade_in") {
        part.fade_in = read.integer(value, "fade_in", 0, kMaxDemoFrames);
      } else if (k == "fade_out") {
        part.fade_out = read.integer(value, "fade_out", 0, kMaxDemoFrames);
      } else if (k == "fade_colour") {
        part.fade_colour = toml_support::colour(value, name, "fade_colour");
      } else {
        read.bad(value, "unknown key '" + shown(k) +
                            "' in [[part]] (expected name, scene, start, length, fade_in, fade_out or fade_colour)");
      }
    }
    if (!length) read.bad(t, "part \"" + part.name + "\" has no length (expected length = ROWS)");
    part.length = read.integer(*length, "length", 1, kMaxDemoFrames);
    part.start = start ? read.integer(*start, "start", 0, kMaxDemoFrames) : next;
    if (part.start < next)
      read.bad(*start, "part \"" + part.name + "\" starts at row " + std::to_string(part.start) +
                           ", inside the part before, which ends at row " + std::to_string(next) + " (expected parts not to overlap)");
    if (part.start > next && !demo.gaps)
      read.bad(*start, "part \"" + part.name + "\" starts at row " + std::to_string(part.start) + ", leaving rows " +
                           std::to_string(next) + " to " + std::to_string(part.start - 1) + " empty (expected it at row " +
                           std::to_string(next) + ", or gaps = true)");
    if (part.fade_in + part.fade_out > part.length)
      read.bad(t, "part \"" + part.name + "\" fades for " + std::to_string(part.fade_in + part.fade_out) + " rows of its " +
                      std::to_string(part.length) + " (expected fade_in + fade_out at most its length)");
    next = part.start + part.length;
    if (frame_at(demo.clock, next) > kMaxDemoFrames)
      read.bad(t, "the demo runs past " + std::to_string(kMaxDemoFrames) + " frames (expected a shorter one)");
    if (!scene && !inline_scene) read.bad(t, "part \"" + part.name + "\" has no scene (expected scene = \"FILE\" or [part.scene])");
    part.scene = scene ? load_scene_file(read.path(*scene, "scene"))
                       : scene_from_table(*inline_scene->as_table(), name, line_of(*inline_scene));
    for (const SceneObject& o : part.scene.objects) object_names.push_back(o.name);
    demo.parts.push_back(std::move(part));
  }
  demo.frames = frame_at(demo.clock, demo.rows());

  // Tracks: the file's, then the Rocket project's.
  const auto unknown_track = [&](const DemoTrack& track) {
    fail(name, track.line, "unknown track \"" + shown(track.name) + "\" (expected one of " + listed(demo_track_names()) +
                               ", OBJECT an object's name)");
  };
  const auto add_track = [&](DemoTrack track, bool from_rocket) {
    const Property* property = property_of(track.name, object_names);
    if (!property && from_rocket) {
      warnings.push_back(name + ": Rocket track \"" + shown(track.name) + "\" animates nothing of this demo, left out");
      return;
    }
    if (!property) unknown_track(track);
    for (const TrackKey& k : track.keys)
      if (k.value < to_value(property->lo) || k.value > to_value(property->hi))
        fail(name, track.line, track.name + " value " + toml_support::shortest_text(static_cast<double>(k.value) / kTrackOne) +
                                   " is out of range (expected a number from " + toml_support::shortest_text(property->lo) +
                                   " to " + toml_support::shortest_text(property->hi) + ")");
    check_keys(track.keys, name, track.line, track.name);
    for (const DemoTrack& other : demo.tracks)
      if (other.name == track.name) fail(name, track.line, "a second track " + track.name + " (expected one a property)");
    if (demo.tracks.size() == static_cast<size_t>(kMaxDemoTracks))
      fail(name, track.line, "too many tracks (expected at most " + std::to_string(kMaxDemoTracks) + ")");
    demo.tracks.push_back(std::move(track));
  };
  if (tracks) {
    if (!tracks->is_array_of_tables()) read.bad(*tracks, "track is " + type_name(*tracks) + " (expected [[track]] tables)");
    for (const toml::node& node : *tracks->as_array()) {
      const toml::table& t = *node.as_table();
      DemoTrack track;
      track.line = line_of(t);
      const toml::node* keys = nullptr;
      for (auto&& [key, value] : t) {
        if (key.str() == "name") {
          if (!value.is_string()) read.bad(value, "track name is " + type_name(value) + " (expected \"GROUP:PROPERTY\")");
          track.name = value.as_string()->get();
        } else if (key.str() == "keys") {
          keys = &value;
        } else {
          read.bad(value, "unknown key '" + shown(key.str()) + "' in [[track]] (expected name or keys)");
        }
      }
      const Property* property = property_of(track.name, object_names);
      if (!property) unknown_track(track);
      if (!keys || !keys->is_array()) read.bad(keys ? *keys : t, track.name + " has no keys (expected keys = [[row, value, \"linear\"], …])");
      for (const toml::node& k : *keys->as_array()) {
        TrackKey key = read.key(k, *property, track.name);
        if (!track.keys.empty() && key.row <= track.keys.back().row) track.line = line_of(k);
        track.keys.push_back(key);
      }
      add_track(std::move(track), false);
    }
  }
  if (rocket) {
    const std::string path = read.path(*rocket, "rocket");
    for (DemoTrack& track : parse_rocket(read_file(path, kMaxRocketFileBytes), path)) {
      track.line = line_of(*rocket);
      add_track(std::move(track), true);
    }
  }
  if (rocket_tracks) {
    // BASE_NAME.track beside BASE, one a track, in the order of their names.
    const std::filesystem::path base(read.path(*rocket_tracks, "rocket_tracks"));
    const std::string prefix = base.filename().string() + "_";
    std::vector<std::filesystem::path> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(base.parent_path().empty() ? "." : base.parent_path(), error)) {
      const std::string file = entry.path().filename().string();
      if (file.size() > prefix.size() + 6 && file.starts_with(prefix) && file.ends_with(".track")) files.push_back(entry.path());
    }
    if (error) read.bad(*rocket_tracks, "cannot list the folder of " + base.string() + ": " + error.message());
    if (files.empty()) read.bad(*rocket_tracks, "no " + prefix + "*.track files beside " + base.string() + " (expected Rocket's saved tracks)");
    std::sort(files.begin(), files.end());
    for (const std::filesystem::path& f : files) {
      const std::string file = f.filename().string();
      const std::string track = rocket_track_name(file.substr(prefix.size(), file.size() - prefix.size() - 6));
      DemoTrack t = parse_rocket_track(read_file(f.string(), kMaxRocketFileBytes), f.string(), track);
      t.line = line_of(*rocket_tracks);
      add_track(std::move(t), true);
    }
  }
  resolve(demo, palette);
  return demo;
}

Demo load_demo(const std::string& path, Warnings& warnings) { return parse_demo(read_file(path), path, warnings); }

DemoMeshes load_demo_meshes(const Demo& demo, Warnings& warnings) {
  DemoMeshes out;
  for (const DemoPart& part : demo.parts) {
    SceneFile loading = part.scene;
    // An object whose shading is tracked may be drawn Gouraud: it needs vertex normals.
    for (SceneObject& o : loading.objects)
      if (std::any_of(demo.tracks.begin(), demo.tracks.end(), [&](const DemoTrack& t) { return t.name == o.name + ":gouraud"; }))
        o.shading = Shading::Gouraud;
    out.parts.push_back(load_scene_file_meshes(loading, part.palette, warnings));
  }
  return out;
}

}  // namespace mode13

namespace mode13 {
namespace {

TrackValue value_at(const Demo& demo, const DemoValue& v, int64_t frame) {
  return v.track < 0 ? v.value : track_value(demo.tracks[static_cast<size_t>(v.track)].keys, demo.clock, frame);
}

// A track value rounded to the nearest whole number, halves up, within lo..hi.
int whole(TrackValue v, int lo, int hi) {
  return static_cast<int>(std::clamp<TrackValue>((v + kTrackOne / 2) >> kTrackBits, lo, hi));
}

// 0..1 as a palette weight, 0..kBlendOne.
int weight(TrackValue v) {
  return static_cast<int>(std::clamp<TrackValue>((v * kBlendOne + kTrackOne / 2) >> kTrackBits, 0, kBlendOne));
}

}  // namespace

DemoFrame demo_frame(const Demo& demo, const DemoMeshes& meshes, int64_t frame) {
  DemoFrame out;
  const int64_t row = row_at(demo.clock, frame);
  size_t p = 0;
  while (p < demo.parts.size() && !(demo.parts[p].start <= row && row < demo.parts[p].start + demo.parts[p].length)) ++p;
  if (p == demo.parts.size()) {  // a gap: the background, in the first part's palette
    out.palette = demo.parts.front().palette;
    return out;
  }
  const DemoPart& part = demo.parts[p];
  out.part = static_cast<int>(p);
  const int64_t into = frame - frame_at(demo.clock, part.start);  // frames into the part
  TrackValue camera[3];
  for (int a = 0; a < 3; ++a) camera[a] = demo.camera[a] < 0 ? 0 : value_at(demo, {demo.camera[a], 0}, frame);
  const TrackValue light[3] = {value_at(demo, part.light[0], frame), value_at(demo, part.light[1], frame),
                               value_at(demo, part.light[2], frame)};
  const int ambient = whole(value_at(demo, part.ambient, frame), 0, kMaxShade);
  out.background = static_cast<uint8_t>(whole(value_at(demo, part.background, frame), 0, 255));
  for (size_t k = 0; k < part.objects.size(); ++k) {
    const DemoObject& o = part.objects[k];
    const Mesh& mesh = meshes.parts[p][k];
    DrawParams d;
    const auto angle = [&](const DemoValue& v, TrackValue spin) {
      return angle_from_track(v.track < 0 ? v.value + spin * into : value_at(demo, v, frame));
    };
    d.yaw = angle(o.yaw, o.spin[0]);
    d.pitch = angle(o.pitch, o.spin[1]);
    d.roll = angle(o.roll, o.spin[2]);
    // Track values of units are kPosBits fixed point already (both 16 fraction bits).
    static_assert(kTrackBits == kPosBits);
    const Vec3Pos at{static_cast<int32_t>(value_at(demo, o.x, frame) - camera[0]),
                     static_cast<int32_t>(value_at(demo, o.y, frame) - camera[1]),
                     static_cast<int32_t>(value_at(demo, o.z, frame) - camera[2])};
    d.position = at;
    d.distance = -at.z;
    if (!scene_in_range(mesh, d)) continue;  // beyond the pipeline's range: too far to see
    d.shading = value_at(demo, o.gouraud, frame) >= kTrackOne / 2 && !mesh.vertex_normals.empty() ? Shading::Gouraud
                                                                                                    : Shading::Flat;
    d.ramp = whole(value_at(demo, o.ramp, frame), 0, kRamps - 1);
    d.ambient = ambient;
    d.light.kind = part.scene.light_kind;
    if (d.light.kind == LightKind::Sun) {
      const Vec3Q12 n = normalize_q12(light[0], light[1], light[2]);
      if (n != Vec3Q12{}) d.light.direction = n;  // a sun of no length keeps the default
    } else {
      d.light.position = Vec3Pos{static_cast<int32_t>(light[0] - camera[0]), static_cast<int32_t>(light[1] - camera[1]),
                                 static_cast<int32_t>(light[2] - camera[2])};
      // A light at the object's centre has no direction: it is moved by the least step.
      if (d.light.position == at) d.light.position.x += 1;
    }
    out.items.push_back({&mesh, d});
  }
  // The palette: cycles, blend, fade, flash, then the part's own fades.
  Palette palette = part.palette;
  for (int r = 0; r < kRamps; ++r)
    if (demo.cycle[r] >= 0)
      palette = cycle_ramp(palette, r, whole(value_at(demo, {demo.cycle[r], 0}, frame), -1'000'000, 1'000'000), 1);
  if (demo.blend >= 0 && demo.blend_palette)
    palette = blend_palettes(palette, *demo.blend_palette, weight(value_at(demo, {demo.blend, 0}, frame)));
  if (demo.fade >= 0) palette = fade_palette(palette, demo.fade_colour, weight(value_at(demo, {demo.fade, 0}, frame)));
  if (demo.flash >= 0) palette = fade_palette(palette, Rgb{255, 255, 255}, weight(value_at(demo, {demo.flash, 0}, frame)));
  // Where the frame lies in the part, in 1/(rate * seconds) rows: exact, so the fades are.
  const int64_t unit = int64_t{demo.clock.rate} * demo.clock.seconds;
  const int64_t since = frame * demo.clock.rows - part.start * unit;
  const int64_t until = (part.start + part.length) * unit - frame * demo.clock.rows;
  if (since < part.fade_in * unit)
    palette = fade_palette(palette, part.fade_colour, kBlendOne - static_cast<int>(since * kBlendOne / (part.fade_in * unit)));
  if (until <= part.fade_out * unit)
    palette = fade_palette(palette, part.fade_colour, kBlendOne - static_cast<int>(until * kBlendOne / (part.fade_out * unit)));
  out.palette = std::move(palette);
  return out;
}

bool same_geometry(const DemoFrame& a, const DemoFrame& b) {
  if (a.part != b.part || a.background != b.background || a.items.size() != b.items.size()) return false;
  for (size_t k = 0; k < a.items.size(); ++k) {
    const DrawParams &p = a.items[k].params, &q = b.items[k].params;
    if (a.items[k].mesh != b.items[k].mesh || !(p.quality == q.quality) || p.pitch != q.pitch || p.yaw != q.yaw ||
        p.roll != q.roll || p.distance != q.distance || p.position != q.position || p.shading != q.shading ||
        p.light.kind != q.light.kind || p.light.position != q.light.position || p.light.direction != q.light.direction ||
        p.ambient != q.ambient || p.ramp != q.ramp || p.depth_test != q.depth_test)
      return false;
  }
  return true;
}

}  // namespace mode13
