#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "sbfdem/io/progress.hpp"
#include "sbfdem/io/vtk.hpp"

namespace io = sbfdem::io;
namespace fs = std::filesystem;
using sbfdem::vec2;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sbfdem_test_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a command and returns what it prints.
std::string run(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  pclose(f);
  return out;
}

// Two wall segments and three grains (a triangle, a square, a pentagon), with the fields a frame has.
io::vtk_polydata sample_frame() {
  io::vtk_polydata d;
  d.points = {{0, 0}, {3, 0}, {0, 2}, {3, 2}};
  d.lines = {{0, 1}, {2, 3}};
  const std::vector<std::vector<vec2>> shapes{{{0.1, 0.1}, {0.6, 0.1}, {0.3, 0.5}},
                                              {{1, 0.1}, {1.5, 0.1}, {1.5, 0.6}, {1, 0.6}},
                                              {{2, 0.2}, {2.4, 0.1}, {2.6, 0.4}, {2.3, 0.7}, {2, 0.5}}};
  for (const auto& s : shapes) {
    d.polys.emplace_back();
    for (const vec2& p : s) {
      d.polys.back().push_back(std::int64_t(d.points.size()));
      d.points.push_back(p);
    }
  }
  d.cell_fields = {{"id", 1, true, {-1, -2, 0, 1, 2}},
                   {"velocity", 3, false, std::vector<double>(15, 0.25)},
                   {"principal_stress", 2, false, std::vector<double>(10, -1e5)},
                   {"broken", 1, true, {0, 0, 0, 1, 0}}};
  return d;
}
}  // namespace

TEST_CASE("CSV: header and rows read back; a row of the wrong length is refused") {
  const fs::path d = scratch("csv");
  {
    io::csv_writer w((d / "t.csv").string(), {"t", "q"});
    w.row({0.0, 1.5});
    w.row({1e-3, 123456.789});
    CHECK_THROWS_AS(w.row({1.0}), sbfdem::invalid_parameter);
  }
  CHECK(slurp(d / "t.csv") == "t,q\n0,1.5\n0.001,123456.789\n");
  CHECK_THROWS_AS(io::csv_writer((d / "no/such/dir.csv").string(), {"a"}), sbfdem::error);
}

TEST_CASE("VTK: a frame and a collection that VTK's own reader (or an XML parser) reads back") {
  const fs::path d = scratch("vtk");
  io::write_vtp((d / "frame_0000.vtp").string(), sample_frame());
  io::pvd_collection pvd;
  pvd.add(0.0, "frame_0000.vtp");
  pvd.add(0.5, "frame_0000.vtp");
  pvd.write((d / "run.pvd").string());
  // vtk's XML reader when python3-vtk is there, else ElementTree checking the same counts.
  const std::string script =
      "import sys\n"
      "f, pvd = sys.argv[1], sys.argv[2]\n"
      "import xml.etree.ElementTree as ET\n"
      "n = len(ET.parse(pvd).getroot().find('Collection').findall('DataSet'))\n"
      "try:\n"
      "  import vtk\n"
      "  r = vtk.vtkXMLPolyDataReader(); r.SetFileName(f); r.Update(); o = r.GetOutput(); cd = o.GetCellData()\n"
      "  c = [cd.GetArray(i).GetNumberOfComponents() for i in range(cd.GetNumberOfArrays())]\n"
      "  t = [cd.GetArray(i).GetNumberOfTuples() for i in range(cd.GetNumberOfArrays())]\n"
      "  print('vtk', o.GetNumberOfCells(), o.GetNumberOfPolys(), o.GetNumberOfLines(), cd.GetNumberOfArrays(), c, "
      "min(t), n)\n"
      "except ImportError:\n"
      "  p = ET.parse(f).getroot().find('PolyData').find('Piece')\n"
      "  a = p.find('CellData').findall('DataArray')\n"
      "  c = [int(x.get('NumberOfComponents')) for x in a]\n"
      "  t = [len(x.text.split()) // int(x.get('NumberOfComponents')) for x in a]\n"
      "  nl, npo = int(p.get('NumberOfLines')), int(p.get('NumberOfPolys'))\n"
      "  print('xml', nl + npo, npo, nl, len(a), c, min(t), n)\n";
  if (!fs::exists("/usr/bin/python3")) {
    // No Python at all: check the counts the header declares and the number of field arrays.
    const std::string vtp = slurp(d / "frame_0000.vtp");
    CHECK(vtp.find("NumberOfLines=\"2\" NumberOfStrips=\"0\" NumberOfPolys=\"3\"") != std::string::npos);
    std::size_t arrays = 0;
    for (std::size_t at = vtp.find("<CellData>"); (at = vtp.find("<DataArray", at + 1)) != std::string::npos;) ++arrays;
    CHECK(arrays == 4);
    return;
  }
  std::ofstream((d / "check.py").string()) << script;
  const std::string out = run("/usr/bin/python3 " + (d / "check.py").string() + " " + (d / "frame_0000.vtp").string() +
                              " " + (d / "run.pvd").string() + " 2>&1");
  MESSAGE("reader: " << out);
  CHECK(out.substr(out.find(' ') + 1) == "5 3 2 4 [1, 3, 2, 1] 5 2\n");
}

