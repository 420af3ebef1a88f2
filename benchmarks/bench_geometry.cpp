// Geometry hot paths against polygon size n: split by a line (breakage) and convex-convex
// intersection (contact detection), in ns per call. Targets: 8-gon split < 200 ns, 8 x 8
// intersection < 300 ns on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "sbfdem/geometry/clip.hpp"

namespace g = sbfdem::geometry;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

// A regular n-gon of circumradius 1 about c, rotated by `phase`.
g::polygon regular(std::size_t n, vec2 c, double phase) {
  std::vector<vec2> v;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = phase + 2 * pi * double(i) / double(n);
    v.push_back(c + vec2(std::cos(t), std::sin(t)));
  }
  return g::polygon(v);
}

const g::line<double> cut{vec2(0.1, -0.05), vec2(std::cos(0.7), std::sin(0.7))};

// Two n-gons overlapping as two grains in contact do (centres 1.6 radii apart, rotated).
g::polygon first(std::size_t n) { return regular(n, vec2(0, 0), 0.1); }
g::polygon second(std::size_t n) { return regular(n, vec2(1.6, 0.2), 0.37); }
}  // namespace

// Split of an n-gon into two children (allocates the two child rings).
static void split(benchmark::State& state) {
  const g::polygon p = first(std::size_t(state.range(0)));
  for (auto _ : state) {
    g::split_result<double> r = g::split(p, cut);
    benchmark::DoNotOptimize(r);
  }
}

// Intersection ring of two n-gons, returned as a std::vector.
static void intersection_vector(benchmark::State& state) {
  const g::polygon a = first(std::size_t(state.range(0))), b = second(std::size_t(state.range(0)));
  for (auto _ : state) {
    std::vector<vec2> r = g::intersection_ring(a, b);
    benchmark::DoNotOptimize(r);
  }
}

// Overlap (ring, area and centroid) of two n-gons into a fixed buffer: the contact hot path.
static void overlap_buffer(benchmark::State& state) {
  const g::polygon a = first(std::size_t(state.range(0))), b = second(std::size_t(state.range(0)));
  g::ring_buffer<double> buf;
  for (auto _ : state) {
    g::overlap_result<double> o = g::overlap(a, b, buf);
    benchmark::DoNotOptimize(o);
    benchmark::ClobberMemory();
  }
}

BENCHMARK(split)->RangeMultiplier(2)->Range(4, 64);
BENCHMARK(intersection_vector)->RangeMultiplier(2)->Range(4, 64);
BENCHMARK(overlap_buffer)->RangeMultiplier(2)->Range(4, 64);
BENCHMARK_MAIN();
