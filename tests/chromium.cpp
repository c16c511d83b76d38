// chromium.cpp — headless Chromium over the DevTools pipe (chromium.hpp). Replies are found
// by their id; the few fields read ("targetId", "sessionId", "data", "value") are picked out
// of the text, which is all a test needs of JSON.
#include "chromium.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>
#include <vector>

namespace mode13::testing {
namespace {

constexpr int kReplyMs = 120000;  // a hang guard on one reply, not a time limit on the page

// The string value of "key" in `json` (the first one), "" if none.
std::string string_field(const std::string& json, const std::string& key) {
  const std::string start = "\"" + key + "\":\"";
  const size_t at = json.find(start);
  if (at == std::string::npos) return {};
  const size_t from = at + start.size();
  return json.substr(from, json.find('"', from) - from);
}

std::string base64_decode(const std::string& text) {
  std::string out;
  int bits = 0, value = 0;
  for (const char c : text) {
    const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* p = std::strchr(digits, c);
    if (c == '=' || !p || c == '\0') break;
    value = value << 6 | static_cast<int>(p - digits);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((value >> bits) & 0xff));
    }
  }
  return out;
}

}  // namespace

bool chromium_installed() { return ::access("/usr/bin/chromium", X_OK) == 0; }

Chromium::Chromium(const std::string& profile, int width, int height) : width_(width), height_(height) {
  int commands[2], replies[2];
  if (::pipe(commands) != 0 || ::pipe(replies) != 0) std::abort();
  pid_ = ::fork();
  if (pid_ == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0), ::dup2(null, 1), ::dup2(null, 2);
    ::dup2(commands[0], 3);
    ::dup2(replies[1], 4);
    for (int fd : {commands[0], commands[1], replies[0], replies[1], null})
      if (fd > 4) ::close(fd);
    std::vector<std::string> args = {
        "/usr/bin/chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--user-data-dir=" + profile, "--remote-debugging-pipe", "--hide-scrollbars", "--mute-audio",
        "--force-device-scale-factor=1", "--window-size=" + std::to_string(width) + "," + std::to_string(height),
        "about:blank"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(commands[0]);
  ::close(replies[1]);
  to_ = commands[1];
  from_ = replies[0];
  ::signal(SIGPIPE, SIG_IGN);  // a browser gone is a failed write, not the end of the test
  const std::string target = string_field(call("Target.createTarget", R"({"url":"about:blank"})", false), "targetId");
  session_ = string_field(
      call("Target.attachToTarget", R"({"targetId":")" + target + R"(","flatten":true})", false), "sessionId");
  call("Emulation.setDeviceMetricsOverride",
       R"({"width":)" + std::to_string(width_) + R"(,"height":)" + std::to_string(height_) +
           R"(,"deviceScaleFactor":1,"mobile":false})",
       true);
}

Chromium::~Chromium() {
  if (to_ >= 0) {
    const std::string close = R"({"id":999999,"method":"Browser.close"})";
    [[maybe_unused]] const ssize_t n = ::write(to_, close.c_str(), close.size() + 1);
    ::close(to_);
  }
  if (from_ >= 0) ::close(from_);
  if (pid_ > 0) {
    // Up to 30 s for it to close, then the one process this started is killed.
    for (int i = 0; i < 300; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

// Sends one command and reads messages (events, other replies) until its reply.
std::string Chromium::call(const std::string& method, const std::string& params, bool in_page) {
  const int id = ++next_id_;
  std::string message = R"({"id":)" + std::to_string(id) + R"(,"method":")" + method + R"(","params":)" + params;
  if (in_page) message += R"(,"sessionId":")" + session_ + "\"";
  message += "}";
  message.push_back('\0');
  for (size_t sent = 0; sent < message.size();) {
    const ssize_t n = ::write(to_, message.data() + sent, message.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ADD_FAILURE() << "chromium: cannot send " << method;
      return {};
    }
    sent += static_cast<size_t>(n);
  }
  const std::string reply_start = R"({"id":)" + std::to_string(id) + ",";
  for (;;) {
    const size_t end = pending_.find('\0');
    if (end != std::string::npos) {
      std::string reply = pending_.substr(0, end);
      pending_.erase(0, end + 1);
      if (!reply.starts_with(reply_start)) continue;  // an event, or a reply to another
      if (reply.find(R"("error":)") != std::string::npos) ADD_FAILURE() << "chromium: " << method << ": " << reply;
      return reply;
    }
    pollfd p{from_, POLLIN, 0};
    if (::poll(&p, 1, kReplyMs) <= 0) {
      ADD_FAILURE() << "chromium: no reply to " << method << " (hang guard)";
      return {};
    }
    char buffer[65536];
    const ssize_t n = ::read(from_, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ADD_FAILURE() << "chromium: the browser ended before its reply to " << method;
      return {};
    }
    pending_.append(buffer, static_cast<size_t>(n));
  }
}

void Chromium::open(const std::string& url) { call("Page.navigate", R"({"url":")" + url + "\"}", true); }

std::string Chromium::evaluate(const std::string& expression) {
  std::string quoted;
  for (const char c : expression) {
    if (c == '"' || c == '\\') quoted.push_back('\\');
    quoted.push_back(c);
  }
  const std::string reply =
      call("Runtime.evaluate", R"({"expression":")" + quoted + R"(","returnByValue":true})", true);
  const size_t at = reply.find(R"("value":)");
  if (at == std::string::npos) return {};
  const size_t from = at + 8;
  return reply.substr(from, reply.find('}', from) - from);
}

bool Chromium::wait_until(const std::string& expression, int tries) {
  for (int i = 0; i < tries; ++i) {
    if (evaluate("Boolean(" + expression + ")") == "true") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

std::string Chromium::screenshot() {
  return base64_decode(string_field(call("Page.captureScreenshot", R"({"format":"png"})", true), "data"));
}

}  // namespace mode13::testing
