#pragma once
// Single-grain crushing: one grain between two rigid platens, the top one moving down at a constant
// speed, the bottom one fixed. Records the platen force against the displacement, the breakage
// load (the platen force at the first split), the fragments and their size distribution.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/crush_params.hpp"
#include "sbfdem/experiments/frames.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "sbfdem/io/vtk.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem::experiments {

struct crush_record {
  double time = 0, displacement = 0, force_top = 0, force_bottom = 0, grains = 0, breakage_events = 0;
  std::vector<double> row() const { return {time, displacement, force_top, force_bottom, grains, breakage_events}; }
};

inline std::vector<std::string> crush_columns() {
  return {"time_s", "displacement_m", "force_top_N_per_m", "force_bottom_N_per_m", "grains", "breakage_events"};
}

struct crush_result {
  std::vector<crush_record> records;
  double breakage_load = 0;            // top platen force at the first split [N/m] (0: none)
  double displacement_at_break = 0;    // [m]
  double peak_force = 0;               // [N/m]
  std::size_t breakage_events = 0, fragments = 0, steps = 0;
  double area_initial = 0, area_final = 0;
  std::uint64_t state_hash = 0;  // basic_simulation::state_hash() at the end (bitwise determinism)
  std::vector<size_sample> fragment_sizes;  // d_eq and area of every final piece
  grading fragment_psd;                     // by area, at log sieves from size_cut to the diameter
  std::vector<std::string> files, warnings;
  double seconds = 0;
};

// The grain of a crushing test, in world coordinates, resting on y = 0.
inline geometry::polygon crush_grain(const crush_params& c) {
  std::vector<vec2> v = c.vertices;
  if (v.empty()) {
    for (std::size_t k = 0; k < c.sides; ++k) {
      const double t = 2 * 3.14159265358979323846 * (double(k) + 0.5) / double(c.sides);
      v.emplace_back(0.5 * c.diameter * std::cos(t), 0.5 * c.diameter * std::sin(t));
    }
  }
  geometry::polygon p(v, "crush.grain");
  double y0 = p[0].y();
  for (const vec2& q : p) y0 = std::min(y0, q.y());
  std::vector<vec2> moved;
  for (const vec2& q : p) moved.push_back(q - vec2(0, y0));
  return geometry::polygon::from_valid_ccw(std::move(moved));
}

