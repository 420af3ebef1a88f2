// Checkpoints of `sbfdem run`: beside the simulation (io/checkpoint.hpp) a section "run" keeps
// where the loop is, the start values the summary compares with (energy, grain area, Δt) and the
// length of every output file at the checkpoint, so that a resumed run first cuts off whatever a
// killed run wrote after it and then appends: no row is lost and none is written twice.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "checkpoint_options.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/io/binary_codec.hpp"
#include "sbfdem/io/checkpoint.hpp"

namespace sbfdem::cli {

struct run_progress {
  std::uint64_t step = 0;        // steps done when the checkpoint was written
  std::uint64_t scene_hash = 0;  // FNV-1a of the scene file
  dem::energy_account<double> e0{};
  double area0 = 0, initial_time_step = 0;
  std::vector<std::uint64_t> output_bytes;  // states.csv, walls.csv, breakage.csv (0: not written)
};

inline std::vector<unsigned char> encode_run_progress(const run_progress& p) {
  io::byte_writer w;
  w.u64(p.step);
  w.u64(p.scene_hash);
  for (double x :
       {p.e0.kinetic_translational, p.e0.kinetic_rotational, p.e0.elastic_normal, p.e0.elastic_tangential,
        p.e0.work_gravity, p.e0.work_walls, p.e0.work_external, p.e0.dissipated_friction, p.e0.dissipated_damping})
    w.real(x);
  w.real(p.area0);
  w.real(p.initial_time_step);
  w.list(p.output_bytes, [&](std::uint64_t n) { w.u64(n); });
  return w.take();
}

inline run_progress decode_run_progress(const std::vector<unsigned char>& b, const std::string& source) {
  io::byte_reader r(b, "checkpoint '" + source + "' section run");
  run_progress p;
  p.step = r.u64();
  p.scene_hash = r.u64();
  for (double* x :
       {&p.e0.kinetic_translational, &p.e0.kinetic_rotational, &p.e0.elastic_normal, &p.e0.elastic_tangential,
        &p.e0.work_gravity, &p.e0.work_walls, &p.e0.work_external, &p.e0.dissipated_friction, &p.e0.dissipated_damping})
    *x = r.real<double>();
  p.area0 = r.real<double>();
  p.initial_time_step = r.real<double>();
  p.output_bytes = r.list<std::uint64_t>(8, [&] { return r.u64(); });
  r.expect_end();
  return p;
}

// Loads `path` into `sim` and returns the run's progress; checkpoint_error when the file has no
// run section (a checkpoint of another program).
template <class Sim>
run_progress resume_run(Sim& sim, const std::string& path) {
  const io::checkpoint_sections extra = io::load_checkpoint(sim, path);
  const std::vector<unsigned char>* b = extra.find("run");
  if (!b) throw checkpoint_error("checkpoint '" + path + "': no section 'run' (not written by sbfdem run)");
  return decode_run_progress(*b, path);
}

// Cuts `file` back to `bytes` (what it held at the checkpoint); config_error naming it when it
// is missing or shorter (not the outputs of this run).
inline void cut_output(const std::string& file, std::uint64_t bytes) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec || size < bytes)
    throw config_error("--resume: output '" + file + "' is " + (ec ? "missing" : "shorter than at the checkpoint") +
                       " (resume into the --out directory of the stopped run)");
  std::filesystem::resize_file(file, bytes);
}

}  // namespace sbfdem::cli
