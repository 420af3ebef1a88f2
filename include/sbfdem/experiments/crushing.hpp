#pragma once
// Single-grain crushing: one grain between two rigid platens, the top one moving down at a constant
// speed, the bottom one fixed. Records the platen force against the displacement, the breakage
// load (the platen force at the first split), the fragments and their size distribution; output
// through the recorder, timing and breakage counts through the run report.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/crush_params.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/recorder.hpp"
#include "sbfdem/experiments/run_report.hpp"
#include "sbfdem/experiments/traits.hpp"
#include "sbfdem/io/binary_codec.hpp"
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
  double breakage_load = 0;          // top platen force at the first split [N/m] (0: none)
  double displacement_at_break = 0;  // [m]
  double peak_force = 0;             // [N/m]
  std::size_t breakage_events = 0, fragments = 0, steps = 0;
  breakage::breakage_stats breakage_counts;  // criterion hits, splits, refusals by reason, ...
  double area_initial = 0, area_final = 0;
  std::uint64_t state_hash = 0;             // basic_simulation::state_hash() at the end (bitwise determinism)
  std::vector<size_sample> fragment_sizes;  // d_eq and area of every final piece
  grading fragment_psd;                     // by area, at log sieves from size_cut to the diameter
  std::vector<std::string> files, warnings;
  double seconds = 0;
  work_times work;
};

// Rigid grains (experiment_traits), and the same with the default breakage model.
struct crush_traits : experiment_traits {};
struct breakable_crush_traits : crush_traits {
  using breakage_model = default_breakage_model;
};

// Runs one crushing test with the traits' breakage model.
template <class Traits>
class crush_test {
 public:
  using simulation_type = basic_simulation<Traits>;

  crush_test(const crush_params& c, typename Traits::breakage_model model = {}, progress_fn progress = {})
      : c_((validate(c), c)),
        report_(std::move(progress)),
        grain_(crush_grain(c)),
        sim_(host_params<Traits>(c.contact), std::move(model),
             body::make_body_model<body_model_t<Traits>>(c.body, c.deformable, "crush")),
        lin_(std::make_shared<lineage>()),
        out_(c.directory) {
    sim_.add_grain(grain_, c.density);
    x0_ = x1_ = grain_[0].x();
    for (const vec2& q : grain_) {
      height_ = std::max(height_, q.y());
      x0_ = std::min(x0_, q.x());
      x1_ = std::max(x1_, q.x());
    }
    bottom_ = sim_.add_half_plane(vec2(0, 0), vec2(1, 0));
    top_ = sim_.add_half_plane(vec2(1, height_), vec2(0, height_), vec2(0, -c.platen_speed));
    set_time_step(sim_, c.time_step_fraction);  // Δt: traits.hpp
    attach(sim_, lin_);
    frames_ = cadence(c.target_displacement * height_ / double(std::max<std::size_t>(1, c.vtk_frames)));
    r_.area_initial = geometry::area(grain_);
  }

  simulation_type& sim() { return sim_; }

  // Called after every step (a checkpoint, a stop request): when it returns true the test stops
  // there, stopped() is true and run() returns the result so far; a test restored from its
  // progress then continues where it stopped (as biaxial_test).
  void set_step_hook(std::function<bool()> hook) { hook_ = std::move(hook); }
  bool stopped() const noexcept { return stopped_; }

  // The protocol's state beside the simulation's (steps, cadences, rows so far, breakage load,
  // lineage, frames, the length of the series), the series flushed.
  std::vector<unsigned char> save_progress() {
    io::byte_writer w;
    w.u64(r_.steps);
    w.boolean(started_);
    w.real(rows_.next());
    w.real(frames_.next());
    w.list(r_.records, [&](const crush_record& x) { w.list(x.row(), [&](double v) { w.real(v); }); });
    for (double x : {r_.peak_force, r_.breakage_load, r_.displacement_at_break, r_.seconds + run_report::since(t0_)})
      w.real(x);
    w.list(lin_->parent, [&](std::int64_t x) { w.i64(x); });
    w.u64(lin_->events);
    w.list(out_.frame_list(), [&](const std::pair<double, std::string>& f) {
      w.real(f.first);
      w.text(f.second);
    });
    w.real(out_.seconds());
    w.u64(out_.flush_series());
    return w.take();
  }
  // Continues from `bytes` of save_progress after the simulation's state was restored; throws
  // checkpoint_error naming `source` for bytes of another layout.
  void restore_progress(const std::vector<unsigned char>& bytes, const std::string& source) {
    io::byte_reader r(bytes, "checkpoint '" + source + "' section crush");
    crush_result res = r_;
    res.steps = static_cast<std::size_t>(r.u64());
    const bool started = r.boolean();
    const double next_row = r.real<double>(), next_frame = r.real<double>();
    res.records = r.list<crush_record>(8, [&] {
      const std::vector<double> v = r.list<double>(8, [&] { return r.real<double>(); });
      if (v.size() != 6) r.fail("a row of " + std::to_string(v.size()) + " values, not 6");
      return crush_record{v[0], v[1], v[2], v[3], v[4], v[5]};
    });
    for (double* x : {&res.peak_force, &res.breakage_load, &res.displacement_at_break, &res.seconds})
      *x = r.real<double>();
    lineage lin;
    lin.parent = r.list<std::int64_t>(8, [&] { return r.i64(); });
    lin.events = static_cast<std::size_t>(r.u64());
    std::vector<std::pair<double, std::string>> frames = r.list<std::pair<double, std::string>>(16, [&] {
      const double t = r.real<double>();
      return std::pair<double, std::string>(t, r.text());
    });
    const double output_seconds = r.real<double>();
    const std::uint64_t series_bytes = r.u64();
    r.expect_end();
    if (started) out_.reopen_series("force_displacement.csv", crush_columns(), series_bytes);
    r_ = std::move(res);
    started_ = started;
    rows_.resume_at(next_row);
    frames_.resume_at(next_frame);
    *lin_ = std::move(lin);
    out_.restore_frames(std::move(frames), output_seconds);
  }

