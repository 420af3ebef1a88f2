// Breakage costs (benchmarks/RESULTS.md, section "Breakage"):
//  - BM_step/<k>/<d>: one DEM step of a packed box of 400 heptagons, without breakage (k = 0) and
//    with stress checks every k steps (strength too high to break, so the scenes stay identical),
//    with the default S-elements (d = 0: the resolved layout, issue 11) or the old default (d = 1:
//    one linear element per edge);
//  - BM_check_scaling/<cols>: the stress check alone (every step, nothing breaks) on packed boxes of
//    cols x cols heptagons, per grain checked, to see how a check grows with the grain count;
//  - BM_check_path/<p>: one grain's centre and average stress from its contacts on the packed box
//    (its 400 S-elements built once), CPU time per grain: p = 0 the nodal route (the 2n nodal
//    loads, their d'Alembert load, stress_from_loads: the breakage model's check before issue 13),
//    p = 1 the contact sums (add_contact, stress_from_contacts: the check since);
//  - BM_breakage_event: one split (fragments + replace_grain with contact hand-over) plus the two
//    children's S-elements;
//  - after the benchmarks, a crushing run (the test's 10 x 10 box, >= 1000 events) timed by stage,
//    printed as a table and as CSV (skipped with --no-crushing).
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/model_loads.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/dem/profiler.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

// Accumulated wall time per stage of the DEM step and of the stress checks.
struct stage_clock {
  using clock = std::chrono::steady_clock;
  std::array<double, 10> seconds{};  // DEM stages 0..3, then the breakage stages
  std::array<clock::time_point, 10> started{};
  void begin(sbfdem::dem::stage s) { started[std::size_t(s)] = clock::now(); }
  void end(sbfdem::dem::stage s) { add(std::size_t(s)); }
  void begin(b::stage s) { started[4 + std::size_t(s)] = clock::now(); }
  void end(b::stage s) { add(4 + std::size_t(s)); }
  void add(std::size_t i) { seconds[i] += std::chrono::duration<double>(clock::now() - started[i]).count(); }
};

struct rigid_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::local_damping;
};
template <class Profiler = sbfdem::no_profiler>
struct breaking_traits : rigid_traits {
  using breakage_model = b::stress_breakage<b::tensile_at_centre<double>, b::split_by_failure_mode, Profiler>;
};
struct profiled_traits : breaking_traits<stage_clock> {
  using profiler = stage_clock;
};

// `cols` x `cols` heptagons of circumradius `radius` x 1 cm in a box closed by a platen at speed v (m/s).
template <class Sim>
void fill_box(Sim& sim, int cols, double v, std::uint64_t seed, double radius = 0.47) {
  const double cell = 0.01, w = cols * cell;
  for (int i = 0; i < cols * cols; ++i) {
    const double turn = b::uniform_open01(seed, std::uint64_t(i)) * 2 * pi;
    const vec2 centre((i % cols + 0.5) * cell, (i / cols + 0.5) * cell);
    sim.add_grain(sbfdem::testing::regular_polygon<double>(7, radius * cell, turn, centre), 2650.0);
  }
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  sim.add_half_plane(vec2(0, 1), vec2(0, 0));
  sim.add_half_plane(vec2(w, 0), vec2(w, 1));
  sim.add_half_plane(vec2(1, w), vec2(0, w), vec2(0, -v));
}

sbfdem::simulation_params_for<rigid_traits> box_params() {
  sbfdem::simulation_params_for<rigid_traits> p;
  p.contact.law.area_stiffness = 1e13;
  p.contact.damping.coefficient = 0.3;
  p.time_step = 4e-6;
  p.time_step_safety = 0.5;  // the limit the recorded tables ran at (the default is 0.2 since issue 11)
  return p;
}

// The packed box: 400 grains (cols = 20) placed overlapping their neighbours (circumradius 0.55
// cell), pushed apart against the walls and pressed by the platen for 1500 steps, then the platen
// stops.
template <class Sim>
void packed_box(Sim& sim, int cols = 20) {
  fill_box(sim, cols, 0.5, 3, 0.55);
  sim.run(1500);
  sim.set_wall_velocity(3, vec2::Zero());
}

