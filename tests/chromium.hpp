#pragma once
// Headless Chromium driven through the DevTools protocol over a pipe (--remote-debugging-pipe:
// commands on the browser's fd 3, replies on its fd 4, each a JSON text ended by a NUL), so a
// test can wait for what a page says before it takes a screenshot — `--screenshot` takes one
// when the load ends, which is before a video has seeked.
#include <string>

namespace mode13::testing {

bool chromium_installed();

class Chromium {
 public:
  // Starts /usr/bin/chromium headless (no GPU, no network services, a fresh profile in
  // `profile`) with a page of width x height CSS pixels at scale 1.
  Chromium(const std::string& profile, int width, int height);
  ~Chromium();  // closes the browser and waits for it
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  // Opens `url` in the one tab.
  void open(const std::string& url);
  // The value of `expression` in the page as JSON text ("" while the page has none, e.g.
  // during a navigation).
  std::string evaluate(const std::string& expression);
  // Polls `expression` every 100 ms until it is true; false if it is not after `tries`.
  bool wait_until(const std::string& expression, int tries = 1200);
  // A PNG of the page's viewport.
  std::string screenshot();

 private:
  std::string call(const std::string& method, const std::string& params, bool in_page);
  int width_, height_;
  int to_ = -1, from_ = -1;
  int pid_ = -1;
  int next_id_ = 0;
  std::string session_;
  std::string pending_;  // bytes read past the last message
};

}  // namespace mode13::testing
