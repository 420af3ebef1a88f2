#pragma once
// The biaxial (plane-strain compression) test: a Voronoi/Laguerre specimen in a rectangular cell
// of four rigid walls; (1) isotropic consolidation with every wall servo-controlled to sigma3 until
// the wall stresses and the kinetic energy settle; (2) shearing with the platens (top, bottom) at a
// constant axial strain rate and the side walls servo-controlled at sigma3, to a target axial
// strain. Records sigma1, sigma3, q, p, phi_mob, eps_a, eps_v, coordination, grains, breakage events,
// Hardin B_r, Einav B and the inertial number; PSD snapshots; optional CSV / VTK / PNG output.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/dem/contact_model.hpp"
#include "sbfdem/experiments/biaxial_params.hpp"
#include "sbfdem/experiments/breakage_indices.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/frames.hpp"
#include "sbfdem/experiments/granular_measures.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/stage_timer.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "sbfdem/io/vtk.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem::experiments {

// One row of the time series.
struct biaxial_record {
  double time = 0, axial_strain = 0, volumetric_strain = 0, sigma1 = 0, sigma3 = 0, q = 0, p = 0;
  double friction_angle = 0, coordination = 0, grains = 0, breakage_events = 0, hardin_br = 0;
  double einav_b = 0, inertial_number = 0, kinetic_energy = 0;
  std::vector<double> row() const {
    return {time, axial_strain, volumetric_strain, sigma1, sigma3, q, p, friction_angle, coordination,
            grains, breakage_events, hardin_br, einav_b, inertial_number, kinetic_energy};
  }
};

// The column names (with units) of biaxial_record::row().
inline std::vector<std::string> biaxial_columns() {
  return {"time_s", "axial_strain", "volumetric_strain", "sigma1_Pa", "sigma3_Pa", "q_Pa", "p_Pa",
          "friction_angle_deg", "coordination", "grains", "breakage_events", "hardin_br", "einav_b",
          "inertial_number", "kinetic_energy_J_per_m"};
}

struct psd_snapshot {
  double axial_strain = 0;
  grading psd;
};

// Wall-clock seconds by stage: the protocol's stages, and the same time by kind of work (DEM
// steps, stress checks, breakage splits, output; "other" is the rest: servo, records, checks of
// the consolidation criteria). The work split needs the stage_timer profilers of biaxial_traits
// and default_breakage_model; with other traits its entries stay 0.
struct stage_times {
  double specimen = 0, consolidation = 0, shearing = 0, output = 0;
  double dem = 0, stress_checks = 0, breakage = 0, other = 0;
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
  double hardin_br = 0, einav_b = 0, max_inertial_number = 0;
  double area_initial = 0, area_final = 0;
  std::uint64_t state_hash = 0;  // basic_simulation::state_hash() at the end (bitwise determinism)
  std::vector<std::string> warnings;
  std::vector<std::string> files;
  stage_times times;
};

// Called with the fraction done (0..1) and a one-line status.
using progress_fn = std::function<void(double, const std::string&)>;

namespace detail {
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// The cell of a biaxial test: four half-plane walls around the specimen and the simulation.
template <class Traits>
class biaxial_cell {
 public:
  using simulation_type = basic_simulation<Traits>;
  enum side : std::size_t { bottom, right, top, left };

  biaxial_cell(const biaxial_params& bp, const specimen& sp, typename Traits::breakage_model model)
      : bp_(bp), sim_(make_params(bp), std::move(model)), lineage_(std::make_shared<lineage>()) {
    for (const geometry::polygon& g : sp.grains) sim_.add_grain(g, bp.density);
    const double w = sp.width, h = sp.height;
    walls_[bottom] = sim_.add_half_plane(vec2(0, 0), vec2(1, 0));
    walls_[right] = sim_.add_half_plane(vec2(w, 0), vec2(w, 1));
    walls_[top] = sim_.add_half_plane(vec2(1, h), vec2(0, h));
    walls_[left] = sim_.add_half_plane(vec2(0, 1), vec2(0, 0));
    for (dem::wall_id id : walls_) sim_.set_wall_friction(id, bp.wall_friction);
    sim_.params().time_step = bp.time_step_fraction * sim_.critical_time_step();
    attach(sim_, lineage_);
    double d2 = 0;
    for (const geometry::polygon& g : sp.grains) d2 += geometry::area(g);
    ref_stiffness_ = bp.contact.law.area_stiffness * 4 / 3.14159265358979323846 * d2 / double(sp.grains.size());
  }

