// Tests of the body models (body module): a deformable grain's S-element dynamics on its own
// (eigenmode period and energy against the generalized eigenproblem K phi = omega^2 M phi and the
// exact phase error of velocity Verlet, momentum kept out of the deformation, Rayleigh decay, the
// quasi-static limit against sbfem::quasi_static_solve), and bad input. Tolerances at each check.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/body/deformable.hpp"
#include "sbfdem/body/deformable_element.hpp"
#include "sbfdem/body/deformation_dynamics.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/experiments/frames.hpp"
#include "sbfdem/sbfem/quasi_static.hpp"
#include "sbfdem/sbfem/stress.hpp"
#include "sbfdem/simulation/simulation.hpp"

using namespace sbfdem;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

geometry::polygon regular(int n, double r, double phase) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * pi * i / n;
    v.push_back(r * vec2(std::cos(t), std::sin(t)));
  }
  return geometry::polygon(v);
}

// A 1 mm hexagon of a stiff rock-like material (plane strain).
const sbfem::material rock{5e9, 0.25, 2650, sbfem::plane::strain};
const geometry::polygon hexagon = regular(6, 1e-3, 0.1);

// One linear element per edge unless told (the measured numbers below are of that mesh).
body::deformable_element hexagon_element(body::body_discretisation d = {1, 1}) {
  return body::make_deformable_element(hexagon, rock, d, body::mass_scheme::consistent, "grain 0");
}

// The generalized eigenpairs of (K, M), ascending (three rigid zeros first), phi' M phi = 1.
Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> modes_of(const body::deformable_element& e) {
  const MatrixXd k = 0.5 * (e.element.stiffness() + e.element.stiffness().transpose());
  const MatrixXd m = 0.5 * (e.element.mass() + e.element.mass().transpose());
  return Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd>(k, m);
}

struct free_run {
  std::vector<double> crossings;  // times where the modal coordinate changes sign upward
  double worst_energy = 0;        // max |E / E0 - 1|
};

// A free grain started at rest in `u0`, `steps` steps of dt; the modal coordinate phi' M u.
free_run run_free(const body::deformable_element& e, const VectorXd& u0, const VectorXd& phi, double dt, int steps) {
  body::deformation_state s = body::deformation_state::at_rest(e.dof_count());
  s.displacement = u0;
  body::deformation_scratch work;
  const VectorXd zero = VectorXd::Zero(e.dof_count());
  body::accelerate(e, s, zero, 0, {}, dt, work);
  const VectorXd mphi = e.element.mass() * phi;
  const double e0 = e.strain_energy(s.displacement);
  free_run r;
  double q_old = mphi.dot(s.displacement);
  for (int k = 1; k <= steps; ++k) {
    body::first_half(s, dt);
    body::accelerate(e, s, zero, 0, {}, dt, work);
    body::second_half(s, dt);
    const double q = mphi.dot(s.displacement);
    if (q_old < 0 && q >= 0) r.crossings.push_back(dt * (k - 1 + q_old / (q_old - q)));
    q_old = q;
    const double energy = e.kinetic_energy(s.velocity) + e.strain_energy(s.displacement);
    r.worst_energy = std::max(r.worst_energy, std::abs(energy / e0 - 1));
  }
  return r;
}

}  // namespace

