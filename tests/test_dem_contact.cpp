// Narrow phase and contact laws: exact overlaps, forces equal to minus the gradient of the laws'
// potentials (finite differences), Munjiza's flat-contact force in closed form, and the hard
// geometric cases run in time (parallel edges, vertex on vertex, vertex past a corner, a fragment
// inside a large grain, grains 1000x different in size).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/described_values.hpp"
#include "sbfdem/dem/contact_laws.hpp"
#include "sbfdem/dem/munjiza.hpp"
#include "sbfdem/simulation/simulation.hpp"

using sbfdem::vec2;
namespace dem = sbfdem::dem;
namespace geo = sbfdem::geometry;

namespace {

using sbfdem::pi;

doctest::Approx rel(double expected, double tol) { return doctest::Approx(expected).epsilon(tol).scale(0); }

std::vector<vec2> square(vec2 c, double h, double angle = 0) {
  std::vector<vec2> v = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (vec2& p : v) p = vec2(c + sbfdem::rotation(angle) * p);
  return v;
}

std::vector<vec2> ngon(vec2 c, double r, int n, unsigned seed) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const double a = 2 * pi * (i + 0.3 * ((seed >> 8) / 16777216.0 - 0.5)) / n;
    v.emplace_back(c + r * vec2(std::cos(a), std::sin(a)));
  }
  return v;
}

// A body for the narrow phase: world vertices with centroid and box.
struct body {
  std::vector<vec2> v;
  dem::polygon_view<double> view() const {
    dem::polygon_view<double> p{v.data(), v.size(), geo::centroid(geo::polygon(v)), {}};
    p.box = {v[0], v[0]};
    for (const vec2& x : v) p.box = {p.box.lo.cwiseMin(x), p.box.hi.cwiseMax(x)};
    return p;
  }
  body moved(vec2 d, double turn) const {
    const vec2 c = geo::centroid(geo::polygon(v));
    body b;
    for (const vec2& x : v) b.v.push_back(c + d + sbfdem::rotation(turn) * (x - c));
    return b;
  }
};

// The laws with their test stiffness: k = 3 N/m^4, p = 5 Pa.
template <class Law>
Law law();
template <>
dem::overlap_area_penalty law() {
  return {3.0};
}
template <>
dem::munjiza_potential law() {
  return {5.0};
}

template <class Law>
bool respond(const body& a, const body& b, dem::normal_response<double>& r) {
  dem::overlap_scratch<double> s;
  s.reserve(16);
  dem::overlap<double> ov;
  const auto va = a.view(), vb = b.view();
  if (!dem::overlap_polygons(va, vb, s, ov)) return false;
  r = law<Law>().grain_grain(ov, va, vb);
  return true;
}

template <class Law>
double energy(const body& a, const body& b) {
  dem::normal_response<double> r;
  return respond<Law>(a, b, r) ? r.energy : 0.0;
}

// Force and torque on a equal minus the derivatives of the potential (central differences).
template <class Law>
void check_gradient(const body& a, const body& b, double tol) {
  dem::normal_response<double> r;
  REQUIRE(respond<Law>(a, b, r));
  const double h = 1e-6;
  const double fx = -(energy<Law>(a.moved({h, 0}, 0), b) - energy<Law>(a.moved({-h, 0}, 0), b)) / (2 * h);
  const double fy = -(energy<Law>(a.moved({0, h}, 0), b) - energy<Law>(a.moved({0, -h}, 0), b)) / (2 * h);
  const double t = -(energy<Law>(a.moved({0, 0}, h), b) - energy<Law>(a.moved({0, 0}, -h), b)) / (2 * h);
  const double scale = r.force.norm();
  CHECK(std::abs(r.force.x() - fx) <= tol * scale);
  CHECK(std::abs(r.force.y() - fy) <= tol * scale);
  CHECK(std::abs(r.torque - t) <= tol * scale);
}

}  // namespace