  simulation_type& sim() { return sim_; }
  const simulation_type& sim() const { return sim_; }
  const lineage& lin() const { return *lineage_; }
  double width() const { return wall(right).a.x() - wall(left).a.x(); }
  double height() const { return wall(top).a.y() - wall(bottom).a.y(); }
  const dem::wall<double>& wall(side s) const { return sim_.wall(walls_[s]); }

  stress_state stress() const {
    return cell_stress(wall(top).normal_force, wall(bottom).normal_force, wall(left).normal_force,
                       wall(right).normal_force, width(), height());
  }

  // Servo on the given walls towards sigma3, with the gain that corrects a fraction of the stress
  // error in one step: G = alpha L / (K dt), K the summed contact stiffness on the wall (PFC servo),
  // each contact's stiffness as its law reports it.
  void servo(std::initializer_list<side> sides, double max_speed) {
    double k[4] = {0, 0, 0, 0};
    for (const auto& c : sim_.contacts()) {
      if (c.second.kind != dem::body_kind::wall) continue;
      for (std::size_t s = 0; s < 4; ++s) {
        if (c.second.id == walls_[s]) k[s] += c.stiffness;
      }
    }
    for (side s : sides) {
      const double len = (s == top || s == bottom) ? width() : height();
      const double gain = bp_.servo_relaxation * len / (std::max(k[s], ref_stiffness_) * sim_.params().time_step);
      sim_.set_servo(walls_[s], {bp_.confining_stress, len, gain, max_speed});
    }
  }

  void move_platens(double speed) {
    sim_.set_wall_velocity(walls_[top], vec2(0, -speed));
    sim_.set_wall_velocity(walls_[bottom], vec2(0, speed));
  }

  // Largest relative stress error of the servo walls.
  double stress_error(std::initializer_list<side> sides) const {
    double e = 0;
    for (side s : sides) {
      const double len = (s == top || s == bottom) ? width() : height();
      e = std::max(e, std::abs(wall(s).normal_force / len - bp_.confining_stress) / bp_.confining_stress);
    }
    return e;
  }

  double kinetic_ratio() const {
    const auto e = sim_.energy();
    return e.elastic() > 0 ? e.kinetic() / e.elastic() : 1e300;
  }

  std::vector<std::pair<vec2, vec2>> wall_segments() const {
    const double x0 = wall(left).a.x(), x1 = wall(right).a.x(), y0 = wall(bottom).a.y(), y1 = wall(top).a.y();
    return {{vec2(x0, y0), vec2(x1, y0)}, {vec2(x1, y0), vec2(x1, y1)},
            {vec2(x1, y1), vec2(x0, y1)}, {vec2(x0, y1), vec2(x0, y0)}};
  }

  std::vector<size_sample> samples() const {
    std::vector<size_sample> s;
    s.reserve(sim_.grains().size());
    for (const auto& g : sim_.grains()) {
      s.push_back({geometry::equivalent_diameter(g.body_shape), geometry::area(g.body_shape)});
    }
    return s;
  }

  double grain_area() const {
    double a = 0;
    for (const auto& g : sim_.grains()) a += geometry::area(g.body_shape);
    return a;
  }

  std::size_t grain_grain_contacts() const {
    std::size_t n = 0;
    for (const auto& c : sim_.contacts()) n += c.second.kind == dem::body_kind::grain ? 1 : 0;
    return n;
  }

 private:
  static typename simulation_type::params_type make_params(const biaxial_params& bp) {
    static_assert(std::is_same_v<typename simulation_type::contact_model_type, experiment_contact>,
                  "biaxial_cell: the traits' contact law, friction and damping must be those of "
                  "experiment_contact (biaxial_params::contact)");
    typename simulation_type::params_type p;
    p.contact = bp.contact;
    p.auto_time_step = true;  // fragments may lower the stable step; the host then lowers dt
    return p;
  }

