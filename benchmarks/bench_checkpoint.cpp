// Checkpoint cost (io/checkpoint.hpp) on the settled pile of bench_dem (benchmarks/dem_pile.hpp):
// one step (`step/N`), the state encoded to bytes in memory (`encode/N`), the file written through
// its temporary and the rename (`save/N`), and read, checked and restored into a new simulation
// (`load/N`); the counter `bytes` is the file size. `element_rebuild`: one S-element of a pile
// hexagon (R = 10 mm) with the breakage model's default discretisation (/0) or corner-graded cubic
// elements (/1), rebuilt on use after a load instead of
// stored (counter `dof`; storing it would take at least its stiffness and flexibility, 2 dof^2
// doubles). Results: benchmarks/RESULTS.md "Checkpoint".
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dem_pile.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/core/reproducible.hpp"
#include "sbfdem/io/checkpoint.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace {

using sbfdem::vec2;

struct pile_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
};
using pile_simulation = sbfdem::basic_simulation<pile_traits>;

// As bench_dem: k L^2 = 1e9 N/m for a contact as long as R, k_t = 1e9 N/m^2, mu = 0.5, local
// damping 0.7, Δt = 0.5 x the critical step; settled 300 steps (contacts and friction springs).
pile_simulation& settled(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<pile_simulation>> cache;
  std::unique_ptr<pile_simulation>& sim = cache[n];
  if (sim) return *sim;
  sbfdem::simulation_params_for<pile_traits> p;
  bench::set_pile_contact(p);
  const bench::pile pile = bench::make_pile(n);
  sim = std::make_unique<pile_simulation>(p);
  for (const std::vector<vec2>& g : pile.grains) sim->add_grain(sbfdem::geometry::polygon(g), pile.density);
  sim->add_half_plane(vec2(0, 0), vec2(1, 0));
  sim->add_half_plane(vec2(0, 1), vec2(0, 0));
  sim->add_half_plane(vec2(pile.width, 0), vec2(pile.width, 1));
  sim->params().time_step = 0.5 * sim->critical_time_step();
  sim->params().time_step_safety = 0.5;
  sim->run(300);
  return *sim;
}

std::string checkpoint_path() {
  return (std::filesystem::temp_directory_path() / ("sbfdem_bench_checkpoint_" + std::to_string(getpid()) + ".sbfck"))
      .string();
}

void step(benchmark::State& state) {
  pile_simulation& sim = settled(std::size_t(state.range(0)));
  for (auto _ : state) sim.step();
  state.counters["contacts"] = double(sim.contacts().size());
}

void encode(benchmark::State& state) {
  const pile_simulation& sim = settled(std::size_t(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<unsigned char> b = sbfdem::io::checkpoint_bytes(sim);
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["bytes"] = double(bytes);
}

void save(benchmark::State& state) {
  const pile_simulation& sim = settled(std::size_t(state.range(0)));
  const std::string path = checkpoint_path();
  for (auto _ : state) sbfdem::io::save_checkpoint(sim, path);
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

void load(benchmark::State& state) {
  const pile_simulation& sim = settled(std::size_t(state.range(0)));
  const std::string path = checkpoint_path();
  sbfdem::io::save_checkpoint(sim, path);
  pile_simulation back;
  for (auto _ : state) sbfdem::io::load_checkpoint(back, path);
  if (back.state_hash() != sim.state_hash()) state.SkipWithError("the loaded state differs");
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

void element_rebuild(benchmark::State& state) {
  // The pile's first hexagon scaled to R = 10 mm (a grain of the biaxial test's 10-40 mm).
  const bench::pile pile = bench::make_pile(1);
  std::vector<vec2> v;
  for (const vec2& p : pile.grains[0]) v.push_back(0.02 * p);
  const sbfdem::geometry::polygon shape = sbfdem::grain_at_rest(sbfdem::geometry::polygon(v), pile.density).body_shape;
  const sbfdem::sbfem::material m{70e9, 0.25, pile.density, sbfdem::sbfem::plane::stress};
  // 0: the breakage model's default discretisation; 1: corner-graded cubic elements.
  const sbfdem::breakage::grain_discretisation d = state.range(0) == 0
                                                       ? sbfdem::breakage::default_model_params().discretisation
                                                       : sbfdem::breakage::grain_discretisation::corner_graded();
  std::size_t dof = 0;
  for (auto _ : state) {
    const sbfdem::breakage::stress_element e =
        sbfdem::breakage::make_stress_element(sbfdem::breakage::make_grain_element(shape, m, d));
    dof = e.element.dof_count();
    benchmark::DoNotOptimize(e.mass);
  }
  state.counters["dof"] = double(dof);
  state.counters["stored_bytes_at_least"] = double(2 * dof * dof * sizeof(double));
}

}  // namespace

BENCHMARK(element_rebuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(step)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(encode)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(save)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(load)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  sbfdem::pin_product_blocking();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
