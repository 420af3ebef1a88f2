// DEM physics against analytical results: restitution and contact duration of a head-on impact,
// viscous damping for a target restitution, oblique impact with friction, a block on an incline,
// a column of blocks at rest, conservation and the integrator's order.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

using sbfdem::vec2;
namespace dem = sbfdem::dem;
namespace geo = sbfdem::geometry;

namespace {

using sbfdem::pi;

// Relative comparison: |x - expected| <= tol |expected| (doctest's Approx adds an absolute scale).
doctest::Approx rel(double expected, double tol) { return doctest::Approx(expected).epsilon(tol).scale(0); }

using sbfdem::testing::rectangle;

struct frictionless_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
};
struct damped_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using damping = dem::viscous_restitution;
};

struct combined_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using damping = dem::viscous_and_local_damping;
};

// The restitution e and local damping α a test asks for, on whichever damping the traits chose.
void set_damping(dem::no_damping&, double, double) {}
void set_damping(dem::viscous_restitution& d, double e, double) { d.restitution = e; }
void set_damping(dem::local_damping& d, double, double alpha) { d.coefficient = alpha; }
void set_damping(dem::viscous_and_local_damping& d, double e, double alpha) {
  d.viscous.restitution = e;
  d.local.coefficient = alpha;
}

// Two unit squares (m = 1000 kg/m) meeting face to face at relative speed 1 m/s; the flat contact
// is a linear spring of stiffness K = k L^2 = k.
template <class Sim>
struct head_on {
  double k = 1e6, m = 1000, v = 0.5;
  double duration = 0, e = 0;
  explicit head_on(double restitution) {
    typename Sim::params_type p;
    p.contact.law.area_stiffness = k;
    set_damping(p.contact.damping, restitution, 0);
    const double t_contact = pi * std::sqrt(m / 2 / k);
    p.time_step = t_contact / 2000;
    Sim sim(p);
    const auto a = sim.add_grain(rectangle({-0.5 - 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(v, 0));
    const auto b = sim.add_grain(rectangle({0.5 + 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(-v, 0));
    int in_contact = 0;
    for (int i = 0; i < 20000; ++i) {
      sim.step();
      if (!sim.contacts().empty())
        ++in_contact;
      else if (in_contact > 0)
        break;
    }
    duration = in_contact * p.time_step;
    e = (sim.grain(b).velocity.x() - sim.grain(a).velocity.x()) / (2 * v);
  }
};

}  // namespace

TEST_CASE("head-on elastic impact: restitution 1 and the linear-spring contact duration") {
  const head_on<sbfdem::basic_simulation<frictionless_traits>> h(1.0);
  CHECK(h.e == rel(1.0, 1e-3));
  const double expected = pi * std::sqrt(h.m / 2 / h.k);  // half period of m* = m/2 on K = k
  CHECK(h.duration == rel(expected, 1e-2));
}

TEST_CASE("viscous damping set for e = 0.5 gives e = 0.5 within 1 %") {
  const head_on<sbfdem::basic_simulation<damped_traits>> h(0.5);
  CHECK(h.e == rel(0.5, 1e-2));
}

TEST_CASE("viscous_and_local_damping is exactly no damping at e = 1 and the dashpot at e < 1") {
  // Bitwise: with restitution 1 the dashpot force is 0 and local damping (alpha = 0) is skipped.
  const head_on<sbfdem::basic_simulation<combined_traits>> elastic(1.0), damped(0.5);
  CHECK(elastic.e == head_on<sbfdem::basic_simulation<frictionless_traits>>(1.0).e);
  CHECK(elastic.duration == head_on<sbfdem::basic_simulation<frictionless_traits>>(1.0).duration);
  CHECK(damped.e == head_on<sbfdem::basic_simulation<damped_traits>>(0.5).e);
}

TEST_CASE("oblique impact of a square vertex on a wall, gross sliding: impulse theory within 2 %") {
  // A unit square stood on a vertex below its centroid (h = 1/sqrt 2) hits a floor with
  // v = (vx, -vy). Rigid-body impulse theory with sliding throughout (Stronge 2000, ch. 4):
  // P_n = 2 m vy (normal impulse through the centroid, e = 1), P_t = -μ P_n at the vertex, so
  // vx' = vx - 2 μ vy and ω' = -2 μ m h vy / I, I = m/6 (valid while vx > 8 μ vy).
  sbfdem::simulation_params<> p;
  p.contact.law.area_stiffness = 1e14;
  p.contact.friction.tangential_stiffness = 1e11;
  p.contact.friction.friction_coefficient = 0.3;
  p.time_step = 2e-7;
  sbfdem::simulation sim(p);
  const double h = std::sqrt(0.5), vx = 5, vy = 1, mu = 0.3, m = 1000, inertia = m / 6;
  const auto id = sim.add_grain(rectangle({0, h + 1e-4}, 0.5, 0.5, pi / 4), 1000.0, 0, vec2(vx, -vy));
  sim.add_half_plane({0, 0}, {1, 0});
  bool touched = false;
  for (int i = 0; i < 200000; ++i) {
    sim.step();
    if (!sim.contacts().empty())
      touched = true;
    else if (touched)
      break;
  }
  REQUIRE(touched);
  const auto& g = sim.grain(id);
  CHECK(g.velocity.y() == rel(vy, 2e-2));
  CHECK(g.velocity.x() == rel(vx - 2 * mu * vy, 2e-2));
  CHECK(g.angular_velocity == rel(-2 * mu * m * h * vy / inertia, 2e-2));
}

namespace {
// A unit block on a wall inclined at theta under gravity g = 9.81; returns its position along the
// slope at t1 and t2 (the wall through the origin, the block's lower-left corner at s = 1).
template <class Sim>
std::pair<double, double> block_on_incline(double theta, double mu, double t1, double t2, double* v1 = nullptr,
                                           double* v2 = nullptr) {
  typename Sim::params_type p;
  p.contact.law.area_stiffness = 1e8;
  p.contact.friction.tangential_stiffness = 1e8;
  p.contact.friction.friction_coefficient = mu;
  set_damping(p.contact.damping, 0.2, 0.7);
  p.gravity = vec2(0, -9.81);
  p.time_step = 2e-4;
  Sim sim(p);
  const vec2 d(std::cos(theta), std::sin(theta)), n(-d.y(), d.x());
  sim.add_half_plane(vec2(0, 0), d);
  const vec2 c = 1.5 * d + 0.5 * n;
  const auto id = sim.add_grain(rectangle(c, 0.5, 0.5, theta), 1000.0);
  std::pair<double, double> s;
  const auto steps = [&](double t) { return static_cast<std::size_t>(std::lround(t / p.time_step)); };
  sim.run(steps(t1));
  s.first = sim.grain(id).position.dot(d);
  if (v1) *v1 = sim.grain(id).velocity.dot(d);
  sim.run(steps(t2) - steps(t1));
  s.second = sim.grain(id).position.dot(d);
  if (v2) *v2 = sim.grain(id).velocity.dot(d);
  return s;
}
struct local_traits : sbfdem::default_traits<> {
  using damping = dem::local_damping;
};
struct viscous_traits : sbfdem::default_traits<> {
  using damping = dem::viscous_restitution;
};
}  // namespace

TEST_CASE("block on an incline sticks when tan θ < μ: drift below 1e-6 of its size over 1 s") {
  const auto s = block_on_incline<sbfdem::basic_simulation<local_traits>>(20 * pi / 180, 0.5, 1.0, 2.0);
  CHECK(std::abs(s.second - s.first) < 1e-6);
}

TEST_CASE("block on an incline slides with a = g (sin θ − μ cos θ) within 1 %") {
  const double theta = 30 * pi / 180, mu = 0.3;
  double v1 = 0, v2 = 0;
  block_on_incline<sbfdem::basic_simulation<viscous_traits>>(theta, mu, 0.5, 1.0, &v1, &v2);
  const double a = -(v2 - v1) / 0.5;  // down the slope, -d
  CHECK(a == rel(9.81 * (std::sin(theta) - mu * std::cos(theta)), 1e-2));
}

TEST_CASE("column of ten blocks at rest: overlaps carry the weight above, no drift, no jitter") {
  sbfdem::simulation_params_for<local_traits> p;
  const double k = 1e8, m = 1000, g = 9.81;
  p.contact.law.area_stiffness = k;
  p.contact.friction.tangential_stiffness = 1e8;
  p.contact.damping.coefficient = 0.7;
  p.gravity = vec2(0, -g);
  p.time_step = 2e-4;
  sbfdem::basic_simulation<local_traits> sim(p);
  const auto floor = sim.add_half_plane({-5, 0}, {5, 0});
  std::vector<sbfdem::dem::grain_id> ids;
  for (int i = 0; i < 10; ++i) ids.push_back(sim.add_grain(rectangle({0, 0.5 + i}, 0.5, 0.5), 1000.0));
  sim.run(10000);
  // A flat contact of length L = 1 carries F = k A L, so the overlap below block i is (10 - i) m g
  // / k.
  int checked = 0;
  for (const auto& c : sim.contacts()) {
    const auto below = c.second.kind == dem::body_kind::wall ? -1 : static_cast<int>(c.second.id);
    const auto i = std::max(static_cast<int>(c.first.id), below);
    const int above = c.second.kind == dem::body_kind::wall ? 10 : 10 - i;
    CHECK(c.overlap == rel(above * m * g / k, 1e-2));
    ++checked;
  }
  CHECK(checked == 10);
  CHECK(sim.wall(floor).normal_force == rel(10 * m * g, 1e-6));
  const double y_top = sim.grain(ids.back()).position.y();
  double vmax1 = 0, vmax2 = 0;
  for (int i = 0; i < 2500; ++i) {
    sim.step();
    for (const auto& gr : sim.grains()) vmax1 = std::max(vmax1, gr.velocity.norm());
  }
  for (int i = 0; i < 2500; ++i) {
    sim.step();
    for (const auto& gr : sim.grains()) vmax2 = std::max(vmax2, gr.velocity.norm());
  }
  CHECK(std::abs(sim.grain(ids.back()).position.y() - y_top) < 1e-9);
  CHECK(vmax2 <= vmax1);  // no jitter growth
  CHECK(vmax1 < 1e-6);
}

namespace {
// A convex n-gon of circumradius about r around c, radii and angles perturbed by a fixed LCG.
geo::polygon rough_polygon(vec2 c, double r, int n, unsigned seed) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const double jitter = 0.15 * ((seed >> 8) / 16777216.0 - 0.5);
    const double a = 2 * pi * (i + jitter) / n;
    v.emplace_back(c + r * vec2(std::cos(a), std::sin(a)));
  }
  return geo::polygon(v);
}

// Six polygons flying at each other (no walls, no gravity).
template <class Sim>
void add_swarm(Sim& sim) {
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * pi * i / 6;
    const vec2 c = 2.2 * vec2(std::cos(a), std::sin(a));
    sim.add_grain(rough_polygon(c, 1.0, 5 + i % 3, 17u + i), 1000.0, 0,
                  vec2(-0.9 * c + vec2(0.3 * std::sin(3.0 * i), 0.2)), 0.5 * (i - 2.5));
  }
}
}  // namespace

