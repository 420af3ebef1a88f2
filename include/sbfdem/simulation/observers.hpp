#pragma once
// Run-time callbacks for output without touching the core; each list is invoked only when
// non-empty.
#include <functional>
#include <vector>

#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"

namespace sbfdem {

template <class Simulation, class Scalar>
struct observer_lists {
  std::vector<std::function<void(const Simulation&)>> step;  // after each completed step
  std::vector<std::function<void(const Simulation&, const dem::contact<Scalar>&)>> contact;
  std::vector<std::function<void(const Simulation&, dem::grain_id)>> grain_added;
  std::vector<std::function<void(const Simulation&, dem::grain_id)>> grain_removed;
  // After replace_grain (a split): the parent's id and its children's ids. The removal and the
  // additions have been reported to grain_removed and grain_added before.
  std::vector<std::function<void(const Simulation&, dem::grain_id, const std::vector<dem::grain_id>&)>> grain_replaced;
};

// Counters of the work done (cumulative unless marked current).
struct simulation_stats {
  unsigned long long steps = 0;
  unsigned long long force_evaluations = 0;
  unsigned long long broad_phase_rebuilds = 0;
  unsigned long long narrow_phase_tests = 0;  // candidate pairs tested, all steps
  unsigned long long candidate_pairs = 0;     // current Verlet list size
  unsigned long long contacts = 0;            // current active contacts (grain and wall)
  unsigned long long engulfed_contacts = 0;   // current contacts with one body wholly inside the other
  unsigned long long engulfed_pushes = 0;     // force evaluations of such contacts, all steps
  unsigned long long grains_added = 0;
  unsigned long long grains_removed = 0;
  unsigned long long time_step_reductions = 0;  // splits after which the host lowered Δt
};

}  // namespace sbfdem
