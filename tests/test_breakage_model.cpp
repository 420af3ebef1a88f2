// The breakage model inside basic_simulation: single-grain tests against the criterion's
// prediction (Brazilian 32-gon, Mohr–Coulomb square), a crushing run with >= 1000 events
// (conservation, guards, convexity), determinism, and the cost of "none".
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/fallback_cuts.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace g = sbfdem::geometry;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

template <class Criterion, class Rule = b::split_by_failure_mode>
struct breakage_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
  using breakage_model = b::stress_breakage<Criterion, Rule>;
};

// sigma_xx at the centre per unit load pair +-F along y at the two given boundary points, from the
// polygon's own S-element with the breakage model's default discretisation (the "centre-stress factor"
// the prediction uses).
sbfdem::voigt3<double> centre_stress_per_unit_load(const g::polygon& p, const vec2& top, const vec2& bottom) {
  const b::stress_element e = b::make_stress_element(
      b::make_grain_element(p, sbfdem::sbfem::material{70e9, 0.25, 2650, sbfdem::sbfem::plane::stress},
                            b::default_model_params().discretisation));
  const vec2 c = g::centroid(p);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(e.element.dof_count());
  b::add_point_load(e.element.mesh(), top - c, vec2(0, -1), f, 0);
  b::add_point_load(e.element.mesh(), bottom - c, vec2(0, 1), f, 0);
  return b::stress_from_loads(e, f).centre;
}

// A grain between a fixed floor at y = -h and a platen at y = +h moving down at speed v.
template <class Sim>
sbfdem::dem::wall_id add_platens(Sim& sim, double h, double v) {
  sim.add_half_plane(vec2(-1, -h), vec2(1, -h));
  return sim.add_half_plane(vec2(1, h), vec2(-1, h), vec2(0, -v));
}

// Mirror image in the vertical line x = x0: the reflected vertex set of `a` equals that of `b`.
bool mirror_images(const g::polygon& a, const g::polygon& b, double x0, double tol) {
  if (a.size() != b.size()) return false;
  for (const vec2& p : a) {
    const vec2 m(2 * x0 - p.x(), p.y());
    if (std::none_of(b.begin(), b.end(), [&](const vec2& q) { return (q - m).norm() < tol; })) return false;
  }
  return true;
}
}  // namespace

TEST_CASE("Brazilian 32-gon between platens breaks at the predicted load along the loaded diameter") {
  const double r = 0.01, st = 1e6;
  const g::polygon disc = sbfdem::testing::regular_polygon<double>(32, r, pi / 2);
  const double per_force = centre_stress_per_unit_load(disc, vec2(0, r), vec2(0, -r))[0];
  const double predicted = st / per_force;                         // platen force at which sigma_xx(centre) = sigma_t
  CHECK(predicted == doctest::Approx(pi * r * st).epsilon(0.03));  // the disc's 2F/(pi D)

  using traits = breakage_traits<b::tensile_at_centre<double>>;
  sbfdem::simulation_params_for<traits> p;
  p.contact.law.area_stiffness = 1e15;
  p.contact.damping.coefficient = 0.7;
  p.time_step = 3e-7;        // the half discs need < 4.9e-7 s (with 5e-7 the time-step rule refuses the split)
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  sbfdem::basic_simulation<traits> sim(p, traits::breakage_model{{st}});
  sim.add_grain(disc, 2650.0);
  const auto top = add_platens(sim, r, 0.02);
  std::vector<b::breakage_event> events;
  double force_at_break = 0;
  sim.breakage().observers().push_back([&](const b::breakage_event& e) {
    events.push_back(e);
    force_at_break = sim.wall(top).normal_force;
  });
  for (int i = 0; i < 40000 && events.empty(); ++i) sim.step();
  REQUIRE(events.size() == 1);
  CHECK(force_at_break == doctest::Approx(predicted).epsilon(0.03));
  const b::breakage_event& e = events.front();
  CHECK(e.verdict.mode == b::failure_mode::tensile);
  CHECK(e.verdict.value >= 1.0);
  const double angle = std::atan2(std::abs(e.cut.direction.x()), std::abs(e.cut.direction.y()));
  CHECK(angle < pi / 180);  // within 1° of the vertical loaded diameter
  REQUIRE(sim.grain_count() == 2);
  const g::polygon left = sim.world_polygon(e.children[0]), right = sim.world_polygon(e.children[1]);
  CHECK(g::area(left) == doctest::Approx(g::area(right)).epsilon(1e-9));
  CHECK(g::area(left) + g::area(right) == doctest::Approx(g::area(disc)).epsilon(1e-12));
  CHECK(mirror_images(left, right, e.cut.point.x(), 1e-6 * r));
}

