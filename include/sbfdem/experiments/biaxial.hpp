#pragma once
// The biaxial (plane-strain compression) test, a protocol on the rectangular cell: a Voronoi/
// Laguerre specimen between four rigid walls; (1) isotropic consolidation with every wall
// servo-controlled to sigma3 until the wall stresses and the kinetic energy settle; (2) shearing
// with the platens (top, bottom) at a constant axial strain rate and the side walls servo-controlled
// at sigma3, to a target axial strain. Records sigma1, sigma3, q, p, phi_mob, eps_a, eps_v,
// coordination, grains, breakage events, Hardin B_r, Einav B and the inertial number; PSD snapshots;
// output through the recorder (CSV, VTK, PNG), timing and breakage counts through the run report.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/biaxial_params.hpp"
#include "sbfdem/experiments/biaxial_progress.hpp"
#include "sbfdem/experiments/breakage_indices.hpp"
#include "sbfdem/experiments/granular_measures.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/recorder.hpp"
#include "sbfdem/experiments/rectangular_cell.hpp"
#include "sbfdem/experiments/run_report.hpp"
#include "sbfdem/experiments/traits.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"

namespace sbfdem::experiments {

// One row of the time series.
struct biaxial_record {
  double time = 0, axial_strain = 0, volumetric_strain = 0, sigma1 = 0, sigma3 = 0, q = 0, p = 0;
  double friction_angle = 0, coordination = 0, grains = 0, breakage_events = 0, hardin_br = 0;
  double einav_b = 0, inertial_number = 0, kinetic_energy = 0;
  std::vector<double> row() const {
    return {time,    axial_strain,    volumetric_strain, sigma1, sigma3,          q,
            p,       friction_angle,  coordination,      grains, breakage_events, hardin_br,
            einav_b, inertial_number, kinetic_energy};
  }
  // The record of a row() (a resumed test's rows so far); nullopt-free: throws checkpoint_error
  // for a row of another length.
  static biaxial_record from_row(const std::vector<double>& v) {
    if (v.size() != 15) throw checkpoint_error("biaxial row of " + std::to_string(v.size()) + " values, not 15");
    return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], v[13], v[14]};
  }
};

// The column names (with units) of biaxial_record::row().
inline std::vector<std::string> biaxial_columns() {
  return {"time_s",  "axial_strain",       "volumetric_strain",     "sigma1_Pa", "sigma3_Pa",       "q_Pa",
          "p_Pa",    "friction_angle_deg", "coordination",          "grains",    "breakage_events", "hardin_br",
          "einav_b", "inertial_number",    "kinetic_energy_J_per_m"};
}

struct psd_snapshot {
  double axial_strain = 0;
  grading psd;
};

// Wall-clock seconds by stage of the protocol (output excluded from consolidation and shearing),
// and the same by kind of work.
struct stage_times {
  double specimen = 0, consolidation = 0, shearing = 0, output = 0;
  work_times work;
};

struct biaxial_result {
  double confining_stress = 0;
  std::size_t initial_grains = 0, final_grains = 0;
  double specimen_porosity = 0, consolidated_porosity = 0;
  bool consolidated = false;
  std::size_t consolidation_steps = 0, shearing_steps = 0;
  double time_step = 0;
  std::vector<biaxial_record> records;
  std::vector<psd_snapshot> psd;
  double peak_q = 0, peak_axial_strain = 0, peak_friction_angle = 0, final_friction_angle = 0;
  std::size_t breakage_events = 0;
  breakage::breakage_stats breakage_counts;  // criterion hits, splits, refusals by reason, ...
  double hardin_br = 0, einav_b = 0, max_inertial_number = 0;
  double area_initial = 0, area_final = 0;
  std::uint64_t state_hash = 0;  // basic_simulation::state_hash() at the end (bitwise determinism)
  std::vector<std::string> warnings;
  std::vector<std::string> files;
  stage_times times;
};