TEST_CASE("isolated system with friction: linear and angular momentum kept to 1e-12") {
  sbfdem::simulation_params<> p;
  p.contact.law.area_stiffness = 1e7;
  p.contact.friction.tangential_stiffness = 1e6;
  p.contact.friction.friction_coefficient = 0.4;
  p.time_step = 2e-4;
  sbfdem::simulation sim(p);
  add_swarm(sim);
  const vec2 p0 = sim.linear_momentum();
  const double l0 = sim.angular_momentum();
  double scale_p = 0, scale_l = 0;
  for (const auto& g : sim.grains()) {
    scale_p += g.mass * g.velocity.norm();
    scale_l +=
        std::abs(g.mass * sbfdem::cross<double>(g.position, g.velocity)) + std::abs(g.inertia * g.angular_velocity);
  }
  std::size_t max_contacts = 0;
  for (int i = 0; i < 6000; ++i) {
    sim.step();
    max_contacts = std::max<std::size_t>(max_contacts, sim.contacts().size());
  }
  CHECK(max_contacts >= 3);
  CHECK(sim.energy().dissipated_friction > 0);
  CHECK((sim.linear_momentum() - p0).norm() <= 1e-12 * scale_p);
  CHECK(std::abs(sim.angular_momentum() - l0) <= 1e-12 * scale_l);
}

