#pragma once
// A rectangular cell of four rigid half-plane walls around a set of grains, the simulation that
// moves them and the lineage of their fragments. Each wall is velocity-controlled (held still, or
// closing at a speed) or servo-controlled to a target normal stress; the cell reports the wall
// stresses and the strains (axial, lateral, volumetric; compression positive) against a reference
// size. The biaxial test, the oedometer example and user protocols are loading paths on it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/granular_measures.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem::experiments {

// The four walls, in the order the cell adds them to the host (wall ids 0..3 of a fresh host).
enum class cell_side : std::size_t { bottom, right, top, left };

struct cell_params {
  double width = 0, height = 0;   // inner size: the walls at x = 0, width and y = 0, height [m]
  double density = 2650;          // of the grains [kg/m^3]
  double wall_friction = 0;       // Coulomb friction of the four walls (0: lubricated) [-]
  double servo_relaxation = 0.5;  // servo gain as a fraction of the one-step correction (0, 1] [-]
  // The wall stiffness the servo assumes for a wall without contacts [N/m^2]; 0: the cell takes
  // one contact of the mean grain under the area-penalty law (area_penalty_reference_stiffness).
  double reference_stiffness = 0;
};

// When a servo stage counts as settled: every servo wall within stress_tolerance of its target
// and the kinetic energy below kinetic_tolerance x the elastic contact energy, checked every
// check_every steps; given up after max_steps.
struct settle_params {
  double stress_tolerance = 0.01;   // |sigma_wall - target| / target [-]
  double kinetic_tolerance = 1e-4;  // kinetic / elastic energy [-]
  double max_speed = 0.05;          // servo speed limit [m/s]
  std::size_t max_steps = 200000;
  std::size_t check_every = 50;
};
struct settle_result {
  std::size_t steps = 0;  // at the last check
  bool settled = false;
  std::size_t done = 0;  // steps done (a stopped settle continues after these)
  bool stopped = false;  // the step hook stopped it before it settled
};

// What a checkpoint keeps of a cell beside its simulation: the PI servo's integral terms, the
// reference size of the strains and the lineage of the fragments.
struct cell_state {
  std::array<double, 4> integral{};
  double reference_width = 0, reference_height = 0;
  lineage lin;
};

// One contact's stiffness of the mean grain under the area-penalty law, k_A d_mean^2 with
// d_mean^2 = 4 A_mean / pi (docs/method.md §2.2, §4.7).
inline double area_penalty_reference_stiffness(double area_stiffness, const std::vector<geometry::polygon>& grains) {
  double d2 = 0;
  for (const geometry::polygon& g : grains) d2 += geometry::area(g);
  return area_stiffness * 4 / sbfdem::pi * d2 / double(grains.size());
}

template <class Traits>
class rectangular_cell {
 public:
  using simulation_type = basic_simulation<Traits>;
  using params_type = typename simulation_type::params_type;
  using side = cell_side;

  // The grains (world coordinates, inside the box) in a host with `sim_params`, `model` and `body`. The
  // time step is the caller's: set_time_step (traits.hpp) before the first step.
  rectangular_cell(const params_type& sim_params, typename Traits::breakage_model model,
                   const std::vector<geometry::polygon>& grains, const cell_params& cp, body_model_t<Traits> body = {})
      : cp_(checked(cp, grains)),
        sim_(sim_params, std::move(model), std::move(body)),
        lineage_(std::make_shared<lineage>()) {
    for (const geometry::polygon& g : grains) sim_.add_grain(g, cp.density);
    const double w = cp.width, h = cp.height;
    walls_[index(side::bottom)] = sim_.add_half_plane(vec2(0, 0), vec2(1, 0));
    walls_[index(side::right)] = sim_.add_half_plane(vec2(w, 0), vec2(w, 1));
    walls_[index(side::top)] = sim_.add_half_plane(vec2(1, h), vec2(0, h));
    walls_[index(side::left)] = sim_.add_half_plane(vec2(0, 1), vec2(0, 0));
    for (dem::wall_id id : walls_) sim_.set_wall_friction(id, cp.wall_friction);
    attach(sim_, lineage_);
    ref_stiffness_ = cp.reference_stiffness > 0 ? cp.reference_stiffness : default_reference(sim_params, grains);
    mark_reference();
  }

  simulation_type& sim() { return sim_; }
  const simulation_type& sim() const { return sim_; }
  const lineage& lin() const { return *lineage_; }
  const dem::wall<double>& wall(side s) const { return sim_.wall(walls_[index(s)]); }
  double width() const { return wall(side::right).a.x() - wall(side::left).a.x(); }
  double height() const { return wall(side::top).a.y() - wall(side::bottom).a.y(); }
  // The length a wall's force acts over: the width for the platens, the height for the sides [m].
  double length(side s) const { return s == side::top || s == side::bottom ? width() : height(); }