TEST_CASE("a free deformable grain started in an eigenmode oscillates at its frequency and keeps its energy") {
  const body::deformable_element e = hexagon_element({2, 1});
  const auto ges = modes_of(e);
  for (const int mode : {3, 5}) {  // the first non-rigid mode and one above it
    CAPTURE(mode);
    const double omega = std::sqrt(ges.eigenvalues()(mode));
    const VectorXd phi = ges.eigenvectors().col(mode);
    const double dt = std::min(0.05 / omega, 0.5 * e.critical_step);
    const int periods = 6;  // 750 steps
    const int steps = static_cast<int>(periods * 2 * pi / (omega * dt)) + 2;
    // Started at the peak of a cosine, 1e-4 of the grain size.
    const free_run r = run_free(e, 1e-7 / phi.cwiseAbs().maxCoeff() * phi, phi, dt, steps);
    REQUIRE(r.crossings.size() >= 2);
    const double period = (r.crossings.back() - r.crossings.front()) / double(r.crossings.size() - 1);
    const double exact = 2 * pi / omega;
    // Velocity Verlet's own frequency on a harmonic mode: (2/dt) asin(omega dt / 2).
    const double verlet = 2 * pi / ((2 / dt) * std::asin(omega * dt / 2));
    CHECK(std::abs(period / exact - 1) <= 1e-3);   // the tolerance; measured 1.04e-4 = (w dt)^2 / 24
    CHECK(std::abs(period / verlet - 1) <= 2e-7);  // interpolated crossings; measured 6.0e-8
    // The shadow energy 1/2 v'Mv + 1/2 (1 - (w dt)^2/4) u'Ku is exact: E/E0 - 1 in [-(w dt)^2/4, 0].
    const double bound = omega * dt * omega * dt / 4;
    CHECK(r.worst_energy <= 1.001 * bound + 1e-12);
    CHECK(r.worst_energy >= 0.9 * bound);  // the bound is attained: the mode really oscillates
  }
}

TEST_CASE("the deformation keeps no rigid-body content: zero momentum, no drift of the energy") {
  const body::deformable_element e = hexagon_element();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  VectorXd loads(e.dof_count());
  for (Eigen::Index i = 0; i < loads.size(); ++i) loads(i) = 100 * unit(rng);  // not equilibrated [N/m]
  body::deformation_state s = body::deformation_state::at_rest(e.dof_count());
  body::deformation_scratch work;
  const double dt = 0.5 * e.critical_step;
  const double omega = 300;  // a spinning frame [rad/s]: the centrifugal load
  body::accelerate(e, s, loads, omega, {}, dt, work);
  const int steps = sbfdem_test::sanitized ? 400 : 4000;
  const MatrixXd rmr = e.rigid.transpose() * e.element.mass() * e.rigid;  // m, m, I
  double worst_momentum = 0, worst_shift = 0;
  std::vector<double> energy;
  for (int k = 0; k < steps; ++k) {
    body::first_half(s, dt);
    body::accelerate(e, s, loads, omega, {}, dt, work);
    body::second_half(s, dt);
    const Eigen::Vector3d p = e.rigid.transpose() * (e.element.mass() * s.velocity);      // momenta of the deformation
    const Eigen::Vector3d c = e.rigid.transpose() * (e.element.mass() * s.displacement);  // its mass-weighted shift
    const double vs = std::sqrt(s.velocity.dot(e.element.mass() * s.velocity));
    const double us = std::sqrt(s.displacement.dot(e.element.mass() * s.displacement));
    for (int j = 0; j < 3; ++j) {
      worst_momentum = std::max(worst_momentum, std::abs(p(j)) / (std::sqrt(rmr(j, j)) * vs));
      worst_shift = std::max(worst_shift, std::abs(c(j)) / (std::sqrt(rmr(j, j)) * us));
    }
    // Work of the constant projected load and centrifugal field: a potential, so E - f.u is kept.
    const VectorXd f = loads + omega * omega * (e.element.mass() * e.positions);
    // (f . u = P'f . u since u = P u: only the projected load does work on the deformation.)
    energy.push_back(e.kinetic_energy(s.velocity) + e.strain_energy(s.displacement) - f.dot(s.displacement));
  }
  CHECK(worst_momentum <= 1e-13);  // round-off; measured 1.7e-15
  CHECK(worst_shift <= 1e-13);     // measured 6.7e-16
  // No secular drift: the spread of the last 10 % equals that of the first 10 % (Verlet's bounded
  // oscillation), and the mean does not move by more than that spread.
  const auto spread = [&](std::size_t a, std::size_t b, double& mean) {
    double lo = energy[a], hi = energy[a], sum = 0;
    for (std::size_t i = a; i < b; ++i) lo = std::min(lo, energy[i]), hi = std::max(hi, energy[i]), sum += energy[i];
    mean = sum / double(b - a);
    return hi - lo;
  };
  const std::size_t n = energy.size(), tenth = n / 10;
  double m0 = 0, m1 = 0;
  const double s0 = spread(0, tenth, m0), s1 = spread(n - tenth, n, m1);
  CHECK(std::abs(m1 - m0) <= s0);
  CHECK(s1 <= 1.5 * s0);
}

