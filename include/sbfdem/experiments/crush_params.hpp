#pragma once
// The parameters of the single-grain crushing test (experiments/crushing.hpp), their description
// and the check that refuses a set that cannot make a test.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/biaxial_params.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::experiments {

struct crush_params {
  std::size_t sides = 12;                         // the grain: a regular polygon with this many sides ...
  double diameter = 0.02;                         // ... inscribed in a circle of this diameter [m]
  std::vector<vec2> vertices;                     // or these vertices (any convex polygon) when not empty [m]
  double density = 2650;                          // [kg/m^3]
  body::body_kind body = body::body_kind::rigid;  // how the grain moves (body/body_settings.hpp)
  body::deformable_settings deformable{};         // read by body "deformable" only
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
  v.field("vertices", p.vertices,
          {"m", interval::magnitude(1e3), "or these vertices [[x, y], ...] (a convex polygon) when not empty", 0,
           max_crush_sides});
  v.field("density", p.density, {"kg/m^3", interval::open_closed(0, 1e5), "grain density"});
  v.choice("body", p.body, body::body_choices(), body::body_help);
  v.object("deformable", p.deformable);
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

// The grain of a crushing test, in world coordinates, resting on y = 0.
inline geometry::polygon crush_grain(const crush_params& c) {
  std::vector<vec2> v = c.vertices;
  if (v.empty()) {
    for (std::size_t k = 0; k < c.sides; ++k) {
      const double t = 2 * sbfdem::pi * (double(k) + 0.5) / double(c.sides);
      v.emplace_back(0.5 * c.diameter * std::cos(t), 0.5 * c.diameter * std::sin(t));
    }
  }
  geometry::polygon p(v, "crush.grain");
  double y0 = p[0].y();
  for (const vec2& q : p) y0 = std::min(y0, q.y());
  std::vector<vec2> moved;
  for (const vec2& q : p) moved.push_back(q - vec2(0, y0));
  return geometry::polygon::from_valid_ccw(std::move(moved));
}

// The host's time step for the grain scaled by q, over q: time_step_fraction x 2 sqrt(m_eff / k)
// (docs/method.md §2.6) with m_eff = min(m, I / r^2) scaling as q^2 and k = max(the law's bound at
// the scaled size, k_t), computed without forming the scaled grain (no underflow for a tiny q).
inline double time_step_over_scale(const crush_params& c, const geometry::polygon& grain, double q) {
  const vec2 centre = geometry::centroid(grain);
  double radius = 0, inradius = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < grain.size(); ++i) {
    const vec2 a = grain[i] - centre, e = grain[(i + 1) % grain.size()] - grain[i];
    radius = std::max(radius, a.norm());
    inradius = std::min(inradius, cross<double>(a, e) / e.norm());
  }
  const double m_eff =
      std::min(geometry::mass(grain, c.density), geometry::rotational_inertia(grain, c.density) / (radius * radius));
  const double k =
      std::max(c.contact.law.stiffness_bound(2 * q * radius, q * inradius), c.contact.friction.stiffness());
  return c.time_step_fraction * 2 * std::sqrt(m_eff / k);
}

// The smallest piece of a test: the grain scaled down to d_eq = size_cut (the comminution limit),
// or the grain itself when it is smaller. Its size [m] and scale q.
struct smallest_piece {
  double size = 0, scale = 1;
};
inline smallest_piece smallest_piece_of(const crush_params& c, const geometry::polygon& grain) {
  const double d = geometry::equivalent_diameter(grain);
  return c.size_cut < d ? smallest_piece{c.size_cut, c.size_cut / d} : smallest_piece{d, 1.0};
}

// The platen travel per time step over the size of the smallest piece: v Δt(q) / (q d_eq).
inline double platen_travel_per_step(const crush_params& c, const geometry::polygon& grain) {
  const smallest_piece s = smallest_piece_of(c, grain);
  return c.platen_speed * time_step_over_scale(c, grain, s.scale) / geometry::equivalent_diameter(grain);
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
  const geometry::polygon grain = crush_grain(c);
  const double mass = geometry::mass(grain, c.density), rotational = geometry::rotational_inertia(grain, c.density);
  if (!(mass > 1e-290 && rotational > 1e-290))
    throw invalid_parameter(path + ".density: with this grain's area " + interval::number(geometry::area(grain)) +
                            " m^2 the mass " + interval::number(mass) + " kg/m or the rotational inertia " +
                            interval::number(rotational) + " kg m^2/m underflows (must be > 1e-290)");
  const double travel = platen_travel_per_step(c, grain);
  if (!(travel <= max_travel_per_step)) {
    const double allowed = c.platen_speed * max_travel_per_step / travel;
    throw invalid_parameter(path + ".platen_speed: " + interval::number(c.platen_speed) + " m/s moves the platen " +
                            interval::number(travel) + " of the smallest piece (d_eq " +
                            interval::number(smallest_piece_of(c, grain).size) + " m) per time step; the bound is " +
                            interval::number(max_travel_per_step) + " (at most " + interval::number(allowed) +
                            " m/s with this grain, contact and time step)");
  }
  double height = 0;
  for (const vec2& v : grain) height = std::max(height, v.y());
  const double steps = c.target_displacement * height / (c.platen_speed * time_step_over_scale(c, grain, 1.0));
  if (!(steps <= max_test_steps))
    throw invalid_parameter(path + ".platen_speed: " + interval::number(c.platen_speed) + " m/s takes " +
                            interval::number(steps) + " time steps to the target displacement; the bound is " +
                            interval::number(max_test_steps));
}

}  // namespace sbfdem::experiments