  // ---- wall control ---------------------------------------------------------------------
  // Servo on `sides` towards `target` [Pa] with the gain that corrects a fraction of the stress
  // error in one step: G = alpha L / (K dt), K the summed stiffness of the wall's contacts as their
  // law reports it (Itasca PFC servo); call it every step (K and L change). With integral_gain
  // kappa > 0 the cell adds an integral term (PI control): v = G e + I, I += kappa G e per step,
  // both within +-max_speed, so that a wall that must keep moving (a dilating specimen) does so
  // without a standing stress error; reset_servo() clears I.
  void servo(std::initializer_list<side> sides, double target, double max_speed, double integral_gain = 0) {
    if (!(target > 0 && target < 1e300) || !(max_speed >= 0) || !(integral_gain >= 0)) {
      throw invalid_parameter("cell.servo: target must be > 0 [Pa], max_speed >= 0 [m/s] and integral_gain >= 0, got " +
                              std::to_string(target) + ", " + std::to_string(max_speed) + ", " +
                              std::to_string(integral_gain));
    }
    double k[4] = {0, 0, 0, 0};
    for (const auto& c : sim_.contacts()) {
      if (c.second.kind != dem::body_kind::wall) continue;
      for (std::size_t s = 0; s < 4; ++s) {
        if (c.second.id == walls_[s]) k[s] += c.stiffness;
      }
    }
    for (side s : sides) {
      const double len = length(s);
      const double gain =
          cp_.servo_relaxation * len / (std::max(k[index(s)], ref_stiffness_) * sim_.params().time_step);
      if (integral_gain > 0) {
        close(s, pi_speed(s, gain * (target - wall(s).normal_force / len), integral_gain, max_speed));
      } else {
        sim_.set_servo(walls_[index(s)], {target, len, gain, max_speed});
      }
    }
  }
  cell_state state() const { return {integral_, w0_, h0_, *lineage_}; }
  void restore(const cell_state& s) {
    integral_ = s.integral;
    w0_ = s.reference_width;
    h0_ = s.reference_height;
    *lineage_ = s.lin;
  }
  void reset_servo() {
    for (double& i : integral_) i = 0;
  }
  // Servo stage: `sides` servo-controlled to `target` [Pa] (the other walls keep their control)
  // until settled (settle_params); on_check(stress_error, kinetic_ratio) at every check.
  template <class OnCheck>
  settle_result settle(std::initializer_list<side> sides, double target, const settle_params& sp, OnCheck on_check) {
    settle_result r;
    settle(sides, target, sp, r, on_check, [] { return false; });
    return r;
  }
  // The same, continuing `r` (from its r.done steps), with `on_step()` called after every step
  // that does not settle: when it returns true the settle stops there (r.stopped).
  template <class OnCheck, class OnStep>
  void settle(std::initializer_list<side> sides, double target, const settle_params& sp, settle_result& r,
              OnCheck on_check, OnStep on_step) {
    if (sp.check_every == 0 || !(sp.stress_tolerance > 0) || !(sp.kinetic_tolerance > 0)) {
      throw invalid_parameter("cell.settle: check_every must be >= 1 and both tolerances > 0");
    }
    r.stopped = false;
    for (std::size_t n = r.done + 1; n <= sp.max_steps; ++n) {
      servo(sides, target, sp.max_speed);
      sim_.step();
      r.done = n;
      if (n % sp.check_every) {
        if (on_step()) {
          r.stopped = true;
          return;
        }
        continue;
      }
      check_finite_state(sim_, sim_.stats().steps);  // a NaN stress error would never settle (a hang)
      const double err = stress_error(sides, target);
      const double ke = kinetic_ratio();
      on_check(err, ke);
      r.steps = n;
      if (err <= sp.stress_tolerance && ke <= sp.kinetic_tolerance) {
        r.settled = true;
        return;
      }
      if (on_step()) {
        r.stopped = true;
        return;
      }
    }
  }
  settle_result settle(std::initializer_list<side> sides, double target, const settle_params& sp) {
    return settle(sides, target, sp, [](double, double) {});
  }

  // The platens (top, bottom) closing at `speed` [m/s] each.
  void move_platens(double speed) {
    sim_.set_wall_velocity(walls_[index(side::top)], vec2(0, -speed));
    sim_.set_wall_velocity(walls_[index(side::bottom)], vec2(0, speed));
  }
  // A wall moving inwards at `speed` [m/s] (0: held still; negative: opening).
  void close(side s, double speed) {
    const vec2 v = s == side::bottom ? vec2(0, speed)
                   : s == side::top  ? vec2(0, -speed)
                   : s == side::left ? vec2(speed, 0)
                                     : vec2(-speed, 0);
    sim_.set_wall_velocity(walls_[index(s)], v);
  }
  void hold(std::initializer_list<side> sides) {
    for (side s : sides) close(s, 0.0);
  }

