// `sbfdem biaxial [CONFIG.json]`: the biaxial test (with a parametric study over several sigma3
// when test.confining_stresses lists them), writing CSV, VTK and PNG files and a summary.
#pragma once
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "experiment_config.hpp"
#include "hash_text.hpp"
#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"

namespace sbfdem::cli {

struct biaxial_config {
  experiments::biaxial_params test = default_test();
  experiments::breakage_settings breakage{};
  std::vector<double> confining_stresses;  // a parametric study when not empty [Pa]

  // The main job: ~500 grains of 10-40 mm generated loose (porosity 0.3: spread and turned, see
  // voronoi_specimen.hpp) and consolidated with fast servo walls, sigma3 = 500 kPa, breakage on,
  // to 10 % axial strain.
  static experiments::biaxial_params default_test() {
    experiments::biaxial_params p;
    p.specimen.width = 0.25;
    p.specimen.height = 0.5;
    p.specimen.initial_porosity = 0.3;
    p.consolidation.max_wall_speed = 1.0;
    return p;
  }
};

// The fields mirror the library's structs (specimen_params, biaxial_params, breakage_settings),
// so a message about a bad value names the field as it is written in the file.
template <class V>
void visit_contact(V& s, experiments::experiment_contact& c) {
  s.field("area_stiffness", c.law.area_stiffness);
  s.field("tangential_stiffness", c.friction.tangential_stiffness);
  s.field("friction_coefficient", c.friction.friction_coefficient);
  s.field("local_damping", c.damping.coefficient);
}

template <class V>
void visit_breakage(V& s, experiments::breakage_settings& b) {
  s.field("enabled", b.enabled);
  s.field("cohesion", b.cohesion);
  s.field("friction_angle_deg", b.friction_angle_deg);
  s.field("tensile_strength", b.tensile_strength);
  s.field("reference_size", b.reference_size);
  s.field("weibull_modulus", b.weibull_modulus);
  s.field("random_strength", b.random_strength);
  s.field("seed", b.seed);
  s.field("check_interval", b.check_interval);
  s.field("youngs_modulus", b.youngs_modulus);
  s.field("poisson_ratio", b.poisson_ratio);
  s.field("min_area_fraction", b.min_area_fraction);
  s.field("min_angle_deg", b.min_angle_deg);
}

template <class V>
void visit(V& v, biaxial_config& c) {
  experiments::biaxial_params& p = c.test;
  v.object("specimen", [&](V& s) {
    s.field("width", p.specimen.width);
    s.field("height", p.specimen.height);
    s.object("target", [&](V& t) {
      t.field("sizes", p.specimen.target.sizes);
      t.field("passing", p.specimen.target.passing);
    });
    s.field("gap", p.specimen.gap);
    s.field("seed_fill", p.specimen.seed_fill);
    s.field("seed", p.specimen.seed);
    s.field("max_passes", p.specimen.max_passes);
    s.field("initial_porosity", p.specimen.initial_porosity);
    s.field("max_rotation_deg", p.specimen.max_rotation_deg);
    s.choice("tessellation", p.specimen.tessellation,
             {{"laguerre", experiments::tessellation::laguerre}, {"voronoi", experiments::tessellation::voronoi}});
  });
  v.object("biaxial", [&](V& s) {
    s.field("confining_stress", p.confining_stress);
    s.field("confining_stresses", c.confining_stresses);
    s.field("strain_rate", p.strain_rate);
    s.field("target_axial_strain", p.target_axial_strain);
    s.field("density", p.density);
    s.object("contact", [&](V& t) { visit_contact(t, p.contact); });
    s.field("wall_friction", p.wall_friction);
    s.field("time_step_fraction", p.time_step_fraction);
    s.field("servo_relaxation", p.servo_relaxation);
    s.field("size_cut", p.size_cut);
    s.field("fractal_dimension", p.fractal_dimension);
    s.field("inertial_limit", p.inertial_limit);
    s.object("consolidation", [&](V& t) {
      t.field("stress_tolerance", p.consolidation.stress_tolerance);
      t.field("kinetic_tolerance", p.consolidation.kinetic_tolerance);
      t.field("max_wall_speed", p.consolidation.max_wall_speed);
      t.field("max_steps", p.consolidation.max_steps);
      t.field("check_every", p.consolidation.check_every);
    });
    s.object("output", [&](V& t) {
      t.field("record_strain", p.output.record_strain);
      t.field("psd_strains", p.output.psd_strains);
      t.field("vtk_frames", p.output.vtk_frames);
      t.field("plots", p.output.plots);
      t.field("sieves", p.output.sieves);
    });
  });
  v.object("breakage", [&](V& s) { visit_breakage(s, c.breakage); });
}

// Refuses a configuration that cannot make a test, before anything runs.
inline void check_config(const biaxial_config& c) {
  experiments::validate(c.test);
  if (c.breakage.enabled) (void)experiments::make_breakage_model(c.breakage, c.test.size_cut);
}

namespace detail {
// Steps (consolidation + shearing) per second of their wall time.
inline double steps_per_second(const experiments::biaxial_result& r) {
  const double t = r.times.consolidation + r.times.shearing;
  return t > 0 ? double(r.consolidation_steps + r.shearing_steps) / t : 0.0;
}

// Peak resident memory of this process so far (getrusage; Linux reports KiB).
inline double peak_memory_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

inline json summary_json(const experiments::biaxial_result& r) {
  return {{"confining_stress_Pa", r.confining_stress}, {"peak_q_Pa", r.peak_q}, {"axial_strain_at_peak", r.peak_axial_strain},
          {"peak_friction_angle_deg", r.peak_friction_angle}, {"final_friction_angle_deg", r.final_friction_angle},
          {"breakage_events", r.breakage_events}, {"hardin_br", r.hardin_br}, {"einav_b", r.einav_b},
          {"grains_initial", r.initial_grains}, {"grains_final", r.final_grains},
          {"specimen_porosity", r.specimen_porosity}, {"consolidated_porosity", r.consolidated_porosity},
          {"consolidated", r.consolidated}, {"consolidation_steps", r.consolidation_steps},
          {"shearing_steps", r.shearing_steps}, {"time_step_s", r.time_step},
          {"max_inertial_number", r.max_inertial_number}, {"grain_area_initial_m2", r.area_initial},
          {"grain_area_final_m2", r.area_final}, {"state_hash", hex_hash(r.state_hash)}, {"warnings", r.warnings},
          {"seconds", {{"specimen", r.times.specimen}, {"consolidation", r.times.consolidation},
                       {"shearing", r.times.shearing}, {"output", r.times.output}}},
          {"seconds_by_work", {{"dem", r.times.dem}, {"stress_checks", r.times.stress_checks},
                               {"breakage", r.times.breakage}, {"output", r.times.output},
                               {"other", r.times.other}}},
          {"steps_per_second", steps_per_second(r)},
          {"peak_memory_MB", peak_memory_mb()}};
}

inline void print_summary(std::ostream& out, const experiments::biaxial_result& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "sigma3 = %.0f kPa: peak q = %.1f kPa at eps_a = %.2f %%, peak friction angle = %.1f deg "
                "(%.1f deg at the end)\n  breakage events = %zu, grains %zu -> %zu, Hardin B_r = %.4f, Einav B = %.4f, "
                "max inertial number = %.1e\n  porosity %.3f (specimen) %.3f (consolidated), %zu + %zu steps, "
                "%.1f s consolidation + %.1f s shearing + %.1f s output\n"
                "  by work: DEM %.1f s, stress checks %.1f s, breakage %.2f s, output %.1f s, other %.1f s; "
                "%.0f steps/s, peak memory %.0f MB\n",
                r.confining_stress / 1e3, r.peak_q / 1e3, 100 * r.peak_axial_strain, r.peak_friction_angle,
                r.final_friction_angle, r.breakage_events, r.initial_grains, r.final_grains, r.hardin_br, r.einav_b,
                r.max_inertial_number, r.specimen_porosity, r.consolidated_porosity, r.consolidation_steps,
                r.shearing_steps, r.times.consolidation, r.times.shearing, r.times.output, r.times.dem,
                r.times.stress_checks, r.times.breakage, r.times.output, r.times.other, steps_per_second(r),
                peak_memory_mb());
  out << buf;
  for (const std::string& w : r.warnings) out << "  warning: " << w << "\n";
}

template <class Traits, class Model>
experiments::biaxial_result run_one(const experiments::biaxial_params& p, Model model,
                                    const experiment_options& o) {
  std::shared_ptr<io::progress_bar> bar;
  auto progress = progress_for(o, bar);
  experiments::biaxial_result r = experiments::run_biaxial<Traits>(p, std::move(model), progress);
  bar->finish();
  return r;
}
}  // namespace detail

