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
#include "sbfdem/core/math.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/stage_timer.hpp"

namespace sbfdem::experiments {

// Timed by stage_timer (whole stress checks and splits), for the experiments' stage report.
using default_breakage_model =
    breakage::stress_breakage<breakage::mohr_coulomb<>, breakage::split_by_failure_mode, stage_timer>;

struct breakage_settings {
  bool enabled = true;
  double cohesion = 3e6;             // c of the grains at the reference size [Pa]
  double friction_angle_deg = 30;    // phi of the grains [deg]
  double tensile_strength = 1.5e6;   // tension cut-off at the reference size [Pa]
  double reference_size = 0.02;      // d0 of the Weibull size effect [m]
  double weibull_modulus = 3;        // m: strength ~ (d/d0)^(-2/m), scatter of the random strength [-]
  bool random_strength = true;       // a Weibull-distributed strength per grain
  std::uint64_t seed = 1;            // of the random strengths and of the conjugate-plane draws
  std::size_t check_interval = 10;   // stresses checked every this many steps [-]
  double youngs_modulus = 50e9;      // of the grains' S-elements [Pa]
  double poisson_ratio = 0.25;       // [-]
  double min_area_fraction = 0.1;    // smallest child / parent area [-]
  double min_angle_deg = 10;         // smallest interior angle of a child [deg]
};

// The model, with `min_size` [m] as the comminution limit (grains below it never split).
inline default_breakage_model make_breakage_model(const breakage_settings& b, double min_size) {
  const auto need = [](bool ok, const char* field, const char* what) {
    if (!ok) throw invalid_parameter(std::string("breakage.") + field + ": " + what);
  };
  need(b.cohesion > 0, "cohesion", "must be > 0 [Pa]");
  need(b.friction_angle_deg >= 0 && b.friction_angle_deg < 90, "friction_angle_deg", "must be within [0, 90)");
  need(b.tensile_strength > 0, "tensile_strength", "must be > 0 [Pa]");
  need(b.reference_size > 0, "reference_size", "must be > 0 [m]");
  need(b.weibull_modulus > 0, "weibull_modulus", "must be > 0");
  need(b.check_interval >= 1, "check_interval", "must be >= 1");
  need(b.youngs_modulus > 0, "youngs_modulus", "must be > 0 [Pa]");
  need(b.poisson_ratio > -1 && b.poisson_ratio < 0.5, "poisson_ratio", "must be within (-1, 0.5)");
  need(b.min_area_fraction >= 0 && b.min_area_fraction < 0.5, "min_area_fraction", "must be within [0, 0.5)");
  need(b.min_angle_deg >= 0 && b.min_angle_deg < 60, "min_angle_deg", "must be within [0, 60)");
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
  mp.on_unstable_fragments = breakage::time_step_rule::reduce_time_step;
  return default_breakage_model(crit, breakage::split_by_failure_mode{b.seed}, mp);
}

}  // namespace sbfdem::experiments