  // ---- stresses and strains (compression positive) ------------------------------------------
  // Normal force of wall s over its length [Pa].
  double wall_stress(side s) const { return wall(s).normal_force / length(s); }
  // sigma1 = mean platen force / width, sigma3 = mean side force / height (granular_measures.hpp).
  stress_state stress() const {
    return cell_stress(wall(side::top).normal_force, wall(side::bottom).normal_force, wall(side::left).normal_force,
                       wall(side::right).normal_force, width(), height());
  }
  // Largest |sigma_wall - target| / target over `sides`.
  double stress_error(std::initializer_list<side> sides, double target) const {
    double e = 0;
    for (side s : sides) e = std::max(e, std::abs(wall(s).normal_force / length(s) - target) / target);
    return e;
  }
  // The size the strains are measured from: the cell now.
  void mark_reference() {
    w0_ = width();
    h0_ = height();
  }
  double reference_width() const { return w0_; }
  double reference_height() const { return h0_; }
  double axial_strain() const { return experiments::axial_strain(h0_, height()); }
  double lateral_strain() const { return experiments::axial_strain(w0_, width()); }
  double volumetric_strain() const { return experiments::volumetric_strain(w0_, h0_, width(), height()); }
  double porosity() const { return 1 - grain_area() / (width() * height()); }

  // ---- the packing ------------------------------------------------------------------------
  // Kinetic / elastic energy of the last force evaluation (1e300 before any contact).
  double kinetic_ratio() const {
    const auto e = sim_.energy();
    return e.elastic() > 0 ? e.kinetic() / e.elastic() : 1e300;
  }
  // The walls as drawn in a frame: bottom, right, top, left, each clipped to the cell.
  std::vector<std::pair<vec2, vec2>> wall_segments() const {
    const double x0 = wall(side::left).a.x(), x1 = wall(side::right).a.x(), y0 = wall(side::bottom).a.y(),
                 y1 = wall(side::top).a.y();
    return {{vec2(x0, y0), vec2(x1, y0)},
            {vec2(x1, y0), vec2(x1, y1)},
            {vec2(x1, y1), vec2(x0, y1)},
            {vec2(x0, y1), vec2(x0, y0)}};
  }
  // Equivalent diameter and area of every grain (for psd_by_area).
  std::vector<size_sample> samples() const {
    std::vector<size_sample> s;
    s.reserve(sim_.grains().size());
    for (const auto& g : sim_.grains()) {
      s.push_back({geometry::equivalent_diameter(g.body_shape), geometry::area(g.body_shape)});
    }
    return s;
  }
  double grain_area() const {
    double a = 0;
    for (const auto& g : sim_.grains()) a += geometry::area(g.body_shape);
    return a;
  }
  std::size_t grain_grain_contacts() const {
    std::size_t n = 0;
    for (const auto& c : sim_.contacts()) n += c.second.kind == dem::body_kind::grain ? 1 : 0;
    return n;
  }
  double coordination() const { return coordination_number(grain_grain_contacts(), sim_.grain_count()); }

 private:
  static constexpr std::size_t index(side s) { return std::size_t(s); }
  // The PI speed of wall s (inwards) for the proportional speed G e.
  double pi_speed(side s, double proportional, double integral_gain, double max_speed) {
    double& i = integral_[index(s)];
    i += integral_gain * proportional;
    const double v = std::clamp(proportional + i, -max_speed, max_speed);
    i = std::clamp(i, -max_speed, max_speed);
    return v;
  }
  template <class P>
  using area_stiffness_t = decltype(std::declval<const P&>().contact.law.area_stiffness);
  static double default_reference(const params_type& p, const std::vector<geometry::polygon>& grains) {
    if constexpr (is_detected_v<area_stiffness_t, params_type>) {
      return area_penalty_reference_stiffness(p.contact.law.area_stiffness, grains);
    } else {
      throw invalid_parameter("cell.reference_stiffness: must be > 0 [N/m^2] for a contact law without area_stiffness");
    }
  }
  static const cell_params& checked(const cell_params& cp, const std::vector<geometry::polygon>& grains) {
    const auto need = [](bool ok, const char* field, const char* what) {
      if (!ok) throw invalid_parameter(std::string("cell.") + field + ": " + what);
    };
    need(cp.width > 0 && cp.height > 0, "width", "width and height must be > 0 [m]");
    need(cp.density > 0, "density", "must be > 0 [kg/m^3]");
    need(cp.wall_friction >= 0, "wall_friction", "must be >= 0");
    need(cp.servo_relaxation > 0 && cp.servo_relaxation <= 1, "servo_relaxation", "must be within (0, 1]");
    need(!grains.empty(), "grains", "the cell needs at least one grain");
    return cp;
  }

  cell_params cp_;
  simulation_type sim_;
  std::shared_ptr<lineage> lineage_;
  dem::wall_id walls_[4] = {0, 0, 0, 0};
  double ref_stiffness_ = 0;          // one contact of the mean grain, for a wall without contacts
  std::array<double, 4> integral_{};  // the PI servo's integral term by wall [m/s]
  double w0_ = 0, h0_ = 0;
};

}  // namespace sbfdem::experiments