TEST_CASE("Rayleigh damping decays a mode at the ratio mass / (2 omega) + stiffness omega / 2") {
  const body::deformable_element e = hexagon_element();
  const auto ges = modes_of(e);
  const double omega = std::sqrt(ges.eigenvalues()(3));
  const VectorXd phi = ges.eigenvectors().col(3);
  const body::rayleigh_damping c{0.02 * omega, 0.01 / omega};  // zeta = 0.01 + 0.005
  const double zeta = c.mass / (2 * omega) + c.stiffness * omega / 2;
  const double dt = std::min(0.02 / omega, 0.5 * e.critical_step);
  body::deformation_state s = body::deformation_state::at_rest(e.dof_count());
  s.displacement = 1e-7 * phi;
  body::deformation_scratch work;
  const VectorXd zero = VectorXd::Zero(e.dof_count());
  body::accelerate(e, s, zero, 0, c, dt, work);
  const double t_end = 6 * 2 * pi / omega;
  const int steps = static_cast<int>(t_end / dt);
  const double e0 = e.strain_energy(s.displacement);
  double dissipated = 0;
  for (int k = 0; k < steps; ++k) {
    body::first_half(s, dt);
    dissipated += body::accelerate(e, s, zero, 0, c, dt, work);
    body::second_half(s, dt);
  }
  const double energy = e.kinetic_energy(s.velocity) + e.strain_energy(s.displacement);
  // The energy of a damped mode: E0 exp(-2 zeta omega t), up to its oscillation at 2 omega_d
  // (amplitude ~ zeta) and Verlet's (omega dt)^2 / 4.
  const double expected = e0 * std::exp(-2 * zeta * omega * steps * dt);
  CHECK(std::abs(energy / expected - 1) <= 2e-3);           // measured 9.1e-4
  CHECK(std::abs((energy + dissipated) / e0 - 1) <= 2e-4);  // the account closes; measured 6.8e-5
}

TEST_CASE("stiffness damping lowers the stable step to damped_critical_step: stable just below, growing above") {
  const body::deformable_element e = hexagon_element();
  const auto ges = modes_of(e);
  const Eigen::Index top = ges.eigenvalues().size() - 1;
  const double omega_max = std::sqrt(ges.eigenvalues()(top));
  CHECK(2 / omega_max == doctest::Approx(e.critical_step).epsilon(1e-9));
  const VectorXd phi = ges.eigenvectors().col(top);
  const body::rayleigh_damping c{0, 1 / omega_max};  // r = beta omega_max = 1: the bound is 0.414 x 2 / omega_max
  const double bound = body::damped_critical_step(e.critical_step, c);
  CHECK(bound == doctest::Approx((std::sqrt(2.0) - 1) * e.critical_step).epsilon(1e-12));
  // The highest mode, started at rest, 4000 steps: its amplitude at the end.
  const auto amplitude = [&](double dt) {
    body::deformation_state s = body::deformation_state::at_rest(e.dof_count());
    s.displacement = 1e-7 * phi;
    body::deformation_scratch work;
    const VectorXd zero = VectorXd::Zero(e.dof_count());
    body::accelerate(e, s, zero, 0, c, dt, work);
    for (int k = 0; k < 4000; ++k) {
      body::first_half(s, dt);
      body::accelerate(e, s, zero, 0, c, dt, work);
      body::second_half(s, dt);
    }
    return s.displacement.norm() / (1e-7 * phi.norm());
  };
  CHECK(amplitude(0.98 * bound) < 1);    // decays
  CHECK(amplitude(1.02 * bound) > 1e3);  // grows: the undamped limit 2 / omega_max would be unstable
  // Mass damping alone keeps the step near 2 / omega_max.
  CHECK(body::damped_critical_step(e.critical_step, {1e-3 * omega_max, 0}) ==
        doctest::Approx(e.critical_step * (std::sqrt(1 + 1e-6) - 1e-3)).epsilon(1e-12));
}

