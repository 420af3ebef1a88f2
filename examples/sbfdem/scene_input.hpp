#pragma once
// What a scene file of `sbfdem run` holds (README, "Scene runner"), described once: the described
// structs below drive reading (json_reader.hpp: ranges, unknown and missing fields, each refusal
// naming the dotted field), --print-default-config and --print-fields (the README's table). The
// rules between fields are in validate(scene_input) at the end; the breakage block is in
// breakage_input.hpp. scene.hpp turns a scene_input into the simulation's parameters.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "breakage_input.hpp"
#include "described_alternatives.hpp"
#include "field_kinds.hpp"
#include "json_reader.hpp"
#include "sbfdem/body/body_settings.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact_laws.hpp"
#include "sbfdem/simulation/params.hpp"

namespace sbfdem_cli::run {

using sbfdem::field_info;
using sbfdem::interval;
using sbfdem::vec2;
using sbfdem::cli::number_or_auto;
using sbfdem::cli::required;

// The largest values a scene may hold: beyond them a grain's kinetic energy, its first
// displacement or the first step's forces overflow.
inline constexpr double max_coordinate = 1e10;    // [m]
inline constexpr double max_speed = 1e6;          // [m/s]
inline constexpr double max_angular_speed = 1e8;  // [rad/s]
inline constexpr double max_stiffness = 1e20;     // any contact stiffness or penalty
inline constexpr double max_density = 1e8;        // [kg/m^3]

struct grain_input {
  required<std::vector<vec2>> vertices{{vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 1)}};
  required<double> density{1000};
  int material = 0;
  vec2 velocity = vec2::Zero();
  double angular_velocity = 0;
};

template <class V>
void describe(V& v, grain_input& g) {
  v.field("vertices", g.vertices,
          {"m", interval::magnitude(max_coordinate), "a convex polygon [[x, y], ...], either orientation", 3, 1024});
  v.field("density", g.density, {"kg/m^3", interval::open_closed(0, max_density), "grain density"});
  v.field("material", g.material, {"", interval::closed(0, 1e6), "material id, written to states.csv"});
  v.field("velocity", g.velocity, {"m/s", interval::magnitude(max_speed), "initial velocity of the centroid"});
  v.field("angular_velocity", g.angular_velocity,
          {"rad/s", interval::magnitude(max_angular_speed), "initial angular velocity"});
}

struct servo_input {
  required<double> target_stress{1e5}, gain{1e-7};
  double max_speed = 0;
  required<double> length{1};
};

template <class V>
void describe(V& v, servo_input& s) {
  v.field("target_stress", s.target_stress,
          {"Pa", interval::magnitude(1e12), "wall stress the servo keeps (compression positive)"});
  v.field("gain", s.gain, {"m/(s Pa)", interval::non_negative(), "wall speed per stress error"});
  v.field("max_speed", s.max_speed, {"m/s", interval::closed(0, max_speed), "speed limit (0: unlimited)"});
  v.field("length", s.length,
          {"m", interval::open_closed(0, max_coordinate), "length over which the wall force is averaged"});
}

enum class wall_kind { half_plane, segment };

struct wall_input {
  required<wall_kind> type{wall_kind::half_plane};
  required<vec2> a{vec2(0, 0)}, b{vec2(1, 0)};
  std::optional<vec2> velocity;
  std::optional<servo_input> servo;
  std::optional<double> friction;
};

template <class V>
void describe(V& v, wall_input& w) {
  v.choice("type", w.type,
           sbfdem::choice_list<wall_kind>{{"half_plane", wall_kind::half_plane}, {"segment", wall_kind::segment}},
           "an infinite half-plane or a finite segment");
  v.field("a", w.a, {"m", interval::magnitude(max_coordinate), "first point"});
  v.field("b", w.b, {"m", interval::magnitude(max_coordinate), "second point: the grains lie on the left of a -> b"});
  v.field("velocity", w.velocity,
          {"m/s", interval::magnitude(max_speed), "prescribed velocity (null: at rest, or the servo's)"});
  v.field("servo", w.servo, {"", interval::any(), "stress-controlled motion instead of a velocity"});
  v.field("friction", w.friction,
          {"-", interval::non_negative(), "Coulomb coefficient of this wall (null: the contact's)"});
}

