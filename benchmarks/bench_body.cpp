// Cost per grain-step of deformable grains (body::deformable, docs/method.md §5) against rigid
// ones at the same Δt (issue 14's target: at most 5x): the pile of bench_dem (N irregular
// hexagons, R = 0.5 m, in a box under gravity, local damping 0.7, contact k L^2 = 1e9 N/m), E =
// 5e10 Pa (rock; E / k = 50), ν = 0.25, plane strain, one linear element per edge (12 dofs), Δt =
// 0.5 x the deformable grains' stable step for both models. Each model settles 200 steps first;
// one step is one iteration. Variants: undamped, and with Rayleigh damping (one more K product).
// deformable_mesh/<order>/<N>: the undamped pile with line elements of that order (one per edge)
// at 0.5 x its own stable step (counter dt), for the default mesh's cost against its frequency
// error (bench_body_mass; docs/method.md §5.3): cost per simulated second = CPU per step / dt.
//   bench_body [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "dem_pile.hpp"
#include "sbfdem/body/deformable.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace {

using sbfdem::vec2;

struct rigid_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
};
struct deformable_traits : rigid_traits {
  using body_model = sbfdem::body::deformable;
};

sbfdem::body::deformable rock(double rayleigh_mass, int order = 1) {
  sbfdem::body::deformable_params p;
  p.material = {5e10, 0.25, 0, sbfdem::sbfem::plane::strain};
  p.damping.mass = rayleigh_mass;
  p.discretisation = {order, 1};  // one element per edge: the 12-DOF hexagon of the tables
  return sbfdem::body::deformable(p);
}

template <class Traits>
std::unique_ptr<sbfdem::basic_simulation<Traits>> pile(std::size_t n, sbfdem::body_model_t<Traits> body, double dt) {
  sbfdem::simulation_params_for<Traits> p;
  bench::set_pile_contact(p);
  auto sim = std::make_unique<sbfdem::basic_simulation<Traits>>(p, typename Traits::breakage_model{}, std::move(body));
  const bench::pile pl = bench::make_pile(n);
  for (const std::vector<vec2>& g : pl.grains) sim->add_grain(sbfdem::geometry::polygon(g), pl.density);
  sim->add_half_plane(vec2(0, 0), vec2(1, 0));
  sim->add_half_plane(vec2(0, 1), vec2(0, 0));
  sim->add_half_plane(vec2(pl.width, 0), vec2(pl.width, 1));
  sim->params().time_step_safety = 0.5;
  sim->params().time_step = dt;
  return sim;
}

// 0.5 x the deformable pile's critical step (its elements' 2 / omega_max).
double deformable_dt(std::size_t n, int order = 1) {
  auto sim = pile<deformable_traits>(n, rock(0, order), 1e-9);
  sim->update_forces();
  return 0.5 * sim->critical_time_step();
}

template <class Sim>
void run(benchmark::State& state, Sim& sim, std::size_t n) {
  sim.run(200);
  for (auto _ : state) sim.step();
  state.counters["grains"] = double(n);
  state.counters["contacts"] = double(sim.stats().contacts);
  state.counters["dt"] = sim.params().time_step;
  state.counters["grain_steps_per_s"] =
      benchmark::Counter(double(state.iterations()) * double(n), benchmark::Counter::kIsRate);
}

void rigid(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto sim = pile<rigid_traits>(n, {}, deformable_dt(n));
  state.counters["own_dt"] = 0.5 * sim->critical_time_step();  // the rigid pile's own step
  run(state, *sim, n);
}

void deformable(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto sim = pile<deformable_traits>(n, rock(0), deformable_dt(n));
  run(state, *sim, n);
}

void deformable_damped(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto sim = pile<deformable_traits>(n, rock(100), deformable_dt(n));
  run(state, *sim, n);
}

void deformable_mesh(benchmark::State& state) {
  const auto order = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  auto sim = pile<deformable_traits>(n, rock(0, order), deformable_dt(n, order));
  run(state, *sim, n);
}

}  // namespace

BENCHMARK(deformable_mesh)->Args({1, 100})->Args({2, 100})->Args({3, 100})->Unit(benchmark::kMicrosecond);
BENCHMARK(rigid)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(deformable)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(deformable_damped)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
