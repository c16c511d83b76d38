// mode13: one executable, one subcommand per job. Exit status 0 on success, 1 for bad input
// (the message names file:line), 2 for bad usage.
#include <iostream>

#include "commands.hpp"
#include "mode13/version.hpp"

namespace {

#if !defined(MODE13_PLATFORM)
// A build without the platform layer (MODE13_BUILD_PLATFORM=OFF) still knows the other
// subcommands' names, and says why they cannot run (a usage error: this build lacks them).
mode13::app::Command add_unavailable_command(CLI::App& app, const std::string& name) {
  CLI::App* c = app.add_subcommand(name, "not in this build (MODE13_BUILD_PLATFORM=OFF)");
  c->allow_extras();
  return [name] {
    std::cerr << "mode13 " << name
              << ": not in this build: it was built without the platform layer (MODE13_BUILD_PLATFORM=OFF)\n";
    return mode13::app::kExitUsage;
  };
}
#endif

}  // namespace

int main(int argc, char** argv) {
  using namespace mode13::app;
  CLI::App app{"mode13 — an integer-only, DOS-style 3D demo engine (320x200, 256 colours)"};
  app.set_version_flag("--version", std::string("mode13 ") + mode13::kVersionString);
  app.require_subcommand(1);
  Command render = add_render_command(app);
#if defined(MODE13_PLATFORM)
  Command capture = add_capture_command(app);
  Command demo = add_demo_command(app);
  Command bench = add_bench_command(app);
  Command palette = add_palette_command(app);
#else
  Command capture = add_unavailable_command(app, "capture");
  Command demo = add_unavailable_command(app, "demo");
  Command bench = add_unavailable_command(app, "bench");
  Command palette = add_unavailable_command(app, "palette");
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  for (CLI::App* command : app.get_subcommands()) {
    if (command->get_name() == "render") return render();
    if (command->get_name() == "capture") return capture();
    if (command->get_name() == "demo") return demo();
    if (command->get_name() == "bench") return bench();
    if (command->get_name() == "palette") return palette();
  }
  return kExitUsage;
}