// The contact block: the law by name among those of the registry (dem/contact_laws.hpp) with the
// law's own fields beside it, then friction and the Verlet skin.
struct contact_input {
  sbfdem::dem::any_contact_law law{};
  double tangential_stiffness = sbfdem::dem::coulomb_spring{}.tangential_stiffness;
  double friction = sbfdem::dem::coulomb_spring{}.friction_coefficient;
  std::optional<double> skin;
};

template <class V>
void describe(V& v, contact_input& c) {
  using laws = sbfdem::dem::any_contact_law;
  sbfdem::cli::describe_alternatives(
      v, "law", c.law.held, laws::names(), [](std::size_t i) { return laws::alternative(i).held; },
      "the normal contact law");
  v.field("tangential_stiffness", c.tangential_stiffness,
          {"N/m^2", interval::open_closed(0, max_stiffness), "k_t of the tangential spring"});
  v.field("friction", c.friction, {"-", interval::non_negative(), "Coulomb coefficient μ of grain-grain contacts"});
  v.field("skin", c.skin,
          {"m", interval::open_closed(0, max_coordinate), "Verlet buffer (null: 0.1 x the largest grain radius)"});
}

enum class damping_kind { none, viscous, local };

struct damping_input {
  damping_kind model = damping_kind::none;
  std::optional<double> restitution;
  std::optional<double> coefficient;
};

template <class V>
void describe(V& v, damping_input& d) {
  v.choice("model", d.model,
           sbfdem::choice_list<damping_kind>{
               {"none", damping_kind::none}, {"viscous", damping_kind::viscous}, {"local", damping_kind::local}},
           "viscous: a contact dashpot for a restitution; local: Cundall's local damping");
  v.field("restitution", d.restitution,
          {"-", interval::open_closed(0, 1), "model viscous (required there): restitution e of a normal impact"});
  v.field("coefficient", d.coefficient,
          {"-", interval::closed_open(0, 1), "model local (required there): α of F <- F - α |F| sign(v)"});
}

struct output_input {
  std::optional<std::uint64_t> every;
  std::optional<double> interval;
  bool states = true;
};

template <class V>
void describe(V& v, output_input& o) {
  v.field("every", o.every,
          {"", interval::closed(1, 1e9), "steps between rows (null and no interval: 100 rows over the run)"});
  v.field("interval", o.interval, {"s", interval::positive(), "or seconds between rows"});
  v.field("states", o.states, {"", interval::any(), "write states.csv"});
}

// The largest number of steps a run may take.
inline constexpr double max_steps = 1e9;

struct scene_input {
  std::string description;
  required<std::vector<grain_input>> grains;
  std::vector<wall_input> walls;
  contact_input contact{};
  damping_input damping{};
  vec2 gravity = vec2::Zero();
  required<number_or_auto> time_step;
  double time_step_safety = sbfdem::default_time_step_safety;
  std::optional<double> duration;
  std::optional<std::uint64_t> steps;
  output_input output{};
  double initial_overlap_tolerance = 1e-3;
  std::optional<breakage_input> breakage;  // absent or null: rigid grains, no S-element is ever built
  sbfdem::body::body_kind body = sbfdem::body::body_kind::rigid;
  sbfdem::body::deformable_settings deformable{};  // read by body "deformable" only
};

