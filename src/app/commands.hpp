#pragma once
// The subcommands of the mode13 executable. Each adds itself to the command line and
// returns the callback that runs it once the line is parsed; a callback returns the exit
// status (0 ok, 1 bad input) and reports through stderr.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mode13/scene.hpp"
#include "mode13/scene_file.hpp"

namespace mode13::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

using Command = std::function<int()>;

// Runs a subcommand's body and turns what it throws into the exit status, reported on
// stderr: bad input (LoadError, IoError — the message names file:line) and a failing GL
// exit 1; options that cannot be used together (std::invalid_argument) exit 2.
int run_reporting(const std::string& command, const std::function<int()>& body);

// The scene options of DESIGN.md, shared by every subcommand that draws.
void add_scene_options(CLI::App& command, SceneOptions& options);

// --scene FILE.toml (scene_file.hpp), excluding every option of add_scene_options (call it
// after them).
void add_scene_file_option(CLI::App& command, std::string& path);

// What a drawing subcommand draws: the scene file when `scene_path` is set, else the one
// object of the scene options (drawn by render_frame, exactly as before scene files).
// Loading throws LoadError / IoError as the loaders do.
class FrameSource {
 public:
  FrameSource(const SceneOptions& options, const std::string& scene_path, Warnings& warnings);
  // Clears the frame and draws spin frame `frame_index` into it.
  DrawStats render(int frame_index, Frame& frame, DepthBuffer& depth, Workspace& work) const;
  const Palette& palette() const { return palette_; }
  // Scene files only: the skips of SceneSkips (on unless turned off).
  void set_skips(bool on) { skips_.bounds = skips_.relight = on; }
  // What the analysis of the scene can skip, one line each (the --explain text).
  std::string explain() const;

 private:
  SceneSkips skips_{.bounds = true, .relight = true};
  const SceneOptions& options_;
  bool from_file_ = false;
  SceneFile file_;
  std::vector<Mesh> meshes_;
  Palette palette_;
};

Command add_render_command(CLI::App& app);
Command add_capture_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_palette_command(CLI::App& app);

// The spin's pace in real time: the demo advances this many spin frames (DESIGN.md) a
// second, and a captured GIF shows each frame for 1/50 s, so both turn at the same speed.
inline constexpr int kSpinFramesPerSecond = 50;
inline constexpr int kGifDelayCs = 100 / kSpinFramesPerSecond;

// Prints load warnings as "mode13: warning: ..." on stderr.
void print_warnings(const Warnings& warnings);

}  // namespace mode13::app