void BM_step(benchmark::State& state) {
  const auto k = static_cast<std::size_t>(state.range(0));
  b::model_params mp = b::default_model_params();
  mp.check_interval = k == 0 ? 1 : k;
  if (state.range(1) == 1) mp.discretisation = {b::grain_discretisation::rule::uniform, 1, 1};
  if (k == 0) {
    sbfdem::basic_simulation<rigid_traits> sim(box_params());
    packed_box(sim);
    for (auto _ : state) sim.step();
    state.counters["elements"] = 0;  // every run reports the same counters (the CSV reporter needs them)
    state.counters["stresses/step"] = 0;
    state.counters["contacts"] = double(sim.contacts().size());
  } else {
    using traits = breaking_traits<>;
    sbfdem::basic_simulation<traits> sim(box_params(), traits::breakage_model({1e12}, {}, mp));
    packed_box(sim);
    const auto before = sim.breakage().stats().stress_evaluations;
    for (auto _ : state) sim.step();
    state.counters["elements"] = double(sim.breakage().stats().elements_built);
    state.counters["stresses/step"] =
        double(sim.breakage().stats().stress_evaluations - before) / double(state.iterations());
    state.counters["contacts"] = double(sim.contacts().size());
  }
}
BENCHMARK(BM_step)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({10, 0})
    ->Args({100, 0})
    ->Args({1, 1})
    ->Args({10, 1})
    ->Args({100, 1})
    ->Unit(benchmark::kMillisecond);

// Wall time of the stress checks (the breakage model's `check` stage, splits excluded: none happen)
// per check and per grain checked, on a packed box of cols x cols grains.
void BM_check_scaling(benchmark::State& state) {
  const int cols = static_cast<int>(state.range(0));
  b::model_params mp = b::default_model_params();
  sbfdem::basic_simulation<profiled_traits> sim(box_params(), profiled_traits::breakage_model({1e12}, {}, mp));
  packed_box(sim, cols);
  const auto checks0 = sim.breakage().stats().checks, stresses0 = sim.breakage().stats().stress_evaluations;
  const double seconds0 = sim.breakage().profiler().seconds[4 + std::size_t(b::stage::check)];
  for (auto _ : state) sim.step();
  const double seconds = sim.breakage().profiler().seconds[4 + std::size_t(b::stage::check)] - seconds0;
  const double checks = double(sim.breakage().stats().checks - checks0);
  const double stresses = double(sim.breakage().stats().stress_evaluations - stresses0);
  state.counters["grains"] = double(sim.grain_count());
  state.counters["check_ms"] = 1e3 * seconds / checks;
  state.counters["check_us_per_grain"] = 1e6 * seconds / stresses;
}
BENCHMARK(BM_check_scaling)->Arg(20)->Arg(40)->Arg(80)->Iterations(100)->Unit(benchmark::kMillisecond);

// The two routes from contacts to stress of a check, grain by grain over the packed box.
void BM_check_path(benchmark::State& state) {
  sbfdem::basic_simulation<rigid_traits> sim(box_params());
  packed_box(sim);
  sim.step();
  const b::model_params mp = b::default_model_params();
  b::contact_buckets buckets;
  buckets.gather(sim.contacts());
  std::vector<b::stress_element> elements;
  std::vector<sbfdem::dem::grain_id> ids;
  for (const auto& g : sim.grains()) {
    elements.push_back(b::make_grain_stress_element(g.body_shape, mp.material, mp.discretisation));
    ids.push_back(g.id);
  }
  Eigen::VectorXd loads;
  double sum = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const auto& g = sim.grain(ids[i]);
      const b::stress_element& e = elements[i];
      const sbfdem::mat2 r = sbfdem::rotation(g.angle), rt = r.transpose();
      const vec2 centre = g.position + r * e.element.scaling_centre();
      b::stress_pair sp;
      if (state.range(0) == 0) {
        loads.setZero(e.element.dof_count());
        for (const auto& c : buckets.of(g.id))
          b::add_point_load(e.element.mesh(), vec2(rt * (c.point - centre)), vec2(rt * c.force), loads, g.id);
        b::add_dalembert_load(e, g.angular_velocity, loads);
        sp = b::stress_from_loads(e, loads);
      } else {
        b::contact_sums sums;
        for (const auto& c : buckets.of(g.id))
          b::add_contact(e, vec2(rt * (c.point - centre)), vec2(rt * c.force), sums, g.id);
        sp = b::stress_from_contacts(e, sums, g.angular_velocity);
      }
      sum += sp.centre[0];
    }
  }
  benchmark::DoNotOptimize(sum);
  state.counters["grains"] = double(ids.size());
  state.counters["contacts"] = double(sim.contacts().size());
  state.counters["us_per_grain"] = benchmark::Counter(double(state.iterations()) * double(ids.size()),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_check_path)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// One breakage event in the packed box: fragments along a line through the centroid, the split
