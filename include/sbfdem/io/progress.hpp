#pragma once
// A one-line progress bar with elapsed time and an estimate of the time left, redrawn at most ten
// times a second; silent when the stream is not a terminal (logs and pipes stay clean).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#if __has_include(<unistd.h>)
#include <unistd.h>
#endif

namespace sbfdem::io {

// Whether standard output is a terminal.
inline bool stdout_is_terminal() {
#if __has_include(<unistd.h>)
  return isatty(fileno(stdout)) != 0;
#else
  return false;
#endif
}

// m:ss (or h:mm:ss) for a duration in seconds.
inline std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// "[#####.....]  50.0 %  elapsed 0:10  left 0:10  <status>": the time left assumes a constant rate.
inline std::string format_progress(double fraction, double elapsed_s, const std::string& status, int width = 30) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int filled = int(f * width);
  std::string bar = "[" + std::string(std::size_t(filled), '#') + std::string(std::size_t(width - filled), '.') + "]";
  char pct[16];
  std::snprintf(pct, sizeof pct, " %5.1f %%", 100 * f);
  std::string left = f > 0 ? format_duration(elapsed_s * (1 - f) / f) : std::string("?");
  return bar + pct + "  elapsed " + format_duration(elapsed_s) + "  left " + left +
         (status.empty() ? "" : "  " + status);
}

class progress_bar {
 public:
  using clock = std::chrono::steady_clock;

  progress_bar(std::ostream& out, bool enabled) : out_(out), enabled_(enabled), start_(clock::now()) {}

  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

  // Redraws the line (throttled to 10 Hz) with the fraction done and a status text.
  void update(double fraction, const std::string& status) {
    if (!enabled_) return;
    const clock::time_point now = clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    out_ << '\r' << format_progress(fraction, elapsed(), status) << "\033[K" << std::flush;
  }

  // Ends the line so that what follows starts on a fresh one.
  void finish() {
    if (enabled_ && drawn_) out_ << '\n' << std::flush;
    drawn_ = false;
  }

 private:
  std::ostream& out_;
  bool enabled_;
  clock::time_point start_, last_{};
  bool drawn_ = false;
};

}  // namespace sbfdem::io