// Rigid grains (experiment_traits), and the same with the default breakage model.
struct biaxial_traits : experiment_traits {};
struct breakable_biaxial_traits : biaxial_traits {
  using breakage_model = default_breakage_model;
};

// Runs one biaxial test (see the file comment). The breakage model is the traits' one.
template <class Traits>
class biaxial_test {
 public:
  using cell_type = rectangular_cell<Traits>;
  using side = cell_side;

  biaxial_test(const biaxial_params& bp, typename Traits::breakage_model model = {}, progress_fn progress = {})
      : bp_((validate(bp), bp)),
        report_(std::move(progress)),
        specimen_(run_report::timed(result_.times.specimen, [&] { return generate_voronoi_specimen(bp.specimen); })),
        cell_(checked_host_params(bp), std::move(model), specimen_.grains, cell_geometry(bp, specimen_),
              body::make_body_model<body_model_t<Traits>>(bp.body, bp.deformable, "biaxial")),
        out_(bp.output.directory) {
    set_time_step(cell_.sim(), bp.time_step_fraction);  // Δt: traits.hpp
    sieves_ = log_sieves(bp.size_cut, bp.specimen.target.sizes.back(), bp.output.sieves);
    initial_ = psd_by_area(cell_.samples(), sieves_);
    result_.confining_stress = bp.confining_stress;
    result_.initial_grains = cell_.sim().grain_count();
    result_.specimen_porosity = specimen_.porosity;
    result_.area_initial = cell_.grain_area();
  }

  // The cell, for observers and custom loading stages.
  cell_type& cell() { return cell_; }
  const biaxial_result& result() const { return result_; }

  // Called after every step of both stages (a checkpoint, a stop request): when it returns true
  // the test stops there, stopped() is true and run() returns the result so far. A test restored
  // from its progress (restore_progress) then continues where it stopped.
  void set_step_hook(std::function<bool()> hook) { hook_ = std::move(hook); }
  bool stopped() const noexcept { return stopped_; }
  biaxial_stage stage() const noexcept { return stage_; }
  // The protocol's state beside the simulation's (biaxial_progress.hpp), series.csv flushed.
  std::vector<unsigned char> save_progress() {
    biaxial_progress p;
    p.stage = stage_;
    p.consolidation = settle_;
    p.shearing_started = shearing_started_;
    p.shear_start_time = t_start_;
    p.next_row = rows_.next();
    p.next_frame = frames_.next();
    p.next_psd = next_psd_;
    p.shearing_steps = result_.shearing_steps;
    for (const biaxial_record& r : result_.records) p.rows.push_back(r.row());
    for (const psd_snapshot& x : result_.psd) p.psd.emplace_back(x.axial_strain, x.psd);
    p.consolidated_porosity = result_.consolidated_porosity;
    const double now = run_report::since(stage_clock_) - (out_.seconds() - stage_output_);
    p.seconds_consolidation = result_.times.consolidation + (stage_ == biaxial_stage::consolidation ? now : 0.0);
    p.seconds_shearing = result_.times.shearing + (stage_ == biaxial_stage::shearing ? now : 0.0);
    p.cell = cell_.state();
    p.frames = out_.frame_list();
    p.output_seconds = out_.seconds();
    p.series_bytes = out_.flush_series();
    p.warnings = report_.warnings();
    return encode(p);
  }
  // Continues from `bytes` of save_progress, after the simulation's own state was restored
  // (io::load_checkpoint on cell().sim()); series.csv is cut back to its length at the checkpoint
  // and appended to. Throws checkpoint_error naming `source` for bytes of another layout.
  void restore_progress(const std::vector<unsigned char>& bytes, const std::string& source) {
    const biaxial_progress p = decode_biaxial_progress(bytes, source);
    std::vector<biaxial_record> records;
    for (const std::vector<double>& r : p.rows) records.push_back(biaxial_record::from_row(r));
    if (p.shearing_started) out_.reopen_series("series.csv", biaxial_columns(), p.series_bytes);
    stage_ = p.stage;
    settle_ = p.consolidation;
    shearing_started_ = p.shearing_started;
    t_start_ = p.shear_start_time;
    rows_.resume_at(p.next_row);
    frames_.resume_at(p.next_frame);
    next_psd_ = p.next_psd;
    result_.shearing_steps = p.shearing_steps;
    result_.records = std::move(records);
    result_.psd.clear();
    for (const auto& [eps, g] : p.psd) result_.psd.push_back({eps, g});
    result_.consolidation_steps = p.consolidation.steps;
    result_.consolidated = p.consolidation.settled;
    result_.consolidated_porosity = p.consolidated_porosity;
    result_.times.consolidation = p.seconds_consolidation;
    result_.times.shearing = p.seconds_shearing;
    cell_.restore(p.cell);
    out_.restore_frames(p.frames, p.output_seconds);
    report_.restore_warnings(p.warnings);
  }

