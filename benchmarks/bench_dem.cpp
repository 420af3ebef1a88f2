// DEM step cost on settled piles of N = 1e2 .. 1e5 hexagons (benchmarks/dem_pile.hpp): steps/s,
// grain-steps/s and contacts/s on one core (`step/N`), and the time split by stage:
// - `step_stages/N`: the host's own stage hooks (Traits::profiler, dem/profiler.hpp) reading this
//   thread's CPU clock: broad phase, grain contacts (narrow phase + contact law + friction), wall
//   contacts, integration; "other" is the rest of the step;
// - `stage_*/N`: the public functions the host calls, replayed on the settled pile, to split the
//   grain-contact stage into narrow phase (overlap_polygons on every candidate pair) and forces
//   (the same plus the area-penalty law and the Coulomb spring), and to time one broad-phase
//   rebuild (cell_grid::find_pairs on the skin-inflated boxes; the host rebuilds rarely);
// - `step_threads/N/T`: wall time per step on T threads (parallel::openmp_threads), and in the CPU
//   column the CPU time of the whole process (every thread; with OMP_WAIT_POLICY=passive the
//   threads' work without their spin-waiting: CPU / wall is the threads kept busy); the other
//   benchmarks run on the threads OMP_NUM_THREADS gives (set it to 1 for the one-core tables).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem_pile.hpp"
#include "sbfdem/parallel/openmp_threads.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace {

namespace dem = sbfdem::dem;
using sbfdem::vec2;

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// CPU seconds per stage while `enabled` (a branch per stage when off).
struct stage_clock {
  static constexpr std::size_t count = std::size_t(dem::stage::count);
  bool enabled = false;
  std::array<double, count> started{}, seconds{};
  void begin(dem::stage s) noexcept {
    if (enabled) started[std::size_t(s)] = thread_seconds();
  }
  void end(dem::stage s) noexcept {
    if (enabled) seconds[std::size_t(s)] += thread_seconds() - started[std::size_t(s)];
  }
};

struct pile_traits : sbfdem::default_traits<> {
  using damping = dem::local_damping;
  using profiler = stage_clock;
  using threads = sbfdem::parallel::openmp_threads;
};
using pile_simulation = sbfdem::basic_simulation<pile_traits>;

// The pile contact of dem_pile.hpp (bench::set_pile_contact); Δt = 0.5 x the critical step.
sbfdem::simulation_params_for<pile_traits> pile_params() {
  sbfdem::simulation_params_for<pile_traits> p;
  bench::set_pile_contact(p);
  return p;
}

// Settling: 1000 steps (N <= 1e4) or 200 (N = 1e5), done once per N and kept for all benchmarks.
pile_simulation& settled(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<pile_simulation>> cache;
  std::unique_ptr<pile_simulation>& sim = cache[n];
  if (sim) return *sim;
  const bench::pile p = bench::make_pile(n);
  sim = std::make_unique<pile_simulation>(pile_params());
  for (const std::vector<vec2>& g : p.grains) sim->add_grain(sbfdem::geometry::polygon(g), p.density);
  sim->add_half_plane(vec2(0, 0), vec2(1, 0));
  sim->add_half_plane(vec2(0, 1), vec2(0, 0));
  sim->add_half_plane(vec2(p.width, 0), vec2(p.width, 1));
  // 0.5 x critical, as in the recorded tables (the measured stable limit of dense hexagons is
  // 0.41: benchmarks/RESULTS.md "Time step (issue 11)"; the pile's short runs stay bounded).
  sim->params().time_step_safety = 0.5;
  sim->params().time_step = 0.5 * sim->critical_time_step();
  sim->run(n <= 10000 ? 1000 : 200);
  return *sim;
}

// Google Benchmark's CSV reporter takes its columns from the first run and aborts on a counter
// that a later run adds: every benchmark here reports this one set (0 where it does not apply).
void complete_counters(benchmark::State& state) {
  static const char* const names[] = {
      "grains",   "contacts", "rebuilds_per_step", "steps_per_s",       "grain_steps_per_s", "contacts_per_s",
      "dt",       "threads",  "broad_phase_us",    "grain_contacts_us", "wall_contacts_us",  "integration_us",
      "other_us", "step_us",  "candidates",        "touching"};
  for (const char* name : names)
    if (state.counters.find(name) == state.counters.end()) state.counters[name] = 0;
}