template <class V>
void describe(V& v, scene_input& s) {
  v.field("description", s.description, {"", interval::any(), "free text"});
  v.field("grains", s.grains, {"", interval::any(), "the grains", 1, 1000000});
  v.field("walls", s.walls, {"", interval::any(), "rigid walls", 0, 10000});
  v.object("contact", s.contact);
  v.object("damping", s.damping);
  v.field("gravity", s.gravity, {"m/s^2", interval::magnitude(1e6), "gravitational acceleration [gx, gy]"});
  v.field("time_step", s.time_step,
          {"s", interval::positive(), "Δt, or \"auto\": time_step_safety x the critical step, kept so by the host"});
  v.field("time_step_safety", s.time_step_safety,
          {"-", interval::open_closed(0, 1),
           "a fixed Δt above this x the critical step 2 sqrt(m/k) is refused (docs/method.md §2.6)"});
  v.field("duration", s.duration, {"s", interval::positive(), "simulated time (exactly one of duration and steps)"});
  v.field("steps", s.steps, {"", interval::closed(1, max_steps), "or the number of steps"});
  v.object("output", s.output);
  v.field("initial_overlap_tolerance", s.initial_overlap_tolerance,
          {"-", interval::closed(0, 1), "largest overlap at the start / the smaller grain's area"});
  v.field("breakage", s.breakage, {"", interval::any(), "the breakage model (null: grains never break)"});
  v.choice("body", s.body, sbfdem::body::body_choices(), sbfdem::body::body_help);
  v.object("deformable", s.deformable);
}

// What --print-default-config prints: every field at its default, the required ones with an
// example (one unit square at rest, the stable time step, one second).
inline scene_input example_scene() {
  scene_input s;
  s.grains.value.emplace_back();
  s.duration = 1.0;
  return s;
}

// Refuses damping parameters of another model, or a model without its parameter.
inline void validate(const damping_input& d) {
  using sbfdem::cli::reading::refuse;
  const bool viscous = d.model == damping_kind::viscous, local = d.model == damping_kind::local;
  if (d.restitution && !viscous) refuse("damping.restitution", "only used by model \"viscous\"");
  if (d.coefficient && !local) refuse("damping.coefficient", "only used by model \"local\"");
  if (viscous && !d.restitution) refuse("damping.restitution", "missing (model \"viscous\" needs e in (0, 1])");
  if (local && !d.coefficient) refuse("damping.coefficient", "missing (model \"local\" needs alpha in [0, 1))");
}

// Refuses a contact law parameter beyond max_stiffness (the law's own description bounds it below).
class stiffness_bound_check {
 public:
  template <class T>
  void field(const char* name, T& value, const field_info& info) {
    if (!(static_cast<double>(value) <= max_stiffness))
      sbfdem::cli::reading::refuse(std::string("contact.") + name,
                                   "must be <= " + interval::number(max_stiffness) +
                                       sbfdem::cli::reading::unit_suffix(info) +
                                       " (the first step's forces would overflow), got " + interval::number(value));
  }
  template <class E>
  void choice(const char*, E&, const sbfdem::choice_list<E>&, const char*) {}
  template <class Sub>
  void object(const char*, Sub&) {}
};

// The rules between fields, each refusal naming the field it refuses.
inline void validate(const scene_input& s) {
  using sbfdem::cli::reading::refuse;
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const wall_input& w = s.walls[i];
    const std::string path = "walls[" + std::to_string(i) + "]";
    if (w.servo && w.velocity) refuse(path + ".servo", "a wall has either velocity or servo, not both");
    if (!((w.b.value - w.a.value).norm() > 0)) refuse(path + ".b", "must differ from a");
  }
  sbfdem::dem::any_contact_law law = s.contact.law;
  stiffness_bound_check bound;
  std::visit([&](auto& held) { describe(bound, held); }, law.held);
  validate(s.damping);
  if (s.output.every && s.output.interval)
    refuse("output.interval", "give either every (steps) or interval (s), not both");
  if (!s.duration == !s.steps) refuse(s.duration ? "steps" : "duration", "give exactly one of duration (s) and steps");
  if (s.breakage) validate(*s.breakage);
}

}  // namespace sbfdem_cli::run
