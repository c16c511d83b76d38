// The window tests' processes and X server (xvfb.hpp).
#include "xvfb.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "support.hpp"

namespace mode13::testing {
namespace {

using namespace std::chrono_literals;

// The PID an X server wrote into its lock file (/tmp/.Xn-lock, the PID as text), or -1.
pid_t lock_pid(const std::string& lock) {
  try {
    return static_cast<pid_t>(std::stol(read_file(lock)));
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    if (access((dirs.substr(start, end - start) + "/" + program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& display, const std::string& log,
            const std::vector<std::pair<std::string, std::string>>& env) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(out, 1);
    dup2(out, 2);
    if (display.empty())
      unsetenv("DISPLAY");
    else
      setenv("DISPLAY", display.c_str(), 1);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(20ms);
  }
  return -1;
}

Xvfb::Xvfb(const std::string& log) {
  for (int n = 73; n < 200; ++n) {
    const std::string lock = "/tmp/.X" + std::to_string(n) + "-lock";
    const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
    if (std::filesystem::exists(lock) || std::filesystem::exists(socket)) continue;
    display = ":" + std::to_string(n);
    pid = spawn({"Xvfb", display, "-screen", "0", "800x600x24", "-nolisten", "tcp"}, "", log);
    for (int i = 0; i < 500 && !std::filesystem::exists(socket); ++i) {
      if (wait_for(pid, 20ms) != -1) {  // it exited: the display was taken after all
        pid = -1;
        break;
      }
    }
    // The socket may be another server's, started at the same moment by a test running
    // beside this one (ctest -j): the display is ours only if the lock holds our PID.
    if (pid != -1 && std::filesystem::exists(socket) && lock_pid(lock) == pid) return;
    stop();
  }
  display.clear();
}

void Xvfb::stop() {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  if (wait_for(pid, 5000ms) == -1) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  pid = -1;
}

}  // namespace mode13::testing
