// The simulation host's API: grains in the body frame, stable ids, replace_grain keeping momentum
// and contact history, the time-step guard, walls (prescribed velocity, servo, reported force),
// energy balance, observers, determinism, error messages.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/dense_packing.hpp"
#include "sbfdem/testing/grain_stub.hpp"

using sbfdem::vec2;
namespace dem = sbfdem::dem;
namespace geo = sbfdem::geometry;

// Counts heap allocations (the whole test binary goes through it; only the count is read).
namespace {
std::size_t allocation_count = 0;
}  // namespace
// Not inlined: GCC 12 would otherwise see malloc() or free() inside them and warn that memory
// from operator new goes to free() (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t n) {
  ++allocation_count;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

doctest::Approx rel(double expected, double tol) { return doctest::Approx(expected).epsilon(tol).scale(0); }

using sbfdem::testing::rectangle;

// k = 1e8 N/m^4, k_t = 1e8 N/m^2, Δt = 2e-4 s, for the simulation of the given traits.
template <class Traits = sbfdem::default_traits<>>
sbfdem::simulation_params_for<Traits> soft_params() {
  sbfdem::simulation_params_for<Traits> p;
  p.contact.law.area_stiffness = 1e8;
  p.contact.friction.tangential_stiffness = 1e8;
  p.time_step = 2e-4;
  return p;
}

}  // namespace

TEST_CASE("a grain is stored in its body frame and reported back in the world frame") {
  sbfdem::simulation sim(soft_params());
  const geo::polygon tri({{1, 1}, {4, 1}, {1, 3}});
  const auto id = sim.add_grain(tri, 2000.0, 7, vec2(1, 2), 0.5);
  const auto& g = sim.grain(id);
  CHECK(g.position.x() == rel(2.0, 1e-15));
  CHECK(g.position.y() == rel(5.0 / 3.0, 1e-15));
  CHECK(g.mass == rel(2000.0 * 3.0, 1e-15));
  // Triangle about its centroid: J = A (a^2 + b^2 + c^2) / 36 with sides 3, 2, sqrt 13.
  CHECK(g.inertia == rel(2000.0 * 3.0 * (9 + 4 + 13) / 36.0, 1e-14));
  CHECK(g.material_id == 7);
  CHECK(geo::centroid(g.body_shape).norm() < 1e-15);
  const auto w = sim.world_polygon(id);
  for (std::size_t i = 0; i < 3; ++i) CHECK((w[i] - tri[i]).norm() < 1e-15);
  sim.step();
  // Free flight: x = x0 + v t, θ = ω t.
  CHECK(sim.grain(id).position.x() == rel(2.0 + 2e-4, 1e-14));
  CHECK(sim.grain(id).angle == rel(1e-4, 1e-14));
  const vec2 moved = sim.world_vertices(id)[0];
  const vec2 expect = sim.grain(id).position + sbfdem::rotation(1e-4) * (tri[0] - vec2(2, 5.0 / 3));
  CHECK((moved - expect).norm() < 1e-14);
}

