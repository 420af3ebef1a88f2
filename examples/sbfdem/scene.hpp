#pragma once
// A scene of `sbfdem run` ready to build: read (scene_input.hpp), checked field by field and
// between fields, its grains validated as polygons, and put into a simulation by prepare(), which
// refuses an unstable time step, a run too long, a body too fast for the time step, and grains
// overlapping at the start. check_scene() does all of it without running a step (`sbfdem run
// --check`, the fuzz target).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "breakage_input.hpp"
#include "json_reader.hpp"
#include "sbfdem/body/body_settings.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/contact_laws.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "scene_input.hpp"
#include "threads_option.hpp"

namespace sbfdem_cli::run {

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw sbfdem::config_error(path + ": " + what);
}

inline std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

struct grain_spec {
  sbfdem::geometry::polygon shape;
  double density = 0;
  int material = 0;
  vec2 velocity = vec2::Zero();
  double angular_velocity = 0;
};

struct wall_spec {
  bool segment = false;
  vec2 a = vec2::Zero(), b = vec2::Zero(), velocity = vec2::Zero();
  double friction = -1;  // negative: the contact block's coefficient
  std::optional<sbfdem::dem::servo_params<double>> servo;
};

// The contact law is chosen by name among those of the registry (dem/contact_laws.hpp), the
// damping model by the parameters (restitution < 1, local damping > 0), so four simulation types
// serve every scene: rigid grains, grains that break, and both with deformable grains ("body":
// "deformable", body/body_settings.hpp).
struct rigid_traits : sbfdem::default_traits<> {
  using contact_law = sbfdem::dem::any_contact_law;
  using damping = sbfdem::dem::viscous_and_local_damping;
  using threads = sbfdem::cli::program_threads;  // --threads (threads_option.hpp)
};
struct breakage_traits : rigid_traits {
  using breakage_model = run::breakage_model;
};
struct deformable_traits : rigid_traits {
  using body_model = sbfdem::body::deformable;
};
struct deformable_breakage_traits : breakage_traits {
  using body_model = sbfdem::body::deformable;
};

struct scene {
  std::vector<grain_spec> grains;
  std::vector<wall_spec> walls;
  sbfdem::simulation_params_for<rigid_traits> params{};
  bool auto_time_step = false;
  std::optional<double> duration;
  std::optional<std::uint64_t> steps;
  double overlap_tolerance = 1e-3;  // largest initial overlap / smaller grain's area
  output_input output;
  std::optional<breakage_spec> breakage;                          // absent: no breakage model
  sbfdem::body::body_kind body = sbfdem::body::body_kind::rigid;  // rigid: no S-element for the motion
  sbfdem::body::deformable_settings deformable{};
};

// Refuses a grain whose mass or rotational inertia underflows or overflows (density x size).
inline void check_grain_scale(const grain_spec& g, const std::string& path) {
  const double area = sbfdem::geometry::area(g.shape);
  double r2 = 0;
  const vec2 c = sbfdem::geometry::centroid(g.shape);
  for (const vec2& p : g.shape.vertices()) r2 = std::max(r2, (p - c).squaredNorm());
  const double mass = g.density * area, inertia = mass * r2;
  if (!(mass > 1e-290 && inertia > 1e-290 && inertia < 1e290))
    fail(path + ".density", "with this grain's area the mass " + interval::number(mass) +
                                " kg/m or its rotational inertia " + interval::number(inertia) +
                                " is out of range (density x area x radius^2 must be in (1e-290, 1e290))");
}

inline grain_spec make_grain(const grain_input& in, const std::string& path) {
  grain_spec g;
  g.shape = sbfdem::geometry::polygon(in.vertices.value, path);  // names the grain and the vertex when invalid
  g.density = in.density.value;
  g.material = in.material;
  g.velocity = in.velocity;
  g.angular_velocity = in.angular_velocity;
  check_grain_scale(g, path);
  return g;
}

inline wall_spec make_wall(const wall_input& in) {
  wall_spec w;
  w.segment = in.type.value == wall_kind::segment;
  w.a = in.a.value;
  w.b = in.b.value;
  w.velocity = in.velocity.value_or(vec2::Zero());
  if (in.servo)
    w.servo = sbfdem::dem::servo_params<double>{in.servo->target_stress.value, in.servo->length.value,
                                                in.servo->gain.value, in.servo->max_speed};
  if (in.friction) w.friction = *in.friction;
  return w;
}

