#pragma once
// The breakage log: one CSV row per breakage event (who split into whom, when, under which stress,
// by how much the criterion was exceeded, along which line). Register write() as an observer of
// a stress_breakage model:
//
//   auto log = std::make_shared<sbfdem::io::breakage_log>("breakage.csv");
//   sim.breakage().observers().push_back([&sim, log](const auto& e) { log->write(sim, e); });
#include <string>
#include <vector>

#include "sbfdem/breakage/model.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/io/csv.hpp"

namespace sbfdem::io {

inline std::vector<std::string> breakage_log_columns() {
  return {"step",        "time",         "parent",       "child_a",  "child_b",  "parent_x", "parent_y", "parent_size",
          "parent_area", "child_a_area", "child_b_area", "sigma_xx", "sigma_yy", "sigma_xy", "sigma1",   "sigma2",
          "criterion",   "mode",         "point_x",      "point_y",  "cut_dx",   "cut_dy"};
}

// `mode` is 1 for a tensile and 2 for a shear failure (breakage::failure_mode); sizes are
// equivalent diameters [m], areas [m^2], stresses tension-positive at the scaling centre [Pa];
// the cut passes through (point_x, point_y) along (cut_dx, cut_dy).
class breakage_log {
 public:
  // A new log, or (mode append) rows added to the log of a resumed run.
  explicit breakage_log(const std::string& path, csv_writer::mode m = csv_writer::mode::create)
      : csv_(path, breakage_log_columns(), m) {}

  // One row for event `e` of `sim` (which must still hold the children, i.e. called from the
  // model's observer).
  template <class Sim>
  void write(const Sim& sim, const breakage::breakage_event& e) {
    const auto& parent = e.parent_state.body_shape;
    const breakage::principal_stress<double> p = breakage::principal(e.stress);
    csv_.row({double(sim.stats().steps),
              e.time,
              double(e.parent),
              double(e.children[0]),
              double(e.children[1]),
              e.parent_state.position.x(),
              e.parent_state.position.y(),
              geometry::equivalent_diameter(parent),
              geometry::area(parent),
              geometry::area(sim.grain(e.children[0]).body_shape),
              geometry::area(sim.grain(e.children[1]).body_shape),
              e.stress[0],
              e.stress[1],
              e.stress[2],
              p.sigma1,
              p.sigma2,
              e.verdict.value,
              double(int(e.verdict.mode)),
              e.cut.point.x(),
              e.cut.point.y(),
              e.cut.direction.x(),
              e.cut.direction.y()});
    ++rows_;
  }

  std::size_t rows() const noexcept { return rows_; }
  const std::string& path() const noexcept { return csv_.path(); }
  void flush() { csv_.flush(); }
  // Flushes and closes the log (throws io_error when the last rows cannot be written).
  void close() { csv_.close(); }

 private:
  csv_writer csv_;
  std::size_t rows_ = 0;
};

}  // namespace sbfdem::io
