#pragma once
// The parameters of the biaxial test (experiments/biaxial.hpp): the specimen, the contact model,
// the loading, the consolidation criteria and the output, with the check that refuses a set that
// cannot make a test.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/body/body_settings.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact_model.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"
#include "sbfdem/simulation/time_step.hpp"

namespace sbfdem::experiments {

// When the isotropic consolidation counts as done.
struct consolidation_params {
  double stress_tolerance = 0.01;   // |sigma_wall - sigma3| / sigma3 on every wall [-]
  double kinetic_tolerance = 1e-4;  // kinetic energy / elastic contact energy [-]
  double max_wall_speed = 1.0;      // servo speed limit [m/s] (in shearing at least 5x the platen speed)
  std::size_t max_steps = 200000;   // give up (with a warning) after this many steps
  std::size_t check_every = 50;     // steps between checks of the criteria
};

template <class V>
void describe(V& v, consolidation_params& p) {
  v.field("stress_tolerance", p.stress_tolerance,
          {"-", interval::positive(), "done when |sigma_wall - sigma3| / sigma3 is below this on every wall"});
  v.field("kinetic_tolerance", p.kinetic_tolerance,
          {"-", interval::positive(), "and kinetic / elastic contact energy below this"});
  v.field("max_wall_speed", p.max_wall_speed,
          {"m/s", interval::open_closed(0, 1e3), "servo speed limit (in shearing at least 5x the platen speed)"});
  v.field("max_steps", p.max_steps, {"", interval::closed(1, 1e9), "give up (with a warning) after this many steps"});
  v.field("check_every", p.check_every, {"", interval::closed(1, 1e6), "steps between checks of the criteria"});
}

// What to write (nothing when directory is empty) and how often.
struct output_params {
  std::string directory;
  double record_strain = 0.001;                             // a time-series row every d(eps_a) [-]
  std::vector<double> psd_strains{0.0, 0.025, 0.05, 0.10};  // PSD snapshots at these eps_a [-]
  std::size_t vtk_frames = 20;                              // frames over the shearing (plus eps_a = 0)
  bool plots = true;                                        // PNG plots through gnuplot
  std::size_t sieves = 25;                                  // log-spaced sieves from size_cut to d_max
};

// The directory is the program's --out, not a parameter of the file.
template <class V>
void describe(V& v, output_params& p) {
  v.field("record_strain", p.record_strain,
          {"-", interval::open_closed(0, 1), "a time-series row every this increment of eps_a"});
  v.field("psd_strains", p.psd_strains,
          {"-", interval::closed(0, 1), "particle size distributions at these eps_a", 0, 100});
  v.field("vtk_frames", p.vtk_frames,
          {"", interval::closed(0, 10000), "VTK frames over the shearing (plus eps_a = 0)"});
  v.field("plots", p.plots, {"", interval::any(), "PNG plots through gnuplot"});
  v.field("sieves", p.sieves, {"", interval::closed(2, 1000), "log-spaced sieves from size_cut to d_max"});
}

// The contact model of the experiments: area penalty, Coulomb spring, Cundall's local damping.
using experiment_contact = dem::contact_model<dem::overlap_area_penalty, dem::coulomb_spring, dem::local_damping>;

struct biaxial_params {
  specimen_params specimen = default_specimen();
  double density = 2650;                          // grain density [kg/m^3]
  body::body_kind body = body::body_kind::rigid;  // how the grains move (body/body_settings.hpp)
  body::deformable_settings deformable{};         // read by body "deformable" only
  experiment_contact contact = default_biaxial_contact();
  double confining_stress = 500e3;    // sigma3 [Pa]
  double strain_rate = 0.5;           // axial strain rate of the shearing [1/s]
  double target_axial_strain = 0.10;  // stop the shearing here [-]
  double time_step_fraction = 0.2;    // time step / critical time step, at most 0.5 [-]
  double servo_relaxation = 0.5;      // servo gain as a fraction of the one-step correction [-]
  double wall_friction = 0.0;         // Coulomb friction of all four walls (0: lubricated) [-]
  consolidation_params consolidation{};
  output_params output{};
  double size_cut = 0.002;         // Hardin d_cut and Einav d_m: the comminution limit [m]
  double fractal_dimension = 1.5;  // D of Einav's ultimate grading in the plane [-]
  double inertial_limit = 1e-3;    // warn when the inertial number exceeds this [-]

