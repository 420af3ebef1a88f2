#pragma once
// VTK XML PolyData (.vtp, ASCII) frames and a ParaView collection (.pvd) that opens a whole run.
// Cells are written in VTK's order, lines (walls) before polygons (grains); every cell field holds
// one tuple per cell in that order.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::io {

// One array of cell data: `components` numbers per cell (3 for a vector field).
struct vtk_cell_field {
  std::string name;
  int components = 1;
  bool integer = false;  // written as Int64 (ids, flags) instead of Float64
  std::vector<double> values;
};

// Points in the plane (written with z = 0), line cells and polygon cells as point indices.
struct vtk_polydata {
  std::vector<vec2> points;
  std::vector<std::vector<std::int64_t>> lines;
  std::vector<std::vector<std::int64_t>> polys;
  std::vector<vtk_cell_field> cell_fields;

  std::size_t cell_count() const noexcept { return lines.size() + polys.size(); }
};

namespace detail {
inline void write_connectivity(std::ofstream& out, const char* tag,
                               const std::vector<std::vector<std::int64_t>>& cells) {
  out << "      <" << tag << ">\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : cells) {
    for (std::int64_t i : c) out << ' ' << i;
    out << '\n';
  }
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::int64_t off = 0;
  for (const auto& c : cells) out << ' ' << (off += std::int64_t(c.size()));
  out << "\n        </DataArray>\n      </" << tag << ">\n";
}

inline void check_fields(const vtk_polydata& d, const std::string& path) {
  for (const vtk_cell_field& f : d.cell_fields) {
    if (f.components < 1 || f.values.size() != d.cell_count() * std::size_t(f.components)) {
      throw invalid_parameter("vtk field '" + f.name + "' for '" + path + "' has " + std::to_string(f.values.size()) +
                              " values for " + std::to_string(d.cell_count()) + " cells");
    }
  }
}
}  // namespace detail

// Writes one frame as VTK XML PolyData.
inline void write_vtp(const std::string& path, const vtk_polydata& d) {
  detail::check_fields(d, path);
  std::ofstream out(path);
  if (!out) throw io_error("cannot open '" + path + "' for writing");
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\""
      << d.points.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << d.lines.size()
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << d.polys.size() << "\">\n";
  out << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const vec2& p : d.points) out << ' ' << p.x() << ' ' << p.y() << " 0\n";
  out << "        </DataArray>\n      </Points>\n";
  detail::write_connectivity(out, "Lines", d.lines);
  detail::write_connectivity(out, "Polys", d.polys);
  out << "      <CellData>\n";
  for (const vtk_cell_field& f : d.cell_fields) {
    out << "        <DataArray type=\"" << (f.integer ? "Int64" : "Float64") << "\" Name=\"" << f.name
        << "\" NumberOfComponents=\"" << f.components << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < f.values.size(); ++i) {
      if (f.integer)
        out << ' ' << std::int64_t(f.values[i]);
      else
        out << ' ' << f.values[i];
      if ((i + 1) % std::size_t(f.components) == 0) out << '\n';
    }
    out << "        </DataArray>\n";
  }
  out << "      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  out.close();
  if (!out) throw io_error("failed writing '" + path + "' (disk full or file system error)");
}

// A ParaView collection: the frames of a run with their times.
class pvd_collection {
 public:
  pvd_collection() = default;
  // A collection continued from its frames so far (a resumed run).
  explicit pvd_collection(std::vector<std::pair<double, std::string>> frames) : frames_(std::move(frames)) {}
  const std::vector<std::pair<double, std::string>>& frames() const noexcept { return frames_; }
  // Records a frame file (a path relative to the .pvd's directory) at time t [s].
  void add(double t, std::string file) { frames_.emplace_back(t, std::move(file)); }
  std::size_t size() const noexcept { return frames_.size(); }

  void write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw io_error("cannot open '" + path + "' for writing");
    out.precision(12);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
    for (const auto& [t, f] : frames_) {
      out << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
    out.close();
    if (!out) throw io_error("failed writing '" + path + "' (disk full or file system error)");
  }

 private:
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace sbfdem::io
