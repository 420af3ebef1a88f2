#pragma once
// The report of an experiment's run: progress to a callback, wall-clock seconds by stage and by
// kind of work (from the stage_timer profilers), warnings, and the breakage counts (criterion hits,
// splits, refusals by reason, S-elements not built, grains unbreakable) with a warning when a split
// the criterion asked for was refused or an S-element could not be built.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/experiments/stage_timer.hpp"

namespace sbfdem::experiments {

// Called with the fraction done (0..1) and a one-line status.
using progress_fn = std::function<void(double, const std::string&)>;

// x with `digits` decimals ("%.*f"), for status lines and messages.
inline std::string format_fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// Wall-clock seconds by kind of work: DEM steps, stress checks, breakage splits, output, and the
// rest of the run ("other": servo, records, the protocol's own checks). The split needs the
// stage_timer profilers (experiment_traits, default_breakage_model); with others it stays 0.
struct work_times {
  double dem = 0, stress_checks = 0, breakage = 0, output = 0, other = 0;
};

namespace detail {
template <class M>
using profiler_ref_t = decltype(std::declval<M&>().profiler());
template <class M, bool = is_detected_v<profiler_ref_t, M>>
inline constexpr bool timed_by_stage_v = false;
template <class M>
inline constexpr bool timed_by_stage_v<M, true> = std::is_same_v<profiler_ref_t<M>, stage_timer&>;
template <class M>
using stats_t = decltype(std::declval<const M&>().stats());
}  // namespace detail

// The breakage model's counters (all zero for a model without them, e.g. no_breakage).
template <class Simulation>
breakage::breakage_stats breakage_stats_of(const Simulation& sim) {
  using model = typename Simulation::breakage_model;
  if constexpr (is_detected_v<detail::stats_t, model>) {
    if constexpr (std::is_convertible_v<detail::stats_t<model>, const breakage::breakage_stats&>) {
      return sim.breakage().stats();
    }
  }
  return {};
}

class run_report {
 public:
  using clock = std::chrono::steady_clock;

  explicit run_report(progress_fn progress = {}) : progress_(std::move(progress)) {}

  // Runs f, adds its wall-clock seconds to `seconds` and returns what f returns.
  template <class F>
  static auto timed(double& seconds, F f) {
    const clock::time_point t0 = clock::now();
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      seconds += since(t0);
    } else {
      auto r = f();
      seconds += since(t0);
      return r;
    }
  }
  static double since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }

  // Progress: passes the fraction done and status() to the callback (status() is called only when
  // there is one); progress_every does so when `count` is a multiple of `every`.
  template <class Status>
  void progress(double fraction, Status status) const {
    if (progress_) progress_(fraction, status());
  }
  template <class Status>
  void progress_every(std::size_t count, std::size_t every, double fraction, Status status) const {
    if (count % every == 0) progress(fraction, status);
  }

  void warn(std::string w) { warnings_.push_back(std::move(w)); }
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  // The warnings of a resumed run's earlier part.
  void restore_warnings(std::vector<std::string> w) { warnings_ = std::move(w); }

  // The work split of `run_seconds` of loading (output excluded), output seconds apart.
  template <class Simulation>
  static work_times work(Simulation& sim, double run_seconds, double output_seconds) {
    work_times t;
    if constexpr (detail::timed_by_stage_v<Simulation>) t.dem = sim.profiler().dem_seconds();
    if constexpr (detail::timed_by_stage_v<typename Simulation::breakage_model>) {
      t.stress_checks = sim.breakage().profiler().check_seconds();
      t.breakage = sim.breakage().profiler().split_seconds();
    }
    t.output = output_seconds;
    t.other = std::max(0.0, run_seconds - t.dem - t.stress_checks - t.breakage);
    return t;
  }

  // The breakage counters at the end of a run, with a warning (breakage::summary) when a split was
  // refused or an S-element could not be built.
  template <class Simulation>
  breakage::breakage_stats breakage_counts(const Simulation& sim) {
    const breakage::breakage_stats s = breakage_stats_of(sim);
    if (s.refusals() > 0 || s.element_failures > 0) warn(breakage::summary(s));
    return s;
  }

 private:
  progress_fn progress_;
  std::vector<std::string> warnings_;
};

}  // namespace sbfdem::experiments