TEST_CASE("overlap of two offset squares: area, centroid and contact chord exact") {
  const body a{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const body b{{{0.9, 0.2}, {1.9, 0.2}, {1.9, 1.2}, {0.9, 1.2}}};
  dem::overlap_scratch<double> s;
  s.reserve(4);
  dem::overlap<double> ov;
  REQUIRE(dem::overlap_polygons(a.view(), b.view(), s, ov));
  CHECK(ov.area == rel(0.08, 1e-13));
  CHECK(ov.centroid.x() == rel(0.95, 1e-13));
  CHECK(ov.centroid.y() == rel(0.6, 1e-13));
  vec2 chord = vec2::Zero();
  for (std::size_t i = 0; i < ov.a_count; ++i) chord += ov.a_pieces[i].q - ov.a_pieces[i].p;
  CHECK((chord - vec2(-0.1, 0.8)).norm() < 1e-14);  // from (1, 0.2) up the edge, left to (0.9, 1)
  CHECK((ov.chord - chord).norm() == 0);            // the narrow phase sums the same pieces
  // Area penalty (Feng 2012): F = k A perp(chord).
  const auto r = law<dem::overlap_area_penalty>().grain_grain(ov, a.view(), b.view());
  CHECK((r.force - 3.0 * 0.08 * vec2(-0.8, -0.1)).norm() < 1e-14);
  // Separated and touching-at-a-point pairs are no contact.
  CHECK_FALSE(dem::overlap_polygons(a.view(), body{square({3, 3}, 0.5)}.view(), s, ov));
  CHECK_FALSE(dem::overlap_polygons(a.view(), body{{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}.view(), s, ov));
}

TEST_CASE("both laws are conservative: force and torque are minus the potential's gradient") {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const body a{ngon({0, 0}, 1.0, 5 + seed % 4, seed)};
    const body b{ngon({1.4, 0.2 * seed - 0.6}, 0.8, 4 + seed % 3, 100 + seed)};
    check_gradient<dem::overlap_area_penalty>(a, b, 1e-6);
    check_gradient<dem::munjiza_potential>(a, b, 1e-6);
    check_gradient<dem::munjiza_potential>(b, a, 1e-6);
  }
}

TEST_CASE("grain–wall forces are minus the gradient of the potential, both laws") {
  const auto wall_energy = [](auto law, const body& g, const dem::wall_view<double>& w,
                              dem::normal_response<double>* out) {
    dem::overlap_scratch<double> s;
    s.reserve(16);
    dem::overlap<double> ov;
    if (!dem::overlap_wall(g.view(), w, s, ov)) return 0.0;
    const auto r = law.grain_wall(ov, g.view(), w);
    if (out) *out = r;
    return r.energy;
  };
  const auto check = [&](auto law, const body& g, const dem::wall_view<double>& w) {
    dem::normal_response<double> r;
    wall_energy(law, g, w, &r);
    REQUIRE(r.force.norm() > 0);
    const double h = 1e-6;
    const double fx =
        -(wall_energy(law, g.moved({h, 0}, 0), w, nullptr) - wall_energy(law, g.moved({-h, 0}, 0), w, nullptr)) /
        (2 * h);
    const double fy =
        -(wall_energy(law, g.moved({0, h}, 0), w, nullptr) - wall_energy(law, g.moved({0, -h}, 0), w, nullptr)) /
        (2 * h);
    const double t =
        -(wall_energy(law, g.moved({0, 0}, h), w, nullptr) - wall_energy(law, g.moved({0, 0}, -h), w, nullptr)) /
        (2 * h);
    CHECK(std::abs(r.force.x() - fx) <= 1e-6 * r.force.norm());
    CHECK(std::abs(r.force.y() - fy) <= 1e-6 * r.force.norm());
    CHECK(std::abs(r.torque - t) <= 1e-6 * r.force.norm());
  };
  const vec2 d = vec2(1, 0.2).normalized();
  const dem::wall_view<double> floor{{-2, -0.9}, vec2(vec2(-2, -0.9) + d), d, sbfdem::perp(d), false};
  const dem::wall_view<double> seg{{-0.3, -0.9}, vec2(vec2(-0.3, -0.9) + 0.8 * d), d, sbfdem::perp(d), true};
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const body g{ngon({0, 0}, 1.0, 5 + seed, seed)};
    check(law<dem::overlap_area_penalty>(), g, floor);
    check(law<dem::munjiza_potential>(), g, floor);
    check(law<dem::overlap_area_penalty>(), g, seg);  // the strip's end caps cut the overlap
    check(law<dem::munjiza_potential>(), g, seg);
  }
}