TEST_CASE("the quasi-static limit: a slowly loaded grain has the centre stress of the quasi-static solve") {
  // Two cases: opposite forces across the grain (a platen pair) and one force off the centre line
  // (not equilibrated: the d'Alembert load of its rigid acceleration enters the quasi-static solve).
  const body::body_discretisation disc{3, 1};
  const body::deformable_element e = hexagon_element(disc);
  const sbfem::s_element qs = sbfem::make_element(hexagon, rock, sbfem::runtime_edges{disc.element_order, 1},
                                                  sbfem::automatic_decomposition{}, vec2::Zero());
  const auto ges = modes_of(e);
  const double omega1 = std::sqrt(ges.eigenvalues()(3));
  const vec2 top = hexagon.vertex(1), bottom = hexagon.vertex(4);
  for (const bool balanced : {true, false}) {
    CAPTURE(balanced);
    VectorXd f0 = VectorXd::Zero(e.dof_count());
    sbfem::add_point_force(qs, top, vec2(0, -50), f0);
    if (balanced)
      sbfem::add_point_force(qs, bottom, vec2(0, 50), f0);
    else
      sbfem::add_point_force(qs, vec2(0.5 * (hexagon.vertex(2) + hexagon.vertex(3))), vec2(20, 0), f0);
    const Eigen::Vector3d net = sbfem::net_load(qs, f0);
    const double mass = rock.density * geometry::area(hexagon);
    const double inertia = e.rigid.col(2).dot(e.element.mass() * e.rigid.col(2));
    const sbfem::quasi_static_result ref =
        sbfem::quasi_static_solve(qs, f0, {net.head<2>() / mass, net(2) / inertia, 0});
    // A half-cosine ramp over 30 periods of the first mode, then 10 periods held; damping ratio 0.3
    // on the first mode (mass-proportional).
    const double period = 2 * pi / omega1, ramp = 30 * period, hold = 10 * period;
    const body::rayleigh_damping c{0.6 * omega1, 0};
    const double dt = 0.5 * e.critical_step;
    body::deformation_state s = body::deformation_state::at_rest(e.dof_count());
    body::deformation_scratch work;
    const int steps = static_cast<int>((ramp + hold) / dt);
    for (int k = 0; k <= steps; ++k) {
      const double t = k * dt;
      const double level = t >= ramp ? 1.0 : 0.5 * (1 - std::cos(pi * t / ramp));
      if (k > 0) body::first_half(s, dt);
      body::accelerate(e, s, level * f0, 0, c, dt, work);
      if (k > 0) body::second_half(s, dt);
    }
    const voigt3<double> sigma = sbfem::stress_at_centre(e.element, s.displacement);
    const double scale = ref.centre_stress.norm();
    CAPTURE(sigma.transpose());
    CAPTURE(ref.centre_stress.transpose());
    CHECK((sigma - ref.centre_stress).norm() <= 0.01 * scale);   // the 1 %
    CHECK((sigma - ref.centre_stress).norm() <= 1e-10 * scale);  // the damped steady state; measured 6e-13
  }
}