namespace {
// Frictionless polygons bouncing in a fixed box; returns the largest |E(t) - E(0)| / E(0).
double energy_error_in_box(double dt, std::size_t steps) {
  sbfdem::simulation_params_for<frictionless_traits> p;
  p.contact.law.area_stiffness = 1e7;
  p.time_step = dt;
  sbfdem::basic_simulation<frictionless_traits> sim(p);
  add_swarm(sim);
  sim.add_half_plane({-4, -4}, {4, -4});
  sim.add_half_plane({4, -4}, {4, 4});
  sim.add_half_plane({4, 4}, {-4, 4});
  sim.add_half_plane({-4, 4}, {-4, -4});
  const double e0 = sim.energy().total();
  double worst = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    sim.step();
    worst = std::max(worst, std::abs(sim.energy().total() - e0) / e0);
  }
  return worst;
}
}  // namespace

TEST_CASE("no damping, 1e5 steps: total energy drifts less than 1e-4 relative") {
  CHECK(energy_error_in_box(2e-4, 100000) < 1e-4);
}

namespace {
// One oblique collision of two rough polygons; the largest |E(t) - E(0)| / E(0) over it.
template <class Traits>
double energy_error_one_collision(double dt) {
  sbfdem::simulation_params_for<Traits> p;
  p.contact.law.area_stiffness = 1e7;
  p.time_step = dt;
  sbfdem::basic_simulation<Traits> sim(p);
  sim.add_grain(rough_polygon({-1.2, 0.3}, 1.0, 6, 3u), 1000.0, 0, vec2(1, 0), 0.4);
  sim.add_grain(rough_polygon({1.2, -0.3}, 1.0, 7, 5u), 1000.0, 0, vec2(-1, 0), -0.2);
  const double e0 = sim.energy().total();
  double worst = 0;
  const auto steps = static_cast<std::size_t>(std::lround(1.5 / dt));
  for (std::size_t i = 0; i < steps; ++i) {
    sim.step();
    worst = std::max(worst, std::abs(sim.energy().total() - e0) / e0);
  }
  return worst;
}
}  // namespace