TEST_CASE("VTK: a field with the wrong number of values is refused with its name") {
  io::vtk_polydata d = sample_frame();
  d.cell_fields[1].values.pop_back();
  try {
    io::write_vtp((scratch("bad") / "x.vtp").string(), d);
    FAIL("no exception");
  } catch (const sbfdem::invalid_parameter& e) {
    CHECK(std::string(e.what()).find("'velocity'") != std::string::npos);
  }
}

TEST_CASE("gnuplot: the script plots CSV columns to a PNG, or says why not") {
  const fs::path d = scratch("plot");
  io::write_csv((d / "q.csv").string(), {"eps_a", "q"}, {{0, 0}, {0.05, 1e5}, {0.1, 0.8e5}});
  const std::vector<io::plot> plots{{"q.png", "q", "eps_a [-]", "q [Pa]", {{"q.csv", 1, 2, "run"}}, false}};
  const std::string script = io::gnuplot_script(plots);
  CHECK(script.find("plot 'q.csv' using 1:2 with lines lw 2 title 'run'") != std::string::npos);
  const std::string note = io::run_gnuplot(d.string(), "plots.gp", plots);
  CHECK(fs::exists(d / "plots.gp"));
  if (io::gnuplot_available()) {
    CHECK(note.empty());
    const std::string png = slurp(d / "q.png");
    CHECK(png.substr(1, 3) == "PNG");  // the PNG signature
  } else {
    CHECK(note.find("gnuplot not found") != std::string::npos);
  }
}

TEST_CASE("progress line: bar, percentage, elapsed and estimated time left") {
  CHECK(io::format_duration(83) == "1:23");
  CHECK(io::format_duration(3725) == "1:02:05");
  CHECK(io::format_progress(0.5, 10, "q = 1", 10) == "[#####.....]  50.0 %  elapsed 0:10  left 0:10  q = 1");
  CHECK(io::format_progress(0.0, 3, "", 4) == "[....]   0.0 %  elapsed 0:03  left ?");
}

TEST_CASE("a write error (a full disk: /dev/full) throws io_error naming the file; nothing is lost silently") {
  if (!fs::exists("/dev/full")) return;
  const auto fails_naming = [](auto write, const std::string& file) {
    try {
      write();
    } catch (const sbfdem::io_error& e) {
      CHECK(std::string(e.what()).find("'" + file + "'") != std::string::npos);
      return true;
    }
    return false;
  };
  // Rows are buffered: the error shows at a row once the buffer is full, or at close() at the latest.
  CHECK(fails_naming(
      [] {
        io::csv_writer w("/dev/full", {"a", "b"});
        w.row({1, 2});
        w.close();
      },
      "/dev/full"));
  CHECK(fails_naming(
      [] {
        io::csv_writer w("/dev/full", {"a"});
        for (int i = 0; i < 100000; ++i) w.row({double(i)});
      },
      "/dev/full"));
  CHECK(fails_naming([] { io::write_csv("/dev/full", {"a"}, {{1.0}}); }, "/dev/full"));
  io::vtk_polydata d;
  d.points = {vec2(0, 0), vec2(1, 0), vec2(0, 1)};
  d.polys = {{0, 1, 2}};
  CHECK(fails_naming([&] { io::write_vtp("/dev/full", d); }, "/dev/full"));
  io::pvd_collection pvd;
  pvd.add(0.0, "frames/frame_0000.vtp");
  CHECK(fails_naming([&] { pvd.write("/dev/full"); }, "/dev/full"));
  // A file that cannot be opened names itself too.
  const fs::path dir = scratch("dev_full");
  CHECK(fails_naming([&] { io::csv_writer w((dir / "no" / "such.csv").string(), {"a"}); },
                     (dir / "no" / "such.csv").string()));
  // Appending (a resumed run) writes no second header.
  {
    io::csv_writer w((dir / "s.csv").string(), {"a", "b"});
    w.row({1, 2});
    w.close();
  }
  {
    io::csv_writer w((dir / "s.csv").string(), {"a", "b"}, io::csv_writer::mode::append);
    w.row({3, 4});
    w.close();
  }
  CHECK(slurp(dir / "s.csv") == "a,b\n1,2\n3,4\n");
  fs::remove_all(dir);
}
