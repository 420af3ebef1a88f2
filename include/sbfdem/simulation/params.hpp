#pragma once
// Run-time parameters of a simulation, SI units, per unit thickness (2D): the time step and its
// guard, gravity, the Verlet skin, and the contact model (law, friction, damping, each owning its
// own parameters: dem/contact_model.hpp).
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact_model.hpp"

namespace sbfdem {

// The default time_step_safety: below the smallest stable Δt / Δt_crit measured on dense packings,
// 0.279 for hexagons with local damping 0.7 (benchmarks/bench_time_step.cpp, benchmarks/RESULTS.md
// "Time step (issue 11)", docs/method.md §2.6).
inline constexpr double default_time_step_safety = 0.2;

template <class Scalar = double, class ContactModel = dem::contact_model<>>
struct simulation_params {
  using contact_model_type = ContactModel;
  Scalar time_step = Scalar(1e-6);                  // Δt [s]
  point2<Scalar> gravity = point2<Scalar>::Zero();  // [m/s^2]
  ContactModel contact{};                           // normal law, friction, damping
  Scalar skin = Scalar(-1);                         // Verlet buffer [m]; negative: 0.1 x the largest bounding radius
  // The stable limit is time_step_safety x 2 sqrt(m/k) minimised over the grains (m includes the
  // rotational inertia as I/r^2, k the contact law's stiffness bound): step() refuses a larger
  // fixed Δt; a split that lowers the limit lowers Δt to it (simulation/time_step.hpp).
  Scalar time_step_safety = Scalar(default_time_step_safety);
  bool auto_time_step = false;  // the stable step: Δt = the limit, recomputed when grains change
};

// The parameters of basic_simulation<Traits>: its scalar and its contact model.
template <class Traits>
using simulation_params_for = simulation_params<
    typename Traits::scalar_type,
    dem::contact_model<typename Traits::contact_law, typename Traits::friction, typename Traits::damping>>;

template <class Scalar = double, class ContactModel = dem::contact_model<>>
simulation_params<Scalar, ContactModel> default_simulation_params() {
  return simulation_params<Scalar, ContactModel>{};
}

template <class V, class ContactModel>
void describe(V& v, simulation_params<double, ContactModel>& p) {
  v.field("time_step", p.time_step, {"s", interval::positive(), "time step Δt"});
  v.field("gravity", p.gravity, {"m/s^2", interval::any(), "gravitational acceleration [x, y]"});
  v.object("contact", p.contact);
  v.field("skin", p.skin, {"m", interval::any(), "Verlet buffer; negative: 0.1 x the largest bounding radius"});
  v.field("time_step_safety", p.time_step_safety,
          {"-", interval::positive(), "Δt may be at most this fraction of the critical step"});
  v.field("auto_time_step", p.auto_time_step,
          {"", interval::any(), "Δt = time_step_safety x the critical step, set by the host whenever grains change"});
}

}  // namespace sbfdem