  biaxial_params bp_;
  simulation_type sim_;
  std::shared_ptr<lineage> lineage_;
  dem::wall_id walls_[4] = {0, 0, 0, 0};
  double ref_stiffness_ = 0;  // k d_mean^2, one contact, for a wall without contacts
};
}  // namespace detail

// Rigid grains, Cundall's local damping for the quasi-static loading, no breakage; the DEM stages
// timed for the report.
struct biaxial_traits : default_traits<> {
  using damping = dem::local_damping;
  using profiler = stage_timer;
};

namespace detail {
template <class M>
using profiler_ref_t = decltype(std::declval<M&>().profiler());
template <class M, bool = is_detected_v<profiler_ref_t, M>>
inline constexpr bool timed_by_stage_v = false;
template <class M>
inline constexpr bool timed_by_stage_v<M, true> = std::is_same_v<profiler_ref_t<M>, stage_timer&>;
}  // namespace detail

// The same with the default breakage model (breakage_settings.hpp).
struct breakable_biaxial_traits : biaxial_traits {
  using breakage_model = default_breakage_model;
};

// Runs one biaxial test (see the file comment). The breakage model is the traits' one.
template <class Traits>
class biaxial_test {
 public:
  biaxial_test(const biaxial_params& bp, typename Traits::breakage_model model = {}, progress_fn progress = {})
      : bp_((validate(bp), bp)), progress_(std::move(progress)),
        specimen_(timed(times_.specimen, [&] { return generate_voronoi_specimen(bp.specimen); })),
        cell_(bp, specimen_, std::move(model)) {
    sieves_ = log_sieves(bp.size_cut, bp.specimen.target.sizes.back(), bp.output.sieves);
    initial_ = psd_by_area(cell_.samples(), sieves_);
    result_.times.specimen = times_.specimen;
    result_.confining_stress = bp.confining_stress;
    result_.initial_grains = cell_.sim().grain_count();
    result_.specimen_porosity = specimen_.porosity;
    result_.area_initial = cell_.grain_area();
  }

  // The simulation, for observers and custom loading stages.
  detail::biaxial_cell<Traits>& cell() { return cell_; }
  const biaxial_result& result() const { return result_; }

  // Stage 1: all four walls servo-controlled to sigma3 until the criteria hold.
  void consolidate() {
    using c = detail::biaxial_cell<Traits>;
    const auto t0 = std::chrono::steady_clock::now();
    const consolidation_params& cp = bp_.consolidation;
    auto& sim = cell_.sim();
    for (std::size_t n = 1; n <= cp.max_steps; ++n) {
      cell_.servo({c::bottom, c::right, c::top, c::left}, cp.max_wall_speed);
      sim.step();
      if (n % cp.check_every) continue;
      check_finite_state(sim, sim.stats().steps);  // a NaN stress error would never converge
      const double err = cell_.stress_error({c::bottom, c::right, c::top, c::left});
      const double ke = cell_.kinetic_ratio();
      if (progress_) {
        progress_(0.0, "consolidating: stress error " + detail::fixed(100 * err, 2) + " %, Ek/Ee " + detail::fixed(ke, 6));
      }
      result_.consolidation_steps = n;
      if (err <= cp.stress_tolerance && ke <= cp.kinetic_tolerance) {
        result_.consolidated = true;
        break;
      }
    }
    if (!result_.consolidated) {
      result_.warnings.push_back("consolidation did not meet the stress and kinetic energy criteria in " +
                                 std::to_string(cp.max_steps) + " steps; shearing anyway");
    }
    result_.consolidated_porosity = 1 - cell_.grain_area() / (cell_.width() * cell_.height());
    result_.times.consolidation = detail::seconds_since(t0);
  }

