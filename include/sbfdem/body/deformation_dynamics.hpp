#pragma once
// The deformation of one grain in its co-rotating body frame, integrated explicitly by velocity
// Verlet like the host's rigid motion (docs/method.md §5.1-5.2): the first half (kick, drift) before
// the force evaluation, the accelerations from the nodal loads after it, the second half (kick)
// after that.
//   M ü + C u̇ + K u = P'(f + ω² M X),   C = α M + β K (Rayleigh),
// with P the M-orthogonal projection off the rigid modes (deformable_element::project): the
// translation and Euler parts of the frame's d'Alembert load -M a_frame are exactly what P' takes
// out of the contact loads, the centrifugal part ω² M X stays. u, u̇ and ü stay M-orthogonal to
// the rigid modes, which the grain's rigid motion carries.
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "sbfdem/body/deformable_element.hpp"
#include "sbfdem/core/error.hpp"

namespace sbfdem::body {

// Mass- and stiffness-proportional damping C = mass M + stiffness K (Rayleigh): `mass` [1/s],
// `stiffness` [s]; both >= 0 (zero: undamped). A mode of frequency ω gets the damping ratio
// ζ = mass / (2ω) + stiffness ω / 2.
struct rayleigh_damping {
  double mass = 0;
  double stiffness = 0;
};

// Throws invalid_parameter naming the field ("body.damping.mass").
inline void validate(const rayleigh_damping& c) {
  if (!(c.mass >= 0) || !std::isfinite(c.mass))
    throw invalid_parameter("body.damping.mass must be finite and >= 0 [1/s], got " + std::to_string(c.mass));
  if (!(c.stiffness >= 0) || !std::isfinite(c.stiffness))
    throw invalid_parameter("body.damping.stiffness must be finite and >= 0 [s], got " + std::to_string(c.stiffness));
}

// The stable step of the integration below with damping `c`, from the undamped one 2 / omega_max
// (docs/method.md §5.2): on a mode of frequency ω the damping reads the velocity estimate
// u̇ + Δt/2 ü, which lags, and the step is stable for ω Δt <= 2 (sqrt(1 + r²) - r) with
// r = c.mass / ω + c.stiffness ω (twice the mode's damping ratio; the root of det(A + I) = 0 of the
// step's amplification matrix A, checked against the recursion itself in test_body). The bound
// 2 / (sqrt(ω² + (α + β ω²)²) + α + β ω²) falls with ω: omega_max sets it.
inline double damped_critical_step(double undamped, const rayleigh_damping& c) {
  if (!(c.mass > 0 || c.stiffness > 0)) return undamped;
  const double omega = 2 / undamped, r = c.mass / omega + c.stiffness * omega;
  return 2 / omega * (std::sqrt(1 + r * r) - r);
}

// Boundary displacements, velocities and accelerations in the body frame (2n each, zero at rest).
struct deformation_state {
  Eigen::VectorXd displacement, velocity, acceleration;

  static deformation_state at_rest(Eigen::Index dofs) {
    return {Eigen::VectorXd::Zero(dofs), Eigen::VectorXd::Zero(dofs), Eigen::VectorXd::Zero(dofs)};
  }
};

// The first half of velocity Verlet: u̇ += dt/2 ü, u += dt u̇.
inline void first_half(deformation_state& s, double dt) {
  s.velocity += (dt / 2) * s.acceleration;
  s.displacement += dt * s.velocity;
}

// The second half: u̇ += dt/2 ü (ü of the new force evaluation).
inline void second_half(deformation_state& s, double dt) { s.velocity += (dt / 2) * s.acceleration; }

// Scratch of accelerate (2n each), reused between calls.
struct deformation_scratch {
  Eigen::VectorXd residual, velocity;
};

// The accelerations of the nodal loads `loads` (body frame; any rigid content is projected out) at
// angular velocity `omega` of the frame, with damping `c` on the velocity estimate at the force
// evaluation (u̇ + dt/2 ü, as the host's integrator estimates the rigid velocity). Returns the
// damping's dissipation over dt (u̇_est' C u̇_est dt). docs/method.md §5.1:
//   ü = P [M^-1 (f - K (u + β u̇))] - α u̇ + ω² P X.
inline double accelerate(const deformable_element& e, deformation_state& s,
                         const Eigen::Ref<const Eigen::VectorXd>& loads, double omega, const rayleigh_damping& c,
                         double dt, deformation_scratch& w) {
  const Eigen::MatrixXd& k = e.element.stiffness();
  e.project(s.displacement);  // round-off only: u and u̇ stay M-orthogonal to R in exact arithmetic
  e.project(s.velocity);
  const bool damped = c.mass > 0 || c.stiffness > 0;
  double dissipated = 0;
  w.residual.noalias() = k * s.displacement;
  if (damped) w.velocity = s.velocity + (dt / 2) * s.acceleration;
  if (c.stiffness > 0) {
    s.acceleration.noalias() = k * w.velocity;  // K u̇ (s.acceleration as scratch)
    dissipated += c.stiffness * w.velocity.dot(s.acceleration);
    w.residual += c.stiffness * s.acceleration;
  }
  w.residual = loads - w.residual;  // f - K (u + β u̇)
  e.mass_solve(w.residual, s.acceleration);
  if (c.mass > 0) {
    e.mass_times(w.velocity, w.residual);
    dissipated += c.mass * w.velocity.dot(w.residual);
    s.acceleration -= c.mass * w.velocity;
  }
  s.acceleration += (omega * omega) * e.positions;  // the centrifugal field ω² X (M^-1 of ω² M X)
  e.project(s.acceleration);
  return dissipated * dt;
}

}  // namespace sbfdem::body