// Steps per measured repetition: a few seconds at most per N.
std::size_t steps_for(std::size_t n) { return n <= 100 ? 4000 : n <= 1000 ? 1000 : n <= 10000 ? 200 : 40; }

void step(benchmark::State& state, std::size_t n) {
  pile_simulation& sim = settled(n);
  const auto rebuilds0 = sim.stats().broad_phase_rebuilds, steps0 = sim.stats().steps;
  double contacts = 0;
  for (auto _ : state) {
    sim.step();
    contacts += double(sim.stats().contacts);
  }
  const double steps = double(state.iterations());
  state.counters["grains"] = double(n);
  state.counters["contacts"] = contacts / steps;
  state.counters["rebuilds_per_step"] =
      double(sim.stats().broad_phase_rebuilds - rebuilds0) / double(sim.stats().steps - steps0);
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["grain_steps_per_s"] = benchmark::Counter(steps * double(n), benchmark::Counter::kIsRate);
  state.counters["contacts_per_s"] = benchmark::Counter(contacts, benchmark::Counter::kIsRate);
  state.counters["dt"] = sim.params().time_step;
  state.counters["threads"] = double(sim.threads().thread_count());
  complete_counters(state);
}

// Wall time per step on `threads` threads (the same bits on any count), as step() reports.
void step_threads(benchmark::State& state, std::size_t n, std::size_t threads) {
  pile_simulation& sim = settled(n);
  const std::size_t before = sim.threads().threads;
  sim.threads().threads = threads;
  step(state, n);
  sim.threads().threads = before;
}

// CPU microseconds per step in each host stage.
void step_stages(benchmark::State& state, std::size_t n) {
  pile_simulation& sim = settled(n);
  stage_clock& clock = sim.profiler();
  clock.seconds.fill(0);
  clock.enabled = true;
  double total = 0;
  for (auto _ : state) {
    const double t0 = thread_seconds();
    sim.step();
    total += thread_seconds() - t0;
  }
  clock.enabled = false;
  const double per_step = 1e6 / double(state.iterations());
  const char* names[] = {"broad_phase_us", "grain_contacts_us", "wall_contacts_us", "integration_us"};
  double staged = 0;
  for (std::size_t s = 0; s < stage_clock::count; ++s) {
    state.counters[names[s]] = clock.seconds[s] * per_step;
    staged += clock.seconds[s];
  }
  state.counters["other_us"] = (total - staged) * per_step;
  state.counters["step_us"] = total * per_step;
  state.counters["grains"] = double(n);
  state.counters["threads"] = double(sim.threads().thread_count());
  complete_counters(state);
}

// The pile's current world state as the host's narrow phase sees it.
struct snapshot {
  std::vector<dem::polygon_view<double>> views;
  std::vector<dem::aabb<double>> inflated;
  std::vector<dem::index_pair> candidates;
  dem::overlap_scratch<double> scratch;
  std::size_t touching = 0;
  explicit snapshot(const pile_simulation& sim) {
    double rmax = 0;
    for (const auto& g : sim.grains()) rmax = std::max(rmax, g.radius);
    const vec2 h = vec2::Constant(0.1 * rmax / 2);  // the host's default skin, 0.1 x largest radius
    for (const auto& g : sim.grains()) {
      const std::vector<vec2>& v = sim.world_vertices(g.id);
      vec2 lo = v[0], hi = v[0];
      for (const vec2& x : v) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
      views.push_back({v.data(), v.size(), g.position, {lo, hi}});
      inflated.push_back({vec2(lo - h), vec2(hi + h)});
    }
    dem::cell_grid().find_pairs(inflated, candidates);
    scratch.reserve(16);
    for (const dem::index_pair& p : candidates) {
      dem::overlap<double> ov;
      touching += dem::overlap_polygons(views[p.first], views[p.second], scratch, ov);
    }
  }
  // The same counters on every stage_* benchmark (Google Benchmark's CSV wants them in every row).
  void report(benchmark::State& state) const {
    state.counters["grains"] = double(views.size());
    state.counters["candidates"] = double(candidates.size());
    state.counters["touching"] = double(touching);
    complete_counters(state);
  }
};