// with contact hand-over (replace_grain), and the S-elements of both children (the breakage
// model's default discretisation; 60 iterations since issue 11, 300 before).
void BM_breakage_event(benchmark::State& state) {
  sbfdem::basic_simulation<rigid_traits> sim(box_params());
  packed_box(sim);
  const b::fragment_guards<double> guards{};
  const sbfdem::sbfem::material mat{50e9, 0.25, 2650, sbfdem::sbfem::plane::stress};
  std::vector<sbfdem::dem::grain_id> ids;
  for (const auto& g : sim.grains()) ids.push_back(g.id);
  std::size_t next = 0, splits = 0;
  for (auto _ : state) {
    const auto id = ids[next++ % ids.size()];
    if (!sim.contains(id)) continue;
    const auto& g = sim.grain(id);
    const sbfdem::geometry::line<double> cut{g.position, vec2(std::cos(0.3 + 0.1 * double(next)), 1.0)};
    const b::fragments<double> f = b::make_fragments(sim.world_polygon(id), cut, guards);
    if (!f) continue;
    const auto children = sim.replace_grain(id, {f.children[0], f.children[1]});
    for (const auto c : children) {
      benchmark::DoNotOptimize(
          b::make_stress_element(b::make_grain_element(sim.grain(c).body_shape, mat, b::grain_discretisation{})));
    }
    ++splits;
  }
  state.counters["splits"] = double(splits);
}
BENCHMARK(BM_breakage_event)->Iterations(60)->Unit(benchmark::kMicrosecond);

// The crushing run of tests/test_breakage_model.cpp, timed by stage.
void crushing_by_stage() {
  b::model_params mp = b::default_model_params();
  mp.guards.min_size = 0.002;
  mp.on_unstable_fragments = b::time_step_rule::reduce_time_step;
  const b::tensile_at_centre<double> crit{2e3, {0.01, 3.0, true, 7}};
  sbfdem::basic_simulation<profiled_traits> sim(box_params(), profiled_traits::breakage_model(crit, {}, mp));
  fill_box(sim, 10, 3.0, 7);
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(4800);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const stage_clock& d = sim.profiler();
  const stage_clock& s = sim.breakage().profiler();
  const auto& st = sim.breakage().stats();
  const char* names[] = {"DEM broad phase",
                         "DEM grain contacts",
                         "DEM wall contacts",
                         "DEM integration",
                         "stress: contact gather",
                         "stress: S-element builds",
                         "stress: loads + solve + criterion",
                         "split (fragments + replace)"};
  double listed = 0;
  std::printf(
      "\ncrushing run: 4800 steps, %llu events, %llu S-elements, %llu stress evaluations, %zu grains at the end\n",
      st.events, st.elements_built, st.stress_evaluations, sim.grain_count());
  std::printf("| stage | s | share |\n|---|---|---|\n");
  for (std::size_t i = 0; i < 8; ++i) {
    const double v = i < 4 ? d.seconds[i] : s.seconds[i];
    listed += v;
    std::printf("| %s | %.3f | %.1f %% |\n", names[i], v, 100 * v / total);
  }
  std::printf("| rest (bookkeeping) | %.3f | %.1f %% |\n| total | %.3f | 100 %% |\n", total - listed,
              100 * (total - listed) / total, total);
  std::printf("\nstage,seconds\n");
  for (std::size_t i = 0; i < 8; ++i) std::printf("%s,%.6f\n", names[i], i < 4 ? d.seconds[i] : s.seconds[i]);
  std::printf("total,%.6f\n", total);
}
}  // namespace

int main(int argc, char** argv) {
  bool crushing = true;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--no-crushing") {
      crushing = false;
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (crushing) crushing_by_stage();
  return 0;
}