TEST_CASE("Munjiza potential, aligned squares at depth δ: F = 2 p (2δ − δ²/h) per closed form") {
  // A's face inside B sees φ_B = min(δ/h, 1 − |y|/h); ∫ φ dy = 2δ − δ²/h; both passes equal.
  const double h = 0.5, delta = 0.01;
  const body a{square({-h + delta / 2, 0}, h)}, b{square({h - delta / 2, 0}, h)};
  dem::normal_response<double> r;
  REQUIRE(respond<dem::munjiza_potential>(a, b, r));
  CHECK(r.force.x() == rel(-2 * 5.0 * (2 * delta - delta * delta / h), 1e-12));
  CHECK(std::abs(r.force.y()) < 1e-12);
  CHECK(std::abs(r.torque) < 1e-12);
}

TEST_CASE("grain on a wall: overlap area and the area-penalty force") {
  sbfdem::simulation_params<> p;
  p.contact.law.area_stiffness = 1e6;
  p.time_step = 1e-5;
  sbfdem::basic_simulation<sbfdem::default_traits<>> sim(p);
  sim.add_half_plane({-3, 0}, {3, 0});
  const auto g = sim.add_grain(geo::polygon(square({0.5, 0.45}, 0.5)), 1000.0);
  sim.update_forces();
  REQUIRE(sim.contacts().size() == 1);
  const auto& c = sim.contacts()[0];
  CHECK(c.overlap == rel(0.05, 1e-12));
  CHECK(c.length == rel(1.0, 1e-12));
  CHECK(c.normal_force.y() == rel(1e6 * 0.05 * 1.0, 1e-12));  // k A L, up
  CHECK((c.normal + vec2(0, 1)).norm() < 1e-12);              // from the grain into the wall
  CHECK(std::abs(c.point.x() - 0.5) < 1e-12);
  CHECK(sim.grain(g).acceleration.y() == rel(1e6 * 0.05 / 1000.0, 1e-12));
}

namespace {

struct frictionless_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
};
struct munjiza_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using contact_law = dem::munjiza_potential;
};

// The encounters' stiffness for either law: k = 1e8 N/m^4, p = 1e6 Pa.
void set_stiffness(dem::overlap_area_penalty& l) { l.area_stiffness = 1e8; }
void set_stiffness(dem::munjiza_potential& l) { l.penalty = 1e6; }

// Runs a two-grain encounter and watches every step: forces finite, no flip of a pair's normal,
// no jump of the total energy above `jump` x the largest kinetic energy of the run.
template <class Traits>
void watch(const std::vector<vec2>& a, vec2 va, double wa, const std::vector<vec2>& b, vec2 vb, double dt,
           std::size_t steps, double jump, bool expect_contact = true) {
  sbfdem::simulation_params_for<Traits> p;
  set_stiffness(p.contact.law);
  sbfdem::basic_simulation<Traits> sim(p);
  sim.add_grain(geo::polygon(a), 1000.0, 0, va, wa);
  sim.add_grain(geo::polygon(b), 1000.0, 0, vb, 0);
  sim.params().time_step = std::min(dt, sim.time_step_limit());  // dt, or the stable limit if lower
  sim.update_forces();
  double k0 = sim.energy().kinetic();
  double e_prev = sim.energy().total(), worst = 0;
  vec2 n_prev = vec2::Zero();
  std::size_t touching = 0, flips = 0;
  bool finite = true;
  for (std::size_t i = 0; i < steps; ++i) {
    sim.step();
    const double e = sim.energy().total();
    worst = std::max(worst, std::abs(e - e_prev));
    k0 = std::max(k0, sim.energy().kinetic());
    e_prev = e;
    for (const auto& g : sim.grains()) finite = finite && g.force.allFinite() && std::isfinite(g.torque);
    if (sim.contacts().empty()) {
      n_prev.setZero();
      continue;
    }
    ++touching;
    const vec2 n = sim.contacts()[0].normal;
    finite = finite && n.allFinite();
    if (n_prev.norm() > 0 && !(n.dot(n_prev) > 0.5)) ++flips;
    n_prev = n;
  }
  CHECK(finite);
  CHECK(flips == 0);
  if (expect_contact) CHECK(touching > 10);
  MESSAGE("largest energy jump per step / largest kinetic energy: " << worst / k0);
  CHECK(worst <= jump * k0);
}

}  // namespace