TEST_CASE("square under uniaxial compression with Mohr–Coulomb: predicted load and Coulomb angle") {
  const double a = 0.01, c = 1e5, phi = 30 * pi / 180;
  const g::polygon sq({{-a, -a}, {a, -a}, {a, a}, {-a, a}});
  // Platens load the edge midpoints; the prediction uses the square's own centre-stress factor.
  const sbfdem::voigt3<double> s = centre_stress_per_unit_load(sq, vec2(0, a), vec2(0, -a));
  const double n = (1 + std::sin(phi)) / (1 - std::sin(phi));
  const double predicted = 2 * c * std::sqrt(n) / (std::max(s[0], s[1]) * n - std::min(s[0], s[1]));

  using traits = breakage_traits<b::mohr_coulomb<double>>;
  sbfdem::simulation_params_for<traits> p;
  p.contact.law.area_stiffness = 1e13;
  p.contact.damping.coefficient = 0.7;
  p.time_step = 2e-6;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  sbfdem::basic_simulation<traits> sim(p, traits::breakage_model{{c, phi, 1e9}});
  sim.add_grain(sq, 2650.0);
  const auto top = add_platens(sim, a, 5e-4);
  std::vector<b::breakage_event> events;
  double force_at_break = 0;
  sim.breakage().observers().push_back([&](const b::breakage_event& e) {
    events.push_back(e);
    force_at_break = sim.wall(top).normal_force;
  });
  for (int i = 0; i < 20000 && events.empty(); ++i) sim.step();
  REQUIRE(events.size() == 1);
  CHECK(force_at_break == doctest::Approx(predicted).epsilon(0.03));
  CHECK(events[0].verdict.mode == b::failure_mode::shear);
  // The Coulomb plane makes 45° - phi/2 = 30° with the (vertical) major compression direction.
  const vec2 d = events[0].cut.direction.normalized();
  CHECK(std::acos(std::abs(d.y())) == doctest::Approx(pi / 4 - phi / 2).epsilon(pi / 180 / (pi / 6)));
  CHECK(g::area(sim.world_polygon(events[0].children[0])) + g::area(sim.world_polygon(events[0].children[1])) ==
        doctest::Approx(4 * a * a).epsilon(1e-12));
}

namespace {
struct crushing_result {
  std::uint64_t hash = 0;
  std::vector<b::breakage_event> events;
  double area_before = 0, area_after = 0;
  bool all_valid = true;           // every grain finite, convex and counter-clockwise at the end
  double worst_momentum = 0;       // max relative change of linear momentum across a split
  double worst_angular = 0;        // ... of angular momentum about the origin
  double smallest_parent = 1e300;  // smallest d_eq of a parent that was split [m]
  double smallest_angle = 1e300;   // smallest interior angle of a child [rad]
  b::breakage_stats stats;
};

double min_angle_of(const g::polygon& p) {
  double m = pi;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const vec2 e1 = p.vertex(i + 1) - p[i], e2 = p.vertex(i + 2) - p.vertex(i + 1);
    m = std::min(m, pi - std::atan2(sbfdem::cross<double>(e1, e2), e1.dot(e2)));
  }
  return m;
}