  crush_result run() {
    t0_ = run_report::clock::now();
    stopped_ = false;
    if (!started_) out_.open_series("force_displacement.csv", crush_columns());
    started_ = true;
    const double target = c_.target_displacement * height_;
    cadence& rows = rows_;
    cadence& frames = frames_;
    for (;;) {
      const double disp = height_ - sim_.wall(top_).a.y();
      const bool last = disp >= target;
      const crush_record rec{sim_.time(),
                             disp,
                             sim_.wall(top_).normal_force,
                             sim_.wall(bottom_).normal_force,
                             double(sim_.grain_count()),
                             double(lin_->events)};
      r_.peak_force = std::max(r_.peak_force, rec.force_top);
      if (lin_->events > 0 && r_.breakage_load == 0) {
        r_.breakage_load = r_.records.empty() ? rec.force_top : std::max(r_.records.back().force_top, rec.force_top);
        r_.displacement_at_break = disp;
      }
      if (rows.due(double(r_.steps), last)) {
        // A non-finite state stops the run: its displacement would never reach the target (a hang).
        check_finite_state(sim_, sim_.stats().steps);
        r_.records.push_back(rec);
        out_.row(rec.row());
      }
      if (frames.due(disp, last)) out_.frame(sim_, *lin_, platens(), sim_.time());
      if (last) break;
      sim_.step();
      ++r_.steps;
      report_.progress_every(r_.steps, 200, disp / target, [&] {
        return "force " + format_fixed(rec.force_top / 1e3, 2) + " kN/m  fragments " +
               std::to_string(sim_.grain_count());
      });
      if (hook_ && hook_()) {
        stopped_ = true;
        r_.seconds += run_report::since(t0_);
        return r_;
      }
    }
    finish();
    r_.seconds += run_report::since(t0_);
    r_.work = run_report::work(sim_, r_.seconds - out_.seconds(), out_.seconds());
    return r_;
  }

 private:
  // The platens as drawn: a quarter of the grain's width beyond it on each side.
  std::vector<std::pair<vec2, vec2>> platens() const {
    const double pad = 0.25 * (x1_ - x0_), yt = sim_.wall(top_).a.y();
    return {{vec2(x0_ - pad, 0), vec2(x1_ + pad, 0)}, {vec2(x1_ + pad, yt), vec2(x0_ - pad, yt)}};
  }

  void finish() {
    r_.breakage_events = lin_->events;
    r_.fragments = sim_.grain_count();
    r_.state_hash = sim_.state_hash();
    for (const auto& q : sim_.grains()) {
      r_.fragment_sizes.push_back({geometry::equivalent_diameter(q.body_shape), geometry::area(q.body_shape)});
      r_.area_final += geometry::area(q.body_shape);
    }
    const double d_top = std::max(geometry::equivalent_diameter(grain_), 2 * c_.size_cut);
    r_.fragment_psd = psd_by_area(r_.fragment_sizes, log_sieves(c_.size_cut, d_top, 20));
    if (r_.breakage_events == 0) report_.warn("the grain did not break");
    r_.breakage_counts = report_.breakage_counts(sim_);
    write_outputs();
    r_.files = out_.files();
    r_.warnings = report_.warnings();
  }

  void write_outputs() {
    if (!out_.writes()) return;
    std::vector<std::vector<double>> rows;
    const grading& g = r_.fragment_psd;
    for (std::size_t i = 0; i < g.sizes.size(); ++i) rows.push_back({g.sizes[i], g.passing[i]});
    out_.table("fragment_psd.csv", {"size_m", "passing"}, rows);
    if (c_.plots) {
      out_.plot({"force_displacement.png",
                 "Single-grain crushing",
                 "platen displacement [m]",
                 "platen force [N/m]",
                 {{"force_displacement.csv", 2, 3, "top platen"}},
                 false});
      out_.plot({"fragment_psd.png",
                 "Fragment size distribution (by area)",
                 "size d_eq [m]",
                 "passing [-]",
                 {{"fragment_psd.csv", 1, 2, "fragments"}},
                 true});
    }
    const std::string note = out_.finish("crush.pvd");
    if (!note.empty()) report_.warn(note);
  }

  crush_params c_;
  run_report report_;
  geometry::polygon grain_;
  simulation_type sim_;
  std::shared_ptr<lineage> lin_;
  recorder out_;
  crush_result r_;
  dem::wall_id bottom_ = 0, top_ = 0;
  double height_ = 0, x0_ = 0, x1_ = 0;
  // Where the test is (saved and restored with save_progress).
  cadence rows_{double(c_.record_every)};
  cadence frames_{0.0};  // set in the constructor, once the grain's height is known
  bool started_ = false;
  std::function<bool()> hook_;
  bool stopped_ = false;
  run_report::clock::time_point t0_ = run_report::clock::now();
};

// One crushing test.
template <class Traits>
crush_result run_crush(const crush_params& c, typename Traits::breakage_model model = {}, progress_fn progress = {}) {
  crush_test<Traits> t(c, std::move(model), std::move(progress));
  return t.run();
}

}  // namespace sbfdem::experiments