  // Stage 2: platens at the constant strain rate, side walls at sigma3, up to the target strain.
  void shear() {
    using c = detail::biaxial_cell<Traits>;
    const auto t0 = std::chrono::steady_clock::now();
    auto& sim = cell_.sim();
    h0_ = cell_.height();
    w0_ = cell_.width();
    cell_.move_platens(0.5 * bp_.strain_rate * h0_);
    // The side walls must follow the dilation: up to 5x the platen speed.
    const double side_speed = std::max(bp_.consolidation.max_wall_speed, 2.5 * bp_.strain_rate * h0_);
    t_start_ = sim.time();
    open_outputs();
    double next_record = 0, next_frame = 0;
    std::size_t next_psd = 0;
    const double frame_strain = bp_.target_axial_strain / double(std::max<std::size_t>(1, bp_.output.vtk_frames));
    for (;;) {
      // A non-finite state stops the run: its strain would never reach the target (a hang).
      if (result_.shearing_steps % 20 == 0) check_finite_state(sim, sim.stats().steps);
      const double eps = axial_strain(h0_, cell_.height());
      const bool last = eps >= bp_.target_axial_strain;
      if (eps >= next_record || last) {
        record(eps);
        next_record += bp_.output.record_strain;
      }
      while (next_psd < bp_.output.psd_strains.size() && (eps >= bp_.output.psd_strains[next_psd] || last)) {
        result_.psd.push_back({eps, psd_by_area(cell_.samples(), sieves_)});
        ++next_psd;
      }
      if (eps >= next_frame || last) {
        frame();
        next_frame += frame_strain;
      }
      if (last) break;
      cell_.servo({c::right, c::left}, side_speed);
      sim.step();
      ++result_.shearing_steps;
      if (progress_ && result_.shearing_steps % 20 == 0) {
        progress_(eps / bp_.target_axial_strain, "eps_a " + detail::fixed(100 * eps, 2) + " %  q " +
                                                     detail::fixed(cell_.stress().q() / 1e3, 1) + " kPa  grains " +
                                                     std::to_string(sim.grain_count()));
      }
    }
    result_.times.shearing = detail::seconds_since(t0) - out_seconds_;
    finish();
  }

  // Both stages.
  biaxial_result run() {
    consolidate();
    shear();
    return result_;
  }

