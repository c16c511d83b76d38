// mode13: one executable, one subcommand per job. Exit status 0 on success, 1 for bad input
// (the message names file:line) or output that could not be written (stdout too), 2 for bad
// usage.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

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

// The first word of the command line that is no option must name a subcommand, as must the
// word after a subcommand that requires one (`mode13 palette make`): CLI11 says only "A
// subcommand is required" of a misspelt one. The message, or "" when the words are known.
std::string unknown_subcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string command = "mode13";
  for (int i = 1; i < argc && at->get_require_subcommand_min() > 0; ++i) {
    const std::string word = argv[i];
    if (word.starts_with('-')) return {};
    CLI::App* next = nullptr;
    std::string names;
    const std::vector<CLI::App*> subcommands = at->get_subcommands([](CLI::App*) { return true; });
    for (size_t k = 0; k < subcommands.size(); ++k) {
      if (subcommands[k]->get_name() == word) next = subcommands[k];
      names += (k == 0 ? "" : k + 1 == subcommands.size() ? " or " : ", ") + subcommands[k]->get_name();
    }
    if (next == nullptr)
      return command + ": unknown subcommand '" + word + "' (expected " + names + "; " + command + " --help lists them)";
    at = next;
    command += " " + word;
  }
  return {};
}

// Everything written to stdout must have arrived (a full disk, a closed file): otherwise the
// exit status is 1, not 0 with the output lost.
int check_stdout(int status) {
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;  // first: std::cout's flush would take its errno
  const int error = errno;
  std::cout.flush();
  const bool failed_before = !std::cout || std::ferror(stdout);
  if (!failed_before && !flush_failed) return status;
  std::cerr << "mode13: standard output: cannot write"
            << (flush_failed && error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << '\n';
  return status == mode13::app::kExitOk ? mode13::app::kExitBadInput : status;
}

int run(int argc, char** argv) {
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
  Command music = add_music_command(app);
#else
  Command capture = add_unavailable_command(app, "capture");
  Command demo = add_unavailable_command(app, "demo");
  Command bench = add_unavailable_command(app, "bench");
  Command palette = add_unavailable_command(app, "palette");
  Command music = add_unavailable_command(app, "music");
#endif
  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << unknown << '\n';
    return kExitUsage;
  }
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
    if (command->get_name() == "music") return music();
  }
  return kExitUsage;
}

}  // namespace

// A last resort: every error has its own message and status where it arises (run_reporting);
// an exception that reaches here is a bug, reported instead of an abort.
int main(int argc, char** argv) {
  int status = mode13::app::kExitBadInput;
  try {
    status = run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "mode13: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "mode13: internal error: " << e.what() << '\n';
  }
  return check_stdout(status);
}