TEST_CASE("ids are stable and never reused; unknown ids and bad input are refused") {
  sbfdem::simulation sim(soft_params());
  const auto a = sim.add_grain(rectangle({0, 0}, 0.5, 0.5), 1000.0);
  const auto b = sim.add_grain(rectangle({3, 0}, 0.5, 0.5), 1000.0);
  const auto c = sim.add_grain(rectangle({6, 0}, 0.5, 0.5), 1000.0);
  sim.remove_grain(a);
  CHECK_FALSE(sim.contains(a));
  CHECK(sim.grain(c).position.x() == rel(6.0, 1e-15));
  CHECK(sim.grain(b).position.x() == rel(3.0, 1e-15));
  const auto d = sim.add_grain(rectangle({9, 0}, 0.5, 0.5), 1000.0);
  CHECK(d == 3);
  CHECK_THROWS_WITH_AS(sim.grain(a), "grain 0 does not exist", sbfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(sim.remove_grain(a), "grain 0 does not exist", sbfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(sim.add_grain(rectangle({0, 5}, 0.5, 0.5), -1.0),
                       doctest::Contains("grain 4): density must be positive"), sbfdem::invalid_parameter);
  CHECK_THROWS_AS(sim.add_segment({0, 0}, {0, 0}), sbfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(sim.wall(9), "wall 9 does not exist", sbfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(sim.replace_grain(b, {}), doctest::Contains("grain 1): no children"), sbfdem::invalid_parameter);
  CHECK(sim.contains(b));
  CHECK_THROWS_WITH_AS(sim.set_velocity(c, vec2(std::nan(""), 0), 0), "set_velocity (grain 2): not finite",
                       sbfdem::invalid_parameter);
  sim.params().time_step_safety = 0;
  CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("time_step_safety must be positive"), sbfdem::invalid_parameter);
}

TEST_CASE("replace_grain keeps linear and angular momentum to round-off and fires observers") {
  sbfdem::simulation sim(soft_params());
  int added = 0, removed = 0;
  std::vector<dem::grain_id> replaced;  // parent, then children
  sim.observers().grain_added.push_back([&](const sbfdem::simulation&, dem::grain_id) { ++added; });
  sim.observers().grain_removed.push_back([&](const sbfdem::simulation&, dem::grain_id) { ++removed; });
  sim.observers().grain_replaced.push_back(
      [&](const sbfdem::simulation&, dem::grain_id parent, const std::vector<dem::grain_id>& children) {
        replaced.push_back(parent);
        replaced.insert(replaced.end(), children.begin(), children.end());
      });
  const auto other = sim.add_grain(rectangle({5, 5}, 0.3, 0.2), 1500.0, 0, vec2(-0.1, 0.2), 0.3);
  const auto id = sim.add_grain(rectangle({0.2, -0.1}, 0.6, 0.4, 0.3), 2650.0, 2, vec2(0.7, -0.4), 3.0);
  sim.step();
  const vec2 p0 = sim.linear_momentum();
  const double l0 = sim.angular_momentum();
  const auto& g = sim.grain(id);
  const auto parts = geo::split(sim.world_polygon(id), geo::line<double>{g.position + vec2(0.1, 0), vec2(0.3, 1)});
  REQUIRE(parts.status == geo::split_status::split);
  const auto kids = sim.replace_grain(id, {parts.left, parts.right});
  REQUIRE(kids.size() == 2);
  CHECK_FALSE(sim.contains(id));
  CHECK(sim.grain(kids[0]).material_id == 2);
  CHECK(added == 4);
  CHECK(removed == 1);
  CHECK(replaced == std::vector<dem::grain_id>{id, kids[0], kids[1]});
  const double scale_p = p0.norm(), scale_l = std::abs(l0);
  CHECK((sim.linear_momentum() - p0).norm() <= 1e-13 * scale_p);
  CHECK(std::abs(sim.angular_momentum() - l0) <= 1e-13 * scale_l);
  CHECK(sim.grain(kids[0]).angular_velocity == 3.0);
  CHECK(sim.contains(other));
}

TEST_CASE("replace_grain hands a contact's friction history to the child that holds the point") {
  // Block b is pushed down on block a and dragged sideways: a stuck contact with a loaded spring.
  sbfdem::simulation_params<> p = soft_params();
  p.contact.friction.friction_coefficient = 1.0;
  sbfdem::simulation sim(p);
  const auto a = sim.add_grain(rectangle({0, 0}, 1.0, 0.5), 1000.0);
  const auto b = sim.add_grain(rectangle({0.6, 1.0 - 1e-4}, 0.3, 0.5), 1000.0);
  sim.set_velocity(a, vec2(0, 0), 0);
  sim.set_velocity(b, vec2(1e-3, 0), 0);
  sim.step();
  sim.step();
  REQUIRE(sim.contacts().size() == 1);
  const vec2 ft = sim.contacts()[0].tangential_force;
  REQUIRE(ft.norm() > 0);
  // Split a vertically at x = 0.2: b (x in [0.3, 0.9]) touches only the right child.
  const auto parts = geo::split(sim.world_polygon(a), geo::line<double>{vec2(0.2, 0), vec2(0, 1)});
  REQUIRE(parts.status == geo::split_status::split);
  const auto kids = sim.replace_grain(a, {parts.left, parts.right});
  sim.set_velocity(b, vec2(0, 0), 0);
  for (auto k : kids) sim.set_velocity(k, vec2(0, 0), 0);
  sim.step();
  bool found = false;
  for (const auto& c : sim.contacts()) {
    CHECK_FALSE((c.first.id == b && c.second.id == kids[0]));
    if (c.first.id != b || c.second.id != kids[1]) continue;
    found = true;
    // Before the split a (id 0) was first, so the force on b was -ft; now b is first. The
    // spring carries over (a fresh one would give about 1 % of it after one step).
    CHECK((c.tangential_force + ft).norm() <= 5e-2 * ft.norm());
  }
  CHECK(found);
}

TEST_CASE("the time-step guard names the limiting grain; auto adjustment lowers the step") {
  sbfdem::simulation_params<> p = soft_params();
  p.time_step = 1e-2;
  p.contact.friction.tangential_stiffness = 1e4;
  sbfdem::simulation sim(p);
  sim.add_grain(rectangle({0, 0}, 0.5, 0.5), 1000.0);
  const auto small = sim.add_grain(rectangle({3, 0}, 0.25, 0.01), 1000.0);
  // The sliver: m = 10, I = m (0.5^2 + 0.02^2) / 12, r^2 = 0.0626, m_eff = I / r^2 < m,
  // k = area_stiffness (2 r)^2 > k_t; the unit square gives 1.29e-3, the sliver less.
  const double r2 = 0.0625 + 0.0001, crit = 2 * std::sqrt((10 * 4 * r2 / 12 / r2) / (1e8 * 4 * r2));
  CHECK(sim.critical_time_step() == rel(crit, 1e-12));
  // The same limit predicted for a shape not (yet) added, anywhere and at any angle: the formula
  // in the body frame about the centroid.
  const geo::polygon sliver_elsewhere = rectangle({-7, 2}, 0.25, 0.01, 0.3);
  CHECK(sim.critical_time_step(sliver_elsewhere, 1000.0) == rel(crit, 1e-12));
  CHECK(sim.critical_time_step(rectangle({0, 0}, 0.5, 0.5), 1000.0) > crit);
  CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains(("set by grain " + std::to_string(small)).c_str()),
                       sbfdem::numerical_error);
  CHECK(sim.time_step_limit() == rel(p.time_step_safety * crit, 1e-12));
  sim.params().auto_time_step = true;  // the stable step: the host sets Δt
  sim.step();
  CHECK(sim.params().time_step == rel(p.time_step_safety * crit, 1e-12));
  CHECK(sim.stats().time_step_reductions == 0);  // no split
  sim.params().auto_time_step = false;
  sim.params().time_step = -1;
  CHECK_THROWS_AS(sim.step(), sbfdem::invalid_parameter);
}

TEST_CASE("a split lowers a fixed time step to the children's limit, and counts it") {
  sbfdem::simulation_params<> p = soft_params();
  sbfdem::simulation sim(p);
  const auto id = sim.add_grain(rectangle({0, 0}, 1.0, 1.0), 1000.0);
  const double whole = sim.time_step_limit();
  sim.params().time_step = 0.9 * whole;
  sim.step();  // accepted: below the limit
  // The 2 x 2 square cut into 2 x 0.2 and 2 x 1.8: the thin one has the smaller critical step.
  const std::vector<geo::polygon> halves = {rectangle({0, -0.9}, 1.0, 0.1), rectangle({0, 0.1}, 1.0, 0.9)};
  const double predicted = sim.time_step_limit_with(halves, 1000.0);
  CHECK(predicted == rel(p.time_step_safety * sim.critical_time_step(halves[0], 1000.0), 1e-12));
  REQUIRE(predicted < sim.params().time_step);
  sim.replace_grain(id, halves);
  CHECK(sim.params().time_step == rel(predicted, 1e-12));
  CHECK(sim.time_step_limit() == rel(predicted, 1e-12));
  CHECK(sim.stats().time_step_reductions == 1);
  sim.step();  // the lowered fixed Δt is accepted
  // A fixed Δt above the limit set by the user is still refused.
  sim.params().time_step = 1.01 * predicted;
  CHECK_THROWS_AS(sim.step(), sbfdem::numerical_error);
}

TEST_CASE("a stable-step limit that is NaN or zero is refused, never passed") {
  // A NaN stiffness makes that grain's critical step NaN: before, the minimum skipped it and the
  // guard passed; now it names the grain. An infinite one makes the limit 0.
  for (const double k : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    sbfdem::simulation sim(soft_params());
    sim.add_grain(rectangle({0, 0}, 0.5, 0.5), 1000.0);
    sim.params().contact.law.area_stiffness = k;
    CHECK_THROWS_WITH_AS(sim.step(),
                         doctest::Contains(std::isnan(k) ? "the stable time step limit is nan s (set by grain 0)"
                                                         : "the stable time step limit is 0 s (set by grain 0)"),
                         sbfdem::numerical_error);
  }
}

TEST_CASE("a non-finite state is refused naming the step, the grain or wall, and the quantity") {
  sbfdem::simulation sim(soft_params());
  sim.add_grain(rectangle({0, 0}, 0.5, 0.5), 1000.0);
  const auto fast = sim.add_grain(rectangle({3, 0}, 0.5, 0.5), 1000.0);
  sim.add_half_plane({-5, -1}, {5, -1});
  sim.step();
  CHECK_NOTHROW(sbfdem::check_finite_state(sim, 1));
  // m = 1000 kg/m, v = 1e160 m/s: every coordinate finite, m v^2 / 2 = 5e322 overflows.
  sim.set_velocity(fast, {1e160, 0}, 0);
  CHECK_THROWS_WITH_AS(sbfdem::check_finite_state(sim, 1),
                       "step 1 (t = 0.0002 s): grain 1: kinetic energy is not finite (inf); the run is stopped",
                       sbfdem::numerical_error);
  // Each quantity by name, on plain grain and wall records.
  std::vector<dem::grain<double>> grains(1);
  grains[0].id = 5;
  grains[0].angular_velocity = std::nan("");
  const std::vector<dem::wall<double>> none;
  CHECK_THROWS_WITH_AS(sbfdem::check_finite_state(grains, none, 7, 0.5),
                       "step 7 (t = 0.5 s): grain 5: angular velocity is not finite (nan); the run is stopped",
                       sbfdem::numerical_error);
  grains[0].angular_velocity = 0;
  grains[0].force = vec2(1, -std::numeric_limits<double>::infinity());
  CHECK_THROWS_WITH_AS(sbfdem::check_finite_state(grains, none, 7, 0.5),
                       doctest::Contains("grain 5: force is not finite (-inf)"), sbfdem::numerical_error);
  grains[0].force = vec2::Zero();
  std::vector<dem::wall<double>> walls(1);
  walls[0].id = 2;
  walls[0].b = vec2(std::nan(""), 0);
  CHECK_THROWS_WITH_AS(sbfdem::check_finite_state(grains, walls, 7, 0.5),
                       doctest::Contains("wall 2: end point is not finite (nan)"), sbfdem::numerical_error);
}

TEST_CASE("walls: prescribed velocity, reported force equals the contact forces, segment ends") {
  sbfdem::simulation_params<> p = soft_params();
  p.gravity = vec2(0, -9.81);
  sbfdem::basic_simulation<sbfdem::default_traits<>> sim(p);
  const auto floor = sim.add_segment({-1, 0}, {1, 0});
  const auto plate = sim.add_half_plane({5, 1}, {6, 1}, vec2(0, 0.5));
  const auto on = sim.add_grain(rectangle({0, 0.5}, 0.4, 0.5), 1000.0);
  const auto off = sim.add_grain(rectangle({3, 0.5}, 0.4, 0.5), 1000.0);  // beyond the segment's end
  sim.run(100);
  CHECK(sim.wall(plate).a.y() == rel(1 + 0.5 * 100 * 2e-4, 1e-12));
  CHECK(sim.grain(off).position.y() < 0.5 - 0.5 * 9.81 * 0.02 * 0.02 * 0.99);
  vec2 sum = vec2::Zero();
  for (const auto& c : sim.contacts())
    if (c.second.kind == dem::body_kind::wall && c.second.id == floor) sum -= c.force();
  CHECK(sim.wall(floor).contacts == 1);
  CHECK((sum - sim.wall(floor).force).norm() < 1e-9 * sum.norm());
  CHECK(sim.grain(on).position.y() > 0.49);
}

TEST_CASE("a wall moved or turned between steps finds every grain it reaches (its candidates follow it)") {
  sbfdem::simulation_params<> p = soft_params();
  p.gravity = vec2::Zero();
  sbfdem::simulation sim(p);
  // Ten unit squares in a row, bottoms at y = -0.5; the skin is 0.1 x 0.707 m.
  for (int i = 0; i < 10; ++i) sim.add_grain(rectangle({1.5 * i, 0.0}, 0.5, 0.5), 1000.0);
  const auto floor = sim.add_half_plane({0, -0.6}, {1, -0.6});
  sim.update_forces();
  CHECK(sim.wall(floor).contacts == 0);
  // Turned about a by 0.02 rad: b moves 0.02 m (under half the skin), but far along the wall the
  // face rises above y = -0.5 for x > 5 m: grains 4 to 9 are reached, grain 3 just touches.
  sim.set_wall_position(floor, {0, -0.6}, {1, -0.58});
  sim.update_forces();
  CHECK(sim.wall(floor).contacts == 6);
  // Moved 0.5 m up at once, far beyond the skin: every grain.
  sim.set_wall_position(floor, {0, -0.1}, {1, -0.1});
  sim.update_forces();
  CHECK(sim.wall(floor).contacts == 10);
  // And at speed: 3 skins in one step.
  sim.set_wall_position(floor, {0, -0.7}, {1, -0.7});
  const double skin = 0.1 * std::sqrt(0.5), dt = 2e-4;
  sim.set_wall_velocity(floor, vec2(0, 3 * skin / dt));
  sim.step();  // the face at -0.7 + 3 skins = -0.488: into every grain at once
  CHECK(sim.wall(floor).a.y() == rel(-0.7 + 3 * skin, 1e-12));
  CHECK(sim.wall(floor).contacts == 10);
}

namespace {
struct quiet_traits : sbfdem::default_traits<> {
  using damping = dem::local_damping;
};
}  // namespace

TEST_CASE("a servo wall holds the target normal stress on a block") {
  auto p = soft_params<quiet_traits>();
  p.contact.damping.coefficient = 0.7;
  sbfdem::basic_simulation<quiet_traits> sim(p);
  sim.add_half_plane({-5, 0}, {5, 0});
  const auto top = sim.add_half_plane({5, 1.05}, {-5, 1.05});  // grains below it
  sim.add_grain(rectangle({0, 0.5}, 0.5, 0.5), 1000.0);
  dem::servo_params<double> s;
  s.target_stress = 2e4;
  s.stress_length = 1.0;
  s.gain = 1e-5;
  s.max_speed = 0.5;
  sim.set_servo(top, s);
  sim.run(5000);
  CHECK(sim.wall(top).stress() == rel(2e4, 1e-2));
  CHECK(sim.wall(0).normal_force == rel(2e4, 1e-2));
  sim.set_servo_length(top, 2.0);  // the same force now means half the stress
  CHECK(sim.wall(top).stress() == rel(1e4, 1e-2));
  CHECK_THROWS_AS(sim.set_servo_length(top, 0.0), sbfdem::invalid_parameter);
}

namespace {
struct viscous_traits : sbfdem::default_traits<> {
  using damping = dem::viscous_restitution;
};
}  // namespace

namespace {
// Six blocks pushed by a wall along a floor under gravity, with friction and contact damping, for
// 1 s; returns |E_total(end) - E_total(0)| / max(kinetic, |work of gravity|).
double balance_error(double dt) {
  auto p = soft_params<viscous_traits>();
  p.gravity = vec2(0, -9.81);
  p.contact.friction.friction_coefficient = 0.4;
  p.contact.damping.restitution = 0.6;
  p.time_step = dt;
  sbfdem::basic_simulation<viscous_traits> sim(p);
  sim.add_half_plane({-5, 0}, {5, 0});
  sim.add_half_plane({-2, 5}, {-2, -5}, vec2(1.0, 0));  // a pusher from the left
  for (int i = 0; i < 6; ++i)
    sim.add_grain(rectangle({-1.5 + 0.55 * i, 0.3 + 0.6 * (i % 2)}, 0.25, 0.25, 0.1 * i), 1000.0, 0,
                  vec2(0.5 - 0.2 * i, 0), 0.1 * i);
  sim.update_forces();  // one grain starts overlapping the floor: count its elastic energy
  const double e0 = sim.energy().total();
  double scale = 0;
  const auto steps = static_cast<std::size_t>(std::lround(1.0 / dt));
  for (std::size_t i = 0; i < steps; ++i) {
    sim.step();
    const auto e = sim.energy();
    scale = std::max({scale, e.kinetic(), std::abs(e.work_gravity)});
  }
  const auto e = sim.energy();
  CHECK(e.dissipated_friction > 0);
  CHECK(e.dissipated_damping > 0);
  CHECK(e.work_walls > 0);
  return std::abs(e.total() - e0) / scale;
}
}  // namespace

TEST_CASE("energy balance with gravity, friction, damping and a moving wall closes") {
  // Dissipation is integrated with the step's velocities: the balance closes at first order.
  const double e1 = balance_error(1e-4), e2 = balance_error(5e-5);
  MESSAGE("relative balance error " << e1 << " (dt), " << e2 << " (dt/2)");
  CHECK(e1 < 5e-3);
  CHECK(e2 < 0.6 * e1);
}

TEST_CASE("observers and counters; the same scene twice gives a bitwise-identical hash") {
  const auto run = [](double nudge) {
    sbfdem::simulation sim(soft_params());
    std::size_t steps = 0, contacts = 0;
    sim.observers().step.push_back([&](const sbfdem::simulation&) { ++steps; });
    sim.observers().contact.push_back([&](const sbfdem::simulation&, const dem::contact<double>&) { ++contacts; });
    sim.add_half_plane({-5, 0}, {5, 0});
    for (int i = 0; i < 8; ++i)
      sim.add_grain(rectangle({0.3 * i, 0.5 + 1.1 * i}, 0.5, 0.5, 0.2 * i + nudge), 1000.0, 0, vec2(0, -1));
    sim.run(3000);
    CHECK(steps == 3000);
    CHECK(sim.stats().steps == 3000);
    CHECK(contacts > 0);
    return sim.state_hash();
  };
  CHECK(run(0) == run(0));
  CHECK(run(0) != run(1e-12));
}

namespace {
// Counts the stage hooks (a benchmark would read a clock here instead).
struct counting_profiler {
  std::array<int, std::size_t(dem::stage::count)> begun{}, ended{};
  void begin(dem::stage s) { ++begun[std::size_t(s)]; }
  void end(dem::stage s) { ++ended[std::size_t(s)]; }
};
struct profiled_traits : sbfdem::default_traits<> {
  using profiler = counting_profiler;
};
}  // namespace

TEST_CASE("an optional profiler sees every stage of every step") {
  sbfdem::basic_simulation<profiled_traits> sim(soft_params<profiled_traits>());
  sim.add_half_plane({-5, 0}, {5, 0});
  sim.add_grain(rectangle({0, 0.49}, 0.5, 0.5), 1000.0);
  sim.run(10);
  const auto& p = sim.profiler();
  CHECK(p.begun == p.ended);
  CHECK(p.begun[std::size_t(dem::stage::grain_contacts)] == 11);  // 10 steps + the first evaluation
  CHECK(p.begun[std::size_t(dem::stage::wall_contacts)] == 11);
  CHECK(p.begun[std::size_t(dem::stage::broad_phase)] >= 1);
  // Per step: the first half, then accelerate with the second half in one pass (rigid grains, no
  // contact observer); the first evaluation accelerates once.
  CHECK(p.begun[std::size_t(dem::stage::integration)] == 2 * 10 + 1);
}

TEST_CASE("no heap allocation per step once warm (only rare buffer growth)") {
  auto p = soft_params<quiet_traits>();
  p.gravity = vec2(0, -9.81);
  p.contact.friction.friction_coefficient = 0.5;
  p.contact.damping.coefficient = 0.3;
  sbfdem::basic_simulation<quiet_traits> sim(p);
  sim.add_half_plane({-5, 0}, {5, 0});
  sim.add_half_plane({-5, 10}, {-5, 0});
  sim.add_half_plane({5, 0}, {5, 10});
  for (int i = 0; i < 60; ++i)
    sim.add_grain(rectangle({-4.4 + 0.8 * (i % 12), 0.4 + 0.8 * (i / 12)}, 0.35, 0.3, 0.3 * i), 1000.0);
  sim.run(2000);  // warm: buffers reach their working size
  const std::size_t before = allocation_count;
  sim.run(1000);
  CHECK(sim.stats().contacts > 60);
  // A buffer may still grow (geometrically) while the pile compacts; a per-step allocation
  // would show up here as >= 1000.
  CHECK(allocation_count - before <= 2);
}

// The time step's default safety factor (docs/method.md §2.6, benchmarks/RESULTS.md "Time step
// (issue 11)") on small dense packings pressed into their box, under gravity, with the experiments'
// contact: at the accepted limit nothing grows over 1e5 steps; at 1.5x the limit the packing that
// sets the default (hexagons with local damping 0.7, largest stable ratio 0.279 for 8 x 8 in the
// benchmark) blows up. The other packings are stable well above 1.5x (the estimate is conservative
// for them: benchmarks/RESULTS.md), so only this one can show the blow-up.
namespace {
// ASan + UBSan at -O1 ran 1e4 steps of the three packings in 54 s of CPU (about 50x Release per
// step): 3000 there (the hexagons at 1.5x blow up within 2000 steps), 1e5 in Release.
constexpr std::size_t stability_steps = sbfdem_test::sanitized ? 3000 : 100000;

struct stability_traits : sbfdem::default_traits<> {
  using damping = dem::viscous_and_local_damping;
};

sbfdem::simulation_params_for<stability_traits> stability_params(double local_damping) {
  sbfdem::simulation_params_for<stability_traits> p;
  p.gravity = vec2(0, -9.81);
  p.contact.law.area_stiffness = 2.5e12;  // experiments/biaxial_params.hpp
  p.contact.friction.tangential_stiffness = 5e8;
  p.contact.friction.friction_coefficient = 0.5;
  p.contact.damping.local.coefficient = local_damping;
  return p;
}

struct stability_case {
  const char* name;
  sbfdem::testing::dense_packing packing;
  double local_damping;
};

std::vector<stability_case> stability_cases() {
  namespace t = sbfdem::testing;
  const double squeeze = 0.005;
  return {{"hexagons 7 x 7, local damping", t::hexagon_packing(7, 7, 0.005, squeeze), 0.7},
          {"voronoi, local damping", t::voronoi_packing(0.06, 0.06, 0.01, 0.03, squeeze, 7), 0.7},
          {"voronoi + fragments/10", t::fragment_packing(0.04, 0.04, 0.01, 0.02, squeeze, 7), 0.0}};
}
}  // namespace

TEST_CASE("dense packings at the accepted time-step limit: no energy or kinetic-energy growth over 1e5 steps") {
  for (const stability_case& c : stability_cases()) {
    const sbfdem::testing::stability_result r = sbfdem::testing::stability_run<stability_traits>(
        c.packing, stability_params(c.local_damping), 2650, sbfdem::default_time_step_safety, stability_steps, 1.1);
    INFO(std::string(c.name) << ": " << c.packing.grains.size() << " grains");
    MESSAGE(std::string(c.name) << ": " << c.packing.grains.size() << " grains, max energy ratio " << r.max_energy_ratio
                                << ", kinetic first/last tenth " << r.kinetic_first << " / " << r.kinetic_last);
    CHECK_FALSE(r.blew_up);
    CHECK(r.max_energy_ratio <= 1.015);  // measured 1.0071 (hexagons), 1.0018, 1.00003
    CHECK(r.kinetic_last <= 1.5 * r.kinetic_first);
  }
}

TEST_CASE("at 1.5x the accepted time-step limit the hexagon packing with local damping blows up") {
  const stability_case c = stability_cases()[0];
  const sbfdem::testing::stability_result r = sbfdem::testing::stability_run<stability_traits>(
      c.packing, stability_params(c.local_damping), 2650, 1.5 * sbfdem::default_time_step_safety, stability_steps, 1.1);
  CHECK(r.blew_up);
}
