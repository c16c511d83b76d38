#pragma once
// The subcommands of the mode13 executable. Each adds itself to the command line and
// returns the callback that runs it once the line is parsed; a callback returns the exit
// status (0 ok, 1 bad input) and reports through stderr.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mode13/scene.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/timeline.hpp"

namespace mode13::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

using Command = std::function<int()>;

// The folder of the run-time files (meshes, palettes, scene files), found relative to the
// executable: DATADIR/mode13 of an installed copy, share/mode13 beside it in the build tree.
// Empty when there is none.
std::string data_dir();

// Runs a subcommand's body and turns what it throws into the exit status, reported on
// stderr: bad input (LoadError, IoError — the message names file:line) and a failing GL
// exit 1; options that cannot be used together (std::invalid_argument) exit 2.
int run_reporting(const std::string& command, const std::function<int()>& body);

// Checks of option values, for every subcommand (a failure is a usage error, exit 2):
//   finite_range  a number within low..high; NaN and +-Inf are refused (CLI::Range lets NaN
//                 through: every comparison with it is false)
//   not_empty     a file or folder name, which cannot be empty ("--out: empty path")
CLI::Validator finite_range(double low, double high);
CLI::Validator not_empty();

// The scene options of docs/design.md, shared by every subcommand that draws.
void add_scene_options(CLI::App& command, SceneOptions& options);

// --scene FILE.toml (scene_file.hpp), excluding every option of add_scene_options (call it
// after them). With `positional`, the file may also be given as the command's one
// positional argument (`mode13 demo SCENE.toml`).
void add_scene_file_option(CLI::App& command, std::string& path, bool positional = false);

// The demo's live changes to a scene file, applied to every object alike.
struct LiveView {
  double spin = 0;                 // spin frames, fractional (the clock's)
  Vec3d turn = {0, 0, 0};          // yaw, pitch, roll added, degrees (the mouse drag)
  int ambient = 3;                 // in place of the file's
  LightKind light_kind = LightKind::Sun;
  Vec3d light = {-1, 1, 1};        // in place of the file's
  std::optional<Shading> shading;  // every object's, else each object's own
};

// What a drawing subcommand draws: the scene file when `scene_path` is set, else the one
// object of the scene options (drawn by render_frame, exactly as before scene files).
// Loading throws LoadError / IoError as the loaders do.
class FrameSource {
 public:
  // With `any_shading`, every object's mesh gets vertex normals, flat ones too, so that a
  // LiveView may draw it Gouraud (the demo's F); else only Gouraud objects get them.
  FrameSource(const SceneOptions& options, const std::string& scene_path, Warnings& warnings,
              bool any_shading = false);
  // Clears the frame and draws spin frame `frame_index` into it.
  DrawStats render(int frame_index, Frame& frame, DepthBuffer& depth, Workspace& work) const;
  const Palette& palette() const { return palette_; }
  // Scene files only: the skips of SceneSkips (on unless turned off).
  void set_skips(bool on) { skips_.bounds = skips_.relight = skips_.background = on; }
  // What the analysis of the scene can skip, one line each (the --explain text).
  std::string explain() const;

  // Scene files only, for the demo and the bench, which build a frame's objects apart from
  // drawing them: render(i) is render_items(items(i)).
  bool from_file() const { return from_file_; }
  const SceneFile& file() const { return file_; }
  // The objects of spin frame `frame_index` (scene_items).
  std::vector<SceneItem> items(int frame_index) const;
  // The objects as `view` shows them. LoadError for an impossible light (scene_items).
  // view.shading Gouraud needs the source made with any_shading (std::logic_error if not).
  std::vector<SceneItem> items(const LiveView& view) const;
  // Clears the frame to the file's background and draws `items` with the skips set.
  DrawStats render_items(std::span<const SceneItem> items, Frame& frame, DepthBuffer& depth,
                         Workspace& work) const;

 private:
  SceneSkips skips_{.bounds = true, .relight = true, .background = true};
  const SceneOptions& options_;
  bool from_file_ = false;
  SceneFile file_;
  SceneMeshes meshes_;  // a scene file's, or the one object's
  std::vector<MaterialRamp> material_ramps_;  // the one object's (not a scene file's)
  Palette palette_;
};

// A demo file played frame by frame: each frame drawn only when its geometry changed,
// re-presented when only its palette did, skipped when neither did (timeline.hpp).
class DemoPlayer {
 public:
  enum class Step { Drawn, Presented, Skipped };
  // With `skips` false every frame is drawn (the frames are the same).
  DemoPlayer(const std::string& path, Warnings& warnings, bool skips = true);
  // Makes frame `n` (0 <= n < demo().frames) the one shown; frame() holds its indices.
  Step show(int64_t n);
  const Demo& demo() const { return demo_; }
  const Frame& frame() const { return *frame_; }
  const Palette& palette() const { return last_.palette; }
  // 64-bit FNV-1a of the shown frame's indices and then its palette.
  uint64_t hash() const;
  // Per part, how many frames shown so far were drawn, re-presented and skipped.
  std::string explain() const;

 private:
  struct Counts {
    int64_t drawn = 0, presented = 0, skipped = 0;
  };
  Demo demo_;
  DemoMeshes meshes_;
  std::unique_ptr<Frame> frame_;
  std::unique_ptr<DepthBuffer> depth_;
  Workspace work_;
  DemoFrame last_;
  bool shown_ = false;
  bool skips_ = true;
  std::vector<Counts> counts_;  // per part, then the gaps
};

// `mode13 render --demo`: frame `frame` alone to --out / --indices / --hash; with `hashes`,
// every frame's "FRAME HASH" of a whole playback to that file; with `explain`, the counts.
struct RenderDemo {
  std::string path;
  int64_t frame = 0;
  std::string hashes, out, indices;
  bool hash = false, explain = false, skips = true;
};
int render_demo(const RenderDemo& options);

// `mode13 demo DEMO.toml`: the demo file in a window (demo_play.cpp).
struct PlayDemo {
  std::string path;
  int64_t start_frame = 0;
  double quit_after = 0;  // seconds; 0: never
  bool paused = false, no_overlay = false;
  bool mute = false;       // --mute: no sound, the window's clock
  std::string log_frames;  // --log-frames: "FRAME SAMPLE" a frame shown, written at the end
  double stall = 0;        // --stall (for tests): seconds slept after each frame shown
};
int play_demo(const PlayDemo& options);

// --explain and --no-skips, for the subcommands that draw through a FrameSource.
struct SkipOptions {
  bool explain = false;   // print what the scene's analysis skips
  bool no_skips = false;  // draw every object fully (the frames are the same)
};
void add_skip_options(CLI::App& command, SkipOptions& options);
// Sets the source's skips from the options and prints its explain() text when asked.
void apply_skip_options(FrameSource& source, const SkipOptions& options);

Command add_render_command(CLI::App& app);
Command add_capture_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_palette_command(CLI::App& app);
Command add_music_command(CLI::App& app);

// The spin's pace in real time: the demo advances this many spin frames (docs/design.md) a
// second, and a captured GIF shows each frame for 1/50 s, so both turn at the same speed.
inline constexpr int kSpinFramesPerSecond = 50;
inline constexpr int kGifDelayCs = 100 / kSpinFramesPerSecond;

// Prints load warnings as "mode13: warning: ..." on stderr.
void print_warnings(const Warnings& warnings);

}  // namespace mode13::app