// `cols` x `cols` random heptagons in a box closed by a platen moving down fast; weak grains
// with random Weibull strength crush to the comminution limit.
using crush_traits = breakage_traits<b::tensile_at_centre<double>>;
crushing_result crush(int cols, int steps, double min_size, std::uint64_t seed) {
  const double cell = 0.01, w = cols * cell;
  sbfdem::simulation_params_for<crush_traits> p;
  p.contact.law.area_stiffness = 1e13;
  p.contact.damping.coefficient = 0.3;
  p.time_step = 4e-6;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  b::model_params mp = b::default_model_params();
  // One linear element per edge: these runs check conservation, guards and determinism over
  // >= 1000 splits, not the stress; the resolved default would build ~2000 elements of 24-64
  // nodes and make the test minutes long (its accuracy: test_breakage_stress.cpp).
  mp.discretisation = b::grain_discretisation::uniform();
  mp.guards.min_size = min_size;
  mp.on_unstable_fragments = b::time_step_rule::reduce_time_step;
  const b::tensile_at_centre<double> crit{2e3, {cell, 3.0, true, seed}};
  sbfdem::basic_simulation<crush_traits> sim(p, crush_traits::breakage_model(crit, {}, mp));
  std::uint64_t state = seed;
  for (int i = 0; i < cols * cols; ++i) {
    const double turn = b::uniform_open01(state, std::uint64_t(i)) * 2 * pi;
    const vec2 centre((i % cols + 0.5) * cell, (i / cols + 0.5) * cell);
    sim.add_grain(sbfdem::testing::regular_polygon<double>(7, 0.47 * cell, turn, centre), 2650.0);
  }
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  sim.add_half_plane(vec2(0, 1), vec2(0, 0));
  sim.add_half_plane(vec2(w, 0), vec2(w, 1));
  sim.add_half_plane(vec2(1, w), vec2(0, w), vec2(0, -3.0));
  crushing_result r;
  for (const auto& gr : sim.grains()) r.area_before += g::area(gr.body_shape);
  sim.breakage().observers().push_back([&](const b::breakage_event& e) {
    const auto& pa = e.parent_state;
    vec2 lin = vec2::Zero();
    double ang = 0;
    for (const auto id : e.children) {
      const auto& ch = sim.grain(id);
      lin += ch.mass * ch.velocity;
      ang += ch.inertia * ch.angular_velocity + ch.mass * sbfdem::cross<double>(ch.position, ch.velocity);
      r.smallest_angle = std::min(r.smallest_angle, min_angle_of(sim.world_polygon(id)));
    }
    const double scale = pa.mass * (pa.velocity.norm() + std::abs(pa.angular_velocity) * pa.radius) + 1e-300;
    r.worst_momentum = std::max(r.worst_momentum, (lin - pa.mass * pa.velocity).norm() / scale);
    const double ang0 = pa.inertia * pa.angular_velocity + pa.mass * sbfdem::cross<double>(pa.position, pa.velocity);
    r.worst_angular = std::max(r.worst_angular, std::abs(ang - ang0) / (scale * (pa.position.norm() + pa.radius)));
    r.smallest_parent = std::min(r.smallest_parent, g::equivalent_diameter(pa.body_shape));
    r.events.push_back(e);
  });
  sim.run(static_cast<std::size_t>(steps));
  for (const auto& gr : sim.grains()) {
    r.area_after += g::area(gr.body_shape);
    std::vector<vec2> v = sim.world_vertices(gr.id);
    const std::vector<vec2> before = v;
    try {
      g::validate_convex_ring(v, "fragment");
      r.all_valid = r.all_valid && v == before && gr.position.allFinite() && gr.velocity.allFinite();
    } catch (const sbfdem::invalid_polygon&) {
      r.all_valid = false;
    }
  }
  r.hash = sim.state_hash();
  r.stats = sim.breakage().stats();
  return r;
}
}  // namespace

