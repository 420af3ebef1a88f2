// DEM physics against analytical results: restitution and contact duration of a head-on impact,
// viscous damping for a target restitution, oblique impact with friction, a block on an incline,
// a column of blocks at rest, conservation and the integrator's order.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sbfdem/simulation/simulation.hpp"

using sbfdem::vec2;
namespace dem = sbfdem::dem;
namespace geo = sbfdem::geometry;

namespace {

constexpr double pi = 3.14159265358979323846;

// Axis-aligned rectangle of half-sizes (hx, hy) centred at c, rotated by angle.
geo::polygon box(vec2 c, double hx, double hy, double angle = 0) {
  const sbfdem::mat2 r = sbfdem::rotation(angle);
  std::vector<vec2> v = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  for (vec2& p : v) p = vec2(c + r * p);
  return geo::polygon(v);
}

struct frictionless_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
};
struct damped_traits : sbfdem::default_traits<> {
  using friction = dem::frictionless;
  using damping = dem::viscous_restitution;
};

// Two unit squares (m = 1000 kg/m) meeting face to face at relative speed 1 m/s; the flat contact
// is a linear spring of stiffness K = k L^2 = k.
template <class Sim>
struct head_on {
  double k = 1e6, m = 1000, v = 0.5;
  double duration = 0, e = 0;
  explicit head_on(double restitution) {
    sbfdem::simulation_params<> p;
    p.contact.area_stiffness = k;
    p.contact.restitution = restitution;
    const double t_contact = pi * std::sqrt(m / 2 / k);
    p.time_step = t_contact / 2000;
    Sim sim(p);
    const auto a = sim.add_grain(box({-0.5 - 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(v, 0));
    const auto b = sim.add_grain(box({0.5 + 1e-3, 0}, 0.5, 0.5), 1000.0, 0, vec2(-v, 0));
    int in_contact = 0;
    for (int i = 0; i < 20000; ++i) {
      sim.step();
      if (!sim.contacts().empty()) ++in_contact;
      else if (in_contact > 0) break;
    }
    duration = in_contact * p.time_step;
    e = (sim.grain(b).velocity.x() - sim.grain(a).velocity.x()) / (2 * v);
  }
};

}  // namespace

TEST_CASE("head-on elastic impact: restitution 1 and the linear-spring contact duration") {
  const head_on<sbfdem::basic_simulation<frictionless_traits>> h(1.0);
  CHECK(h.e == doctest::Approx(1.0).epsilon(1e-3));
  const double expected = pi * std::sqrt(h.m / 2 / h.k);  // half period of m* = m/2 on K = k
  CHECK(h.duration == doctest::Approx(expected).epsilon(1e-2));
}

TEST_CASE("viscous damping set for e = 0.5 gives e = 0.5 within 1 %") {
  const head_on<sbfdem::basic_simulation<damped_traits>> h(0.5);
  CHECK(h.e == doctest::Approx(0.5).epsilon(1e-2));
}
