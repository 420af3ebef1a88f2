#pragma once
// Diagnostics of a simulation state: the energy account with the kinetic energy of now, the linear
// and angular momenta, the work of the walls over a step, and a hash of the whole state (grains,
// walls, time) for bitwise determinism checks; the check that the state is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/wall.hpp"

namespace sbfdem {

// `running` (work and dissipation so far, elastic energy of the last force evaluation) with the
// grains' kinetic energy now.
template <class S>
dem::energy_account<S> with_kinetic_energy(dem::energy_account<S> running, const std::vector<dem::grain<S>>& grains) {
  for (const dem::grain<S>& g : grains) {
    running.kinetic_translational += g.mass * g.velocity.squaredNorm() / S(2);
    running.kinetic_rotational += g.inertia * g.angular_velocity * g.angular_velocity / S(2);
  }
  return running;
}

// The strain and the deformation kinetic energy of deformable grains [J/m] (body/deformable.hpp;
// zero for rigid grains): with the account above, energy().total() + this total() is conserved up
// to the integrator's error.
struct deformation_energy {
  double strain = 0;
  double kinetic = 0;
  double total() const { return strain + kinetic; }
};

template <class S>
point2<S> linear_momentum(const std::vector<dem::grain<S>>& grains) {
  point2<S> p = point2<S>::Zero();
  for (const dem::grain<S>& g : grains) p += g.mass * g.velocity;
  return p;
}

// About the origin.
template <class S>
S angular_momentum(const std::vector<dem::grain<S>>& grains) {
  S l(0);
  for (const dem::grain<S>& g : grains) l += g.mass * cross<S>(g.position, g.velocity) + g.inertia * g.angular_velocity;
  return l;
}

// Adds the work of the walls on the grains over a step of dt to the account, wall by wall: the
// trapezoid of each wall's force (before and after the step) over its displacement.
template <class S>
void add_wall_work(dem::energy_account<S>& e, const std::vector<dem::wall<S>>& walls,
                   const std::vector<point2<S>>& force_before, S dt) {
  for (std::size_t k = 0; k < walls.size(); ++k)
    e.work_walls -= (force_before[k] + walls[k].force).dot(walls[k].velocity) * dt / S(2);
}

// FNV-1a over the bits of the time and of every grain's id, position, velocity, angle and angular
// velocity (storage order) and every wall's end points.
template <class S>
std::uint64_t state_hash(S time, const std::vector<dem::grain<S>>& grains, const std::vector<dem::wall<S>>& walls) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const auto& x) {
    unsigned char b[sizeof(x)];
    std::memcpy(b, &x, sizeof(x));
    for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
  };
  mix(time);
  for (const dem::grain<S>& g : grains) {
    mix(g.id);
    for (int k = 0; k < 2; ++k) mix(g.position[k]), mix(g.velocity[k]);
    mix(g.angle);
    mix(g.angular_velocity);
  }
  for (const dem::wall<S>& w : walls)
    for (int k = 0; k < 2; ++k) mix(w.a[k]), mix(w.b[k]);
  return h;
}

namespace detail {
// Throws numerical_error "step 12 (t = 0.001 s): grain 3: angular velocity is not finite (inf)".
template <class S>
void require_finite(bool finite, std::uint64_t step, S time, const std::string& who, const char* quantity, S value) {
  if (finite) return;
  std::ostringstream s;
  s.precision(6);
  s << "step " << step << " (t = " << time << " s): " << who << ": " << quantity << " is not finite (" << value
    << "); the run is stopped";
  throw numerical_error(s.str());
}
}  // namespace detail

// Refuses a state that is no longer finite, naming the step, the grain (by id) or wall and the
// quantity: the grains' positions, angles, velocities, forces, torques and kinetic energies (which
// overflow first: m v^2 / 2), the walls' end points, velocities and forces. O(grains + walls): meant
// for an output cadence (nothing written from a non-finite state), not for every step.
template <class S>
void check_finite_state(const std::vector<dem::grain<S>>& grains, const std::vector<dem::wall<S>>& walls,
                        std::uint64_t step, S time) {
  const auto worst = [](const point2<S>& p) { return std::isfinite(p.x()) ? p.y() : p.x(); };
  for (const dem::grain<S>& g : grains) {
    const std::string who = "grain " + std::to_string(g.id);
    detail::require_finite(g.position.allFinite(), step, time, who, "position", worst(g.position));
    detail::require_finite(std::isfinite(g.angle), step, time, who, "angle", g.angle);
    detail::require_finite(g.velocity.allFinite(), step, time, who, "velocity", worst(g.velocity));
    detail::require_finite(std::isfinite(g.angular_velocity), step, time, who, "angular velocity", g.angular_velocity);
    detail::require_finite(g.force.allFinite(), step, time, who, "force", worst(g.force));
    detail::require_finite(std::isfinite(g.torque), step, time, who, "torque", g.torque);
    const S kinetic =
        g.mass * g.velocity.squaredNorm() / S(2) + g.inertia * g.angular_velocity * g.angular_velocity / S(2);
    detail::require_finite(std::isfinite(kinetic), step, time, who, "kinetic energy", kinetic);
  }
  for (const dem::wall<S>& w : walls) {
    const std::string who = "wall " + std::to_string(w.id);
    detail::require_finite(w.a.allFinite() && w.b.allFinite(), step, time, who, "end point",
                           w.a.allFinite() ? worst(w.b) : worst(w.a));
    detail::require_finite(w.velocity.allFinite(), step, time, who, "velocity", worst(w.velocity));
    detail::require_finite(w.force.allFinite(), step, time, who, "force", worst(w.force));
  }
}

// The same for a simulation (anything with grains(), walls(), time() and energy()) after `step`
// steps, and its energy account (work and dissipation accumulate, and can overflow on their own).
template <class Sim>
void check_finite_state(const Sim& sim, std::uint64_t step) {
  check_finite_state(sim.grains(), sim.walls(), step, sim.time());
  const auto e = sim.energy();
  const std::pair<const char*, decltype(e.total())> terms[] = {{"elastic energy", e.elastic()},
                                                               {"work of gravity", e.work_gravity},
                                                               {"work of the walls", e.work_walls},
                                                               {"work of external forces", e.work_external},
                                                               {"friction dissipation", e.dissipated_friction},
                                                               {"damping dissipation", e.dissipated_damping}};
  for (const auto& [quantity, value] : terms)
    detail::require_finite(std::isfinite(value), step, sim.time(), "energy account", quantity, value);
}

}  // namespace sbfdem