TEST_CASE("crushing run with >= 1000 breakage events keeps area and momentum, guards and convexity") {
  const double min_size = 0.002;
  // Under the sanitizers 4 x 4 grains (>= 300 events: 411 in the ASan + UBSan build, where the
  // program took 48.6 s of CPU, 78.4 s with 6 x 6) instead of 10 x 10 (tests/sanitizer.hpp).
  const int cols = sbfdem_test::sanitized ? 4 : 10;
  const std::size_t wanted_events = sbfdem_test::sanitized ? 300 : 1000;
  const crushing_result r = crush(cols, 4800, min_size, 7);
  MESSAGE("events " << r.events.size() << ", S-elements " << r.stats.elements_built << ", stresses "
                    << r.stats.stress_evaluations << ", refused (sharp angle) " << r.stats.refused[4]);
  REQUIRE(r.events.size() >= wanted_events);
  CHECK(std::abs(r.area_after - r.area_before) <= 1e-12 * r.area_before);
  CHECK(r.worst_momentum <= 1e-12);
  CHECK(r.worst_angular <= 1e-12);
  CHECK(r.smallest_parent >= min_size);
  CHECK(r.smallest_angle >= b::fragment_guards<double>{}.min_angle);
  CHECK(r.all_valid);
}

TEST_CASE("determinism: the same seed gives the same fragments, bitwise") {
  const crushing_result a = crush(4, 600, 0.004, 11), b2 = crush(4, 600, 0.004, 11);
  REQUIRE(a.events.size() > 10);
  CHECK(a.hash == b2.hash);
  REQUIRE(a.events.size() == b2.events.size());
  bool same = true;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    same = same && a.events[i].children == b2.events[i].children && a.events[i].cut.point == b2.events[i].cut.point &&
           a.events[i].cut.direction == b2.events[i].cut.direction && a.events[i].time == b2.events[i].time;
  }
  CHECK(same);
  CHECK(crush(4, 600, 0.004, 12).hash != a.hash);  // another seed, other strengths
}

TEST_CASE("counters: 'none' compiles the hook out; checks every k steps; the comminution limit builds nothing") {
  static_assert(std::is_same_v<sbfdem::default_traits<>::breakage_model, sbfdem::no_breakage>);
  const auto scene = [](auto& sim) {
    sim.add_grain(sbfdem::testing::regular_polygon<double>(6, 0.01, pi / 2), 2650.0);
    sim.add_half_plane(vec2(-1, -0.01), vec2(1, -0.01));
    sim.add_half_plane(vec2(1, 0.0099), vec2(-1, 0.0099));
  };
  using traits = breakage_traits<b::tensile_at_centre<double>>;
  sbfdem::simulation_params_for<traits> p;
  p.time_step = 1e-6;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  b::model_params mp = b::default_model_params();
  mp.check_interval = 10;
  sbfdem::basic_simulation<traits> checked(p, traits::breakage_model({1e12}, {}, mp));
  scene(checked);
  checked.run(100);
  CHECK(checked.breakage().stats().checks == 10);
  CHECK(checked.breakage().stats().stress_evaluations == 10);
  CHECK(checked.breakage().stats().elements_built == 1);
  mp.guards.min_size = 1.0;  // every grain below the comminution limit: nothing to compute
  sbfdem::basic_simulation<traits> limited(p, traits::breakage_model({1e12}, {}, mp));
  scene(limited);
  limited.run(100);
  CHECK(limited.breakage().stats().elements_built == 0);
  CHECK(limited.breakage().stats().stress_evaluations == 0);
  // With no_breakage the same scene runs through the same host with the hook compiled out (local
  // damping of coefficient 0 is no damping, bit for bit).
  sbfdem::simulation_params<> rigid;
  rigid.time_step = p.time_step;
  sbfdem::simulation none(rigid);
  scene(none);
  none.run(100);
  CHECK(none.state_hash() == limited.state_hash());
}

