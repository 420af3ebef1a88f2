// Broad phase: the cell grid and sort-and-sweep find exactly the pairs brute force finds, on
// random boxes of a wide size range and inside simulations as grains move, are added and removed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sbfdem/simulation/simulation.hpp"

using sbfdem::vec2;
namespace dem = sbfdem::dem;
namespace geo = sbfdem::geometry;

namespace {

using sbfdem::pi;

struct lcg {
  unsigned long long s;
  double operator()() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
};

std::vector<dem::aabb<double>> random_boxes(std::size_t n, double size_range, unsigned seed) {
  lcg r{seed};
  std::vector<dem::aabb<double>> b(n);
  const double side = std::sqrt(static_cast<double>(n));
  for (auto& x : b) {
    const vec2 c(side * r(), side * r());
    const double h = 0.5 * std::pow(size_range, -r());  // half-sizes from 0.5 down to 0.5/range
    const vec2 e(h * (0.5 + r()), h * (0.5 + r()));
    x = {c - e, c + e};
  }
  return b;
}

template <class BroadPhase>
std::vector<dem::index_pair> sorted_pairs(BroadPhase& bp, const std::vector<dem::aabb<double>>& b) {
  std::vector<dem::index_pair> p;
  bp.find_pairs(b, p);
  std::sort(p.begin(), p.end());
  return p;
}

}  // namespace

TEST_CASE("cell grid, hierarchical grid and sort-and-sweep equal brute force on random boxes") {
  for (double range : {1.0, 30.0, 1000.0}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto boxes = random_boxes(1500, range, seed);
      dem::brute_force bf;
      dem::cell_grid grid;
      dem::sort_and_sweep sweep;
      dem::hierarchical_grid levels;
      const auto ref = sorted_pairs(bf, boxes);
      CHECK(sorted_pairs(levels, boxes) == ref);
      CHECK(ref.size() > 100);
      CHECK(sorted_pairs(grid, boxes) == ref);
      CHECK(sorted_pairs(sweep, boxes) == ref);
      const auto again = sorted_pairs(grid, boxes);  // reused buffers give the same answer
      CHECK(again == ref);
      // No pair twice, every pair ordered.
      CHECK(std::adjacent_find(ref.begin(), ref.end()) == ref.end());
    }
  }
}

TEST_CASE("broad phase on degenerate input: empty, one box, all boxes identical") {
  dem::cell_grid grid;
  dem::hierarchical_grid levels;
  std::vector<dem::index_pair> p;
  levels.find_pairs(std::vector<dem::aabb<double>>(5, dem::aabb<double>{vec2(0, 0), vec2(1, 1)}), p);
  CHECK(p.size() == 10);
  grid.find_pairs(std::vector<dem::aabb<double>>{}, p);
  CHECK(p.empty());
  const dem::aabb<double> unit{vec2(0, 0), vec2(1, 1)};
  grid.find_pairs(std::vector<dem::aabb<double>>{unit}, p);
  CHECK(p.empty());
  grid.find_pairs(std::vector<dem::aabb<double>>(5, unit), p);
  CHECK(p.size() == 10);  // 5 choose 2
}

namespace {

template <class BroadPhase>
struct traits_with : sbfdem::default_traits<> {
  using broad_phase = BroadPhase;
};

geo::polygon hexagon(vec2 c, double r, double turn) {
  std::vector<vec2> v;
  for (int i = 0; i < 6; ++i) {
    const double a = turn + pi * i / 3;
    v.emplace_back(c + r * vec2(std::cos(a), std::sin(a)));
  }
  return geo::polygon(v);
}

// A gas of hexagons of sizes 0.02 .. 0.4 in a box, grains removed and added as it runs.
template <class Sim>
std::size_t run_gas(Sim& sim) {
  std::size_t contact_steps = 0;  // sum over steps of the active contacts
  sim.observers().step.push_back([&](const Sim& s) { contact_steps += s.contacts().size(); });
  lcg r{7};
  sim.add_half_plane({0, 0}, {1, 0});
  sim.add_half_plane({10, 0}, {10, 1});
  sim.add_half_plane({10, 10}, {9, 10});
  sim.add_half_plane({0, 10}, {0, 9});
  // 15 x 15 sites 0.6 apart, radii 0.01 .. 0.29: no overlap at the start.
  for (int i = 0; i < 225; ++i) {
    const vec2 c(0.8 + 0.6 * (i % 15), 0.8 + 0.6 * (i / 15));
    sim.add_grain(hexagon(c, 0.01 + 0.28 * r() * r(), r()), 1000.0, 0, vec2(2 * r() - 1, 2 * r() - 1), 4 * r() - 2);
  }
  for (int round = 0; round < 5; ++round) {
    sim.run(400);
    for (int k = 0; k < 10; ++k) sim.remove_grain(sim.grains()[(37 * k + round) % sim.grain_count()].id);
    for (int k = 0; k < 10; ++k) sim.add_grain(hexagon(vec2(0.5 + 0.3 * k, 9.75 - 0.05 * round), 0.01, 0), 1000.0);
  }
  sim.run(400);
  sim.observers().step.clear();
  return contact_steps;
}

}  // namespace

TEST_CASE("inside the simulation: every broad phase gives one state") {
  sbfdem::simulation_params<> p;
  p.contact.law.area_stiffness = 1e9;
  p.contact.friction.tangential_stiffness = 1e5;
  p.time_step = 4e-4;
  p.time_step_safety = 0.5;  // the step this comparison was recorded at (the default is 0.2)
  sbfdem::basic_simulation<traits_with<dem::brute_force>> a(p);
  sbfdem::basic_simulation<traits_with<dem::cell_grid>> b(p);
  sbfdem::basic_simulation<traits_with<dem::sort_and_sweep>> c(p);
  sbfdem::basic_simulation<traits_with<dem::hierarchical_grid>> d(p);
  const std::size_t touching = run_gas(a);
  CHECK(run_gas(b) == touching);
  CHECK(run_gas(c) == touching);
  CHECK(run_gas(d) == touching);
  CHECK(touching > 1000);
  CHECK(a.stats().grains_removed == 50);
  // The skin keeps rebuilds well below one per step.
  CHECK(b.stats().broad_phase_rebuilds < b.stats().steps / 2);
  CHECK(a.state_hash() == b.state_hash());
  CHECK(a.state_hash() == c.state_hash());
  CHECK(a.state_hash() == d.state_hash());
  REQUIRE(a.contacts().size() == b.contacts().size());
  for (std::size_t i = 0; i < a.contacts().size(); ++i) {
    CHECK(a.contacts()[i].first == b.contacts()[i].first);
    CHECK(a.contacts()[i].second == b.contacts()[i].second);
  }
}
