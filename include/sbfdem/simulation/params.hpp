#pragma once
// Run-time parameters of a simulation, SI units, per unit thickness (2D).
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/params.hpp"

namespace sbfdem {

template <class Scalar = double>
struct simulation_params {
  Scalar time_step = Scalar(1e-6);                  // Δt [s]
  point2<Scalar> gravity = point2<Scalar>::Zero();  // [m/s^2]
  dem::contact_params<Scalar> contact{};            // normal law, friction, damping
  Scalar skin = Scalar(-1);  // Verlet buffer [m]; negative: 0.1 x the largest bounding radius
  // The stable limit is time_step_safety x 2 sqrt(m/k) minimised over the grains (m includes the
  // rotational inertia as I/r^2, k the contact law's stiffness bound); step() refuses a larger Δt.
  Scalar time_step_safety = Scalar(0.5);
  bool auto_time_step = false;  // instead of refusing, lower Δt to the stable limit
};

template <class Scalar = double>
simulation_params<Scalar> default_simulation_params() {
  return simulation_params<Scalar>{};
}

}  // namespace sbfdem