TEST_CASE("a criterion that asks for samples gets the centre and the sector mid-lines, in the world frame") {
  using traits = breakage_traits<b::tensile_sampled<double>>;
  sbfdem::simulation_params_for<traits> p;
  p.contact.law.area_stiffness = 1e15;
  p.time_step = 3e-7;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  sbfdem::basic_simulation<traits> sim(p, traits::breakage_model{{1e12, {0.5, 1.0}}});
  const double r = 0.01;
  const auto id = sim.add_grain(sbfdem::testing::regular_polygon<double>(16, r, pi / 2, vec2(0.3, 0.2)), 2650.0);
  sim.add_half_plane(vec2(-1, 0.2 - r), vec2(1, 0.2 - r));
  sim.add_half_plane(vec2(1, 0.2 + r - 1e-5), vec2(-1, 0.2 + r - 1e-5));
  sim.run(10);
  const b::loaded_grain<double> lg = sim.breakage().load(sim, id);
  // The centre, then two levels on each boundary element's mid-line (the default's elements on
  // the 16 edges).
  const int elements =
      b::grain_layout(sbfdem::testing::regular_polygon<double>(16, r, pi / 2), b::default_model_params().discretisation)
          .element_count();
  REQUIRE(lg.samples.size() == std::size_t(1 + elements * 2));
  CHECK((lg.samples[0].point - lg.centre).norm() < 1e-12);
  CHECK((lg.samples[0].stress - lg.centre_stress).norm() <= 1e-9 * lg.centre_stress.norm());
  CHECK(lg.centre_stress[1] < 0);  // loaded across the vertical diameter
  for (const auto& s : lg.samples) CHECK((s.point - vec2(0.3, 0.2)).norm() <= r * (1 + 1e-9));
}

TEST_CASE("load() sees the host's contacts of the last step, also between checks (gathered once per step)") {
  using traits = breakage_traits<b::tensile_at_centre<double>>;
  sbfdem::simulation_params_for<traits> p;
  p.time_step = 1e-6;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  b::model_params mp = b::default_model_params();
  mp.check_interval = 10;  // steps 1..9 gather nothing: load() must gather for itself
  sbfdem::basic_simulation<traits> sim(p, traits::breakage_model({1e12}, {}, mp));
  const auto id = sim.add_grain(sbfdem::testing::regular_polygon<double>(6, 0.01, pi / 2), 2650.0);
  sim.add_half_plane(vec2(-1, -0.01), vec2(1, -0.01));
  sim.add_half_plane(vec2(1, 0.0099), vec2(-1, 0.0099));
  const auto host_force = [&] {  // net contact force on the grain, from the host's contact list
    vec2 f = vec2::Zero();
    for (const auto& c : sim.contacts()) {
      if (c.first.kind == sbfdem::dem::body_kind::grain && c.first.id == id) f += c.force();
      if (c.second.kind == sbfdem::dem::body_kind::grain && c.second.id == id) f -= c.force();
    }
    return f;
  };
  std::vector<vec2> seen;
  for (int step = 0; step < 12; ++step) {
    sim.run(1);
    const b::loaded_grain<double> lg = sim.breakage().load(sim, id);
    vec2 f = vec2::Zero();
    for (const b::contact_load<double>& c : lg.contacts) f += c.force;
    CAPTURE(step);
    CHECK((f - host_force()).norm() <= 1e-12 * host_force().norm());
    CHECK(sim.breakage().load(sim, id).centre_stress == lg.centre_stress);  // a second call: the same loads
    seen.push_back(f);
  }
  CHECK(host_force().norm() > 0);
  CHECK((seen.front() - seen.back()).norm() > 1e-6 * seen.back().norm());  // the loads did change
}