TEST_CASE("hard geometry: edge to edge, parallel") {
  watch<frictionless_traits>(square({-0.51, 0}, 0.5), {1, 0}, 0, square({0.51, 0}, 0.5), {-1, 0}, 2e-6, 20000, 1e-6);
  watch<munjiza_traits>(square({-0.51, 0}, 0.5), {1, 0}, 0, square({0.51, 0}, 0.5), {-1, 0}, 2e-6, 20000, 1e-6);
}

TEST_CASE("hard geometry: vertex on vertex") {
  const double d = std::sqrt(0.5);
  watch<frictionless_traits>(square({-d - 0.01, 0}, 0.5, pi / 4), {1, 0}, 0, square({d + 0.01, 0}, 0.5, pi / 4),
                             {-1, 0}, 2e-6, 30000, 1e-6);
  watch<munjiza_traits>(square({-d - 0.01, 0}, 0.5, pi / 4), {1, 0}, 0, square({d + 0.01, 0}, 0.5, pi / 4), {-1, 0},
                        2e-6, 30000, 1e-6);
}

TEST_CASE("hard geometry: a vertex sliding past a corner") {
  // A's top-right corner grazes B's bottom-left corner while moving right.
  watch<frictionless_traits>(square({-1.02, 0}, 0.5), {2, 0}, 0, square({0, 0.98}, 0.5), {0, 0}, 2e-6, 40000, 1e-6);
  watch<munjiza_traits>(square({-1.02, 0}, 0.5), {2, 0}, 0, square({0, 0.98}, 0.5), {0, 0}, 2e-6, 40000, 1e-6);
}

TEST_CASE("hard geometry: a small fragment deep inside a large grain's overlap") {
  // Fully inside, the area penalty has no gradient; its fallback (docs/method.md §2.2) pushes the
  // fragment out along the line of centroids, a force that does not derive from the potential, so
  // energy is not conserved while it is engulfed (measured: jumps up to 1.2e-3 of the largest
  // kinetic energy). Munjiza's potential pushes it out conservatively.
  const std::vector<vec2> frag = {{0.1, 0.1}, {0.15, 0.1}, {0.12, 0.14}};
  watch<frictionless_traits>(frag, {0.1, 0}, 0, square({0, 0}, 0.5), {0, 0}, 1e-5, 2000, 2.5e-3);
  watch<munjiza_traits>(frag, {0.1, 0}, 0, square({0, 0}, 0.5), {0, 0}, 1e-6, 20000, 1e-6);
}

TEST_CASE("hard geometry: grains 1000 times different in size") {
  watch<frictionless_traits>(square({-0.5011, 0.2}, 1e-3, 0.3), {1, 0}, 0, square({0, 0}, 0.5), {0, 0}, 1e-7, 20000,
                             1e-6);
  watch<munjiza_traits>(square({-0.5011, 0.2}, 1e-3, 0.3), {1, 0}, 0, square({0, 0}, 0.5), {0, 0}, 1e-7, 20000, 1e-6);
}

TEST_CASE("each policy describes its own parameters: a bad value is refused by its dotted name") {
  const auto refusal = [](const auto& params) -> std::string {
    try {
      sbfdem::check_fields(params, "scene");
    } catch (const sbfdem::invalid_parameter& e) {
      return e.what();
    }
    return "";
  };
  sbfdem::simulation_params<> p;
  CHECK(refusal(p).empty());
  p.contact.law.area_stiffness = -1;
  CHECK(refusal(p) == "scene.contact.law.area_stiffness: must be > 0 [N/m^4], got -1");
  p = {};
  p.contact.friction.friction_coefficient = -0.1;
  CHECK(refusal(p) == "scene.contact.friction.friction_coefficient: must be >= 0, got -0.1");
  sbfdem::simulation_params_for<munjiza_traits> m;
  m.contact.law.penalty = 0;
  CHECK(refusal(m) == "scene.contact.law.penalty: must be > 0 [Pa], got 0");
  sbfdem::dem::contact_model<dem::overlap_area_penalty, dem::coulomb_spring, dem::viscous_and_local_damping> c;
  c.damping.local.coefficient = 1;
  CHECK(refusal(c) == "scene.damping.coefficient: must be in [0, 1), got 1");
  c.damping.local.coefficient = 0;
  c.damping.viscous.restitution = 0;
  CHECK(refusal(c) == "scene.damping.restitution: must be in (0, 1], got 0");
}

