// S-element hot paths (Google Benchmark): building one S-element (K, M, centre-stress map and the
// flexibility K^+) against the number of boundary nodes for the eigen and the Schur strategies,
// and the per-step centre-stress evaluation from nodal forces. Targets: an 8-node linear element
// in < 150 us, a centre-stress evaluation in < 100 ns.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sbfdem/sbfem/sbfem.hpp"

namespace sb = sbfdem::sbfem;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

sbfdem::geometry::polygon regular(int n) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) v.push_back(vec2(std::cos(0.3 + 2 * pi * i / n), std::sin(0.3 + 2 * pi * i / n)));
  return sbfdem::geometry::polygon(v);
}

const sb::material mat{1.0, 0.25, 1.0, sb::plane::stress};

template <class Strategy>
void build(benchmark::State& state) {
  const sbfdem::geometry::polygon p = regular(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    sb::s_element el = sb::make_element(p, mat, sb::linear_edges{}, Strategy{});
    benchmark::DoNotOptimize(el);
  }
  state.counters["nodes"] = static_cast<double>(state.range(0));
}

void centre_stress(benchmark::State& state) {
  const sb::s_element el = sb::make_element(regular(8), mat);
  Eigen::VectorXd f = sb::point_force_loads(el, el.boundary_nodes()[0], vec2(0, -1)) +
                      sb::point_force_loads(el, el.boundary_nodes()[4], vec2(0, 1));
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& g = el.centre_stress_per_force();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.data());
    const sbfdem::voigt3<double> s = g * f;
    benchmark::DoNotOptimize(s);
  }
}

}  // namespace

BENCHMARK(build<sb::eigen_decomposition>)->RangeMultiplier(2)->Range(4, 256)->Unit(benchmark::kMicrosecond);
BENCHMARK(build<sb::schur_decomposition>)->RangeMultiplier(2)->Range(4, 256)->Unit(benchmark::kMicrosecond);
BENCHMARK(build<sb::automatic_decomposition>)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(centre_stress);

BENCHMARK_MAIN();