  // Stage 1: all four walls servo-controlled to sigma3 until the criteria hold.
  void consolidate() {
    start_stage_clock();
    const consolidation_params& cp = bp_.consolidation;
    const settle_params sp{cp.stress_tolerance, cp.kinetic_tolerance, cp.max_wall_speed, cp.max_steps, cp.check_every};
    cell_.settle(
        {side::bottom, side::right, side::top, side::left}, bp_.confining_stress, sp, settle_,
        [&](double err, double ke) {
          report_.progress(0.0, [&] {
            return "consolidating: stress error " + format_fixed(100 * err, 2) + " %, Ek/Ee " + format_fixed(ke, 6);
          });
        },
        [&] { return hook_ && hook_(); });
    if (settle_.stopped) {
      stopped_ = true;
      return;
    }
    const settle_result& s = settle_;
    result_.consolidation_steps = s.steps;
    result_.consolidated = s.settled;
    if (!s.settled) {
      report_.warn("consolidation did not meet the stress and kinetic energy criteria in " +
                   std::to_string(cp.max_steps) + " steps; shearing anyway");
    }
    result_.consolidated_porosity = cell_.porosity();
    result_.times.consolidation += run_report::since(stage_clock_);
    stage_ = biaxial_stage::shearing;
  }

  // Stage 2: platens at the constant strain rate, side walls at sigma3, up to the target strain.
  void shear() {
    stage_ = biaxial_stage::shearing;
    start_stage_clock();
    auto& sim = cell_.sim();
    if (!shearing_started_) {
      cell_.mark_reference();
      cell_.move_platens(0.5 * bp_.strain_rate * cell_.reference_height());
      cell_.reset_servo();
      t_start_ = sim.time();
      out_.open_series("series.csv", biaxial_columns());
      shearing_started_ = true;
    }
    const double h0 = cell_.reference_height(), target = bp_.target_axial_strain;
    const double side_speed = std::max(bp_.consolidation.max_wall_speed, side_speed_factor * bp_.strain_rate * h0);
    cadence& rows = rows_;
    cadence& frames = frames_;
    std::size_t& next_psd = next_psd_;
    for (;;) {
      // A non-finite state stops the run: its strain would never reach the target (a hang).
      if (result_.shearing_steps % 20 == 0) check_finite_state(sim, sim.stats().steps);
      const double eps = cell_.axial_strain();
      const bool last = eps >= target;
      if (rows.due(eps, last)) out_.timed([&] { record(eps); });
      while (next_psd < bp_.output.psd_strains.size() && (eps >= bp_.output.psd_strains[next_psd] || last)) {
        result_.psd.push_back({eps, psd_by_area(cell_.samples(), sieves_)});
        ++next_psd;
      }
      if (frames.due(eps, last)) out_.frame(sim, cell_.lin(), cell_.wall_segments(), sim.time() - t_start_);
      if (last) break;
      cell_.servo({side::right, side::left}, bp_.confining_stress, side_speed, side_integral_gain);
      sim.step();
      ++result_.shearing_steps;
      report_.progress_every(result_.shearing_steps, 20, eps / target, [&] {
        return "eps_a " + format_fixed(100 * eps, 2) + " %  q " + format_fixed(cell_.stress().q() / 1e3, 1) +
               " kPa  grains " + std::to_string(sim.grain_count());
      });
      if (hook_ && hook_()) {
        stopped_ = true;
        break;
      }
    }
    result_.times.shearing += run_report::since(stage_clock_) - (out_.seconds() - stage_output_);
    if (stopped_) return;
    stage_ = biaxial_stage::finished;
    finish();
  }