TEST_CASE("contact_law_variant: chosen by name, forwards to the held law, its choice is in the cache key") {
  using dem::any_contact_law;
  CHECK(std::string(any_contact_law::named("munjiza").name()) == "munjiza");
  CHECK_THROWS_WITH_AS(any_contact_law::named("hertz"),
                       "unknown contact law \"hertz\" (expected \"area_penalty\" or \"munjiza\")",
                       sbfdem::invalid_parameter);
  const body a{ngon({0, 0}, 1.0, 6, 2u)}, b{ngon({1.5, 0.1}, 0.8, 5, 7u)};
  dem::overlap_scratch<double> s;
  s.reserve(16);
  dem::overlap<double> ov;
  REQUIRE(dem::overlap_polygons(a.view(), b.view(), s, ov));
  const auto direct = law<dem::munjiza_potential>().grain_grain(ov, a.view(), b.view());
  const auto held = any_contact_law{law<dem::munjiza_potential>()}.grain_grain(ov, a.view(), b.view());
  CHECK(held.force == direct.force);
  CHECK(held.energy == direct.energy);
  // The same number under two laws is two keys, so the critical step follows a change of law.
  CHECK(sbfdem::described_values(any_contact_law{dem::overlap_area_penalty{1e8}}) !=
        sbfdem::described_values(any_contact_law{dem::munjiza_potential{1e8}}));
  struct any_law_traits : sbfdem::default_traits<> {
    using contact_law = any_contact_law;
  };
  sbfdem::basic_simulation<any_law_traits> sim;
  sim.params().contact.friction.tangential_stiffness = 0;
  sim.add_grain(geo::polygon(square({0, 0}, 0.5)), 1000.0);
  const double m_eff = 1000.0 / 3;  // I / r^2 of a unit square: m (1/6) / (1/2)
  CHECK(sim.critical_time_step() == rel(2 * std::sqrt(m_eff / (1e12 * 2)), 1e-12));  // k d^2, d^2 = 2
  sim.params().contact.law = any_contact_law{dem::munjiza_potential{1e12}};
  CHECK(sim.critical_time_step() == rel(2 * std::sqrt(m_eff / (2 * 1e12 * std::sqrt(2.0) / 0.5)), 1e-12));  // 2 p d / h
}

TEST_CASE("a law that reads only a's side of the overlap gets it without b's pieces, bit for bit") {
  const body a{ngon({0, 0}, 1.0, 7, 4u)}, b{ngon({1.4, -0.2}, 0.9, 6, 9u)};
  dem::overlap_scratch<double> s, t;
  s.reserve(16);
  t.reserve(16);
  dem::overlap<double> both, a_side;
  REQUIRE(dem::overlap_polygons(a.view(), b.view(), s, both));
  REQUIRE(dem::overlap_polygons(a.view(), b.view(), t, a_side, false));
  CHECK(both.b_count > 0);
  CHECK(a_side.b_count == 0);
  CHECK(a_side.area == both.area);
  CHECK(a_side.chord == both.chord);
  const dem::overlap_area_penalty k = law<dem::overlap_area_penalty>();
  CHECK_FALSE(dem::reads_b_pieces(k));
  CHECK(dem::reads_b_pieces(law<dem::munjiza_potential>()));
  const auto r = k.grain_grain(both, a.view(), b.view()), q = k.grain_grain(a_side, a.view(), b.view());
  CHECK(q.force == r.force);
  CHECK(q.torque == r.torque);
  CHECK(q.energy == r.energy);
}
