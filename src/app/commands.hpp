#pragma once
// The subcommands of the mode13 executable. Each adds itself to the command line and
// returns the callback that runs it once the line is parsed; a callback returns the exit
// status (0 ok, 1 bad input) and reports through stderr.
#include <functional>

#include <CLI/CLI.hpp>

#include "mode13/scene.hpp"

namespace mode13::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

using Command = std::function<int()>;

// The scene options of DESIGN.md, shared by every subcommand that draws.
void add_scene_options(CLI::App& command, SceneOptions& options);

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