TEST_CASE("energy error falls with the time step at second order (velocity Verlet)") {
  const double e1 = energy_error_one_collision<frictionless_traits>(4e-4);
  const double e2 = energy_error_one_collision<frictionless_traits>(2e-4);
  MESSAGE("max relative energy error " << e1 << " (dt) and " << e2 << " (dt/2)");
  CHECK(e1 / e2 == rel(4.0, 0.15));
}

namespace {
struct euler_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using integrator = dem::symplectic_euler;
};
}  // namespace

TEST_CASE("the same measure falls at first order with symplectic Euler") {
  const double e1 = energy_error_one_collision<euler_traits>(4e-4);
  const double e2 = energy_error_one_collision<euler_traits>(2e-4);
  CHECK(e1 / e2 == rel(2.0, 0.15));
}

namespace {
struct munjiza_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using contact_law = dem::munjiza_potential;
};
}  // namespace

TEST_CASE("Munjiza potential, head-on squares: e = 1 and the duration of the spring K = 4p") {
  // Aligned unit squares: F = 2p(2δ − δ²/h) ≈ 4pδ (test_dem_contact); δ_max/h ≈ 0.4 % here.
  sbfdem::simulation_params_for<munjiza_traits> p;
  const double pen = 1e7, m = 1000, v = 0.5;
  p.contact.law.penalty = pen;
  const double t_contact = pi * std::sqrt(m / 2 / (4 * pen));
  p.time_step = t_contact / 2000;
  sbfdem::basic_simulation<munjiza_traits> sim(p);
  const auto a = sim.add_grain(rectangle({-0.5 - 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(v, 0));
  const auto b = sim.add_grain(rectangle({0.5 + 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(-v, 0));
  int in_contact = 0;
  for (int i = 0; i < 20000; ++i) {
    sim.step();
    if (!sim.contacts().empty())
      ++in_contact;
    else if (in_contact > 0)
      break;
  }
  CHECK((sim.grain(b).velocity.x() - sim.grain(a).velocity.x()) / (2 * v) == rel(1.0, 1e-3));
  CHECK(in_contact * p.time_step == rel(t_contact, 1e-2));
}

TEST_CASE("Cundall local damping: a grain falling freely accelerates at (1 − α) g") {
  // F = m g points along v, so F_d = −α |F| sign(v) leaves (1 − α) m g (Cundall 1987).
  sbfdem::simulation_params_for<local_traits> p;
  p.gravity = vec2(0, -9.81);
  p.contact.damping.coefficient = 0.3;
  p.contact.law.area_stiffness = 1e8;
  p.contact.friction.tangential_stiffness = 1e8;
  p.time_step = 1e-4;
  sbfdem::basic_simulation<local_traits> sim(p);
  const auto id = sim.add_grain(rectangle({0, 0}, 0.5, 0.5), 1000.0, 0, vec2(0, -1e-3));
  sim.run(10000);
  CHECK(sim.grain(id).velocity.y() == rel(-1e-3 - 0.7 * 9.81 * 1.0, 1e-9));
  CHECK(sim.energy().dissipated_damping == rel(0.3 / 0.7 * sim.energy().kinetic(), 1e-3));
}

TEST_CASE("an engulfed fragment is pushed out along the line of centroids, momentum kept to 1e-12") {
  // A 0.1 x 0.1 square wholly inside a 1 x 1 one: the area law's chord is empty, so without the
  // fallback (docs/method.md §2.2) the pair would feel no force and stay embedded forever.
  sbfdem::simulation_params<> p;
  p.contact.law.area_stiffness = 1e10;
  p.contact.friction.tangential_stiffness = 1e8;
  p.auto_time_step = true;
  sbfdem::simulation sim(p);
  const auto big = sim.add_grain(rectangle({0.0, 0.0}, 0.5, 0.5), 1000.0);
  const auto small = sim.add_grain(rectangle({0.1, 0.05}, 0.05, 0.05), 1000.0);
  sim.update_forces();
  REQUIRE(sim.contacts().size() == 1);
  const auto& c = sim.contacts().front();
  CHECK(c.engulfed);
  CHECK(sim.stats().engulfed_contacts == 1);
  // Force on the small square k A L, L = 2 sqrt(A / π), along (0.1, 0.05) from the big centroid.
  const double a = 0.01, f = 1e10 * a * 2 * std::sqrt(a / pi);
  const vec2 on_small = c.first.id == small ? c.force() : vec2(-c.force());
  CHECK(on_small.norm() == rel(f, 1e-12));
  CHECK(std::abs(sbfdem::cross<double>(on_small, vec2(0.1, 0.05))) <= 1e-12 * f * 0.12);
  CHECK(on_small.dot(vec2(0.1, 0.05)) > 0);
  std::size_t steps = 0;
  while (!sim.contacts().empty() && steps < 1000) {
    sim.step();
    ++steps;
  }
  CHECK(sim.contacts().empty());  // out within 1000 steps (it takes 8)
  CHECK(sim.stats().engulfed_pushes > 0);
  CHECK(sim.stats().engulfed_contacts == 0);
  const double scale = sim.grain(small).mass * sim.grain(small).velocity.norm();
  CHECK(sim.grain(small).velocity.dot(vec2(0.1, 0.05)) > 0);
  CHECK(sim.linear_momentum().norm() <= 1e-12 * scale);
  CHECK(std::abs(sim.angular_momentum()) <= 1e-12 * scale * 1.0);
  MESSAGE("steps to separate: " << steps);
  (void)big;
}
