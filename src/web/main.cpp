// The browser's entry point: `mode13 demo` with the page's URL parameters as its command
// line (web/index.html turns ?shape=sphere&paused=1 into `demo --shape sphere --paused`).
// The demo's loop runs on after main returns (emscripten_set_main_loop), so the command line
// and the demo it holds live in statics.
#include <iostream>

#include "../app/commands.hpp"

int main(int argc, char** argv) {
  using namespace mode13::app;
  static CLI::App app{"mode13 in the browser: the demo, its options as URL parameters"};
  app.require_subcommand(1);
  static Command demo = add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // the page shows stderr
    return kExitUsage;
  }
  return demo();
}