inline void set_contact(const contact_input& in, const damping_input& d, scene& s) {
  auto& c = s.params.contact;
  c.law = in.law;
  c.friction.tangential_stiffness = in.tangential_stiffness;
  c.friction.friction_coefficient = in.friction;
  if (in.skin) s.params.skin = *in.skin;
  if (d.model == damping_kind::viscous) c.damping.viscous.restitution = *d.restitution;
  if (d.model == damping_kind::local) c.damping.local.coefficient = *d.coefficient;
}

// The scene of a read input: the rules between fields checked, every grain a valid polygon of a
// mass that neither underflows nor overflows.
inline scene make_scene(const scene_input& in) {
  validate(in);
  scene s;
  for (std::size_t i = 0; i < in.grains.value.size(); ++i)
    s.grains.push_back(make_grain(in.grains.value[i], item("grains", i)));
  for (const wall_input& w : in.walls) s.walls.push_back(make_wall(w));
  set_contact(in.contact, in.damping, s);
  s.params.gravity = in.gravity;
  s.auto_time_step = in.time_step.value.automatic;
  if (!s.auto_time_step) s.params.time_step = in.time_step.value.value;
  s.params.time_step_safety = in.time_step_safety;
  s.duration = in.duration;
  s.steps = in.steps;
  s.output = in.output;
  s.overlap_tolerance = in.initial_overlap_tolerance;
  if (in.breakage) s.breakage = make_breakage_spec(*in.breakage);
  s.body = in.body;
  s.deformable = in.deformable;
  return s;
}

// Bounded, strict parsing (json_parse.hpp: size, depth, duplicate keys, finite numbers), then the
// described reading (every field's type and range) and make_scene().
inline scene parse_scene_text(std::string_view text, const std::string& source) {
  scene_input in;
  sbfdem::cli::read_described(text, source, in);
  return make_scene(in);
}

inline scene read_scene(const std::string& path) {
  return parse_scene_text(sbfdem::cli::read_text_file(path, "scene file"), path);
}

inline std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100 * x);
  return b;
}

// Refuses grains overlapping each other or a wall by more than the tolerance (as a fraction of
// the smaller grain's area): such a start releases a large elastic energy and blows up.
template <class Sim>
void check_initial_overlaps(const Sim& sim, double tolerance) {
  namespace dem = sbfdem::dem;
  const std::size_t n = sim.grain_count();
  std::vector<dem::aabb<double>> boxes(n);
  std::vector<dem::polygon_view<double>> views(n);
  std::size_t max_vertices = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<vec2>& v = sim.world_vertices(static_cast<dem::grain_id>(i));
    vec2 lo = v[0], hi = v[0];
    for (const vec2& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    boxes[i] = {lo, hi};
    views[i] = {v.data(), v.size(), sim.grain(static_cast<dem::grain_id>(i)).position, boxes[i]};
    max_vertices = std::max(max_vertices, v.size());
  }
  dem::overlap_scratch<double> scratch;
  scratch.reserve(2 * max_vertices);
  const auto area = [&](std::size_t i) {
    return sbfdem::geometry::area(sim.grain(static_cast<dem::grain_id>(i)).body_shape);
  };
  std::vector<dem::index_pair> pairs;
  dem::cell_grid().find_pairs(boxes, pairs);
  for (const dem::index_pair& p : pairs) {
    dem::overlap<double> ov;
    if (!dem::overlap_polygons(views[p.first], views[p.second], scratch, ov)) continue;
    const double r = ov.area / std::min(area(p.first), area(p.second));
    if (r > tolerance)
      fail(item("grains", p.first), "overlaps grains[" + std::to_string(p.second) + "] by " + percent(r) +
                                        " of the smaller grain's area at the start (initial_overlap_tolerance " +
                                        percent(tolerance) + ")");
  }
  for (std::size_t k = 0; k < sim.walls().size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      dem::overlap<double> ov;
      if (!dem::overlap_wall(views[i], sim.walls()[k].view(), scratch, ov)) continue;
      const double r = ov.area / area(i);
      if (r > tolerance)
        fail(item("grains", i), "overlaps walls[" + std::to_string(k) + "] by " + percent(r) +
                                    " of its area at the start (initial_overlap_tolerance " + percent(tolerance) + ")");
    }
}

// The number of steps of the run at the initial time step `dt`: the given count, or the duration
// over dt, refused (naming the duration) beyond max_steps.
inline std::uint64_t step_count(const scene& s, double dt) {
  if (s.steps) return *s.steps;
  const double n = std::ceil(*s.duration / dt - 1e-9);
  if (!(n <= max_steps))
    fail("duration", interval::number(*s.duration) + " s at the time step " + interval::number(dt) + " s is " +
                         interval::number(n) + " steps; the bound is " + interval::number(max_steps));
  return static_cast<std::uint64_t>(n);
}