// Runs the test with the traits' breakage model.
template <class Traits>
crush_result run_crush(const crush_params& c, typename Traits::breakage_model model = {}, progress_fn progress = {}) {
  validate(c);
  const auto t0 = std::chrono::steady_clock::now();
  simulation_params_for<Traits> sp;
  sp.contact = c.contact;
  sp.auto_time_step = true;
  basic_simulation<Traits> sim(sp, std::move(model));
  const geometry::polygon g = crush_grain(c);
  sim.add_grain(g, c.density);
  double h = 0, x0 = g[0].x(), x1 = g[0].x();
  for (const vec2& q : g) {
    h = std::max(h, q.y());
    x0 = std::min(x0, q.x());
    x1 = std::max(x1, q.x());
  }
  const dem::wall_id bottom = sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  const dem::wall_id top = sim.add_half_plane(vec2(1, h), vec2(0, h), vec2(0, -c.platen_speed));
  sim.params().time_step = c.time_step_fraction * sim.critical_time_step();
  auto lin = std::make_shared<lineage>();
  attach(sim, lin);
  crush_result r;
  r.area_initial = geometry::area(g);
  if (!c.directory.empty()) std::filesystem::create_directories(c.directory + "/frames");
  std::unique_ptr<io::csv_writer> csv;
  if (!c.directory.empty()) csv = std::make_unique<io::csv_writer>(c.directory + "/force_displacement.csv", crush_columns());
  io::pvd_collection pvd;
  const double target = c.target_displacement * h, pad = 0.25 * (x1 - x0);
  double next_frame = 0;
  for (;;) {
    const double disp = h - sim.wall(top).a.y();
    const bool last = disp >= target;
    const crush_record rec{sim.time(), disp, sim.wall(top).normal_force, sim.wall(bottom).normal_force,
                           double(sim.grain_count()), double(lin->events)};
    r.peak_force = std::max(r.peak_force, rec.force_top);
    if (lin->events > 0 && r.breakage_load == 0) {
      r.breakage_load = r.records.empty() ? rec.force_top : std::max(r.records.back().force_top, rec.force_top);
      r.displacement_at_break = disp;
    }
    if (r.steps % c.record_every == 0 || last) {
      // A non-finite state stops the run: its displacement would never reach the target (a hang).
      check_finite_state(sim, sim.stats().steps);
      r.records.push_back(rec);
      if (csv) csv->row(rec.row());
    }
    if (!c.directory.empty() && (disp >= next_frame || last)) {
      char name[32];
      std::snprintf(name, sizeof name, "frames/frame_%04zu.vtp", pvd.size());
      const double yt = sim.wall(top).a.y();
      io::write_vtp(c.directory + "/" + name,
                    make_frame(sim, *lin, {{vec2(x0 - pad, 0), vec2(x1 + pad, 0)}, {vec2(x1 + pad, yt), vec2(x0 - pad, yt)}},
                               [&sim](dem::grain_id id) { return stress_report(sim, id); }));
      pvd.add(sim.time(), name);
      next_frame += target / double(std::max<std::size_t>(1, c.vtk_frames));
    }
    if (last) break;
    sim.step();
    ++r.steps;
    if (progress && r.steps % 200 == 0) {
      progress(disp / target, "force " + detail::fixed(rec.force_top / 1e3, 2) + " kN/m  fragments " +
                                  std::to_string(sim.grain_count()));
    }
  }
  r.breakage_events = lin->events;
  r.fragments = sim.grain_count();
  r.state_hash = sim.state_hash();
  for (const auto& q : sim.grains()) {
    r.fragment_sizes.push_back({geometry::equivalent_diameter(q.body_shape), geometry::area(q.body_shape)});
    r.area_final += geometry::area(q.body_shape);
  }
  const double d_top = std::max(geometry::equivalent_diameter(g), 2 * c.size_cut);
  r.fragment_psd = psd_by_area(r.fragment_sizes, log_sieves(c.size_cut, d_top, 20));
  if (r.breakage_events == 0) r.warnings.push_back("the grain did not break");
  if (!c.directory.empty()) {
    csv->flush();
    r.files.push_back(csv->path());
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < r.fragment_psd.sizes.size(); ++i) rows.push_back({r.fragment_psd.sizes[i], r.fragment_psd.passing[i]});
    io::write_csv(c.directory + "/fragment_psd.csv", {"size_m", "passing"}, rows);
    r.files.push_back(c.directory + "/fragment_psd.csv");
    pvd.write(c.directory + "/crush.pvd");
    r.files.push_back(c.directory + "/crush.pvd (" + std::to_string(pvd.size()) + " frames in frames/)");
    if (c.plots) {
      const std::vector<io::plot> plots{
          {"force_displacement.png", "Single-grain crushing", "platen displacement [m]", "platen force [N/m]",
           {{"force_displacement.csv", 2, 3, "top platen"}}, false},
          {"fragment_psd.png", "Fragment size distribution (by area)", "size d_eq [m]", "passing [-]",
           {{"fragment_psd.csv", 1, 2, "fragments"}}, true}};
      const std::string note = io::run_gnuplot(c.directory, "plots.gp", plots);
      if (note.empty()) {
        for (const io::plot& p : plots) r.files.push_back(c.directory + "/" + p.png);
      } else {
        r.warnings.push_back(note);
      }
    }
  }
  r.seconds = detail::seconds_since(t0);
  return r;
}

}  // namespace sbfdem::experiments
