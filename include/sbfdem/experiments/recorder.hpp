#pragma once
// What an experiment writes, in one place: a CSV time series, VTK frames (frames/frame_NNNN.vtp)
// with the ParaView collection that opens them, whole CSV tables, and gnuplot PNGs drawn once at
// the end. With an empty directory nothing is written (the run keeps its results in memory). A
// cadence says when a row or a frame is due.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/frames.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "sbfdem/io/vtk.hpp"

namespace sbfdem::experiments {

// Due at 0, step, 2 step, ... of a growing measure (strain, displacement, step count), and on the
// last call of a run: due(x, last) is true once x has reached the next mark, which then moves on
// by one step.
class cadence {
 public:
  explicit cadence(double step) : step_(step) {}
  bool due(double x, bool last = false) {
    if (!(x >= next_ || last)) return false;
    next_ += step_;
    return true;
  }
  // The next mark, and a cadence continued from a saved one (a resumed run).
  double next() const noexcept { return next_; }
  void resume_at(double next) noexcept { next_ = next; }

 private:
  double step_, next_ = 0;
};

class recorder {
 public:
  using clock = std::chrono::steady_clock;

  // Writes into `directory` (created when the first file is opened, frames/ with the first
  // frame); empty: nothing.
  explicit recorder(std::string directory) : dir_(std::move(directory)) {}

  bool writes() const noexcept { return !dir_.empty(); }
  const std::string& directory() const noexcept { return dir_; }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  // The time series: `file` with these columns; row() appends one (nothing without a directory).
  void open_series(const std::string& file, std::vector<std::string> columns) {
    if (!writes()) return;
    create_directories();
    series_ = std::make_unique<io::csv_writer>(path(file), std::move(columns));
  }
  // The series of a resumed run: `file` cut back to the `bytes` it had at the checkpoint (rows
  // written after it are dropped), then appended to. io_error when it is missing or shorter.
  void reopen_series(const std::string& file, std::vector<std::string> columns, std::uint64_t bytes) {
    if (!writes()) return;
    create_directories();
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path(file), ec);
    if (ec || size < bytes)
      throw io_error("cannot resume '" + path(file) + "': " + (ec ? "missing" : "shorter than at the checkpoint"));
    std::filesystem::resize_file(path(file), bytes);
    series_ = std::make_unique<io::csv_writer>(path(file), std::move(columns), io::csv_writer::mode::append);
  }
  // The series flushed, and its length in bytes (0 without a series), for a checkpoint.
  std::uint64_t flush_series() {
    if (!series_) return 0;
    series_->flush();
    return std::filesystem::file_size(series_->path());
  }
  void row(const std::vector<double>& values) {
    if (series_) timed([&] { series_->row(values); });
  }

  // One VTK frame at time t [s] of the run: every grain (stress and criterion from the breakage
  // model, frames.hpp) and the walls as `wall_segments`.
  template <class Simulation>
  void frame(Simulation& sim, const lineage& lin, const std::vector<std::pair<vec2, vec2>>& wall_segments, double t) {
    if (!writes()) return;
    timed([&] {
      create_directories();
      if (pvd_.size() == 0) std::filesystem::create_directories(dir_ + "/frames");
      char name[32];
      std::snprintf(name, sizeof name, "frames/frame_%04zu.vtp", pvd_.size());
      io::write_vtp(path(name),
                    make_frame(sim, lin, wall_segments, [&sim](dem::grain_id id) { return stress_report(sim, id); }));
      pvd_.add(t, name);
    });
  }
  std::size_t frames() const noexcept { return pvd_.size(); }
  // The frames written so far (time, file) and the output seconds, for a checkpoint; a resumed run
  // restores them, and numbers its frames on.
  const std::vector<std::pair<double, std::string>>& frame_list() const noexcept { return pvd_.frames(); }
  void restore_frames(std::vector<std::pair<double, std::string>> frames, double seconds) {
    pvd_ = io::pvd_collection(std::move(frames));
    seconds_ = seconds;
  }

  // A whole table at once.
  void table(const std::string& file, const std::vector<std::string>& columns,
             const std::vector<std::vector<double>>& rows) {
    if (!writes()) return;
    timed([&] {
      create_directories();
      io::write_csv(path(file), columns, rows);
      files_.push_back(path(file));
    });
  }

  // A figure to draw in finish().
  void plot(io::plot p) { plots_.push_back(std::move(p)); }

  // Closes the series, writes `pvd_name` for the frames (none when it is empty) and draws the
  // plots with one gnuplot run of `script`. Returns a note when no PNG could be made (gnuplot
  // absent or failing), else an empty string.
  std::string finish(const std::string& pvd_name, const std::string& script = "plots.gp") {
    if (!writes()) return {};
    std::string note;
    timed([&] {
      create_directories();
      if (series_) {
        series_->close();
        files_.insert(files_.begin(), series_->path());
      }
      if (!pvd_name.empty()) {
        pvd_.write(path(pvd_name));
        files_.push_back(path(pvd_name) + " (" + std::to_string(pvd_.size()) + " frames in frames/)");
      }
      if (plots_.empty()) return;
      note = io::run_gnuplot(dir_, script, plots_);
      if (note.empty()) {
        for (const io::plot& p : plots_) files_.push_back(path(p.png));
      }
    });
    return note;
  }

  // Every file written, in order (the series first).
  const std::vector<std::string>& files() const noexcept { return files_; }
  // Wall-clock seconds spent writing (and in work handed to timed()).
  double seconds() const noexcept { return seconds_; }
  // Runs f and counts its time as output (once when nested).
  template <class F>
  void timed(F f) {
    if (timing_) return f();
    struct stopwatch {  // adds the time and ends the timing even when f throws
      recorder& r;
      clock::time_point t0 = clock::now();
      ~stopwatch() {
        r.seconds_ += std::chrono::duration<double>(clock::now() - t0).count();
        r.timing_ = false;
      }
    } watch{*this};
    timing_ = true;
    f();
  }

 private:
  void create_directories() {
    if (created_) return;
    std::filesystem::create_directories(dir_);
    created_ = true;
  }

  std::string dir_;
  std::unique_ptr<io::csv_writer> series_;
  io::pvd_collection pvd_;
  std::vector<io::plot> plots_;
  std::vector<std::string> files_;
  double seconds_ = 0;
  bool created_ = false, timing_ = false;
};

}  // namespace sbfdem::experiments