TEST_CASE("fallback cuts: the conjugate plane splits where the guards refuse the rule's shear plane") {
  // A unit square turned by 77°: shear plane 0 (30° from the vertical compression) runs 2° off its
  // diagonal, 0.025 from two corners; with edges of at least 0.2 the guards refuse it.
  const double phi = 30 * pi / 180;
  const b::loaded_grain<double> sq = sbfdem::testing::grain_stub(
      sbfdem::testing::rectangle<double>(vec2::Zero(), 0.5, 0.5, 77 * pi / 180), sbfdem::voigt3<double>(0, -5e6, 0));
  const b::decision<double> d = b::mohr_coulomb<double>{1e6, phi, 1e9}.evaluate(sq);
  REQUIRE(d.breaks);
  b::fragment_guards<double> guards{};
  guards.min_edge_length = 0.2;
  const g::line<double> plane0{d.point, b::conjugate_shear_direction(d, 0)};
  const b::cut_candidates<double> cuts = b::candidate_cuts(sq, d, plane0);
  REQUIRE(cuts.size == 2);  // the cut runs through the centroid: no centroid candidates
  CHECK(cuts.items[0].origin == b::cut_origin::split_rule);
  CHECK(cuts.items[1].origin == b::cut_origin::conjugate_plane);
  CHECK(std::abs(sbfdem::cross<double>(cuts.items[1].line.direction, b::conjugate_shear_direction(d, 1))) < 1e-15);
  CHECK(b::make_fragments(sq.shape, cuts.items[0].line, guards).status == b::fragment_status::short_edge);
  const b::fragments<double> f = b::make_fragments(sq.shape, cuts.items[1].line, guards);
  REQUIRE(f.status == b::fragment_status::split);
  // Through the centre of a square: two congruent halves; the cut is 17° off an edge normal, so the
  // cut edges are 0.5 -+ 0.5 tan 17° = 0.347 and 0.653.
  CHECK(g::area(f.children[0]) == doctest::Approx(0.5).epsilon(1e-14));
  CHECK(g::area(f.children[1]) == doctest::Approx(0.5).epsilon(1e-14));
  double shortest = 1;
  for (const auto& c : f.children)
    for (std::size_t i = 0; i < c.size(); ++i) shortest = std::min(shortest, (c.vertex(i + 1) - c[i]).norm());
  CHECK(shortest == doctest::Approx(0.5 - 0.5 * std::tan(17 * pi / 180)).epsilon(1e-12));
  // A tensile cut has no conjugate; a cut off the centroid gets the centroid candidate.
  b::decision<double> tensile = d;
  tensile.mode = b::failure_mode::tensile;
  const g::line<double> off{vec2(0.1, 0), d.stress.compression_direction()};
  const b::cut_candidates<double> t = b::candidate_cuts(sq, tensile, off);
  REQUIRE(t.size == 2);
  CHECK(t.items[1].origin == b::cut_origin::through_centroid);
  CHECK(t.items[1].line.point.norm() < 1e-15);
}

namespace {
// Splits along the major compression direction, but through a point `offset` off the evaluation
// point across it: a chord that can leave a sliver.
struct offset_cut {
  double offset = 0;
  std::optional<g::line<double>> cut(const b::loaded_grain<double>&, const b::decision<double>& d) const {
    return g::line<double>{d.point + offset * d.stress.major_direction(), d.stress.compression_direction()};
  }
};

struct brazilian_outcome {
  std::vector<b::breakage_event> events;
  b::breakage_stats stats;
  std::string summary;
  double left_area = 0, right_area = 0;
};

// The Brazilian 32-gon of radius r between platens, split by `rule` under `guards`; runs until the
// first split or 2000 steps after the first criterion hit.
brazilian_outcome brazilian(const offset_cut& rule, const b::fragment_guards<double>& guards, double r) {
  using traits = breakage_traits<b::tensile_at_centre<double>, offset_cut>;
  sbfdem::simulation_params_for<traits> p;
  p.contact.law.area_stiffness = 1e15;
  p.contact.damping.coefficient = 0.7;
  p.time_step = 3e-7;
  p.time_step_safety = 0.5;  // the limit these few-grain runs were set for (dense packings: 0.2, docs/method.md §2.6)
  b::model_params mp = b::default_model_params();
  mp.guards = guards;
  sbfdem::basic_simulation<traits> sim(p, traits::breakage_model({1e6}, rule, mp));
  sim.add_grain(sbfdem::testing::regular_polygon<double>(32, r, pi / 2), 2650.0);
  add_platens(sim, r, 0.02);
  brazilian_outcome out;
  sim.breakage().observers().push_back([&](const b::breakage_event& e) { out.events.push_back(e); });
  int after_hit = 0;
  for (int i = 0; i < 40000 && out.events.empty() && after_hit < 2000; ++i) {
    sim.step();
    after_hit += sim.breakage().stats().criterion_hits > 0;
  }
  out.stats = sim.breakage().stats();
  out.summary = sim.breakage().summary();
  if (!out.events.empty()) {
    out.left_area = g::area(sim.world_polygon(out.events[0].children[0]));
    out.right_area = g::area(sim.world_polygon(out.events[0].children[1]));
  }
  return out;
}
}  // namespace

