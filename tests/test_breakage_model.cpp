// The breakage model inside basic_simulation: single-grain tests against the criterion's
// prediction (Brazilian 32-gon, Mohr–Coulomb square), a crushing run with >= 1000 events
// (conservation, guards, convexity), determinism, and the cost of "none".
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace g = sbfdem::geometry;
using sbfdem::vec2;

namespace {
constexpr double pi = 3.14159265358979323846;

template <class Criterion, class Rule = b::split_by_failure_mode>
struct breakage_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
  using breakage_model = b::stress_breakage<Criterion, Rule>;
};

// sigma_xx at the centre per unit load pair +-F along y at the two given boundary points, from the
// polygon's own S-element (the "centre-stress factor" the prediction uses).
sbfdem::voigt3<double> centre_stress_per_unit_load(const g::polygon& p, const vec2& top, const vec2& bottom) {
  const b::stress_element e = b::make_stress_element(
      sbfdem::sbfem::make_element(p, sbfdem::sbfem::material{70e9, 0.25, 2650, sbfdem::sbfem::plane::stress}));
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
  const double predicted = st / per_force;  // platen force at which sigma_xx(centre) = sigma_t
  CHECK(predicted == doctest::Approx(pi * r * st).epsilon(0.03));  // the disc's 2F/(pi D)

  using traits = breakage_traits<b::tensile_at_centre<double>>;
  auto p = sbfdem::default_simulation_params();
  p.contact.area_stiffness = 1e15;
  p.contact.local_damping = 0.7;
  p.time_step = 3e-7;  // the half discs need < 4.9e-7 s (with 5e-7 the time-step rule refuses the split)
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
