#pragma once
// Where a biaxial test is, beside its simulation's state: the stage, the consolidation's steps,
// the shearing's cadences and counters, the rows and PSD snapshots so far, the cell's servo memory
// and lineage, the frames written and the length of series.csv, the warnings and times. A
// checkpoint holds it as a section of its own (io/checkpoint.hpp); biaxial_test saves and restores
// it, so that a resumed test continues bit for bit and its files continue without a gap or a
// duplicate row.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/rectangular_cell.hpp"
#include "sbfdem/io/binary_codec.hpp"

namespace sbfdem::experiments {

enum class biaxial_stage : std::uint8_t { consolidation, shearing, finished };

struct biaxial_progress {
  biaxial_stage stage = biaxial_stage::consolidation;
  settle_result consolidation{};        // the settle so far (steps done, at the last check, settled)
  bool shearing_started = false;        // the platens were set going and series.csv opened
  double shear_start_time = 0;          // simulation time at the start of the shearing [s]
  double next_row = 0, next_frame = 0;  // the cadences' next marks of eps_a
  std::size_t next_psd = 0;
  std::size_t shearing_steps = 0;
  std::vector<std::vector<double>> rows;        // biaxial_record::row() of each row so far
  std::vector<std::pair<double, grading>> psd;  // (eps_a, grading) snapshots so far
  double consolidated_porosity = 0;
  double seconds_consolidation = 0, seconds_shearing = 0;  // wall clock so far
  cell_state cell{};
  std::vector<std::pair<double, std::string>> frames;  // (time, file) of the frames so far
  double output_seconds = 0;
  std::uint64_t series_bytes = 0;
  std::vector<std::string> warnings;
};

inline std::vector<unsigned char> encode(const biaxial_progress& p) {
  io::byte_writer w;
  const auto reals = [&](const std::vector<double>& v) { w.list(v, [&](double x) { w.real(x); }); };
  w.u8(static_cast<std::uint8_t>(p.stage));
  w.u64(p.consolidation.steps);
  w.boolean(p.consolidation.settled);
  w.u64(p.consolidation.done);
  w.boolean(p.shearing_started);
  w.real(p.shear_start_time);
  w.real(p.next_row);
  w.real(p.next_frame);
  w.u64(p.next_psd);
  w.u64(p.shearing_steps);
  w.list(p.rows, reals);
  w.list(p.psd, [&](const std::pair<double, grading>& s) {
    w.real(s.first);
    reals(s.second.sizes);
    reals(s.second.passing);
  });
  w.real(p.consolidated_porosity);
  w.real(p.seconds_consolidation);
  w.real(p.seconds_shearing);
  for (double x : p.cell.integral) w.real(x);
  w.real(p.cell.reference_width);
  w.real(p.cell.reference_height);
  w.list(p.cell.lin.parent, [&](std::int64_t x) { w.i64(x); });
  w.u64(p.cell.lin.events);
  w.list(p.frames, [&](const std::pair<double, std::string>& f) {
    w.real(f.first);
    w.text(f.second);
  });
  w.real(p.output_seconds);
  w.u64(p.series_bytes);
  w.list(p.warnings, [&](const std::string& s) { w.text(s); });
  return w.take();
}

// Throws checkpoint_error naming `source` for bytes of another layout.
inline biaxial_progress decode_biaxial_progress(const std::vector<unsigned char>& b, const std::string& source) {
  io::byte_reader r(b, "checkpoint '" + source + "' section biaxial");
  const auto reals = [&] { return r.list<double>(8, [&] { return r.real<double>(); }); };
  biaxial_progress p;
  const std::uint8_t stage = r.u8();
  if (stage > 2) r.fail("stage " + std::to_string(stage));
  p.stage = static_cast<biaxial_stage>(stage);
  p.consolidation.steps = static_cast<std::size_t>(r.u64());
  p.consolidation.settled = r.boolean();
  p.consolidation.done = static_cast<std::size_t>(r.u64());
  p.shearing_started = r.boolean();
  p.shear_start_time = r.real<double>();
  p.next_row = r.real<double>();
  p.next_frame = r.real<double>();
  p.next_psd = static_cast<std::size_t>(r.u64());
  p.shearing_steps = static_cast<std::size_t>(r.u64());
  p.rows = r.list<std::vector<double>>(8, reals);
  p.psd = r.list<std::pair<double, grading>>(24, [&] {
    std::pair<double, grading> s;
    s.first = r.real<double>();
    s.second.sizes = reals();
    s.second.passing = reals();
    return s;
  });
  p.consolidated_porosity = r.real<double>();
  p.seconds_consolidation = r.real<double>();
  p.seconds_shearing = r.real<double>();
  for (double& x : p.cell.integral) x = r.real<double>();
  p.cell.reference_width = r.real<double>();
  p.cell.reference_height = r.real<double>();
  p.cell.lin.parent = r.list<std::int64_t>(8, [&] { return r.i64(); });
  p.cell.lin.events = static_cast<std::size_t>(r.u64());
  p.frames = r.list<std::pair<double, std::string>>(16, [&] {
    const double t = r.real<double>();
    return std::pair<double, std::string>(t, r.text());
  });
  p.output_seconds = r.real<double>();
  p.series_bytes = r.u64();
  p.warnings = r.list<std::string>(8, [&] { return r.text(); });
  r.expect_end();
  return p;
}

}  // namespace sbfdem::experiments
