#pragma once
// mode13/timeline.hpp — a demo over time: parts (each a scene) one after another, tracks that
// animate the scene's properties, and effects on the palette (docs/demos.md). Loaded once;
// each frame is then a function of the demo and the frame number alone, computed in
// integers (track.hpp), so that frame N drawn on its own is frame N of a whole playback, on
// every compiler and CPU.
//
// CONVENTIONS
//   Time     frames at DemoClock::rate a second (70 by default, VGA mode 13h's refresh);
//            parts, fades and keys are placed in rows (GNU Rocket's unit), rows_per_second
//            of them (or bpm * rows_per_beat / 60).
//   Parts    back to back from row 0: each starts where the one before ends (or at its own
//            `start`, which may not overlap the one before, nor leave a gap unless the file
//            allows gaps: their frames are the background, index 0). A part can fade in from
//            and out to a colour over some rows, or cut.
//   Tracks   "OBJECT:PROPERTY" for an object of a part's scene (its `name`), or "light:",
//            "camera:", "scene:", "palette:" — the list is demo_track_names(); or from GNU
//            Rocket: a project file (`rocket`) or the player's BASE_NAME.track files
//            (`rocket_tracks = "BASE"`). A track applies
//            to every part whose scene has the object; its value replaces the scene's (an
//            object's angle: angles + spin * frames into the part, when not tracked).
//   Palette  each frame's: the part's palette, then `palette:cycle.R` (ramp R's shades 1..15
//            rotated), `palette:blend` (towards the demo's second palette, 0..1),
//            `palette:fade` (towards fade_colour, 0..1), `palette:flash` (towards white,
//            0..1), then the part's own fade in and out.
//   Music    `music`: a module file (music.hpp) that plays from the demo's frame 0. The
//            parser only names it; a player loads it, and its sound is then the clock.
//   Frames   DemoFrame::geometry_same: the frame draws exactly what the frame before drew
//            (only the palette may differ): a player presents the old indices with the new
//            palette instead of drawing them again.
//   Errors   LoadError "FILE:LINE: what (expected ...)".
#include <algorithm>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "mode13/mesh_data.hpp"
#include "mode13/palette.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/track.hpp"

namespace mode13 {

inline constexpr int kMaxDemoParts = 256;
inline constexpr int kMaxDemoTracks = 1024;
inline constexpr int kMaxTrackKeys = 65536;

// One track: what it animates and its keys.
struct DemoTrack {
  std::string name;  // "cube:yaw", "light:x", "palette:fade", …
  std::vector<TrackKey> keys;
  int line = 0;      // where it was defined, for messages
};

// A property's value: its track's (an index into Demo::tracks) or, with none, a fixed one.
struct DemoValue {
  int track = -1;
  TrackValue value = 0;  // without a track (an angle: at the part's first frame)
};

// An object of a part, its scene's numbers in track units: units, degrees, degrees a frame.
struct DemoObject {
  DemoValue x, y, z, yaw, pitch, roll, ramp, gouraud;
  TrackValue spin[3] = {};  // yaw, pitch, roll a frame, for untracked angles
};

struct DemoPart {
  std::string name;
  SceneFile scene;
  int64_t start = 0, length = 0;       // rows
  int64_t fade_in = 0, fade_out = 0;   // rows
  Rgb fade_colour{0, 0, 0};            // what it fades from and to
  Palette palette;                     // its scene's, or the demo's, or the built-in one
  std::vector<DemoObject> objects;     // of scene.objects, in order
  DemoValue light[3], ambient, background;
  int line = 0;
};

struct Demo {
  std::string source;
  DemoClock clock;
  std::vector<DemoPart> parts;
  std::vector<DemoTrack> tracks;
  std::optional<Palette> blend_palette;  // palette:blend's target
  Rgb fade_colour{0, 0, 0};              // palette:fade's target
  bool gaps = false;
  std::string music;                     // a module file (music.hpp), or none; its line
  int music_line = 0;
  int64_t frames = 0;                    // the frames of the whole demo
  int camera[3] = {-1, -1, -1};          // camera:x, y, z's tracks
  int fade = -1, flash = -1, blend = -1, cycle[kRamps];  // palette:…'s tracks
  Demo() { std::fill(std::begin(cycle), std::end(cycle), -1); }

  int64_t rows() const { return parts.empty() ? 0 : parts.back().start + parts.back().length; }
};

// The track names a demo may use, as patterns: OBJECT and R stand for an object's name and a
// ramp 0..15 ("OBJECT:x", …, "palette:cycle.R").
const std::vector<std::string>& demo_track_names();

// True for text with a line that begins "[[part]]": a demo file rather than a scene file.
bool is_demo_text(std::string_view text);

// Parses a demo file's text; `name` names it in messages and files are resolved against its
// folder. Rocket project files (`rocket = "FILE.rocket"`) are read through `read_file`.
Demo parse_demo(std::string_view text, const std::string& name, Warnings& warnings);
Demo load_demo(const std::string& path, Warnings& warnings);

// Reads a GNU Rocket project file (the editor's XML: <sync><tracks><track name=…><key row=…
// value=… interpolation=…/>…) into tracks, names as written.
std::vector<DemoTrack> parse_rocket(std::string_view text, const std::string& name);

// One track saved by Rocket's player, BASE_NAME.track (`bytes`, named `file` in messages),
// as the track `track`; and the track's name from its file's NAME (-XX decoded).
DemoTrack parse_rocket_track(std::string_view bytes, const std::string& file, const std::string& track);
std::string rocket_track_name(std::string_view file_name);

// The meshes of every part's scene, loaded once (load_scene_file_meshes).
struct DemoMeshes {
  std::vector<SceneMeshes> parts;
};
DemoMeshes load_demo_meshes(const Demo& demo, Warnings& warnings);

// What frame `frame` (0 <= frame < demo.frames) shows.
struct DemoFrame {
  int part = -1;                 // -1: in a gap
  std::vector<SceneItem> items;  // into the DemoMeshes
  uint8_t background = 0;
  Palette palette;
};
DemoFrame demo_frame(const Demo& demo, const DemoMeshes& meshes, int64_t frame);

// True when two frames draw the same indices: the same part, background and items.
bool same_geometry(const DemoFrame& a, const DemoFrame& b);

}  // namespace mode13
