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

// Prints load warnings as "mode13: warning: ..." on stderr.
void print_warnings(const Warnings& warnings);

}  // namespace mode13::app