TEST_CASE("fallback cuts in the model: a sliver refused, the cut through the centroid splits; counted") {
  const double r = 0.01;
  // A chord 0.45 r off the centre leaves a cap of 22.4 % of the disc: below a 25 % sliver guard.
  b::fragment_guards<double> guards{};
  guards.min_area_fraction = 0.25;
  const brazilian_outcome o = brazilian(offset_cut{0.45 * r}, guards, r);
  REQUIRE(o.events.size() == 1);
  CHECK(o.events[0].rule == b::cut_origin::through_centroid);
  CHECK(o.stats.criterion_hits == 1);
  CHECK(o.stats.events == 1);
  CHECK(o.stats.rule_refused[static_cast<std::size_t>(b::fragment_status::sliver)] == 1);
  CHECK(o.stats.splits_by_cut[static_cast<std::size_t>(b::cut_origin::through_centroid)] == 1);
  CHECK(o.stats.refusals() == 0);
  CHECK(o.left_area == doctest::Approx(o.right_area).epsilon(1e-9));  // the loaded diameter
  CHECK(o.summary ==
        "breakage: 1 criterion hits, 1 splits (through_centroid 1), 0 refused, 0 S-elements not built, "
        "0 grains unbreakable");
  // Without the guard the rule's own chord splits: caps of 22.4 % and 77.6 %.
  const brazilian_outcome plain = brazilian(offset_cut{0.45 * r}, b::fragment_guards<double>{}, r);
  REQUIRE(plain.events.size() == 1);
  CHECK(plain.events[0].rule == b::cut_origin::split_rule);
  const double cap = std::min(plain.left_area, plain.right_area) / (plain.left_area + plain.right_area);
  CHECK(cap == doctest::Approx(0.2236).epsilon(0.01));  // of the circle; the 32-gon differs by < 1 %
}

TEST_CASE("refused splits are counted by reason, every check, and the summary warns") {
  const double r = 0.01;
  // Every child of the 32-gon keeps an old edge of 2 r sin(pi/32) = 0.196 r: an edge guard of
  // 0.25 r refuses every cut, and the rule's own chord (3 r off) misses the grain.
  b::fragment_guards<double> guards{};
  guards.min_edge_length = 0.25 * r;
  const brazilian_outcome o = brazilian(offset_cut{3 * r}, guards, r);
  CHECK(o.events.empty());
  const auto misses = o.stats.refused[static_cast<std::size_t>(b::fragment_status::misses)];
  CHECK(misses == 2000);  // checked every step (k = 1) for 2000 steps after the first hit
  CHECK(o.stats.criterion_hits == misses);
  CHECK(o.stats.rule_refused[static_cast<std::size_t>(b::fragment_status::misses)] == misses);
  CHECK(o.stats.refusals() == o.stats.criterion_hits - o.stats.events);
  CHECK(o.summary.find("2000 refused (misses 2000)") != std::string::npos);
  CHECK(o.summary.find("WARNING: 2000 splits the criterion asked for were refused") != std::string::npos);
}

TEST_CASE("stats summary: splits by cut, refusals by reason, element failures and unbreakable grains") {
  b::breakage_stats s;
  s.criterion_hits = 9;
  s.events = 5;
  s.splits_by_cut = {3, 1, 1, 0};
  s.refused[static_cast<std::size_t>(b::fragment_status::sharp_angle)] = 2;
  s.no_cut = 1;
  s.refused_time_step = 1;
  s.element_failures = 1;
  s.marked_unbreakable = 4;
  CHECK(s.refusals() == 4);
  CHECK(b::summary(s) ==
        "breakage: 9 criterion hits, 5 splits (split_rule 3, conjugate_plane 1, through_centroid 1), 4 refused "
        "(sharp_angle 2, no_cut 1, time_step 1), 1 S-elements not built, 4 grains unbreakable; WARNING: 4 splits the "
        "criterion asked for were refused and 1 grains have no S-element: those grains stayed whole, stronger than "
        "their criterion");
}
