#pragma once
// Wall-clock seconds by stage for the experiments' reports: a profiler for both the simulation
// (every DEM stage of a step: a few clock reads per step) and the breakage model (whole stress
// checks and splits only: two clock reads per checking step, none per grain, so the timing costs
// nothing measurable). The library itself never reads a clock; the experiments opt in.
#include <array>
#include <chrono>
#include <cstddef>

#include "sbfdem/breakage/model.hpp"
#include "sbfdem/dem/profiler.hpp"

namespace sbfdem::experiments {

class stage_timer {
 public:
  using clock = std::chrono::steady_clock;

  void begin(dem::stage s) { started_[index(s)] = clock::now(); }
  void end(dem::stage s) { add(index(s)); }
  void begin(breakage::stage s) {
    if (const std::size_t i = index(s); i != none) started_[i] = clock::now();
  }
  void end(breakage::stage s) {
    if (const std::size_t i = index(s); i != none) add(i);
  }

  // Seconds in a DEM stage (broad phase, grain contacts, wall contacts, integration).
  double seconds(dem::stage s) const { return seconds_[index(s)]; }
  double dem_seconds() const {
    double t = 0;
    for (std::size_t i = 0; i < dem_stages; ++i) t += seconds_[i];
    return t;
  }
  // Seconds in stress checks (contacts -> stresses -> criterion, splits excluded) and in splits.
  double check_seconds() const { return seconds_[dem_stages] - seconds_[dem_stages + 1]; }
  double split_seconds() const { return seconds_[dem_stages + 1]; }

 private:
  static constexpr std::size_t dem_stages = std::size_t(dem::stage::count);
  static constexpr std::size_t none = std::size_t(-1);
  static std::size_t index(dem::stage s) { return std::size_t(s); }
  static std::size_t index(breakage::stage s) {
    return s == breakage::stage::check ? dem_stages : s == breakage::stage::split ? dem_stages + 1 : none;
  }
  void add(std::size_t i) { seconds_[i] += std::chrono::duration<double>(clock::now() - started_[i]).count(); }

  std::array<double, dem_stages + 2> seconds_{};
  std::array<clock::time_point, dem_stages + 2> started_{};
};

}  // namespace sbfdem::experiments
