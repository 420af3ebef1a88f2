// `sbfdem biaxial [CONFIG.json]`: the biaxial test (with a parametric study over several sigma3
// when test.confining_stresses lists them), writing CSV, VTK and PNG files and a summary.
#pragma once
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint_options.hpp"
#include "experiment_checkpoint.hpp"
#include "experiment_config.hpp"
#include "experiment_summary.hpp"
#include "hash_text.hpp"
#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/recorder.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "threads_option.hpp"

namespace sbfdem::cli {

// The configuration file: {"biaxial": the test (experiments::biaxial_params), "breakage": the
// grains' strength (experiments::breakage_settings), "confining_stresses": a parametric study}.
// The defaults are the library's: biaxial_params{} is the test `sbfdem biaxial` runs.
struct biaxial_config {
  experiments::biaxial_params test{};
  experiments::breakage_settings breakage{};
  std::vector<double> confining_stresses;  // a parametric study when not empty [Pa]
};

template <class V>
void describe(V& v, biaxial_config& c) {
  v.object("biaxial", c.test);
  v.object("breakage", c.breakage);
  v.field("confining_stresses", c.confining_stresses,
          {"Pa", interval::open_closed(0, experiments::max_stress),
           "a parametric study: one test per sigma3 (empty: biaxial.confining_stress)", 0, 20});
}

// The output directory of one test of a parametric study, named by its sigma3 in kPa.
inline std::string study_directory(double confining_stress) {
  return "sigma3_" + std::to_string(long(confining_stress / 1e3)) + "kPa";
}

// Refuses a configuration that cannot make a test, before anything runs: the test's and the
// breakage's fields, and a study whose two tests would write into one directory.
inline void check_config(const biaxial_config& c) {
  experiments::validate(c.test);
  if (c.breakage.enabled) (void)experiments::make_breakage_model(c.breakage, c.test.size_cut);
  const std::vector<double>& s = c.confining_stresses;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (study_directory(s[i]) == study_directory(s[j]))
        throw config_error("confining_stresses[" + std::to_string(i) + "]: " + interval::number(s[i]) +
                           " Pa would write into " + study_directory(s[i]) + "/ as confining_stresses[" +
                           std::to_string(j) + "] does (each sigma3 of a study needs its own kPa)");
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
  return {{"confining_stress_Pa", r.confining_stress},
          {"peak_q_Pa", r.peak_q},
          {"axial_strain_at_peak", r.peak_axial_strain},
          {"peak_friction_angle_deg", r.peak_friction_angle},
          {"final_friction_angle_deg", r.final_friction_angle},
          {"breakage_events", r.breakage_events},
          {"breakage", breakage_counts_json(r.breakage_counts)},
          {"hardin_br", r.hardin_br},
          {"einav_b", r.einav_b},
          {"grains_initial", r.initial_grains},
          {"grains_final", r.final_grains},
          {"specimen_porosity", r.specimen_porosity},
          {"consolidated_porosity", r.consolidated_porosity},
          {"consolidated", r.consolidated},
          {"consolidation_steps", r.consolidation_steps},
          {"shearing_steps", r.shearing_steps},
          {"time_step_s", r.time_step},
          {"max_inertial_number", r.max_inertial_number},
          {"grain_area_initial_m2", r.area_initial},
          {"grain_area_final_m2", r.area_final},
          {"state_hash", hex_hash(r.state_hash)},
          {"warnings", r.warnings},
          {"seconds",
           {{"specimen", r.times.specimen},
            {"consolidation", r.times.consolidation},
            {"shearing", r.times.shearing},
            {"output", r.times.output}}},
          {"seconds_by_work",
           {{"dem", r.times.work.dem},
            {"stress_checks", r.times.work.stress_checks},
            {"breakage", r.times.work.breakage},
            {"output", r.times.work.output},
            {"other", r.times.work.other}}},
          {"steps_per_second", steps_per_second(r)},
          {"threads", threads_in_use()},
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
                r.shearing_steps, r.times.consolidation, r.times.shearing, r.times.output, r.times.work.dem,
                r.times.work.stress_checks, r.times.work.breakage, r.times.work.output, r.times.work.other,
                steps_per_second(r), peak_memory_mb());
  out << buf << "  " << breakage::summary(r.breakage_counts) << "\n";
  for (const std::string& w : r.warnings) out << "  warning: " << w << "\n";
}

// One test; with checkpoints (DIR/checkpoint.sbfck) and --resume (experiment_checkpoint.hpp).
// Nothing when SIGINT/SIGTERM stopped it (a checkpoint written).
template <class Traits, class Model>
std::optional<experiments::biaxial_result> run_one(const experiments::biaxial_params& p, Model model,
                                                   const experiment_options& o) {
  std::shared_ptr<io::progress_bar> bar;
  auto progress = progress_for(o, bar);
  experiments::biaxial_test<Traits> t(p, std::move(model), progress);
  std::optional<experiments::biaxial_result> r =
      run_with_checkpoints(t, t.cell().sim(), o.checkpoint, p.output.directory, "biaxial", "biaxial");
  bar->finish();
  return r;
}
}  // namespace detail

