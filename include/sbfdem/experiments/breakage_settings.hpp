#pragma once
// Run-time settings of the default breakage model of the experiments (Mohr-Coulomb with a tension
// cut-off at the scaling centre, Weibull size effect and random strength; the split follows the
// failure mode: along the major compression in tension, at 45 - phi/2 to it in shear) and the model
// they make.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/stage_timer.hpp"

namespace sbfdem::experiments {

// Timed by stage_timer (whole stress checks and splits), for the experiments' stage report.
using default_breakage_model =
    breakage::stress_breakage<breakage::mohr_coulomb<>, breakage::split_by_failure_mode, stage_timer>;

struct breakage_settings {
  bool enabled = true;
  double cohesion = 3e6;            // c of the grains at the reference size [Pa]
  double friction_angle_deg = 30;   // phi of the grains [deg]
  double tensile_strength = 1.5e6;  // tension cut-off at the reference size [Pa]
  double reference_size = 0.02;     // d0 of the Weibull size effect [m]
  double weibull_modulus = 3;       // m: strength ~ (d/d0)^(-2/m), scatter of the random strength [-]
  bool random_strength = true;      // a Weibull-distributed strength per grain
  std::uint64_t seed = 1;           // of the random strengths and of the conjugate-plane draws
  std::size_t check_interval = 10;  // stresses checked every this many steps [-]
  double youngs_modulus = 50e9;     // of the grains' S-elements [Pa]
  double poisson_ratio = 0.25;      // [-]
  double min_area_fraction = 0.1;   // smallest child / parent area [-]
  double min_angle_deg = 10;        // smallest interior angle of a child [deg]
  // The grains' S-elements (breakage/grain_stress.hpp): resolved by default.
  breakage::grain_discretisation::rule discretisation = breakage::grain_discretisation::rule::resolved;
};

// The largest strength accepted [Pa].
inline constexpr double max_grain_strength = 1e12;

template <class V>
void describe(V& v, breakage_settings& b) {
  v.field("enabled", b.enabled, {"", interval::any(), "grains break (false: rigid grains)"});
  v.field("cohesion", b.cohesion,
          {"Pa", interval::open_closed(0, max_grain_strength), "Mohr-Coulomb cohesion c at the reference size"});
  v.field("friction_angle_deg", b.friction_angle_deg,
          {"deg", interval::closed_open(0, 90), "Mohr-Coulomb friction angle phi"});
  v.field("tensile_strength", b.tensile_strength,
          {"Pa", interval::open_closed(0, max_grain_strength), "tension cut-off at the reference size"});
  v.field("reference_size", b.reference_size, {"m", interval::positive(), "d0 of the Weibull size effect"});
  v.field("weibull_modulus", b.weibull_modulus,
          {"-", interval::open_closed(0, 1e3), "m: strength ~ (d/d0)^(-2/m) and the scatter of the random strength"});
  v.field("random_strength", b.random_strength, {"", interval::any(), "a Weibull-distributed strength per grain"});
  v.field("seed", b.seed, {"", interval::any(), "seed of the random strengths and of the conjugate-plane draws"});
  v.field("check_interval", b.check_interval, {"", interval::closed(1, 1e6), "stresses checked every this many steps"});
  v.field("youngs_modulus", b.youngs_modulus,
          {"Pa", interval::open_closed(0, 1e15), "Young's modulus of the grains' S-elements"});
  v.field("poisson_ratio", b.poisson_ratio, {"-", interval::open(-1, 0.5), "Poisson's ratio of the grains"});
  v.field("min_area_fraction", b.min_area_fraction,
          {"-", interval::closed_open(0, 0.5), "smallest child / parent area of a split"});
  v.field("min_angle_deg", b.min_angle_deg,
          {"deg", interval::closed_open(0, 60), "smallest interior angle of a child"});
  using rule = breakage::grain_discretisation::rule;
  v.choice("discretisation", b.discretisation,
           choice_list<rule>{
               {"resolved", rule::resolved}, {"corner_graded", rule::corner_graded}, {"uniform", rule::uniform}},
           "line elements of the grains' S-elements: resolved (order and element ends per grain shape, centre stress "
           "within about 1 % for a contact anywhere), corner_graded (cubic, graded toward the corners) or uniform "
           "(one linear element per edge, the pre-issue-11 default)");
}

// The discretisation of a rule with its default parameters.
inline breakage::grain_discretisation discretisation_of(breakage::grain_discretisation::rule r) {
  switch (r) {
    case breakage::grain_discretisation::rule::resolved:
      break;
    case breakage::grain_discretisation::rule::corner_graded:
      return breakage::grain_discretisation::corner_graded();
    case breakage::grain_discretisation::rule::uniform:
      return breakage::grain_discretisation::uniform();
  }
  return {};
}

// The breakage of `sbfdem crush`: deterministic strength (no random draw, so the breakage load is
// repeatable), stresses checked every step.
inline breakage_settings deterministic_breakage_settings() {
  breakage_settings b;
  b.random_strength = false;
  b.check_interval = 1;
  return b;
}

// The model, with `min_size` [m] as the comminution limit (grains below it never split); refuses
// settings outside their described ranges, naming the field "breakage.<name>".
inline default_breakage_model make_breakage_model(const breakage_settings& b, double min_size) {
  check_fields(b, "breakage");
  breakage::mohr_coulomb<> crit;
  crit.cohesion = b.cohesion;
  crit.friction_angle = b.friction_angle_deg * sbfdem::pi / 180;
  crit.tensile_cutoff = b.tensile_strength;
  crit.weibull = {b.reference_size, b.weibull_modulus, b.random_strength, b.seed};
  breakage::model_params mp = breakage::default_model_params();
  mp.check_interval = b.check_interval;
  mp.material = {b.youngs_modulus, b.poisson_ratio, 0.0, sbfem::plane::stress};
  mp.guards.min_size = min_size;
  mp.guards.min_area_fraction = b.min_area_fraction;
  mp.guards.min_angle = b.min_angle_deg * sbfdem::pi / 180;
  mp.discretisation = discretisation_of(b.discretisation);
  mp.on_unstable_fragments = breakage::time_step_rule::reduce_time_step;
  return default_breakage_model(crit, breakage::split_by_failure_mode{b.seed}, mp);
}

}  // namespace sbfdem::experiments
