#include <benchmark/benchmark.h>

#include "sbfdem/geometry/clip.hpp"

namespace g = sbfdem::geometry;

static void split_square(benchmark::State& state) {
  const g::polygon sq({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  for (auto _ : state) {
    auto r = g::split(sq, g::line<double>{sbfdem::vec2(0, 0.1), sbfdem::vec2(1, 0.2)});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(split_square);
BENCHMARK_MAIN();