  // The default test (the `sbfdem biaxial` default): ~500 grains of 10-40 mm in 0.25 x 0.5 m,
  // generated loose (porosity 0.3: spread and turned, see voronoi_specimen.hpp) and consolidated
  // with fast servo walls (consolidation.max_wall_speed 1 m/s).
  static specimen_params default_specimen() {
    specimen_params s;
    s.width = 0.25;
    s.height = 0.5;
    s.initial_porosity = 0.3;
    return s;
  }

  // Contact stiffness for a grain modulus of ~1 GPa at 10-40 mm, friction 0.5, local damping 0.7.
  static experiment_contact default_biaxial_contact() {
    experiment_contact c;
    c.law.area_stiffness = 2.5e12;
    c.friction.tangential_stiffness = 5e8;
    c.friction.friction_coefficient = 0.5;
    c.damping.coefficient = 0.7;
    return c;
  }
};

// The largest stiffness, stress and speed the experiments accept: beyond them the first step's
// forces overflow or the time step underflows.
inline constexpr double max_stiffness = 1e20;  // [N/m^4], [N/m^2]
inline constexpr double max_stress = 1e12;     // [Pa]

template <class V>
void describe(V& v, biaxial_params& p) {
  v.object("specimen", p.specimen);
  v.field("density", p.density, {"kg/m^3", interval::open_closed(0, 1e5), "grain density"});
  v.choice("body", p.body, body::body_choices(), body::body_help);
  v.object("deformable", p.deformable);
  v.object("contact", p.contact);
  v.field("confining_stress", p.confining_stress, {"Pa", interval::open_closed(0, max_stress), "sigma3"});
  v.field("strain_rate", p.strain_rate, {"1/s", interval::open_closed(0, 1e3), "axial strain rate of the shearing"});
  v.field("target_axial_strain", p.target_axial_strain,
          {"-", interval::open(0, 0.5), "stop the shearing at this axial strain"});
  v.field("time_step_fraction", p.time_step_fraction,
          {"-", interval::open_closed(0, 0.5), "time step / critical time step"});
  v.field("servo_relaxation", p.servo_relaxation,
          {"-", interval::open_closed(0, 1), "servo gain as a fraction of the one-step correction"});
  v.field("wall_friction", p.wall_friction,
          {"-", interval::closed(0, 10), "Coulomb friction of all four walls (0: lubricated)"});
  v.object("consolidation", p.consolidation);
  v.object("output", p.output);
  v.field("size_cut", p.size_cut,
          {"m", interval::positive(),
           "comminution limit (Hardin d_cut, Einav d_m), below the smallest size of the grading"});
  v.field("fractal_dimension", p.fractal_dimension,
          {"-", interval::open(1, 2), "D of Einav's ultimate grading in the plane"});
  v.field("inertial_limit", p.inertial_limit,
          {"-", interval::positive(), "warn when the inertial number exceeds this"});
}

// Refuses a contact model the experiments cannot run (`path` names it): the described ranges, and
// stiffnesses within max_stiffness.
inline void validate_contact(const experiment_contact& c, const std::string& path) {
  check_fields(c, path);
  if (!(c.law.area_stiffness <= max_stiffness))
    throw invalid_parameter(path + ".law.area_stiffness: must be <= " + interval::number(max_stiffness) +
                            " [N/m^4] (the first step's forces would overflow), got " +
                            interval::number(c.law.area_stiffness));
  if (!(c.friction.tangential_stiffness <= max_stiffness))
    throw invalid_parameter(path + ".friction.tangential_stiffness: must be <= " + interval::number(max_stiffness) +
                            " [N/m^2] (the first step's forces would overflow), got " +
                            interval::number(c.friction.tangential_stiffness));
}

// The side walls' servo speed limit in the shearing, over eps_rate H0 (the platens' relative speed).
// After the peak a small specimen dilates with side walls several times faster than the platens, and
// a proportional servo leaves a standing error that grows with the wall speed. Largest sigma3 error
// over the recorded rows, 0.16 m specimen of the tests at 0.5 /s: P control with the limit 2.5
// eps_rate H0 (before 2026-12-19) 13.5 %; limit 25 eps_rate H0: 2.2 %.
inline constexpr double side_speed_factor = 25;

// The most steps a test may take (as `sbfdem run`): beyond it a run does not end in any useful time.
inline constexpr double max_test_steps = 1e9;

// The host's time step for a disc of diameter d over d: time_step_fraction x 2 sqrt(m_eff / k) / d
// (docs/method.md §2.6) with m_eff = I / r^2 = m / 2 = density pi d^2 / 8 and k = max(the law's bound
// at d, k_t), without forming m_eff (no underflow for a tiny d). A grain of another shape of the
// same area has a smaller m_eff and a larger bound, so a smaller step: this is an upper bound.
inline double disc_time_step_over_size(const biaxial_params& b, double d) {
  const double k = std::max(b.contact.law.stiffness_bound(d, d / 2), b.contact.friction.stiffness());
  return b.time_step_fraction * 2 * std::sqrt(b.density * sbfdem::pi / 8 / k);
}

// Refuses parameters that cannot make a test, naming the dotted field (`path` prefixes them):
// every described range, then the rules between fields.
inline void validate(const biaxial_params& b, const std::string& path = "biaxial") {
  check_fields(b, path);
  validate_contact(b.contact, path + ".contact");
  validate(b.specimen, path + ".specimen");
  const auto need = [&](bool ok, const char* field, const std::string& what) {
    if (!ok) throw invalid_parameter(path + "." + field + ": " + what);
  };
  const double d_min = b.specimen.target.sizes.front();
  need(b.size_cut < d_min, "size_cut",
       "must be below the smallest size of the specimen grading (" + interval::number(d_min) + " m), got " +
           interval::number(b.size_cut));
  // The grains a box holds at most (the smallest grains filling it): bounded by memory.
  const double grains = b.specimen.width * b.specimen.height / (d_min * d_min);
  need(grains <= 1e6, "specimen",
       "width x height / d_min^2 = " + interval::number(grains) + " grains at most; the bound is 1e6");
  // The smallest grain's rotational inertia ~ density d^4 / 10 must stay a normal number.
  const double inertia = b.density * d_min * d_min * d_min * d_min / 10;
  need(inertia > 1e-290, "density",
       "with grains of " + interval::number(d_min) + " m the rotational inertia density d_min^4 / 10 = " +
           interval::number(inertia) + " underflows (must be > 1e-290)");
  // The walls' speeds against the smallest piece (a fragment of size_cut) and its time step: the
  // servo walls at most max_wall_speed; in the shearing the platens at 0.5 strain_rate x height each
  // and the side walls at most side_speed_factor x strain_rate x height.
  const auto travel = [&](double speed) { return speed * disc_time_step_over_size(b, b.size_cut); };
  const double side_speed = side_speed_factor * b.strain_rate * b.specimen.height;
  need(travel(side_speed) <= max_travel_per_step, "strain_rate",
       interval::number(b.strain_rate) + " /s lets the side walls move at " + interval::number(side_speed) + " m/s (" +
           interval::number(side_speed_factor) + " x strain_rate x height), " + interval::number(travel(side_speed)) +
           " of the smallest piece (size_cut " + interval::number(b.size_cut) + " m) per time step; the bound is " +
           interval::number(max_travel_per_step));
  need(travel(b.consolidation.max_wall_speed) <= max_travel_per_step, "consolidation.max_wall_speed",
       interval::number(b.consolidation.max_wall_speed) + " m/s moves a wall " +
           interval::number(travel(b.consolidation.max_wall_speed)) + " of the smallest piece (size_cut " +
           interval::number(b.size_cut) + " m) per time step; the bound is " + interval::number(max_travel_per_step));
  // The shearing's steps, at the time step of the smallest grain (fragments only lower it).
  const double steps = b.target_axial_strain / (b.strain_rate * d_min * disc_time_step_over_size(b, d_min));
  need(steps <= max_test_steps, "strain_rate",
       interval::number(b.strain_rate) + " /s takes at least " + interval::number(steps) +
           " time steps to the target axial strain; the bound is " + interval::number(max_test_steps));
}

}  // namespace sbfdem::experiments