  // Both stages (from where a restored test stopped); stopped() when the step hook stopped it.
  biaxial_result run() {
    stopped_ = false;
    if (stage_ == biaxial_stage::consolidation) consolidate();
    if (!stopped_ && stage_ == biaxial_stage::shearing) shear();
    return result_;
  }

 private:
  // The side-wall servo of the shearing (speed limit: side_speed_factor, biaxial_params.hpp).
  // Largest sigma3 error over the recorded rows, 0.16 m specimen of the tests at 0.5 /s: PI with
  // kappa = 0.005: 0.59 %, 0.02: 0.34 % (the setting).
  static constexpr double side_integral_gain = 0.05;  // kappa of the PI servo [-]

  void start_stage_clock() {
    stage_clock_ = run_report::clock::now();
    stage_output_ = out_.seconds();
  }

  static typename cell_type::params_type checked_host_params(const biaxial_params& bp) {
    static_assert(std::is_same_v<typename cell_type::simulation_type::contact_model_type, experiment_contact>,
                  "biaxial_test: the traits' contact law, friction and damping must be those of "
                  "experiment_contact (biaxial_params::contact)");
    return host_params<Traits>(bp.contact);
  }

  static cell_params cell_geometry(const biaxial_params& bp, const specimen& sp) {
    cell_params c;
    c.width = sp.width;
    c.height = sp.height;
    c.density = bp.density;
    c.wall_friction = bp.wall_friction;
    c.servo_relaxation = bp.servo_relaxation;
    return c;
  }

  void record(double eps) {
    const auto& sim = cell_.sim();
    const stress_state s = cell_.stress();
    const grading now = psd_by_area(cell_.samples(), sieves_);
    biaxial_record r;
    r.time = sim.time() - t_start_;
    r.axial_strain = eps;
    r.volumetric_strain = cell_.volumetric_strain();
    r.sigma1 = s.sigma1;
    r.sigma3 = s.sigma3;
    r.q = s.q();
    r.p = s.p();
    r.friction_angle = s.friction_angle_deg();
    r.coordination = cell_.coordination();
    r.grains = double(sim.grain_count());
    r.breakage_events = double(cell_.lin().events);
    r.hardin_br = hardin_br(initial_, now, bp_.size_cut);
    r.einav_b = einav_b(initial_, now, {bp_.size_cut, sieves_.back(), bp_.fractal_dimension});
    r.inertial_number = inertial_number(bp_.strain_rate, size_at_passing(now, 0.5), bp_.density, s.p());
    r.kinetic_energy = sim.energy().kinetic();
    result_.records.push_back(r);
    out_.row(r.row());
  }

