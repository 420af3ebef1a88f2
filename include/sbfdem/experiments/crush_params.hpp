#pragma once
// The parameters of the single-grain crushing test (experiments/crushing.hpp), their description
// and the check that refuses a set that cannot make a test.
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/biaxial_params.hpp"

namespace sbfdem::experiments {

struct crush_params {
  std::size_t sides = 12;      // the grain: a regular polygon with this many sides ...
  double diameter = 0.02;      // ... inscribed in a circle of this diameter [m]
  std::vector<vec2> vertices;  // or these vertices (any convex polygon) when not empty [m]
  double density = 2650;       // [kg/m^3]
  experiment_contact contact = biaxial_params::default_biaxial_contact();
  double platen_speed = 0.01;        // of the top platen [m/s]
  double target_displacement = 0.3;  // stop at this platen travel / grain height [-]
  double time_step_fraction = 0.2;   // time step / critical time step [-]
  double size_cut = 0.001;           // comminution limit: fragments below it never split [m]
  std::size_t record_every = 100;    // steps between rows of the force-displacement curve
  std::size_t vtk_frames = 20;       // frames over the run (nothing without a directory)
  bool plots = true;
  std::string directory;  // empty: nothing written
};

// The most sides or vertices of the crushed grain (its S-element has one node per vertex).
inline constexpr std::size_t max_crush_sides = 256;

// The directory is the program's --out, not a parameter of the file.
template <class V>
void describe(V& v, crush_params& p) {
  v.field("sides", p.sides,
          {"", interval::closed(3, double(max_crush_sides)), "the grain: a regular polygon with this many sides ..."});
  v.field("diameter", p.diameter, {"m", interval::open_closed(0, 1e3), "... inscribed in a circle of this diameter"});
  v.field(
      "vertices", p.vertices,
      {"m", interval::any(), "or these vertices [[x, y], ...] (a convex polygon) when not empty", 0, max_crush_sides});
  v.field("density", p.density, {"kg/m^3", interval::open_closed(0, 1e5), "grain density"});
  v.object("contact", p.contact);
  v.field("platen_speed", p.platen_speed, {"m/s", interval::open_closed(0, 1e3), "speed of the top platen"});
  v.field("target_displacement", p.target_displacement,
          {"-", interval::open(0, 0.9), "stop at this platen travel / grain height"});
  v.field("time_step_fraction", p.time_step_fraction,
          {"-", interval::open_closed(0, 0.5), "time step / critical time step"});
  v.field("size_cut", p.size_cut, {"m", interval::positive(), "comminution limit: fragments below it never split"});
  v.field("record_every", p.record_every,
          {"", interval::closed(1, 1e9), "steps between rows of the force-displacement curve"});
  v.field("vtk_frames", p.vtk_frames, {"", interval::closed(0, 10000), "VTK frames over the run"});
  v.field("plots", p.plots, {"", interval::any(), "PNG plots through gnuplot"});
}

// Refuses parameters that cannot make a test, naming the dotted field (`path` prefixes them).
inline void validate(const crush_params& c, const std::string& path = "crush") {
  check_fields(c, path);
  validate_contact(c.contact, path + ".contact");
  if (!c.vertices.empty() && c.vertices.size() < 3)
    throw invalid_parameter(path + ".vertices: needs at least 3 vertices, got " + std::to_string(c.vertices.size()));
  const double size = c.vertices.empty() ? c.diameter : 0.0;
  const double inertia = c.density * size * size * size * size / 10;
  if (c.vertices.empty() && !(inertia > 1e-290))
    throw invalid_parameter(path + ".density: with a grain of " + interval::number(size) +
                            " m the rotational inertia density d^4 / 10 = " + interval::number(inertia) +
                            " underflows (must be > 1e-290)");
}

}  // namespace sbfdem::experiments
