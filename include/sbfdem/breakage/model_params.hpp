#pragma once
// The breakage model's configuration (model_params: check interval, material, discretisation,
// fragment guards, what to do with fragments too small for the time step), the stages it reports
// to a profiler, and the event it reports for each split (model.hpp).
#include <array>
#include <cstddef>

#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/fallback_cuts.hpp"
#include "sbfdem/breakage/fragments.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::breakage {

// What to do when the fragments of a split would be too small for the current time step.
enum class time_step_rule {
  refuse_split,      // keep the grain whole this time (it is checked again later)
  mark_unbreakable,  // keep it whole and never check it again
  reduce_time_step,  // split; the host then lowers the time step to the new stable limit
};

// Stages of a stress check, for a benchmark's profiler (the library never reads a clock): `check`
// spans a whole checking step (it contains the others, splits included); `stress` is the loads,
// stresses and criterion of every checked grain.
enum class stage : std::size_t { contacts, elements, stress, split, check, count };

struct model_params {
  std::size_t check_interval = 1;  // k: stresses are checked every k steps
  // Elastic constants of every grain's S-element (the density comes from the grain).
  sbfem::material material{70e9, 0.25, 0.0, sbfem::plane::stress};
  // Each grain's S-element and load mapping (grain_stress.hpp): the resolved layout by default;
  // grain_discretisation::uniform() (one linear element per edge) is the pre-issue-11 choice.
  grain_discretisation discretisation{};
  fragment_guards<double> guards{};
  time_step_rule on_unstable_fragments = time_step_rule::refuse_split;
};

inline model_params default_model_params() { return model_params{}; }

// One breakage, as reported to observers.
struct breakage_event {
  dem::grain_id parent = 0;
  std::array<dem::grain_id, 2> children{};
  dem::grain<double> parent_state;                          // the parent just before the split
  double time = 0;                                          // simulation time [s]
  voigt3<double> stress = voigt3<double>::Zero();           // centre stress, world frame [Pa]
  decision<double> verdict;                                 // the criterion's decision
  geometry::line<double> cut{vec2::Zero(), vec2::UnitX()};  // the split line, world frame
  cut_origin rule = cut_origin::split_rule;                 // which candidate cut made it (fallback_cuts.hpp)
};

}  // namespace sbfdem::breakage
