#pragma once
// Time integrators for rigid grains, split around the force evaluation:
// first_half (before forces at the new positions) and second_half (after).
#include <utility>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/dem/grain.hpp"

namespace sbfdem::dem {

// Requirements: first_half(grain&, dt) moves the grain to the next positions, second_half(grain&,
// dt) completes the velocities from the new acceleration (already stored in the grain), and
// velocity_estimate(grain, dt) -> {v, ω} at the time of the force evaluation (for damping).
template <class I, class S>
using first_half_t = decltype(std::declval<const I&>().first_half(std::declval<grain<S>&>(), S()));
template <class I, class S>
using second_half_t = decltype(std::declval<const I&>().second_half(std::declval<grain<S>&>(), S()));
template <class I, class S>
using velocity_estimate_t = decltype(std::declval<const I&>().velocity_estimate(std::declval<const grain<S>&>(), S()));

template <class S>
struct velocity_pair {
  point2<S> linear;
  S angular;
};

// Velocity Verlet (kick–drift–kick), second order, symplectic for conservative forces
// (Swope et al. 1982). Velocity-dependent forces see the half-step velocity.
struct velocity_verlet {
  template <class S>
  void first_half(grain<S>& g, S dt) const {
    g.velocity += (dt / S(2)) * g.acceleration;
    g.angular_velocity += (dt / S(2)) * g.angular_acceleration;
    g.position += dt * g.velocity;
    g.angle += dt * g.angular_velocity;
  }
  template <class S>
  void second_half(grain<S>& g, S dt) const {
    g.velocity += (dt / S(2)) * g.acceleration;
    g.angular_velocity += (dt / S(2)) * g.angular_acceleration;
  }
  // Half-step velocity plus half a kick with the last acceleration: second-order at t_{n+1}.
  template <class S>
  velocity_pair<S> velocity_estimate(const grain<S>& g, S dt) const {
    return {g.velocity + (dt / S(2)) * g.acceleration, g.angular_velocity + (dt / S(2)) * g.angular_acceleration};
  }
};

// Symplectic (semi-implicit) Euler: first order; kept as the comparison for the order test.
struct symplectic_euler {
  template <class S>
  void first_half(grain<S>& g, S dt) const {
    g.velocity += dt * g.acceleration;
    g.angular_velocity += dt * g.angular_acceleration;
    g.position += dt * g.velocity;
    g.angle += dt * g.angular_velocity;
  }
  template <class S>
  void second_half(grain<S>&, S) const {}
  template <class S>
  velocity_pair<S> velocity_estimate(const grain<S>& g, S) const {
    return {g.velocity, g.angular_velocity};
  }
};

}  // namespace sbfdem::dem