// Refuses a grain or a wall that starts faster than max_travel_per_step of the smallest grain per
// time step (sbfdem/simulation/time_step.hpp): it would be pressed through a grain, or pass it, in
// a few steps. A grain's speed counts its rotation (|v| + |ω| r, r its bounding radius); a servo
// wall counts at its speed limit, and one without a limit is not bounded before the run.
template <class Sim>
void check_travel_per_step(const Sim& sim, const scene& s) {
  namespace geometry = sbfdem::geometry;
  const std::size_t n = sim.grain_count();
  if (n == 0) return;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    smallest =
        std::min(smallest, geometry::equivalent_diameter(sim.grain(static_cast<sbfdem::dem::grain_id>(i)).body_shape));
  const double dt = sim.params().time_step, bound = sbfdem::max_travel_per_step * smallest / dt;
  const auto check = [&](const std::string& path, double speed) {
    if (speed <= bound) return;
    fail(path, interval::number(speed) + " m/s travels " + interval::number(speed * dt / smallest) +
                   " of the smallest grain (equivalent diameter " + interval::number(smallest) + " m) per time step (" +
                   interval::number(dt) + " s); the bound is " + interval::number(sbfdem::max_travel_per_step) +
                   ", i.e. at most " + interval::number(bound) + " m/s at this time step");
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto& g = sim.grain(static_cast<sbfdem::dem::grain_id>(i));
    check(item("grains", i) + ".velocity", g.velocity.norm() + std::abs(g.angular_velocity) * g.radius);
  }
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const wall_spec& w = s.walls[k];
    if (w.servo)
      check(item("walls", k) + ".servo.max_speed", w.servo->max_speed);
    else
      check(item("walls", k) + ".velocity", w.velocity.norm());
  }
}

// Puts the scene's grains and walls into `sim` and refuses it if unstable, too long or overlapping.
template <class Sim>
void prepare(Sim& sim, const scene& s) {
  for (const grain_spec& g : s.grains) sim.add_grain(g.shape, g.density, g.material, g.velocity, g.angular_velocity);
  for (const wall_spec& w : s.walls) {
    const auto id = w.segment ? sim.add_segment(w.a, w.b, w.velocity) : sim.add_half_plane(w.a, w.b, w.velocity);
    if (w.servo) sim.set_servo(id, *w.servo);
    if (w.friction >= 0) sim.set_wall_friction(id, w.friction);
  }
  if (s.auto_time_step) sim.params().auto_time_step = true;  // the host sets Δt: the stable step
  try {
    sim.check_time_step();
  } catch (const sbfdem::error& e) {
    fail("time_step", std::string(e.what()) + " (in the scene: \"time_step\": \"auto\")");
  }
  (void)step_count(s, sim.params().time_step);
  check_travel_per_step(sim, s);
  check_initial_overlaps(sim, s.overlap_tolerance);
}

inline breakage_model make_breakage_model(const breakage_spec& b) {
  return breakage_model(b.criterion, b.split_rule, b.params);
}

template <class Traits>
struct host_tag {
  using traits = Traits;
};

// visit(host_tag<Traits>{}, breakage model, body model) with the scene's traits: rigid or
// deformable grains ("body"), with or without a breakage model ("breakage").
template <class Visit>
decltype(auto) with_host(const scene& s, Visit&& visit) {
  const auto body = [&](auto tag) {
    using model = sbfdem::body_model_t<typename decltype(tag)::traits>;
    return sbfdem::body::make_body_model<model>(s.body, s.deformable);
  };
  const bool deformable = s.body == sbfdem::body::body_kind::deformable;
  if (s.breakage) {
    if (deformable)
      return visit(host_tag<deformable_breakage_traits>{}, make_breakage_model(*s.breakage),
                   body(host_tag<deformable_breakage_traits>{}));
    return visit(host_tag<breakage_traits>{}, make_breakage_model(*s.breakage), body(host_tag<breakage_traits>{}));
  }
  if (deformable)
    return visit(host_tag<deformable_traits>{}, sbfdem::no_breakage{}, body(host_tag<deformable_traits>{}));
  return visit(host_tag<rigid_traits>{}, sbfdem::no_breakage{}, body(host_tag<rigid_traits>{}));
}

// Everything `run` refuses, refused without running a step.
inline void check_scene(const scene& s) {
  with_host(s, [&](auto tag, auto model, auto body) {
    sbfdem::basic_simulation<typename decltype(tag)::traits> sim(s.params, std::move(model), std::move(body));
    prepare(sim, s);
  });
}

}  // namespace sbfdem_cli::run
