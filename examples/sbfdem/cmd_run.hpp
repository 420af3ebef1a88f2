#pragma once
// `sbfdem run SCENE.json [--out DIR]`: reads a scene (scene_input.hpp: grains, walls, contact
// model, damping, time step, duration, gravity, output cadence, breakage), refuses a malformed or
// unstable scene before it starts (scene.hpp), runs it (with grain breakage when the scene has a
// "breakage" block), writes DIR/states.csv (per-grain states at the cadence), DIR/walls.csv,
// DIR/breakage.csv (one row per breakage event) and DIR/summary.json (scene_output.hpp), and prints
// the summary. The scene format is documented in README.md ("Scene runner").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "finite_json.hpp"
#include "field_table.hpp"
#include "json_reader.hpp"
#include "scene.hpp"
#include "scene_input.hpp"
#include "scene_output.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/io/breakage_log.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem_cli::run {

// Rows every this many steps: `every`, or `interval` at the initial time step `dt` (at most the
// whole run), or 100 rows over the run.
inline std::uint64_t output_every(const output_input& o, std::uint64_t steps, double dt) {
  if (o.every) return *o.every;
  if (o.interval) {
    const double per_row = *o.interval / dt;
    return per_row >= double(steps) ? std::max<std::uint64_t>(1, steps) : std::max<std::uint64_t>(1, std::llround(per_row));
  }
  return std::max<std::uint64_t>(1, steps / 100);
}

// Builds the simulation, refuses it if unstable or overlapping, runs it and writes the outputs.
template <class Traits>
json run_scene(const scene& s, const std::filesystem::path& out_dir,
               typename Traits::breakage_model model) {
  sbfdem::basic_simulation<Traits> sim(s.params, std::move(model));
  prepare(sim, s);
  const double dt = sim.params().time_step;
  // Steps at the initial time step (the cadence); a run given a duration lasts that long even when
  // breakage lowers the time step.
  const std::uint64_t steps = step_count(s, dt);
  const auto done = [&](std::uint64_t i) {
    return s.steps ? i >= steps : sim.time() >= *s.duration - 1e-6 * sim.params().time_step;
  };
  const std::uint64_t every = output_every(s.output, steps, dt);
  std::filesystem::create_directories(out_dir);
  std::optional<sbfdem::io::csv_writer> states;
  if (s.output.states)
    states.emplace((out_dir / "states.csv").string(),
                   std::vector<std::string>{"step", "time", "id", "x", "y", "angle", "vx", "vy",
                                            "omega", "fx", "fy", "torque", "material"});
  sbfdem::io::csv_writer walls((out_dir / "walls.csv").string(),
                               {"step", "time", "id", "ax", "ay", "bx", "by", "vx", "vy", "fx",
                                "fy", "normal_force", "contacts"});
  const sbfdem::dem::energy_account<double> e0 = sim.energy();
  const double area0 = total_area(sim);
  std::shared_ptr<sbfdem::io::breakage_log> log;
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>) {
    if (s.breakage->log) {
      log = std::make_shared<sbfdem::io::breakage_log>((out_dir / "breakage.csv").string());
      sim.breakage().observers().push_back([&sim, log](const br::breakage_event& e) { log->write(sim, e); });
    }
  }
  const auto write = [&](std::uint64_t step) {
    sbfdem::check_finite_state(sim, step);  // nothing written from a non-finite state (exit 1)
    if (states) write_states(*states, sim, step);
    write_walls(walls, sim, step);
  };
  write(0);
  for (std::uint64_t i = 1;; ++i) {
    sim.step();
    if (done(i)) {
      write(i);
      break;
    }
    if (i % every == 0) write(i);
  }
  json summary = summary_json(sim, e0, dt);
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>)
    summary["breakage"] = breakage_json(sim.breakage().stats(), area0, total_area(sim), log.get());
  sbfdem::cli::require_finite_numbers(summary, "summary");
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  return summary;
}

inline json run(const scene& s, const std::filesystem::path& out_dir) {
  if (s.breakage)
    return run_scene<breakage_traits>(s, out_dir, make_breakage_model(*s.breakage));
  return run_scene<rigid_traits>(s, out_dir, sbfdem::no_breakage{});
}

inline constexpr const char* usage = "sbfdem run SCENE.json [--out DIR] [--check] [--print-default-config] [--print-fields]";

inline int command(int argc, char** argv) {
  std::string scene_path, out;
  bool check = false;  // read and check the scene, print "ok", run nothing
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: " << usage << "\n"
                   "  runs the scene; writes DIR/states.csv, DIR/walls.csv, DIR/summary.json (and\n"
                   "  DIR/breakage.csv when the scene has a breakage block) and prints the summary\n"
                   "  (DIR defaults to SCENE_out; format: README, Scene runner)\n";
      return 0;
    }
    if (a == "--print-default-config") {
      std::cout << sbfdem::cli::to_json_described(example_scene()).dump(2) << "\n";
      return 0;
    }
    if (a == "--print-fields") {
      std::cout << sbfdem::cli::field_table<scene_input>();
      return 0;
    }
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--check")
      check = true;
    else if (!a.empty() && a[0] != '-' && scene_path.empty())
      scene_path = a;
    else {
      std::cerr << "sbfdem run: unexpected argument '" << a << "' (usage: " << usage << ")\n";
      return 2;
    }
  }
  if (scene_path.empty()) {
    std::cerr << "sbfdem run: missing SCENE.json (usage: " << usage << ")\n";
    return 2;
  }
  const scene s = read_scene(scene_path);
  if (check) {
    check_scene(s);
    std::cout << "ok\n";
    return 0;
  }
  const std::filesystem::path dir = out.empty() ? std::filesystem::path(scene_path).stem().string() + "_out" : out;
  std::cout << run(s, dir).dump(2) << "\n";
  return 0;
}

}  // namespace sbfdem_cli::run