  void finish() {
    biaxial_result& r = result_;
    auto& sim = cell_.sim();
    r.final_grains = sim.grain_count();
    r.area_final = cell_.grain_area();
    r.state_hash = sim.state_hash();
    r.breakage_events = cell_.lin().events;
    r.time_step = sim.params().time_step;
    for (const biaxial_record& x : r.records) {
      if (x.q > r.peak_q) {
        r.peak_q = x.q;
        r.peak_axial_strain = x.axial_strain;
        r.peak_friction_angle = x.friction_angle;
      }
      r.max_inertial_number = std::max(r.max_inertial_number, x.inertial_number);
    }
    if (!r.records.empty()) {
      r.final_friction_angle = r.records.back().friction_angle;
      r.hardin_br = r.records.back().hardin_br;
      r.einav_b = r.records.back().einav_b;
    }
    if (r.max_inertial_number > bp_.inertial_limit) {
      report_.warn("inertial number reached " + format_fixed(r.max_inertial_number, 5) + " > " +
                   format_fixed(bp_.inertial_limit, 5) + ": not quasi-static, lower strain_rate");
    }
    r.breakage_counts = report_.breakage_counts(sim);
    write_outputs();
    r.times.output = out_.seconds();
    r.times.work = run_report::work(sim, r.times.consolidation + r.times.shearing, r.times.output);
    r.files = out_.files();
    r.warnings = report_.warnings();
  }

  void write_outputs() {
    if (!out_.writes()) return;
    std::vector<std::string> cols{"size_m"};
    for (const psd_snapshot& s : result_.psd) cols.push_back("eps_a=" + format_fixed(s.axial_strain, 4));
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < sieves_.size(); ++i) {
      rows.push_back({sieves_[i]});
      for (const psd_snapshot& s : result_.psd) rows.back().push_back(s.psd.passing[i]);
    }
    out_.table("psd.csv", cols, rows);
    if (bp_.output.plots) add_plots();
    const std::string note = out_.finish("biaxial.pvd");
    if (!note.empty()) report_.warn(note);
  }

  void add_plots() {
    out_.plot(
        {"q_axial_strain.png", "Deviator stress", "axial strain [-]", "q [Pa]", {{"series.csv", 2, 6, "q"}}, false});
    out_.plot({"volumetric_strain.png",
               "Volumetric strain (compression +)",
               "axial strain [-]",
               "volumetric strain [-]",
               {{"series.csv", 2, 3, "eps_v"}},
               false});
    out_.plot({"breakage_axial_strain.png",
               "Breakage",
               "axial strain [-]",
               "index [-]",
               {{"series.csv", 2, 12, "Hardin B_r"}, {"series.csv", 2, 13, "Einav B"}},
               false});
    io::plot psd{"psd.png", "Particle size distribution (by area)", "size d_eq [m]", "passing [-]", {}, true};
    for (std::size_t k = 0; k < result_.psd.size(); ++k) {
      psd.series.push_back({"psd.csv", 1, int(k + 2), "eps_a = " + format_fixed(result_.psd[k].axial_strain, 3)});
    }
    out_.plot(std::move(psd));
  }

  biaxial_params bp_;
  biaxial_result result_;  // before specimen_: its constructor times the specimen into result_.times
  run_report report_;
  specimen specimen_;
  cell_type cell_;
  recorder out_;
  std::vector<double> sieves_;
  grading initial_;
  double t_start_ = 0;
  // Where the protocol is (saved and restored with biaxial_progress).
  biaxial_stage stage_ = biaxial_stage::consolidation;
  settle_result settle_{};
  bool shearing_started_ = false;
  cadence rows_{bp_.output.record_strain};
  cadence frames_{bp_.target_axial_strain / double(std::max<std::size_t>(1, bp_.output.vtk_frames))};
  std::size_t next_psd_ = 0;
  std::function<bool()> hook_;
  bool stopped_ = false;
  run_report::clock::time_point stage_clock_ = run_report::clock::now();  // the current stage's segment
  double stage_output_ = 0;                                               // out_.seconds() at its start
};

// One biaxial test, both stages.
template <class Traits>
biaxial_result run_biaxial(const biaxial_params& bp, typename Traits::breakage_model model = {},
                           progress_fn progress = {}) {
  biaxial_test<Traits> t(bp, std::move(model), std::move(progress));
  return t.run();
}

}  // namespace sbfdem::experiments