void stage_broad_phase(benchmark::State& state, std::size_t n) {
  const snapshot s(settled(n));
  dem::cell_grid grid;
  std::vector<dem::index_pair> out;
  for (auto _ : state) {
    grid.find_pairs(s.inflated, out);
    benchmark::DoNotOptimize(out.data());
  }
  s.report(state);
}

template <bool Forces>
void narrow_phase(benchmark::State& state, std::size_t n) {
  const pile_simulation& sim = settled(n);
  snapshot s(sim);
  const dem::overlap_area_penalty& law = sim.params().contact.law;
  const dem::coulomb_spring& friction = sim.params().contact.friction;
  std::vector<vec2> springs(s.candidates.size(), vec2::Zero());
  for (auto _ : state) {
    for (std::size_t k = 0; k < s.candidates.size(); ++k) {
      const dem::index_pair& p = s.candidates[k];
      dem::overlap<double> ov;
      if (!dem::overlap_polygons(s.views[p.first], s.views[p.second], s.scratch, ov)) continue;
      if constexpr (Forces) {
        const dem::normal_response<double> r = law.grain_grain(ov, s.views[p.first], s.views[p.second]);
        const vec2 normal = r.force.normalized();
        const dem::tangential_response<double> t = friction.apply(springs[k], normal, vec2(1e-9, 0), r.force.norm());
        benchmark::DoNotOptimize(t.force.data());
      }
      benchmark::DoNotOptimize(ov.area);
    }
  }
  s.report(state);
}
// Only the convex clip inside overlap_polygons (geometry::intersection_ring), without the area,
// the centroid and the boundary pieces: how the narrow phase splits.
void stage_clip_only(benchmark::State& state, std::size_t n) {
  snapshot s(settled(n));
  for (auto _ : state)
    for (const dem::index_pair& p : s.candidates) {
      const dem::polygon_view<double>&a = s.views[p.first], &b = s.views[p.second];
      if (!dem::overlaps(a.box, b.box)) continue;
      benchmark::DoNotOptimize(sbfdem::geometry::intersection_ring(a.vertices, a.size, b.vertices, b.size,
                                                                   s.scratch.ring0.data(), s.scratch.ring1.data(),
                                                                   s.scratch.ring0.size()));
    }
  s.report(state);
}
void stage_narrow_phase(benchmark::State& state, std::size_t n) { narrow_phase<false>(state, n); }
void stage_narrow_and_forces(benchmark::State& state, std::size_t n) { narrow_phase<true>(state, n); }

}  // namespace

// Registered by hand: the iteration count (steps) differs per N.
int main(int argc, char** argv) {
  using fn = void (*)(benchmark::State&, std::size_t);
  const std::pair<const char*, fn> benches[] = {{"step", step},
                                                {"step_stages", step_stages},
                                                {"stage_broad_phase", stage_broad_phase},
                                                {"stage_clip_only", stage_clip_only},
                                                {"stage_narrow_phase", stage_narrow_phase},
                                                {"stage_narrow_and_forces", stage_narrow_and_forces}};
  for (const auto& [name, f] : benches)
    for (std::size_t n : {100, 1000, 10000, 100000})
      benchmark::RegisterBenchmark((std::string(name) + "/" + std::to_string(n)).c_str(), f, n)
          ->Iterations(static_cast<benchmark::IterationCount>(steps_for(n)))
          ->Unit(benchmark::kMicrosecond);
  for (std::size_t n : {10000, 100000})
    for (std::size_t t : {1, 2})
      benchmark::RegisterBenchmark(("step_threads/" + std::to_string(n) + "/" + std::to_string(t)).c_str(),
                                   [n, t](benchmark::State& s) { step_threads(s, n, t); })
          ->Iterations(static_cast<benchmark::IterationCount>(steps_for(n)))
          ->UseRealTime()
          ->MeasureProcessCPUTime()
          ->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
