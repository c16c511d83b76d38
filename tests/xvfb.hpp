#pragma once
// What the window tests share (test_demo, test_demo_audio): programs started with their
// output to a log and an X display of their own, waited for with a limit, and an Xvfb
// server started on a free display and stopped by its own PID however the test ends.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace mode13::testing {

// Whether `program` is an executable on PATH.
bool on_path(const std::string& program);

// Starts `args` with stdout and stderr to `log`, DISPLAY set (or removed when empty) and
// the variables of `env` set.
pid_t spawn(const std::vector<std::string>& args, const std::string& display, const std::string& log,
            const std::vector<std::pair<std::string, std::string>>& env = {});

// Waits for the child up to `limit`; its exit status (128 + signal when killed), or -1 if
// it is still running.
int wait_for(pid_t pid, std::chrono::milliseconds limit);

// An Xvfb of its own (800x600, 24 bits), stopped by its PID when the test ends, however it
// ends. `display` is empty when none could start.
struct Xvfb {
  pid_t pid = -1;
  std::string display;
  explicit Xvfb(const std::string& log);
  void stop();
  ~Xvfb() { stop(); }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
};

}  // namespace mode13::testing
