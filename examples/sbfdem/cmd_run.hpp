#pragma once
// `sbfdem run SCENE.json [--out DIR] [--checkpoint-every N] [--resume FILE]`: reads a scene (scene_input.hpp: grains, walls, contact
// model, damping, time step, duration, gravity, output cadence, breakage), refuses a malformed or
// unstable scene before it starts (scene.hpp), runs it (with grain breakage when the scene has a
// "breakage" block), writes DIR/states.csv (per-grain states at the cadence), DIR/walls.csv,
// DIR/breakage.csv (one row per breakage event) and DIR/summary.json (scene_output.hpp), and prints
// the summary; checkpoints and --resume: run_checkpoint.hpp. The scene format is documented in
// README.md ("Scene runner").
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

#include "checkpoint_options.hpp"
#include "field_table.hpp"
#include "finite_json.hpp"
#include "json_reader.hpp"
#include "run_checkpoint.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/io/breakage_log.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "scene.hpp"
#include "scene_input.hpp"
#include "scene_output.hpp"
#include "step_error.hpp"

namespace sbfdem_cli::run {

// Rows every this many steps: `every`, or `interval` at the initial time step `dt` (at most the
// whole run), or 100 rows over the run.
inline std::uint64_t output_every(const output_input& o, std::uint64_t steps, double dt) {
  if (o.every) return *o.every;
  if (o.interval) {
    const double per_row = *o.interval / dt;
    return per_row >= double(steps) ? std::max<std::uint64_t>(1, steps)
                                    : std::max<std::uint64_t>(1, std::llround(per_row));
  }
  return std::max<std::uint64_t>(1, steps / 100);
}

// Where a run checkpoints (DIR/checkpoint.sbfck), how often, and what it resumes from.
struct run_checkpoints {
  sbfdem::cli::checkpoint_options options;
  std::string scene_path;
};

// Builds the simulation, refuses it if unstable or overlapping, runs it and writes the outputs;
// with --resume it continues the run of a checkpoint instead (run_checkpoint.hpp). Returns the
// summary, or nothing when SIGINT/SIGTERM stopped the run (a checkpoint written).
template <class Traits>
std::optional<json> run_scene(const scene& s, const std::filesystem::path& out_dir,
                              typename Traits::breakage_model model, sbfdem::body_model_t<Traits> body,
                              const run_checkpoints& ck = {}) {
  namespace cli = sbfdem::cli;
  sbfdem::basic_simulation<Traits> sim(s.params, std::move(model), std::move(body));
  const std::string ck_path = (out_dir / "checkpoint.sbfck").string();
  const bool resuming = !ck.options.resume.empty();
  const std::uint64_t scene_hash =
      ck.scene_path.empty() ? 0 : sbfdem::io::fnv1a_64(sbfdem::cli::read_text_file(ck.scene_path, "scene file"));
  cli::run_progress at;
  if (resuming) {
    at = cli::resume_run(sim, ck.options.resume);
    if (at.scene_hash != scene_hash)
      std::cerr << "sbfdem run: note: " << ck.scene_path << " changed since the checkpoint; the state (grains, "
                << "walls, parameters) is the checkpoint's, the duration and output the scene's\n";
  } else {
    prepare(sim, s);
    at = {0, scene_hash, sim.energy(), total_area(sim), sim.params().time_step, {}};
  }
  const double dt = at.initial_time_step;
  // Steps at the initial time step (the cadence); a run given a duration lasts that long even when
  // breakage lowers the time step.
  const std::uint64_t steps = step_count(s, dt);
  const auto done = [&](std::uint64_t i) {
    return s.steps ? i >= steps : sim.time() >= *s.duration - 1e-6 * sim.params().time_step;
  };
  const std::uint64_t every = output_every(s.output, steps, dt);
  std::filesystem::create_directories(out_dir);
  const std::string output_files[3] = {(out_dir / "states.csv").string(), (out_dir / "walls.csv").string(),
                                       (out_dir / "breakage.csv").string()};
  if (resuming)  // cut off what a killed run wrote after its checkpoint, then append
    for (std::size_t k = 0; k < at.output_bytes.size() && k < 3; ++k)
      if (at.output_bytes[k] > 0) cli::cut_output(output_files[k], at.output_bytes[k]);
  const auto mode = resuming ? sbfdem::io::csv_writer::mode::append : sbfdem::io::csv_writer::mode::create;
  std::optional<sbfdem::io::csv_writer> states;
  if (s.output.states)
    states.emplace(output_files[0],
                   std::vector<std::string>{"step", "time", "id", "x", "y", "angle", "vx", "vy", "omega", "fx", "fy",
                                            "torque", "material"},
                   mode);
  sbfdem::io::csv_writer walls(
      output_files[1],
      {"step", "time", "id", "ax", "ay", "bx", "by", "vx", "vy", "fx", "fy", "normal_force", "contacts"}, mode);
  const sbfdem::dem::energy_account<double> e0 = at.e0;
  const double area0 = at.area0;
  std::shared_ptr<sbfdem::io::breakage_log> log;
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>) {
    if (s.breakage->log) {
      log = std::make_shared<sbfdem::io::breakage_log>(output_files[2], mode);
      sim.breakage().observers().push_back([&sim, log](const br::breakage_event& e) { log->write(sim, e); });
    }
  }
  const auto write = [&](std::uint64_t step) {
    sbfdem::check_finite_state(sim, step);  // nothing written from a non-finite state (exit 1)
    if (states) write_states(*states, sim, step);
    write_walls(walls, sim, step);
  };
  // A checkpoint after step i: the outputs flushed and their lengths kept with it.
  cli::checkpoint_schedule schedule(ck.options);
  std::uint64_t checkpointed = 0;
  const auto save = [&](std::uint64_t i) {
    if (states) states->flush();
    walls.flush();
    if (log) log->flush();
    at.step = i;
    at.output_bytes = {states ? std::filesystem::file_size(output_files[0]) : 0,
                       std::filesystem::file_size(output_files[1]),
                       log ? std::filesystem::file_size(output_files[2]) : 0};
    sbfdem::io::save_checkpoint(sim, ck_path, cli::named_section("run", cli::encode_run_progress(at)));
    schedule.written();
    checkpointed = i;
  };
  const std::string resume_command =
      "sbfdem run " + ck.scene_path + " --out " + out_dir.string() + " --resume " + ck_path;
  try {
    if (!resuming) write(0);
    for (std::uint64_t i = at.step + 1;; ++i) {
      sim.step();
      if (done(i)) {
        write(i);
        break;
      }
      if (i % every == 0) write(i);
      if (cli::stop_requested()) {
        save(i);
        std::cout << "stopped by " << cli::stop_signal_name() << " after step " << i << "; checkpoint " << ck_path
                  << "\nresume with: " << resume_command << "\n";
        return std::nullopt;
      }
      if (schedule.due(i)) save(i);
    }
    if (states) states->close();
    walls.close();
    if (log) log->close();
  } catch (const sbfdem::numerical_error& e) {
    throw cli::at_step(sim, e);
  } catch (const sbfdem::io_error& e) {
    if (checkpointed == 0) throw;
    throw sbfdem::io_error(std::string(e.what()) + "; the last checkpoint (step " + std::to_string(checkpointed) +
                           ") is " + ck_path + ": after freeing space resume with: " + resume_command);
  }
  json summary = summary_json(sim, e0, dt);
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>)
    summary["breakage"] = breakage_json(sim.breakage().stats(), area0, total_area(sim), log.get());
  sbfdem::cli::require_finite_numbers(summary, "summary");
  {
    std::ofstream out(out_dir / "summary.json");
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) throw sbfdem::io_error("failed writing '" + (out_dir / "summary.json").string() + "'");
  }
  return summary;
}

