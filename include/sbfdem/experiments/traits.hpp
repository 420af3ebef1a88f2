#pragma once
// The traits the experiments run on: rigid grains with Cundall's local damping for quasi-static
// loading, the DEM stages timed for the run report (stage_timer), and the same with the default
// breakage model (breakage_settings.hpp). Each protocol names its own traits from these.
#include "sbfdem/body/deformable.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/stage_timer.hpp"
#include "sbfdem/simulation/params.hpp"
#include "sbfdem/simulation/traits.hpp"

namespace sbfdem::experiments {

struct experiment_traits : default_traits<> {
  using damping = dem::local_damping;
  using profiler = stage_timer;
};

struct breakable_experiment_traits : experiment_traits {
  using breakage_model = default_breakage_model;
};

// The same traits with deformable grains (body/deformable.hpp; the experiments' "body": "deformable").
template <class Traits>
struct with_deformable_grains : Traits {
  using body_model = body::deformable;
};

// The host parameters of an experiment: its contact model, and Δt lowered by the host when
// fragments need it.
template <class Traits>
simulation_params_for<Traits> host_params(const typename simulation_params_for<Traits>::contact_model_type& contact) {
  simulation_params_for<Traits> p;
  p.contact = contact;
  p.auto_time_step = true;
  return p;
}

// The time step of an experiment: the host owns Δt (simulation/time_step.hpp); an experiment only
// chooses the safety factor `fraction` of the host's critical step, and the host sets Δt to that
// limit now and lowers it when fragments need it (auto_time_step). The one place the experiments
// (biaxial, crushing, the examples) touch the time step.
template <class Simulation>
void set_time_step(Simulation& sim, double fraction) {
  sim.params().time_step_safety = fraction;
  sim.check_time_step();
}

}  // namespace sbfdem::experiments