namespace detail {
// One test on the host of the configuration: rigid or deformable grains, with or without breakage.
inline std::optional<experiments::biaxial_result> run_biaxial_host(const biaxial_config& c,
                                                                   const experiments::biaxial_params& p,
                                                                   const experiment_options& o) {
  using experiments::with_deformable_grains;
  const bool deformable = p.body == body::body_kind::deformable;
  if (c.breakage.enabled) {
    auto model = experiments::make_breakage_model(c.breakage, p.size_cut);
    if (deformable)
      return run_one<with_threads<with_deformable_grains<experiments::breakable_biaxial_traits>>>(p, std::move(model),
                                                                                                  o);
    return run_one<with_threads<experiments::breakable_biaxial_traits>>(p, std::move(model), o);
  }
  if (deformable)
    return run_one<with_threads<with_deformable_grains<experiments::biaxial_traits>>>(p, no_breakage{}, o);
  return run_one<with_threads<experiments::biaxial_traits>>(p, no_breakage{}, o);
}
}  // namespace detail

inline int run_biaxial_command(int argc, char** argv) {
  const experiment_options o = parse_options(argc, argv, "biaxial");
  if (o.print_default) {
    std::cout << to_json(biaxial_config{}).dump(2) << "\n";
    return 0;
  }
  if (o.print_fields) {
    std::cout << field_table<biaxial_config>();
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
  const bool checkpoints = o.checkpoint.every || o.checkpoint.interval || !o.checkpoint.resume.empty();
  if (checkpoints && stresses.size() > 1)
    throw config_error("checkpoints and --resume are for one test at a time; confining_stresses lists " +
                       std::to_string(stresses.size()) + " (run one sigma3 per call)");
  std::filesystem::create_directories(o.out_dir);
  if (o.checkpoint.resume.empty()) write_config(o.out_dir + "/config.json", c);
  if (stresses.size() == 1) install_stop_handlers();  // a study's runs are not resumable one by one
  std::vector<experiments::biaxial_result> results;
  json summary = json::array();
  for (double s3 : stresses) {
    experiments::biaxial_params p = c.test;
    p.confining_stress = s3;
    p.output.directory = stresses.size() == 1 ? o.out_dir : o.out_dir + "/" + study_directory(s3);
    std::cout << "biaxial test: sigma3 = " << s3 / 1e3 << " kPa, "
              << (p.body == body::body_kind::deformable ? "deformable" : "rigid") << " grains, breakage "
              << (c.breakage.enabled ? "on" : "off") << ", output in " << p.output.directory << "\n"
              << std::flush;
    std::optional<experiments::biaxial_result> r = detail::run_biaxial_host(c, p, o);
    if (!r) return stopped_status();
    results.push_back(*std::move(r));
    detail::print_summary(std::cout, results.back());
    summary.push_back(detail::summary_json(results.back()));
  }
  write_json(o.out_dir + "/summary.json", stresses.size() == 1 ? summary[0] : summary);
  std::vector<std::string> files{o.out_dir + "/config.json", o.out_dir + "/summary.json"};
  if (stresses.size() > 1) {
    experiments::recorder study(o.out_dir);
    std::vector<std::vector<double>> rows;
    io::plot q{"q_axial_strain_all.png", "Deviator stress", "axial strain [-]", "q [Pa]", {}, false};
    for (const auto& r : results) {
      rows.push_back({r.confining_stress, r.peak_q, r.peak_axial_strain, r.peak_friction_angle, r.final_friction_angle,
                      double(r.breakage_events), r.hardin_br, r.einav_b});
      const std::string dir = study_directory(r.confining_stress);
      q.series.push_back({dir + "/series.csv", 2, 6, dir});
    }
    study.table("peaks.csv",
                {"sigma3_Pa", "peak_q_Pa", "axial_strain_at_peak", "peak_friction_angle_deg",
                 "final_friction_angle_deg", "breakage_events", "hardin_br", "einav_b"},
                rows);
    if (c.test.output.plots) study.plot(std::move(q));
    const std::string note = study.finish("", "plots_all.gp");
    if (!note.empty()) std::cout << "note: " << note << "\n";
    files.insert(files.end(), study.files().begin(), study.files().end());
  }
  std::cout << "wrote:\n";
  for (const auto& r : results) {
    for (const std::string& f : r.files) std::cout << "  " << f << "\n";
  }
  for (const std::string& f : files) std::cout << "  " << f << "\n";
  return 0;
}

}  // namespace sbfdem::cli
