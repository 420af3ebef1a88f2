#pragma once
// Where a biaxial test is, beside its simulation's state: the stage, the consolidation's steps,
// the shearing's cadences and counters, the rows and PSD snapshots so far, the cell's servo memory
// and lineage, the frames written and the length of series.csv, the warnings and times. A
// checkpoint holds it as a section of its own (io/checkpoint.hpp), its bytes written and read by
// one field list (io/checkpoint_fields.hpp); biaxial_test saves and restores it, so that a resumed
// test continues bit for bit and its files continue without a gap or a duplicate row.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/rectangular_cell.hpp"
#include "sbfdem/io/binary_codec.hpp"
#include "sbfdem/io/checkpoint_fields.hpp"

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

// The fields of a biaxial_progress, in file order, to write (const) or read
// (io/checkpoint_fields.hpp).
template <class C, class Progress>
void biaxial_progress_fields(C& c, Progress& p) {
  c.choice(p.stage, 3, "stage");
  c(p.consolidation.steps), c(p.consolidation.settled), c(p.consolidation.done);
  c(p.shearing_started), c(p.shear_start_time), c(p.next_row), c(p.next_frame), c(p.next_psd), c(p.shearing_steps);
  c(p.rows);
  c.list(p.psd, 24,
         [](auto& cc, auto& snapshot) { cc(snapshot.first), cc(snapshot.second.sizes), cc(snapshot.second.passing); });
  c(p.consolidated_porosity), c(p.seconds_consolidation), c(p.seconds_shearing);
  c(p.cell.integral), c(p.cell.reference_width), c(p.cell.reference_height);
  c(p.cell.lin.parent), c(p.cell.lin.events);
  c.list(p.frames, 16, [](auto& cc, auto& frame) { cc(frame.first), cc(frame.second); });
  c(p.output_seconds), c(p.series_bytes), c(p.warnings);
}

inline std::vector<unsigned char> encode(const biaxial_progress& p) {
  return io::encode_section(p, [](auto& c, auto& v) { biaxial_progress_fields(c, v); });
}

// Throws checkpoint_error naming `source` for bytes of another layout.
inline biaxial_progress decode_biaxial_progress(const std::vector<unsigned char>& b, const std::string& source) {
  return io::decode_section<biaxial_progress>(b, "checkpoint '" + source + "' section biaxial",
                                              [](auto& c, auto& v) { biaxial_progress_fields(c, v); });
}

}  // namespace sbfdem::experiments
