#pragma once
// The one-line progress bar of `hstsim run` and `hstsim batch`, on stderr and only when stderr is
// a terminal (a log file or a pipe gets nothing), redrawn at most ten times a second.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

namespace hstsim::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

  /// Whether a redraw is due (enabled, and 100 ms since the last one): callers build the text
  /// only then.
  bool due() {
    if (!enabled_) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return false;
    last_ = now;
    return true;
  }
  /// Draws `fraction` in [0, 1] done, `text` after the bar.
  void update(double fraction, const std::string& text) {
    if (enabled_) draw(fraction, text);
  }
  /// The last state, and a newline.
  void done(double fraction, const std::string& text) {
    if (!enabled_) return;
    draw(fraction, text);
    std::fputc('\n', stderr);
  }

 private:
  void draw(double fraction, const std::string& text) {
    const int width = 40;
    const double f = std::clamp(fraction, 0.0, 1.0);
    const int fill = static_cast<int>(f * width);
    // \033[K clears what a longer previous line left.
    std::fprintf(stderr, "\r[%.*s%*s] %3.0f%%  %s\033[K", fill, "########################################", width - fill, "",
                 f * 100.0, text.c_str());
    std::fflush(stderr);
  }
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace hstsim::cli
