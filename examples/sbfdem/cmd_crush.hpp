// `sbfdem crush [CONFIG.json]`: single-grain crushing between two platens: force-displacement,
// breakage load, fragments and their size distribution.
#pragma once
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cmd_biaxial.hpp"
#include "experiment_checkpoint.hpp"
#include "experiment_config.hpp"
#include "experiment_summary.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/crushing.hpp"
#include "threads_option.hpp"

namespace sbfdem::cli {

// The configuration file: {"crush": the test (experiments::crush_params), "breakage": the grain's
// strength (experiments::breakage_settings, deterministic by default)}.
struct crush_config {
  experiments::crush_params test{};
  experiments::breakage_settings breakage = experiments::deterministic_breakage_settings();
};

template <class V>
void describe(V& v, crush_config& c) {
  v.object("crush", c.test);
  v.object("breakage", c.breakage);
}

// Refuses a configuration that cannot make a test, before anything runs.
inline void check_config(const crush_config& c) {
  experiments::validate(c.test);
  (void)experiments::crush_grain(c.test);
  if (c.breakage.enabled) (void)experiments::make_breakage_model(c.breakage, c.test.size_cut);
}

namespace detail {
template <class Traits, class Model, class Progress>
std::optional<experiments::crush_result> run_crush_test(const experiments::crush_params& p, Model model,
                                                        Progress progress, const experiment_options& o) {
  experiments::crush_test<Traits> t(p, std::move(model), std::move(progress));
  return run_with_checkpoints(t, t.sim(), o.checkpoint, p.directory, "crush", "crush");
}

// The test on the host of the configuration: rigid or deformable grain, with or without breakage.
template <class Progress>
std::optional<experiments::crush_result> run_crush_host(const crush_config& c, Progress progress,
                                                        const experiment_options& o) {
  using experiments::with_deformable_grains;
  const bool deformable = c.test.body == body::body_kind::deformable;
  if (c.breakage.enabled) {
    auto model = experiments::make_breakage_model(c.breakage, c.test.size_cut);
    if (deformable)
      return run_crush_test<with_threads<with_deformable_grains<experiments::breakable_crush_traits>>>(
          c.test, std::move(model), std::move(progress), o);
    return run_crush_test<with_threads<experiments::breakable_crush_traits>>(c.test, std::move(model),
                                                                             std::move(progress), o);
  }
  if (deformable)
    return run_crush_test<with_threads<with_deformable_grains<experiments::crush_traits>>>(c.test, no_breakage{},
                                                                                           std::move(progress), o);
  return run_crush_test<with_threads<experiments::crush_traits>>(c.test, no_breakage{}, std::move(progress), o);
}
}  // namespace detail

inline int run_crush_command(int argc, char** argv) {
  const experiment_options o = parse_options(argc, argv, "crush");
  if (o.print_default) {
    std::cout << to_json(crush_config{}).dump(2) << "\n";
    return 0;
  }
  if (o.print_fields) {
    std::cout << field_table<crush_config>();
    return 0;
  }
  crush_config c = load_config<crush_config>(o);
  check_config(c);
  if (o.check) {
    std::cout << "ok\n";
    return 0;
  }
  c.test.directory = o.out_dir;
  std::filesystem::create_directories(o.out_dir);
  if (o.checkpoint.resume.empty()) write_config(o.out_dir + "/config.json", c);
  install_stop_handlers();
  std::cout << "single-grain crushing, " << (c.test.body == body::body_kind::deformable ? "deformable" : "rigid")
            << " grain, breakage " << (c.breakage.enabled ? "on" : "off") << ", output in " << o.out_dir << "\n"
            << std::flush;
  std::shared_ptr<io::progress_bar> bar;
  auto progress = progress_for(o, bar);
  const std::optional<experiments::crush_result> result = detail::run_crush_host(c, progress, o);
  bar->finish();
  if (!result) return stopped_status();
  const experiments::crush_result& r = *result;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "breakage load = %.4g N/m at a platen displacement of %.4g m, peak force = %.4g N/m\n"
                "breakage events = %zu, fragments = %zu, fragment d50 = %.4g m, %zu steps in %.1f s\n",
                r.breakage_load, r.displacement_at_break, r.peak_force, r.breakage_events, r.fragments,
                experiments::size_at_passing(r.fragment_psd, 0.5), r.steps, r.seconds);
  std::cout << buf << breakage::summary(r.breakage_counts) << "\n";
  for (const std::string& w : r.warnings) std::cout << "  warning: " << w << "\n";
  json sizes = json::array();
  for (const auto& s : r.fragment_sizes) sizes.push_back({{"d_eq_m", s.size}, {"area_m2", s.area}});
  write_json(o.out_dir + "/summary.json", {{"breakage_load_N_per_m", r.breakage_load},
                                           {"displacement_at_break_m", r.displacement_at_break},
                                           {"peak_force_N_per_m", r.peak_force},
                                           {"breakage_events", r.breakage_events},
                                           {"breakage", breakage_counts_json(r.breakage_counts)},
                                           {"fragments", r.fragments},
                                           {"fragment_sizes", sizes},
                                           {"grain_area_initial_m2", r.area_initial},
                                           {"grain_area_final_m2", r.area_final},
                                           {"steps", r.steps},
                                           {"seconds", r.seconds},
                                           {"threads", threads_in_use()},
                                           {"seconds_by_work",
                                            {{"dem", r.work.dem},
                                             {"stress_checks", r.work.stress_checks},
                                             {"breakage", r.work.breakage},
                                             {"output", r.work.output},
                                             {"other", r.work.other}}},
                                           {"state_hash", hex_hash(r.state_hash)},
                                           {"warnings", r.warnings}});
  std::cout << "wrote:\n";
  for (const std::string& f : r.files) std::cout << "  " << f << "\n";
  std::cout << "  " << o.out_dir << "/config.json\n  " << o.out_dir << "/summary.json\n";
  return 0;
}

}  // namespace sbfdem::cli