inline int run_biaxial_command(int argc, char** argv) {
  const experiment_options o = parse_options(argc, argv, "biaxial");
  if (o.print_default) {
    std::cout << to_json(biaxial_config{}).dump(2) << "\n";
    return 0;
  }
  biaxial_config c = load_config<biaxial_config>(o);
  std::vector<double> stresses = c.confining_stresses;
  if (stresses.empty()) stresses.push_back(c.test.confining_stress);
  check_config(c);  // everything before the first run (and before creating the output directory)
  if (o.check) {
    std::cout << "ok\n";
    return 0;
  }
  std::filesystem::create_directories(o.out_dir);
  write_json(o.out_dir + "/config.json", to_json(c));
  std::vector<experiments::biaxial_result> results;
  json summary = json::array();
  for (double s3 : stresses) {
    experiments::biaxial_params p = c.test;
    p.confining_stress = s3;
    p.output.directory = stresses.size() == 1 ? o.out_dir : o.out_dir + "/sigma3_" + std::to_string(long(s3 / 1e3)) + "kPa";
    std::cout << "biaxial test: sigma3 = " << s3 / 1e3 << " kPa, breakage " << (c.breakage.enabled ? "on" : "off")
              << ", output in " << p.output.directory << "\n" << std::flush;
    results.push_back(c.breakage.enabled
                          ? detail::run_one<experiments::breakable_biaxial_traits>(
                                p, experiments::make_breakage_model(c.breakage, p.size_cut), o)
                          : detail::run_one<experiments::biaxial_traits>(p, no_breakage{}, o));
    detail::print_summary(std::cout, results.back());
    summary.push_back(detail::summary_json(results.back()));
  }
  write_json(o.out_dir + "/summary.json", stresses.size() == 1 ? summary[0] : summary);
  std::vector<std::string> files{o.out_dir + "/config.json", o.out_dir + "/summary.json"};
  if (stresses.size() > 1) {
    std::vector<std::vector<double>> rows;
    std::vector<io::plot> plots{{"q_axial_strain_all.png", "Deviator stress", "axial strain [-]", "q [Pa]", {}, false}};
    for (const auto& r : results) {
      rows.push_back({r.confining_stress, r.peak_q, r.peak_axial_strain, r.peak_friction_angle, r.final_friction_angle,
                      double(r.breakage_events), r.hardin_br, r.einav_b});
      const std::string dir = "sigma3_" + std::to_string(long(r.confining_stress / 1e3)) + "kPa";
      plots[0].series.push_back({dir + "/series.csv", 2, 6, dir});
    }
    io::write_csv(o.out_dir + "/peaks.csv", {"sigma3_Pa", "peak_q_Pa", "axial_strain_at_peak", "peak_friction_angle_deg",
                                             "final_friction_angle_deg", "breakage_events", "hardin_br", "einav_b"}, rows);
    files.push_back(o.out_dir + "/peaks.csv");
    if (c.test.output.plots) {
      const std::string note = io::run_gnuplot(o.out_dir, "plots_all.gp", plots);
      if (note.empty()) files.push_back(o.out_dir + "/q_axial_strain_all.png");
      else std::cout << "note: " << note << "\n";
    }
  }
  std::cout << "wrote:\n";
  for (const auto& r : results) {
    for (const std::string& f : r.files) std::cout << "  " << f << "\n";
  }
  for (const std::string& f : files) std::cout << "  " << f << "\n";
  return 0;
}

}  // namespace sbfdem::cli
