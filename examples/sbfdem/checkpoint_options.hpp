// Checkpoints of the sbfdem subcommands: the options (--checkpoint-every N, --checkpoint-interval S,
// --resume), when a checkpoint is due, and the stop request of SIGINT/SIGTERM (a run ends after
// its current step with a checkpoint written and its outputs flushed, then says how to resume).
// The signal flag is the program's state, never the library's. Files: io/checkpoint.hpp.
#pragma once
#include <chrono>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/io/checkpoint_file.hpp"

namespace sbfdem::cli {

struct checkpoint_options {
  std::optional<std::uint64_t> every;  // a checkpoint every N steps
  std::optional<double> interval;      // a checkpoint every S seconds of wall-clock time
  std::string resume;                  // continue from this checkpoint (run: a file; biaxial, crush: DIR)
};

inline constexpr const char* checkpoint_usage = "[--checkpoint-every N | --checkpoint-interval S] [--resume FILE]";
inline constexpr const char* checkpoint_usage_dir = "[--checkpoint-every N | --checkpoint-interval S] [--resume DIR]";

// The options' help: `resume_argument` is FILE or DIR, `resume_note` what --resume needs besides.
inline std::string checkpoint_help(const std::string& resume_argument, const std::string& resume_note) {
  return "  --checkpoint-every N      write a checkpoint every N steps\n"
         "  --checkpoint-interval S   write a checkpoint every S seconds of wall-clock time\n"
         "  --resume " +
         resume_argument + std::string(17 - resume_argument.size(), ' ') +
         "continue a stopped run bit for bit, appending to its outputs\n"
         "                            (" +
         resume_note +
         ")\n"
         "  SIGINT or SIGTERM ends a run after the current step with a checkpoint written.\n";
}

// Consumes argv[i] (and its value) when it is a checkpoint option: true then, false otherwise.
// Throws config_error for a missing or bad value, or both --checkpoint-every and -interval.
inline bool parse_checkpoint_option(int argc, char** argv, int& i, checkpoint_options& o) {
  const std::string a = argv[i];
  if (a != "--checkpoint-every" && a != "--checkpoint-interval" && a != "--resume") return false;
  if (i + 1 >= argc) throw config_error(a + ": missing value");
  const std::string v = argv[++i];
  std::size_t used = 0;
  try {
    if (a == "--resume") {
      o.resume = v;
    } else if (a == "--checkpoint-every") {
      const unsigned long long n = std::stoull(v, &used);
      if (used != v.size() || n == 0 || v[0] == '-') throw std::invalid_argument(v);
      o.every = n;
    } else {
      const double s = std::stod(v, &used);
      if (used != v.size() || !(s > 0) || !(s < 1e9)) throw std::invalid_argument(v);
      o.interval = s;
    }
  } catch (const std::logic_error&) {
    throw config_error(a + ": expected " +
                       (a == "--checkpoint-every" ? "a whole number of steps >= 1" : "seconds > 0") + ", got '" + v +
                       "'");
  }
  if (o.every && o.interval) throw config_error("--checkpoint-every and --checkpoint-interval: give one of them");
  return true;
}

// The signal that asked the run to stop (SIGINT or SIGTERM), or 0.
inline volatile std::sig_atomic_t stop_signal = 0;

inline void request_stop(int signal) { stop_signal = signal; }

// From now on SIGINT and SIGTERM ask the run to stop after its current step.
inline void install_stop_handlers() {
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
}
inline bool stop_requested() { return stop_signal != 0; }
inline const char* stop_signal_name() { return stop_signal == SIGINT ? "SIGINT" : "SIGTERM"; }
// The exit status of a run stopped by a signal: 128 + the signal, as a shell reports it.
inline int stopped_status() { return 128 + int(stop_signal); }

// When a checkpoint is due: every N steps, or once S seconds have passed since the last one.
class checkpoint_schedule {
 public:
  using clock = std::chrono::steady_clock;
  explicit checkpoint_schedule(const checkpoint_options& o) : o_(o), last_(clock::now()) {}
  bool due(std::uint64_t step) const {
    if (o_.every) return step % *o_.every == 0;
    if (o_.interval) return std::chrono::duration<double>(clock::now() - last_).count() >= *o_.interval;
    return false;
  }
  void written() { last_ = clock::now(); }

 private:
  checkpoint_options o_;
  clock::time_point last_;
};

// One section of the program's own, for io::save_checkpoint.
inline io::checkpoint_sections named_section(std::string name, std::vector<unsigned char> bytes) {
  io::checkpoint_sections s;
  s.add(std::move(name), std::move(bytes));
  return s;
}

}  // namespace sbfdem::cli