TEST_CASE("bad input to a deformable grain is refused naming it") {
  sbfem::material no_density = rock;
  no_density.density = 0;
  CHECK_THROWS_WITH_AS(body::make_deformable_element(hexagon, no_density, {}, body::mass_scheme::consistent, "grain 3"),
                       doctest::Contains("grain 3"), invalid_parameter);
  CHECK_THROWS_WITH_AS(body::make_deformable_element(hexagon, rock, {0, 1}, body::mass_scheme::consistent, "grain 3"),
                       doctest::Contains("body.discretisation.element_order"), invalid_parameter);
  CHECK_THROWS_WITH_AS(body::validate(body::rayleigh_damping{-1, 0}), doctest::Contains("body.damping.mass"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(body::make_deformable_element(hexagon, rock, {4, 1}, body::mass_scheme::row_sum, "grain 3"),
                       doctest::Contains("grain 3: the row_sum lumped mass"), numerical_error);
}

TEST_CASE("the consistent S-element mass converges, a lumped one does not (docs/method.md §5.3)") {
  // First non-rigid frequency of the hexagon: order 2 and HRZ at order 4 against consistent order 4.
  const auto first = [](const body::deformable_element& e) {
    const MatrixXd k = 0.5 * (e.element.stiffness() + e.element.stiffness().transpose());
    const MatrixXd m =
        e.scheme == body::mass_scheme::consistent ? MatrixXd(e.element.mass()) : MatrixXd(e.lumped.asDiagonal());
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> g(k, 0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
    return std::sqrt(g.eigenvalues()(3));
  };
  const double reference = first(hexagon_element({4, 1}));
  const double order2 = first(hexagon_element({2, 1}));
  const double hrz = first(body::make_deformable_element(hexagon, rock, {4, 1}, body::mass_scheme::hrz, "grain 0"));
  CHECK(std::abs(order2 / reference - 1) <= 1e-2);  // measured 5.4e-3
  CHECK(hrz / reference - 1 <= -0.25);              // measured -0.30: the boundary carries all the mass
}

namespace {

struct deformable_traits : default_traits<> {
  using body_model = body::deformable;
};
using deformable_simulation = basic_simulation<deformable_traits>;

body::deformable deformable_rock(double youngs_modulus, body::body_discretisation d = {1, 1}) {
  body::deformable_params p;
  p.material = {youngs_modulus, 0.25, 0, sbfem::plane::strain};
  p.discretisation = d;
  return body::deformable(p);
}

geometry::polygon shifted(const geometry::polygon& p, const vec2& by, double angle = 0) {
  std::vector<vec2> v;
  for (const vec2& x : p.vertices()) v.push_back(by + rotation(angle) * x);
  return geometry::polygon(v);
}

// Two hexagons meeting face to face, off-centre, at 1 m/s each (friction 0.5, no damping; the
// contact lasts about 2.5e-4 s), `steps` of dt.
template <class Sim>
void impact(Sim& sim, double dt, int steps) {
  const geometry::polygon flat = regular(6, 1e-3, pi / 6);  // faces normal to x
  sim.params().time_step = dt;
  sim.add_grain(flat, rock.density, 0, vec2(1, 0), 0);
  sim.add_grain(shifted(flat, vec2(2 * std::cos(pi / 6) * 1e-3 + 1e-5, 0.4e-3)), rock.density, 0, vec2(-1, 0), 0);
  sim.run(steps);
}

}  // namespace

TEST_CASE("an impact of deformable grains approaches the rigid one as E grows, keeping momentum and energy") {
  const double dt = 8e-8, t_end = 3e-4;  // dt below every element's limit (0.2 x 4.4e-7 s at E = 4e9); 0.06 s
  const int steps = static_cast<int>(t_end / dt);
  simulation rigid_sim;
  impact(rigid_sim, dt, steps);
  const double mv = rigid_sim.grain(0).mass * 1.0;  // the momentum scale [kg/s per m]
  const double kinetic = rigid_sim.energy().kinetic();
  // The impact happened: both velocities changed by a good part of their 1 m/s.
  REQUIRE((rigid_sim.grain(0).velocity - vec2(1, 0)).norm() >= 0.1);
  std::vector<double> gaps;
  for (const double youngs : {4e7, 4e8, 4e9}) {  // the contact law's stiffness bound: 4e6 N/m
    CAPTURE(youngs);
    deformable_simulation sim(default_simulation_params(), {}, deformable_rock(youngs));
    impact(sim, dt, 1);
    const double e0 = sim.energy().total() + sim.body_energy().total();
    const vec2 p0 = sim.linear_momentum();
    const double l0 = sim.angular_momentum();
    double worst_energy = 0;
    for (int k = 1; k < steps; ++k) {
      sim.step();
      worst_energy = std::max(worst_energy, std::abs(sim.energy().total() + sim.body_energy().total() - e0));
    }
    CHECK(sim.body_energy().strain > 0);  // the grains ring after the impact
    // The nodal loads are placed on the undeformed boundary (§1.8), not the exact gradient of the
    // contact energy in u: an error that falls with E (measured 8.6e-4, 8.8e-5, 1.6e-5 of the
    // kinetic energy).
    CHECK(worst_energy <= (1e-3 * 4e7 / youngs + 2e-5) * kinetic);
    CHECK((sim.linear_momentum() - p0).norm() <= 1e-14 * mv);           // measured 0
    CHECK(std::abs(sim.angular_momentum() - l0) <= 1e-13 * mv * 1e-3);  // measured 1.5e-14
    double gap = 0;
    for (dem::grain_id id : {0u, 1u}) {
      gap += (sim.grain(id).velocity - rigid_sim.grain(id).velocity).norm();
      gap += 1e-3 * std::abs(sim.grain(id).angular_velocity - rigid_sim.grain(id).angular_velocity);
    }
    gaps.push_back(gap);
  }
  // First order in 1/E: the gap falls by about 10 per decade of E (measured 11.0 and 10.1).
  CHECK(gaps[0] / gaps[1] >= 6);
  CHECK(gaps[0] / gaps[1] <= 14);
  CHECK(gaps[1] / gaps[2] >= 6);
  CHECK(gaps[1] / gaps[2] <= 14);
  CHECK(gaps[0] <= 7e-3);  // measured 3.5e-3 m/s against velocities of 1 m/s (E = 10 x contact)
}

TEST_CASE("deformable grains in the host: the mode's period, the time step owner, determinism, bad input") {
  const body::deformable_element e = hexagon_element();
  const auto ges = modes_of(e);
  const double omega = std::sqrt(ges.eigenvalues()(3));
  const VectorXd phi = ges.eigenvectors().col(3);
  deformable_simulation sim(default_simulation_params(), {}, deformable_rock(rock.youngs_modulus));
  const dem::grain_id id = sim.add_grain(hexagon, rock.density, 0, vec2(0.5, 0), 20.0);  // moving, spinning
  sim.update_forces();                                                                   // builds the grain's element
  REQUIRE(sim.body().find(id) != nullptr);
  // The host's step is the minimum of the contact step and the element's 2 / omega_max.
  CHECK(sim.critical_time_step() ==
        std::min(sim.body().find(id)->element->critical_step, simulation().critical_time_step(hexagon, rock.density)));
  CHECK(sim.critical_time_step() == sim.body().find(id)->element->critical_step);
  const double dt = std::min(0.05 / omega, 0.2 * sim.critical_time_step());
  sim.params().time_step = dt;
  sim.body().set_deformation(id, 1e-7 * phi, VectorXd::Zero(phi.size()));
  const VectorXd mphi = e.element.mass() * phi;
  std::vector<double> crossings;
  double q_old = 1;
  const int steps = static_cast<int>(4 * 2 * pi / (omega * dt));
  for (int k = 1; k <= steps; ++k) {
    sim.step();
    const double q = mphi.dot(sim.body().find(id)->state.displacement);
    if (q_old < 0 && q >= 0) crossings.push_back(dt * (k - 1 + q_old / (q_old - q)));
    q_old = q;
  }
  REQUIRE(crossings.size() >= 2);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  // The spin's centrifugal load shifts the mean, not the frequency (the u-terms are dropped, §5.1).
  CHECK(std::abs(period * omega / (2 * pi) - 1) <= 1e-3);  // measured 1.04e-4 = (w dt)^2 / 24
  // The world polygon is the deformed one.
  const vec2 corner = sim.world_vertices(id)[0];
  const dem::grain<double>& g = sim.grain(id);
  const int node = sim.body().find(id)->element->corner_nodes[0];
  const vec2 expected =
      g.position + rotation(g.angle) * vec2(hexagon.vertex(0) - geometry::centroid(hexagon) +
                                            sim.body().find(id)->state.displacement.segment<2>(2 * node));
  CHECK((corner - expected).norm() <= 1e-15);
  // Determinism: the same run twice gives the same hash, and the hash sees the deformation.
  const auto run = [&](double amplitude) {
    deformable_simulation s(default_simulation_params(), {}, deformable_rock(4e8));
    impact(s, 2e-8, 1);
    s.body().set_deformation(0, amplitude * phi, VectorXd::Zero(phi.size()));
    s.run(1000);
    return s.state_hash();
  };
  CHECK(run(1e-9) == run(1e-9));
  CHECK(run(1e-9) != run(2e-9));
  // Bad input, named: a fixed step above the element's limit, a material without stiffness.
  deformable_simulation too_coarse(default_simulation_params(), {}, deformable_rock(4e9));
  too_coarse.add_grain(hexagon, rock.density);
  too_coarse.params().time_step = 1e-6;
  CHECK_THROWS_WITH_AS(too_coarse.step(), doctest::Contains("set by grain 0"), numerical_error);
  CHECK_THROWS_WITH_AS(deformable_rock(-1), doctest::Contains("body.material.youngs_modulus"), invalid_parameter);
}

namespace {
struct breaking_traits : deformable_traits {
  using breakage_model = breakage::stress_breakage<breakage::tensile_at_centre<double>>;
};
using breaking_simulation = basic_simulation<breaking_traits>;

breaking_simulation breaking_impact(double strength, double dt, int steps) {
  breakage::model_params p = breakage::default_model_params();
  p.guards.min_size = 1e-4;
  p.check_interval = 10;                                         // cheap: a check every 8e-7 s of a 2.5e-4 s contact
  p.discretisation = breakage::grain_discretisation::uniform();  // not built for deformable grains (§5.5)
  breaking_traits::breakage_model model(breakage::tensile_at_centre<double>{strength}, {}, p);
  breaking_simulation sim(default_simulation_params(), std::move(model), deformable_rock(4e8));
  impact(sim, dt, steps);
  return sim;
}
}  // namespace

TEST_CASE("deformable grains break from their field: the criterion reads it, a split keeps mass and momentum") {
  // No split (a strength out of reach): the breakage model sees the body's own centre stress.
  breaking_simulation sim = breaking_impact(1e12, 8e-8, 600);
  for (const dem::grain_id id : {0u, 1u}) {
    const voigt3<double> field = breakage::rotate_stress(sim.body().centre_stress(id), sim.grain(id).angle);
    const voigt3<double> seen = sim.breakage().load(sim, id).centre_stress;
    REQUIRE(field.norm() > 0);
    CHECK((seen - field).norm() <= 1e-12 * field.norm());
  }
  CHECK(sim.breakage().stats().checks > 0);
  CHECK(sim.breakage().stats().elements_built == 0);  // no quasi-static element for a deformable grain
  // A split by hand: the children are the reference polygon's halves at the parent's pose, moving
  // with its rigid motion; mass, momentum and angular momentum are kept, the deformation energy is
  // released and counted.
  const double mass = sim.grain(0).mass + sim.grain(1).mass;
  const vec2 p = sim.linear_momentum();
  const double l = sim.angular_momentum();
  const double total = sim.body_energy().total() + sim.body().released_energy().total();
  std::vector<vec2> reference;
  for (const vec2& x : sim.grain(0).body_shape.vertices())
    reference.push_back(sim.grain(0).position + rotation(sim.grain(0).angle) * x);
  const std::vector<vec2> a{reference[0], reference[1], reference[2], reference[3]};
  const std::vector<vec2> b{reference[3], reference[4], reference[5], reference[0]};
  const std::vector<dem::grain_id> children = sim.replace_grain(0, {geometry::polygon(a), geometry::polygon(b)});
  double after = sim.grain(1).mass;
  for (const dem::grain_id c : children) {
    after += sim.grain(c).mass;
    REQUIRE(sim.body().find(c) != nullptr);  // built at the split, at rest
    CHECK(sim.body().find(c)->state.displacement.norm() == 0);
  }
  CHECK(std::abs(after - mass) <= 1e-15 * mass);
  const double mv = mass * 1.0;                                      // the momentum scale: the grains meet at 1 m/s
  CHECK((sim.linear_momentum() - p).norm() <= 1e-15 * mv);           // measured 4.5e-19 / 1.4e-2
  CHECK(std::abs(sim.angular_momentum() - l) <= 1e-15 * mv * 1e-3);  // measured 0
  CHECK(std::abs(sim.body_energy().total() + sim.body().released_energy().total() - total) <= 1e-12 * total);
  sim.run(10);  // the children's elements run

  // A split by the criterion: the impact breaks a grain, the mass is kept exactly.
  const double strength = 2e3;  // [Pa]; the impact loads the centres to sigma_1 = 5.0e3 Pa
  breaking_simulation broken = breaking_impact(strength, 8e-8, 3000);
  CHECK(broken.breakage().stats().events >= 1);          // measured 8
  CHECK(broken.linear_momentum().norm() <= 1e-14 * mv);  // zero at the start
  double m = 0;
  for (const dem::grain<double>& g : broken.grains()) m += g.mass;
  CHECK(std::abs(m - 2 * sim.grain(1).mass) <= 1e-14 * m);
}

TEST_CASE("a VTK frame of deformable grains holds their deformed boundaries and their field's stress") {
  // Order 2: 12 boundary nodes on the hexagon, twice the contact polygon's 6 vertices.
  const body::deformable_element e = hexagon_element({2, 1});
  const VectorXd phi = modes_of(e).eigenvectors().col(3);
  deformable_simulation sim(default_simulation_params(), {}, deformable_rock(rock.youngs_modulus, {2, 1}));
  const dem::grain_id id = sim.add_grain(hexagon, rock.density, 0, vec2(0.5, 0), 2000.0);  // moving, spinning
  sim.update_forces();
  sim.params().time_step = 0.2 * sim.critical_time_step();
  sim.body().set_deformation(id, 1e-5 * phi / phi.cwiseAbs().maxCoeff(), VectorXd::Zero(phi.size()));
  sim.run(7);
  const experiments::lineage lin;
  const io::vtk_polydata d =
      experiments::make_frame(sim, lin, {}, [&](dem::grain_id g) { return experiments::stress_report(sim, g); });
  REQUIRE(d.polys.size() == 1);
  REQUIRE(d.polys[0].size() == 12);
  const dem::grain<double>& g = sim.grain(id);
  const VectorXd& u = sim.body().find(id)->state.displacement;
  const std::vector<vec2>& nodes = e.element.relative_nodes();
  double worst = 0, corner_gap = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const vec2 expected = g.position + rotation(g.angle) * vec2(nodes[i] + u.segment<2>(2 * Eigen::Index(i)));
    worst = std::max(worst, (d.points[std::size_t(d.polys[0][i])] - expected).norm());
  }
  // The vertex nodes among them are the contact polygon (the host's world vertices).
  for (std::size_t k = 0; k < 6; ++k) {
    const int node = e.corner_nodes[k];
    corner_gap =
        std::max(corner_gap, (d.points[std::size_t(d.polys[0][std::size_t(node)])] - sim.world_vertices(id)[k]).norm());
  }
  CHECK(worst <= 1e-18);  // 1 mm grain, round-off of a few 1e-19 m
  CHECK(corner_gap <= 1e-18);
  CHECK(u.cwiseAbs().maxCoeff() >= 1e-6);  // the deformation is visible (1e-3 of the grain)
  // The stress cell field: the field's centre stress D eps_c u, rotated (its invariants checked).
  const voigt3<double> body_stress = e.element.elasticity() * (e.element.centre_strain_map() * u);
  const std::vector<double>& ps = d.cell_fields[2].values;
  REQUIRE(d.cell_fields[2].name == "principal_stress");
  const double scale = body_stress.cwiseAbs().maxCoeff();
  REQUIRE(scale > 0);
  CHECK(std::abs(ps[0] + ps[1] - (body_stress[0] + body_stress[1])) <= 1e-12 * scale);
  CHECK(std::abs(ps[0] * ps[1] - (body_stress[0] * body_stress[1] - body_stress[2] * body_stress[2])) <=
        1e-12 * scale * scale);
}