inline std::optional<json> run(const scene& s, const std::filesystem::path& out_dir, const run_checkpoints& ck) {
  return with_host(s, [&](auto tag, auto model, auto body) {
    return run_scene<typename decltype(tag)::traits>(s, out_dir, std::move(model), std::move(body), ck);
  });
}

inline const std::string usage =
    std::string("sbfdem run SCENE.json [--out DIR] [--check] [--print-default-config] [--print-fields] ") +
    sbfdem::cli::checkpoint_usage;

inline int command(int argc, char** argv) {
  std::string scene_path, out;
  bool check = false;  // read and check the scene, print "ok", run nothing
  run_checkpoints ck;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: " << usage
                << "\n"
                   "  runs the scene; writes DIR/states.csv, DIR/walls.csv, DIR/summary.json (and\n"
                   "  DIR/breakage.csv when the scene has a breakage block) and prints the summary\n"
                   "  (DIR defaults to SCENE_out; format: README, Scene runner); checkpoints go to\n"
                   "  DIR/checkpoint.sbfck\n"
                << sbfdem::cli::checkpoint_help("FILE", "DIR/checkpoint.sbfck, with the same SCENE.json and --out DIR");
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
    if (sbfdem::cli::parse_checkpoint_option(argc, argv, i, ck.options)) continue;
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
  ck.scene_path = scene_path;
  sbfdem::cli::install_stop_handlers();
  const std::optional<json> summary = run(s, dir, ck);
  if (!summary) return sbfdem::cli::stopped_status();
  std::cout << summary->dump(2) << "\n";
  return 0;
}

}  // namespace sbfdem_cli::run