 private:
  template <class F>
  static auto timed(double& seconds, F f) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = f();
    seconds = detail::seconds_since(t0);
    return r;
  }

  std::string path(const std::string& name) const { return bp_.output.directory + "/" + name; }

  void open_outputs() {
    if (bp_.output.directory.empty()) return;
    std::filesystem::create_directories(bp_.output.directory + "/frames");
    series_ = std::make_unique<io::csv_writer>(path("series.csv"), biaxial_columns());
  }

  void record(double eps) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& sim = cell_.sim();
    const stress_state s = cell_.stress();
    const grading now = psd_by_area(cell_.samples(), sieves_);
    biaxial_record r;
    r.time = sim.time() - t_start_;
    r.axial_strain = eps;
    r.volumetric_strain = volumetric_strain(w0_, h0_, cell_.width(), cell_.height());
    r.sigma1 = s.sigma1;
    r.sigma3 = s.sigma3;
    r.q = s.q();
    r.p = s.p();
    r.friction_angle = s.friction_angle_deg();
    r.coordination = coordination_number(cell_.grain_grain_contacts(), sim.grain_count());
    r.grains = double(sim.grain_count());
    r.breakage_events = double(cell_.lin().events);
    r.hardin_br = hardin_br(initial_, now, bp_.size_cut);
    r.einav_b = einav_b(initial_, now, {bp_.size_cut, sieves_.back(), bp_.fractal_dimension});
    r.inertial_number = inertial_number(bp_.strain_rate, size_at_passing(now, 0.5), bp_.density, s.p());
    r.kinetic_energy = sim.energy().kinetic();
    result_.records.push_back(r);
    if (series_) series_->row(r.row());
    out_seconds_ += detail::seconds_since(t0);
  }

  void frame() {
    if (bp_.output.directory.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "frames/frame_%04zu.vtp", pvd_.size());
    auto& sim = cell_.sim();
    io::write_vtp(path(name), make_frame(sim, cell_.lin(), cell_.wall_segments(),
                                         [&sim](dem::grain_id id) { return stress_report(sim, id); }));
    pvd_.add(cell_.sim().time() - t_start_, name);
    out_seconds_ += detail::seconds_since(t0);
  }

  void finish() {
    biaxial_result& r = result_;
    r.final_grains = cell_.sim().grain_count();
    r.area_final = cell_.grain_area();
    r.state_hash = cell_.sim().state_hash();
    r.breakage_events = cell_.lin().events;
    r.time_step = cell_.sim().params().time_step;
    work_split(r.times);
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
      r.warnings.push_back("inertial number reached " + detail::fixed(r.max_inertial_number, 5) + " > " +
                           detail::fixed(bp_.inertial_limit, 5) + ": not quasi-static, lower strain_rate");
    }
    write_outputs();
  }

  // DEM, stress checks and splits from the profilers; the rest of consolidation + shearing is "other".
  void work_split(stage_times& t) {
    auto& sim = cell_.sim();
    if constexpr (detail::timed_by_stage_v<typename detail::biaxial_cell<Traits>::simulation_type>) {
      t.dem = sim.profiler().dem_seconds();
    }
    if constexpr (detail::timed_by_stage_v<typename Traits::breakage_model>) {
      t.stress_checks = sim.breakage().profiler().check_seconds();
      t.breakage = sim.breakage().profiler().split_seconds();
    }
    t.other = std::max(0.0, t.consolidation + t.shearing - t.dem - t.stress_checks - t.breakage);
  }

  void write_outputs() {
    if (bp_.output.directory.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    series_->flush();
    result_.files.push_back(path("series.csv"));
    std::vector<std::string> cols{"size_m"};
    for (const psd_snapshot& s : result_.psd) cols.push_back("eps_a=" + detail::fixed(s.axial_strain, 4));
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < sieves_.size(); ++i) {
      rows.push_back({sieves_[i]});
      for (const psd_snapshot& s : result_.psd) rows.back().push_back(s.psd.passing[i]);
    }
    io::write_csv(path("psd.csv"), cols, rows);
    result_.files.push_back(path("psd.csv"));
    pvd_.write(path("biaxial.pvd"));
    result_.files.push_back(path("biaxial.pvd") + " (" + std::to_string(pvd_.size()) + " frames in frames/)");
    if (bp_.output.plots) plot(cols.size());
    out_seconds_ += detail::seconds_since(t0);
    result_.times.output = out_seconds_;
  }

  void plot(std::size_t psd_columns) {
    std::vector<io::plot> plots{
        {"q_axial_strain.png", "Deviator stress", "axial strain [-]", "q [Pa]", {{"series.csv", 2, 6, "q"}}, false},
        {"volumetric_strain.png", "Volumetric strain (compression +)", "axial strain [-]", "volumetric strain [-]",
         {{"series.csv", 2, 3, "eps_v"}}, false},
        {"breakage_axial_strain.png", "Breakage", "axial strain [-]", "index [-]",
         {{"series.csv", 2, 12, "Hardin B_r"}, {"series.csv", 2, 13, "Einav B"}}, false},
        {"psd.png", "Particle size distribution (by area)", "size d_eq [m]", "passing [-]", {}, true}};
    for (std::size_t k = 2; k <= psd_columns; ++k) plots.back().series.push_back({"psd.csv", 1, int(k), ""});
    for (io::plot_series& s : plots.back().series) s.title = "eps_a = " + detail::fixed(result_.psd[std::size_t(s.y_column - 2)].axial_strain, 3);
    const std::string note = io::run_gnuplot(bp_.output.directory, "plots.gp", plots);
    if (!note.empty()) {
      result_.warnings.push_back(note);
      return;
    }
    for (const io::plot& p : plots) result_.files.push_back(path(p.png));
  }

  biaxial_params bp_;
  progress_fn progress_;
  stage_times times_;
  specimen specimen_;
  detail::biaxial_cell<Traits> cell_;
  std::vector<double> sieves_;
  grading initial_;
  biaxial_result result_;
  double h0_ = 0, w0_ = 0, t_start_ = 0, out_seconds_ = 0;
  std::unique_ptr<io::csv_writer> series_;
  io::pvd_collection pvd_;
};

// One biaxial test, both stages.
template <class Traits>
biaxial_result run_biaxial(const biaxial_params& bp, typename Traits::breakage_model model = {},
                           progress_fn progress = {}) {
  biaxial_test<Traits> t(bp, std::move(model), std::move(progress));
  biaxial_result r = t.run();
  return r;
}

}  // namespace sbfdem::experiments
