#pragma once
// `sbfdem run SCENE.json [--out DIR] [--checkpoint-every N] [--resume FILE]`: reads a scene (grains, walls, contact model, damping, time
// step, duration, gravity, output cadence), refuses a malformed or unstable scene before it starts,
// runs it (with grain breakage when the scene has a "breakage" block), writes DIR/states.csv
// (per-grain states at the cadence), DIR/walls.csv, DIR/breakage.csv (one row per breakage event)
// and DIR/summary.json, and prints the summary. The scene format is documented in README.md
// ("Scene runner").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <initializer_list>
#include <iterator>
#include <type_traits>
#include <utility>
#include <vector>

#include "checkpoint_options.hpp"
#include "finite_json.hpp"
#include "hash_text.hpp"
#include "json_reader.hpp"
#include "run_checkpoint.hpp"
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/variant.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/contact_laws.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/io/breakage_log.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem_cli::run {

using json = nlohmann::ordered_json;  // keeps the summary in the order written
using in_json = sbfdem::cli::input_json;  // the scene as read
using sbfdem::vec2;

// ---- reading JSON with the field named in every message ---------------------------------------

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw sbfdem::config_error(path + ": " + what);
}

inline std::string field(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
inline std::string item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// An object whose keys are all in `allowed` (an unknown key names the nearest allowed one).
inline void check_object(const in_json& j, const std::string& path, const std::vector<std::string>& allowed) {
  if (!j.is_object()) fail(path.empty() ? "scene" : path, "expected an object {...}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end())
      fail(field(path, it.key()), sbfdem::cli::reading::unknown_field_message(it.key(), allowed));
  }
}

inline const in_json* find(const in_json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

inline double number(const in_json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) fail(path, "expected a finite number");
  return x;
}

// A number in [lo, hi] (`what` describes the range in the message).
inline double number_in(const in_json& j, const std::string& path, double lo, double hi,
                        const char* what) {
  const double x = number(j, path);
  if (!(x >= lo && x <= hi)) fail(path, std::string("must be ") + what + ", got " + j.dump());
  return x;
}
inline double positive(const in_json& j, const std::string& path) {
  const double x = number(j, path);
  if (!(x > 0)) fail(path, "must be > 0, got " + j.dump());
  return x;
}

// A count in [1, 1e9] (steps, rows): no wrap-around, the bound in the message.
inline std::uint64_t count(const in_json& j, const std::string& path) {
  return sbfdem::cli::reading::read_integer<std::uint64_t>(j, path, {"", sbfdem::interval::closed(1, 1e9)});
}

// A number of magnitude at most `bound` (beyond it the first step overflows).
inline double bounded(const in_json& j, const std::string& path, double bound) {
  const double x = number(j, path);
  if (!(std::abs(x) <= bound))
    fail(path, "must be of magnitude <= " + sbfdem::interval::number(bound) + " (the first step would overflow), got " + j.dump());
  return x;
}


inline vec2 point(const in_json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    fail(path, "expected [x, y]");
  const vec2 p(j[0].get<double>(), j[1].get<double>());
  if (!p.allFinite()) fail(path, "expected finite [x, y]");
  return p;
}

inline vec2 bounded_point(const in_json& j, const std::string& path, double bound) {
  const vec2 p = point(j, path);
  for (int k = 0; k < 2; ++k) bounded(j[std::size_t(k)], path + "[" + std::to_string(k) + "]", bound);
  return p;
}

// ---- the scene ---------------------------------------------------------------------------------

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

namespace br = sbfdem::breakage;
// Every criterion and split rule of the library, chosen at run time (one simulation type).
using any_criterion = br::criterion_variant<br::tensile_at_centre<>, br::tensile_sampled<>,
                                            br::mohr_coulomb<>, br::hoek_brown<>,
                                            br::octahedral_shear<>>;
using any_split_rule =
    br::split_rule_variant<br::split_along_major_compression, br::split_at_shear_angle,
                           br::split_by_failure_mode, br::split_through_loaded_contacts<>>;
using breakage_model = br::stress_breakage<any_criterion, any_split_rule>;

struct breakage_spec {
  any_criterion criterion;
  any_split_rule split_rule;
  br::model_params params = br::default_model_params();
  bool log = true;  // write breakage.csv
};

struct output_spec {
  std::optional<std::uint64_t> every;  // steps between rows
  std::optional<double> interval;      // or seconds between rows
  bool states = true;                  // write states.csv
};

// The contact law is chosen by name among those of the registry (dem/contact_laws.hpp), the
// damping model by the parameters (restitution < 1, local damping > 0), so two simulation types
// serve every scene: rigid grains, and grains that break.
struct rigid_traits : sbfdem::default_traits<> {
  using contact_law = sbfdem::dem::any_contact_law;
  using damping = sbfdem::dem::viscous_and_local_damping;
};
struct breakage_traits : rigid_traits {
  using breakage_model = run::breakage_model;
};

struct scene {
  std::vector<grain_spec> grains;
  std::vector<wall_spec> walls;
  sbfdem::simulation_params_for<rigid_traits> params{};
  bool auto_time_step = false;
  std::optional<double> duration;
  std::optional<std::uint64_t> steps;
  double overlap_tolerance = 1e-3;  // largest initial overlap / smaller grain's area
  output_spec output;
  std::optional<breakage_spec> breakage;  // absent: rigid grains, no S-element is ever built
};

// The largest speeds a scene may start with: a grain's kinetic energy and first displacement stay
// far from overflow.
inline constexpr double max_speed = 1e6;          // [m/s]
inline constexpr double max_angular_speed = 1e8;  // [rad/s]
inline constexpr double max_stiffness = 1e20;     // any contact stiffness or penalty

// Refuses a grain whose mass or rotational inertia underflows (density x size too small).
inline void check_grain_scale(const grain_spec& g, const std::string& path) {
  const double area = sbfdem::geometry::area(g.shape);
  double r2 = 0;
  const vec2 c = sbfdem::geometry::centroid(g.shape);
  for (const vec2& p : g.shape.vertices()) r2 = std::max(r2, (p - c).squaredNorm());
  const double inertia = g.density * area * r2;
  if (!(g.density * area > 1e-290 && inertia > 1e-290))
    fail(field(path, "density"), "with this grain's area the mass " + sbfdem::interval::number(g.density * area) +
                                     " kg/m or its rotational inertia " + sbfdem::interval::number(inertia) +
                                     " underflows (density x area x radius^2 must be > 1e-290)");
}

// ---- grains, walls and output: described structs read by json_reader.hpp -----------------------

using sbfdem::field_info;
using sbfdem::interval;

// Refuses an object (at `path`) without one of `keys`, which have no default.
inline void require(const in_json& j, const std::string& path, std::initializer_list<const char*> keys) {
  if (!j.is_object()) return;  // the reader refuses it, naming the type
  for (const char* k : keys)
    if (!j.contains(k)) fail(field(path, k), "missing (no default)");
}

struct grain_input {
  std::vector<vec2> vertices;
  double density = 0;
  int material = 0;
  vec2 velocity = vec2::Zero();
  double angular_velocity = 0;
};

template <class V>
void describe(V& v, grain_input& g) {
  v.field("vertices", g.vertices, {"m", interval::any(), "the convex polygon [[x, y], ...] (required)", 3, 1024});
  v.field("density", g.density, {"kg/m^3", interval::positive(), "grain density (required)"});
  v.field("material", g.material, {"", interval::closed(0, 1e6), "material id, written to states.csv"});
  v.field("velocity", g.velocity, {"m/s", interval::magnitude(max_speed), "initial velocity of the centroid"});
  v.field("angular_velocity", g.angular_velocity, {"rad/s", interval::magnitude(max_angular_speed), "initial angular velocity"});
}

inline grain_spec parse_grain(const in_json& j, const std::string& path) {
  require(j, path, {"vertices", "density"});
  grain_input in;
  sbfdem::cli::reading::read_value(j, path, in, field_info{});
  grain_spec g;
  g.shape = sbfdem::geometry::polygon(std::move(in.vertices), path);  // names the grain when invalid
  g.density = in.density;
  g.material = in.material;
  g.velocity = in.velocity;
  g.angular_velocity = in.angular_velocity;
  check_grain_scale(g, path);
  return g;
}

struct servo_input {
  double target_stress = 0, gain = 0, max_speed = 0, length = 1;
};

template <class V>
void describe(V& v, servo_input& s) {
  v.field("target_stress", s.target_stress, {"Pa", interval::magnitude(1e12), "wall stress the servo keeps (compression positive; required)"});
  v.field("gain", s.gain, {"m/(s Pa)", interval::non_negative(), "wall speed per stress error (required)"});
  v.field("max_speed", s.max_speed, {"m/s", interval::closed(0, max_speed), "speed limit (0: unlimited)"});
  v.field("length", s.length, {"m", interval::open_closed(0, 1e10), "length over which the wall force acts (required)"});
}

enum class wall_kind { half_plane, segment };

struct wall_input {
  wall_kind type = wall_kind::half_plane;
  vec2 a = vec2::Zero(), b = vec2::Zero(), velocity = vec2::Zero();
  std::optional<servo_input> servo;
  std::optional<double> friction;
};

template <class V>
void describe(V& v, wall_input& w) {
  v.choice("type", w.type, sbfdem::choice_list<wall_kind>{{"half_plane", wall_kind::half_plane}, {"segment", wall_kind::segment}},
           "a half-plane (grains left of a -> b) or a segment (required)");
  v.field("a", w.a, {"m", interval::any(), "first point (required)"});
  v.field("b", w.b, {"m", interval::any(), "second point; grains lie left of a -> b (required)"});
  v.field("velocity", w.velocity, {"m/s", interval::magnitude(max_speed), "prescribed velocity (or a servo)"});
  v.field("servo", w.servo, {"", interval::any(), "stress-controlled motion instead of a velocity"});
  v.field("friction", w.friction, {"-", interval::non_negative(), "Coulomb coefficient of the wall (default: the contact block's)"});
}

inline wall_spec parse_wall(const in_json& j, const std::string& path) {
  require(j, path, {"type", "a", "b"});
  if (j.is_object() && j.contains("servo") && j["servo"].is_object())
    require(j["servo"], field(path, "servo"), {"target_stress", "gain", "length"});
  wall_input in;
  sbfdem::cli::reading::read_value(j, path, in, field_info{});
  if (j.contains("servo") && j.contains("velocity")) fail(field(path, "servo"), "a wall has either velocity or servo, not both");
  if (!((in.b - in.a).norm() > 0)) fail(field(path, "b"), "must differ from a");
  wall_spec w;
  w.segment = in.type == wall_kind::segment;
  w.a = in.a;
  w.b = in.b;
  w.velocity = in.velocity;
  if (in.servo) w.servo = sbfdem::dem::servo_params<double>{in.servo->target_stress, in.servo->length, in.servo->gain, in.servo->max_speed};
  if (in.friction) w.friction = *in.friction;
  return w;
}

// Reads the contact law of the contact block through the law's description (dem/contact_laws.hpp):
// "law" picks it by name, then each of its described fields is read and range-checked; `names`
// collects the fields' names (the keys the block may hold for this law).
class contact_law_reader {
 public:
  contact_law_reader(const in_json& block, std::vector<std::string>& names) : block_(block), names_(names) {}

  template <class T>
  void field(const char* name, T& value, const sbfdem::field_info& info) {
    static_assert(std::is_same_v<T, double>, "contact law parameters are numbers");
    names_.push_back(name);
    const in_json* x = find(block_, name);
    if (!x) return;
    const std::string path = field_path(name);
    const double v = number(*x, path);
    const std::string unit = *info.unit && std::string(info.unit) != "-" ? std::string(" [") + info.unit + "]" : "";
    if (!info.range.contains(v)) fail(path, "must be " + info.range.text() + unit + ", got " + x->dump());
    if (!(v <= max_stiffness))
      fail(path, "must be <= " + sbfdem::interval::number(max_stiffness) + unit + " (the first step's forces would overflow), got " + x->dump());
    value = v;
  }
  template <class E>
  void choice(const char* name, E& value, const sbfdem::choice_list<E>& choices, const char*) {
    names_.push_back(name);
    const in_json* x = find(block_, name);
    if (!x) return;
    std::string list;
    for (const auto& [n, e] : choices) {
      if (x->is_string() && *x == n) {
        value = e;
        return;
      }
      list += (list.empty() ? "\"" : ", \"") + std::string(n) + "\"";
    }
    fail(field_path(name), "expected one of " + list + ", got " + x->dump());
  }
  template <class Sub>
  void object(const char* name, Sub&) {
    fail(field_path(name), "a contact law's parameters are numbers");
  }

 private:
  static std::string field_path(const char* name) { return std::string("contact.") + name; }
  const in_json& block_;
  std::vector<std::string>& names_;
};

inline void parse_contact(const in_json& j, scene& s) {
  if (!j.is_object()) fail("contact", "expected an object {...}");
  auto& c = s.params.contact;
  std::vector<std::string> allowed;
  contact_law_reader reader(j, allowed);
  describe(reader, c.law);
  for (const char* key : {"tangential_stiffness", "friction", "skin"}) allowed.emplace_back(key);
  check_object(j, "contact", allowed);
  if (const in_json* k = find(j, "tangential_stiffness"))
    c.friction.tangential_stiffness = positive(*k, "contact.tangential_stiffness");
  if (!(c.friction.tangential_stiffness <= max_stiffness))
    fail("contact.tangential_stiffness", "must be <= " + sbfdem::interval::number(max_stiffness) + " (the first step's forces would overflow)");
  if (const in_json* f = find(j, "friction"))
    c.friction.friction_coefficient = number_in(*f, "contact.friction", 0, HUGE_VAL, ">= 0");
  if (const in_json* k = find(j, "skin")) s.params.skin = positive(*k, "contact.skin");
}

inline void parse_damping(const in_json& j, scene& s) {
  check_object(j, "damping", {"model", "restitution", "coefficient"});
  const in_json* m = find(j, "model");
  if (!m || !m->is_string() || (*m != "none" && *m != "viscous" && *m != "local"))
    fail("damping.model", "expected \"none\", \"viscous\" or \"local\"");
  const bool viscous = *m == "viscous", local = *m == "local";
  const in_json* e = find(j, "restitution");
  const in_json* a = find(j, "coefficient");
  if (e && !viscous) fail("damping.restitution", "only used by model \"viscous\"");
  if (a && !local) fail("damping.coefficient", "only used by model \"local\"");
  if (viscous) {
    if (!e) fail("damping.restitution", "missing (model \"viscous\" needs e in (0, 1])");
    const double r = number_in(*e, "damping.restitution", 0, 1, "in (0, 1]");
    if (!(r > 0)) fail("damping.restitution", "must be in (0, 1], got 0");
    s.params.contact.damping.viscous.restitution = r;
  }
  if (local) {
    if (!a) fail("damping.coefficient", "missing (model \"local\" needs alpha in [0, 1))");
    s.params.contact.damping.local.coefficient =
        number_in(*a, "damping.coefficient", 0, 0.999999, "in [0, 1)");
  }
}

struct output_input {
  std::optional<std::uint64_t> every;
  std::optional<double> interval;
  bool states = true;
};

template <class V>
void describe(V& v, output_input& o) {
  v.field("every", o.every, {"", sbfdem::interval::closed(1, 1e9), "steps between rows"});
  v.field("interval", o.interval, {"s", sbfdem::interval::positive(), "or seconds between rows (default: 100 rows)"});
  v.field("states", o.states, {"", sbfdem::interval::any(), "write states.csv"});
}

inline void parse_output(const in_json& j, scene& s) {
  output_input in;
  sbfdem::cli::reading::read_value(j, "output", in, field_info{});
  if (in.every && in.interval) fail("output.interval", "give either every (steps) or interval (s), not both");
  s.output = {in.every, in.interval, in.states};
}

// ---- the breakage block ---------------------------------------------------------------------

inline constexpr double degree = sbfdem::pi / 180;

inline const in_json& need(const in_json& obj, const char* key, const std::string& path,
                        const char* what) {
  const in_json* x = find(obj, key);
  if (!x) fail(field(path, key), std::string("missing (") + what + ")");
  return *x;
}

inline br::weibull_strength<double> parse_weibull(const in_json& j, const std::string& path) {
  check_object(j, path, {"reference_size", "modulus", "random", "seed"});
  br::weibull_strength<double> w;
  if (const in_json* d = find(j, "reference_size"))
    w.reference_size = number_in(*d, field(path, "reference_size"), 0, HUGE_VAL, ">= 0 [m]");
  if (const in_json* r = find(j, "random")) {
    if (!r->is_boolean()) fail(field(path, "random"), "expected true or false");
    w.random = r->get<bool>();
  }
  if (const in_json* sd = find(j, "seed")) {
    w.seed = sbfdem::cli::reading::read_integer<std::uint64_t>(*sd, field(path, "seed"), {});
  }
  if (w.reference_size > 0 || w.random)
    w.modulus = positive(need(j, "modulus", path, "the Weibull modulus m > 0"), field(path, "modulus"));
  else if (const in_json* m = find(j, "modulus"))
    w.modulus = positive(*m, field(path, "modulus"));
  return w;
}

// {"type": ..., strengths in Pa, angles in degrees, "weibull": {...}}
inline any_criterion parse_criterion(const in_json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "expected an object {\"type\": ..., ...}");
  const in_json* t = find(j, "type");
  const std::string types =
      "\"tensile\", \"tensile_sampled\", \"mohr_coulomb\", \"hoek_brown\" or "
      "\"octahedral_shear\"";
  if (!t || !t->is_string()) fail(field(path, "type"), "expected " + types);
  const std::string type = t->get<std::string>();
  const auto weibull = [&] {
    const in_json* w = find(j, "weibull");
    return w ? parse_weibull(*w, field(path, "weibull")) : br::weibull_strength<double>{};
  };
  const auto pos = [&](const char* key, const char* what) {
    return positive(need(j, key, path, what), field(path, key));
  };
  if (type == "tensile") {
    check_object(j, path, {"type", "tensile_strength", "weibull"});
    return {br::tensile_at_centre<>{pos("tensile_strength", "sigma_t [Pa]"), weibull()}};
  }
  if (type == "tensile_sampled") {
    check_object(j, path, {"type", "tensile_strength", "levels", "weibull"});
    br::tensile_sampled<> c;
    c.tensile_strength = pos("tensile_strength", "sigma_t [Pa]");
    if (const in_json* l = find(j, "levels")) {
      if (!l->is_array() || l->empty())
        fail(field(path, "levels"), "expected a non-empty list of xi in (0, 1]");
      c.levels.clear();
      for (std::size_t k = 0; k < l->size(); ++k)
        c.levels.push_back(number_in((*l)[k], item(field(path, "levels"), k), 1e-12, 1, "in (0, 1]"));
    }
    c.weibull = weibull();
    return {c};
  }
  if (type == "mohr_coulomb") {
    check_object(j, path, {"type", "cohesion", "friction_angle_deg", "tensile_cutoff", "weibull"});
    br::mohr_coulomb<> c;
    c.cohesion = pos("cohesion", "c [Pa]");
    c.friction_angle =
        degree * number_in(need(j, "friction_angle_deg", path, "phi [deg]"),
                           field(path, "friction_angle_deg"), 0, 89.999, "in [0, 90) [deg]");
    c.tensile_cutoff = pos("tensile_cutoff", "the tensile strength [Pa]");
    c.weibull = weibull();
    return {c};
  }
  if (type == "hoek_brown") {
    check_object(j, path, {"type", "sigma_ci", "m_b", "s", "a", "weibull"});
    br::hoek_brown<> c;
    c.sigma_ci = pos("sigma_ci", "the uniaxial compressive strength [Pa]");
    c.m_b = pos("m_b", "the constant m_b > 0");
    if (const in_json* x = find(j, "s")) c.s = number_in(*x, field(path, "s"), 1e-12, 1, "in (0, 1]");
    if (const in_json* x = find(j, "a")) c.a = number_in(*x, field(path, "a"), 1e-12, 0.999999, "in (0, 1)");
    c.weibull = weibull();
    return {c};
  }
  if (type == "octahedral_shear") {
    check_object(j, path, {"type", "shear_strength", "weibull"});
    return {br::octahedral_shear<>{pos("shear_strength", "tau_f [Pa]"), weibull()}};
  }
  fail(field(path, "type"), "unknown criterion \"" + type + "\" (expected " + types + ")");
}

inline any_split_rule parse_split_rule(const in_json& j, const std::string& path) {
  if (!j.is_string())
    fail(path, "expected \"major_compression\", \"shear_angle\", \"failure_mode\" or "
               "\"loaded_contacts\"");
  const std::string r = j.get<std::string>();
  if (r == "major_compression") return {br::split_along_major_compression{}};
  if (r == "shear_angle") return {br::split_at_shear_angle{}};
  if (r == "failure_mode") return {br::split_by_failure_mode{}};
  if (r == "loaded_contacts") return {br::split_through_loaded_contacts<>{}};
  fail(path, "unknown split rule \"" + r +
                 "\" (expected \"major_compression\", \"shear_angle\", \"failure_mode\" or "
                 "\"loaded_contacts\")");
}

inline void parse_guards(const in_json& j, br::fragment_guards<double>& g) {
  const std::string path = "breakage.guards";
  check_object(j, path, {"min_size", "min_area_fraction", "min_angle_deg", "min_edge_length"});
  if (const in_json* x = find(j, "min_size"))
    g.min_size = number_in(*x, field(path, "min_size"), 0, HUGE_VAL, ">= 0 [m]");
  if (const in_json* x = find(j, "min_area_fraction"))
    g.min_area_fraction =
        number_in(*x, field(path, "min_area_fraction"), 0, 0.499999, "in [0, 0.5)");
  if (const in_json* x = find(j, "min_angle_deg"))
    g.min_angle = degree * number_in(*x, field(path, "min_angle_deg"), 0, 59.999, "in [0, 60) [deg]");
  if (const in_json* x = find(j, "min_edge_length"))
    g.min_edge_length = number_in(*x, field(path, "min_edge_length"), 0, HUGE_VAL, ">= 0 [m]");
}

inline void parse_grain_material(const in_json& j, sbfdem::sbfem::material& m) {
  const std::string path = "breakage.material";
  check_object(j, path, {"youngs_modulus", "poisson_ratio", "plane"});
  if (const in_json* x = find(j, "youngs_modulus"))
    m.youngs_modulus = positive(*x, field(path, "youngs_modulus"));
  if (const in_json* x = find(j, "poisson_ratio"))
    m.poisson_ratio = number_in(*x, field(path, "poisson_ratio"), -0.999999, 0.499999, "in (-1, 0.5)");
  if (const in_json* x = find(j, "plane")) {
    if (!x->is_string() || (*x != "stress" && *x != "strain"))
      fail(field(path, "plane"), "expected \"stress\" or \"strain\"");
    m.condition = *x == "strain" ? sbfdem::sbfem::plane::strain : sbfdem::sbfem::plane::stress;
  }
}

inline br::time_step_rule parse_time_step_rule(const in_json& j) {
  const char* path = "breakage.time_step_rule";
  if (j == "refuse_split") return br::time_step_rule::refuse_split;
  if (j == "mark_unbreakable") return br::time_step_rule::mark_unbreakable;
  if (j == "reduce_time_step") return br::time_step_rule::reduce_time_step;
  fail(path, "expected \"refuse_split\", \"mark_unbreakable\" or \"reduce_time_step\"");
}

inline int element_count(const in_json& j, const std::string& path, int hi) {
  return sbfdem::cli::reading::read_integer<int>(j, path, {"", sbfdem::interval::closed(1, hi)});
}

// The breakage model (README, "Scene runner"): absent or null means rigid grains.
inline std::optional<breakage_spec> parse_breakage(const in_json& j) {
  if (j.is_null()) return std::nullopt;
  const std::string path = "breakage";
  check_object(j, path,
               {"criterion", "split_rule", "check_interval", "material", "discretisation", "element_order",
                "elements_per_edge", "guards", "time_step_rule", "log"});
  breakage_spec b;
  b.criterion = parse_criterion(need(j, "criterion", path, "{\"type\": ..., strengths}"),
                                field(path, "criterion"));
  if (const in_json* r = find(j, "split_rule")) b.split_rule = parse_split_rule(*r, field(path, "split_rule"));
  else b.split_rule = {br::split_by_failure_mode{}};
  if (const in_json* k = find(j, "check_interval"))
    b.params.check_interval = sbfdem::cli::reading::read_integer<std::size_t>(
        *k, field(path, "check_interval"), {"", sbfdem::interval::closed(1, 1e6)});
  if (const in_json* m = find(j, "material")) parse_grain_material(*m, b.params.material);
  // S-elements (breakage/grain_stress.hpp): "uniform" (default) or "corner_graded"; an order or an
  // element count given without "discretisation" means "uniform".
  br::grain_discretisation& d = b.params.discretisation;
  const in_json* rule = find(j, "discretisation");
  if (rule && *rule != "corner_graded" && *rule != "uniform")
    fail(field(path, "discretisation"), "expected \"corner_graded\" or \"uniform\"");
  const in_json* o = find(j, "element_order");
  const in_json* n = find(j, "elements_per_edge");
  if (rule && *rule == "corner_graded") d = br::grain_discretisation::corner_graded();
  if (o) d.element_order = element_count(*o, field(path, "element_order"), 10);
  if (n) d.elements_per_edge = element_count(*n, field(path, "elements_per_edge"), 64);
  if (const in_json* g = find(j, "guards")) parse_guards(*g, b.params.guards);
  if (const in_json* t = find(j, "time_step_rule")) b.params.on_unstable_fragments = parse_time_step_rule(*t);
  if (const in_json* l = find(j, "log")) {
    if (!l->is_boolean()) fail(field(path, "log"), "expected true or false");
    b.log = l->get<bool>();
  }
  return b;
}

inline void parse_time(const in_json& j, scene& s) {
  const in_json* dt = find(j, "time_step");
  if (!dt) fail("time_step", "missing (seconds, or \"auto\")");
  if (dt->is_string()) {
    if (*dt != "auto") fail("time_step", "expected a number of seconds or \"auto\"");
    s.auto_time_step = true;
  } else {
    s.params.time_step = positive(*dt, "time_step");
  }
  if (const in_json* f = find(j, "time_step_safety"))
    s.params.time_step_safety = number_in(*f, "time_step_safety", 1e-6, 1, "in (0, 1]");
  const in_json* d = find(j, "duration");
  const in_json* n = find(j, "steps");
  if (!d == !n) fail(d ? "steps" : "duration", "give exactly one of duration (s) and steps");
  if (d) s.duration = positive(*d, "duration");
  if (n) s.steps = count(*n, "steps");
}

inline scene parse_scene(const in_json& j) {
  check_object(
      j, "",
      {"description", "grains", "walls", "contact", "damping", "gravity", "time_step",
       "time_step_safety", "duration", "steps", "output", "initial_overlap_tolerance", "breakage"});
  scene s;
  if (const in_json* d = find(j, "description"))
    if (!d->is_string()) fail("description", "expected a string");
  const in_json* g = find(j, "grains");
  if (!g || !g->is_array() || g->empty()) fail("grains", "expected a non-empty list of grains");
  for (std::size_t i = 0; i < g->size(); ++i)
    s.grains.push_back(parse_grain((*g)[i], item("grains", i)));
  if (const in_json* w = find(j, "walls")) {
    if (!w->is_array()) fail("walls", "expected a list of walls");
    for (std::size_t i = 0; i < w->size(); ++i)
      s.walls.push_back(parse_wall((*w)[i], item("walls", i)));
  }
  if (const in_json* c = find(j, "contact")) parse_contact(*c, s);
  if (const in_json* d = find(j, "damping")) parse_damping(*d, s);
  if (const in_json* g = find(j, "gravity")) s.params.gravity = bounded_point(*g, "gravity", 1e6);
  parse_time(j, s);
  if (const in_json* o = find(j, "output")) parse_output(*o, s);
  if (const in_json* t = find(j, "initial_overlap_tolerance"))
    s.overlap_tolerance = number_in(*t, "initial_overlap_tolerance", 0, 1, "in [0, 1]");
  if (const in_json* b = find(j, "breakage")) s.breakage = parse_breakage(*b);
  return s;
}

// Bounded, strict parsing (json_parse.hpp): size, depth, duplicate keys, finite numbers.
inline scene parse_scene_text(std::string_view text, const std::string& source) {
  return parse_scene(sbfdem::cli::parse_input(text, source));
}

inline scene read_scene(const std::string& path) {
  return parse_scene_text(sbfdem::cli::read_text_file(path, "scene file"), path);
}

// ---- checks before the start ------------------------------------------------------------------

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
      fail(item("grains", p.first), "overlaps grains[" + std::to_string(p.second) + "] by " +
                                        percent(r) +
                                        " of the smaller grain's area at the start "
                                        "(initial_overlap_tolerance " +
                                        percent(tolerance) + ")");
  }
  for (std::size_t k = 0; k < sim.walls().size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      dem::overlap<double> ov;
      if (!dem::overlap_wall(views[i], sim.walls()[k].view(), scratch, ov)) continue;
      const double r = ov.area / area(i);
      if (r > tolerance)
        fail(item("grains", i), "overlaps walls[" + std::to_string(k) + "] by " + percent(r) +
                                    " of its area at the start (initial_overlap_tolerance " +
                                    percent(tolerance) + ")");
    }
}

// ---- running -----------------------------------------------------------------------------------

inline json energy_json(const sbfdem::dem::energy_account<double>& e) {
  return {{"kinetic_translational", e.kinetic_translational},
          {"kinetic_rotational", e.kinetic_rotational},
          {"elastic_normal", e.elastic_normal},
          {"elastic_tangential", e.elastic_tangential},
          {"work_gravity", e.work_gravity},
          {"work_walls", e.work_walls},
          {"work_external", e.work_external},
          {"dissipated_friction", e.dissipated_friction},
          {"dissipated_damping", e.dissipated_damping},
          {"total", e.total()}};
}

// The energy balance: total() stays at its initial value up to the integration error; the error
// is reported relative to the sum of the magnitudes of every term (so a run from rest has a scale).
inline json balance_json(const sbfdem::dem::energy_account<double>& e0,
                         const sbfdem::dem::energy_account<double>& e) {
  const double scale = e0.kinetic() + e0.elastic() + e.kinetic() + e.elastic() +
                       std::abs(e.work_gravity) + std::abs(e.work_walls) +
                       std::abs(e.work_external) + e.dissipated_friction + e.dissipated_damping;
  const double err = e.total() - e0.total();
  return {{"initial_total", e0.total()},
          {"final_total", e.total()},
          {"error", err},
          {"relative_error", scale > 0 ? err / scale : 0.0}};
}

template <class Sim>
void write_states(sbfdem::io::csv_writer& out, const Sim& sim, std::uint64_t step) {
  for (const auto& g : sim.grains())
    out.row({double(step), sim.time(), double(g.id), g.position.x(), g.position.y(), g.angle,
             g.velocity.x(), g.velocity.y(), g.angular_velocity, g.force.x(), g.force.y(), g.torque,
             double(g.material_id)});
}

template <class Sim>
void write_walls(sbfdem::io::csv_writer& out, const Sim& sim, std::uint64_t step) {
  for (const auto& w : sim.walls())
    out.row({double(step), sim.time(), double(w.id), w.a.x(), w.a.y(), w.b.x(), w.b.y(),
             w.velocity.x(), w.velocity.y(), w.force.x(), w.force.y(), w.normal_force,
             double(w.contacts)});
}

template <class Sim>
double total_area(const Sim& sim) {
  double a = 0;
  for (const auto& g : sim.grains()) a += sbfdem::geometry::area(g.body_shape);
  return a;
}

// The breakage counters (criterion hits, splits by the cut that made them, refusals by reason,
// S-elements not built, grains marked unbreakable: breakage/stats.hpp), the area balance (splits
// keep the area to round-off), the one-line summary and the log.
inline json breakage_json(const br::breakage_stats& st, double area0, double area,
                          const sbfdem::io::breakage_log* log) {
  static const char* const reasons[] = {"split", "below_comminution_limit", "misses", "sliver",
                                        "sharp_angle", "short_edge"};
  json refused = json::object();
  for (std::size_t k = 1; k < st.refused.size(); ++k) refused[reasons[k]] = st.refused[k];
  refused["time_step"] = st.refused_time_step;
  refused["no_cut"] = st.no_cut;
  json splits = json::object();
  for (std::size_t k = 0; k < st.splits_by_cut.size(); ++k) splits[br::name(br::cut_origin(k))] = st.splits_by_cut[k];
  return {{"events", st.events},
          {"checks", st.checks},
          {"elements_built", st.elements_built},
          {"element_failures", st.element_failures},
          {"stress_evaluations", st.stress_evaluations},
          {"criterion_hits", st.criterion_hits},
          {"splits_by_cut", splits},
          {"refused", refused},
          {"refusals", st.refusals()},
          {"marked_unbreakable", st.marked_unbreakable},
          {"time_step_reductions", st.time_step_reductions},
          {"summary", br::summary(st)},
          {"area_initial", area0},
          {"area_final", area},
          {"area_relative_change", (area - area0) / area0},
          {"log", log ? json(log->path()) : json(nullptr)}};
}

// What the host decided about Δt (simulation/time_step.hpp): the mode, the step at the start and
// now, the critical step and the safety factor of the limit, and how often a split lowered Δt.
template <class Sim>
json time_step_json(const Sim& sim, double initial_time_step) {
  return {{"mode", sim.params().auto_time_step ? "auto" : "fixed"},
          {"initial", initial_time_step},
          {"final", sim.params().time_step},
          {"critical", sim.critical_time_step()},
          {"safety", sim.params().time_step_safety},
          {"limit", sim.time_step_limit()},
          {"reductions", sim.stats().time_step_reductions}};
}

// Warnings of a run: splits refused or S-elements not built (the grains stayed whole, stronger
// than their criterion), a fixed Δt lowered by splits, engulfed bodies pushed out by the fallback.
template <class Sim>
json warnings_json(const Sim& sim) {
  json w = json::array();
  if constexpr (!std::is_same_v<typename Sim::breakage_model, sbfdem::no_breakage>) {
    const br::breakage_stats& st = sim.breakage().stats();
    if (st.refusals() > 0 || st.element_failures > 0) w.push_back(br::summary(st));
  }
  if (sim.stats().time_step_reductions > 0 && !sim.params().auto_time_step)
    w.push_back("the fixed time step was lowered " + std::to_string(sim.stats().time_step_reductions) +
                " times after splits, to " + std::to_string(sim.params().time_step) + " s");
  if (sim.stats().engulfed_pushes > 0)
    w.push_back(std::to_string(sim.stats().engulfed_pushes) +
                " contact evaluations had one body wholly inside the other (pushed out by the fallback "
                "force, docs/method.md 2.2)");
  return w;
}

template <class Sim>
json summary_json(const Sim& sim, const sbfdem::dem::energy_account<double>& e0, double initial_time_step) {
  std::size_t with_walls = 0;
  for (const auto& c : sim.contacts()) with_walls += c.second.kind == sbfdem::dem::body_kind::wall;
  json walls = json::array();
  for (const auto& w : sim.walls())
    walls.push_back({{"id", w.id},
                     {"a", {w.a.x(), w.a.y()}},
                     {"b", {w.b.x(), w.b.y()}},
                     {"force", {w.force.x(), w.force.y()}},
                     {"normal_force", w.normal_force},
                     {"contacts", w.contacts}});
  const vec2 p = sim.linear_momentum();
  const sbfdem::dem::energy_account<double> e = sim.energy();
  return {{"steps", sim.stats().steps},
          {"time", sim.time()},
          {"time_step", sim.params().time_step},
          {"critical_time_step", sim.critical_time_step()},
          {"time_step_decisions", time_step_json(sim, initial_time_step)},
          {"grains", sim.grain_count()},
          {"contacts",
           {{"total", sim.contacts().size()},
            {"grain_grain", sim.contacts().size() - with_walls},
            {"grain_wall", with_walls},
            {"engulfed", sim.stats().engulfed_contacts},
            {"engulfed_evaluations", sim.stats().engulfed_pushes}}},
          {"broad_phase_rebuilds", sim.stats().broad_phase_rebuilds},
          {"energy_initial", energy_json(e0)},
          {"energy", energy_json(e)},
          {"energy_balance", balance_json(e0, e)},
          {"linear_momentum", {p.x(), p.y()}},
          {"angular_momentum", sim.angular_momentum()},
          {"walls", walls},
          {"warnings", warnings_json(sim)},
          {"state_hash", sbfdem::cli::hex_hash(sim.state_hash())}};
}

// Puts the scene's grains and walls into `sim` and refuses it if unstable or overlapping.
template <class Sim>
void prepare(Sim& sim, const scene& s) {
  for (const grain_spec& g : s.grains)
    sim.add_grain(g.shape, g.density, g.material, g.velocity, g.angular_velocity);
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const wall_spec& w = s.walls[k];
    const auto id = w.segment ? sim.add_segment(w.a, w.b, w.velocity)
                              : sim.add_half_plane(w.a, w.b, w.velocity);
    if (w.servo) sim.set_servo(id, *w.servo);
    if (w.friction >= 0) sim.set_wall_friction(id, w.friction);
  }
  if (s.auto_time_step) sim.params().auto_time_step = true;  // the host sets Δt: the stable step
  try {
    sim.check_time_step();
  } catch (const sbfdem::error& e) {
    fail("time_step", std::string(e.what()) + " (in the scene: \"time_step\": \"auto\")");
  }
  check_initial_overlaps(sim, s.overlap_tolerance);
}

inline breakage_model make_breakage_model(const breakage_spec& b) {
  return breakage_model(b.criterion, b.split_rule, b.params);
}

// Everything `run` refuses, refused without running a step.
inline void check_scene(const scene& s) {
  if (s.breakage) {
    sbfdem::basic_simulation<breakage_traits> sim(s.params, make_breakage_model(*s.breakage));
    prepare(sim, s);
  } else {
    sbfdem::basic_simulation<rigid_traits> sim(s.params, sbfdem::no_breakage{});
    prepare(sim, s);
  }
}

// Where a run checkpoints (DIR/checkpoint.sbfck), how often, and what it resumes from.
struct run_checkpoints {
  sbfdem::cli::checkpoint_options options;
  std::string scene_path;
};

// Builds the simulation, refuses it if unstable or overlapping, runs it and writes the outputs;
// with --resume it continues the run of a checkpoint instead (run_checkpoint.hpp). Returns the
// summary, or nothing when SIGINT/SIGTERM stopped the run (a checkpoint written).
template <class Traits>
std::optional<json> run_scene(const scene& s, const std::filesystem::path& out_dir,
                              typename Traits::breakage_model model, const run_checkpoints& ck = {}) {
  namespace cli = sbfdem::cli;
  sbfdem::basic_simulation<Traits> sim(s.params, std::move(model));
  const std::string ck_path = (out_dir / "checkpoint.sbfck").string();
  const bool resuming = !ck.options.resume.empty();
  const std::uint64_t scene_hash =
      ck.scene_path.empty() ? 0 : sbfdem::io::fnv1a_64(sbfdem::cli::read_text_file(ck.scene_path, "scene file"));
  cli::run_progress at;
  if (resuming) {
    at = cli::resume_run(sim, ck.options.resume);
    if (at.scene_hash != scene_hash)
      std::cerr << "sbfdem run: note: " << ck.scene_path << " changed since the checkpoint; the state (grains, "
                << "walls, parameters) is the checkpoint's, the duration and output the scene's\n";
  } else {
    prepare(sim, s);
    at = {0, scene_hash, sim.energy(), total_area(sim), sim.params().time_step, {}};
  }
  const double dt = at.initial_time_step;
  // Steps at the initial time step (the cadence); a run given a duration lasts that long even when
  // breakage lowers the time step.
  const std::uint64_t steps =
      s.steps ? *s.steps : static_cast<std::uint64_t>(std::ceil(*s.duration / dt - 1e-9));
  const auto done = [&](std::uint64_t i) {
    return s.steps ? i >= steps : sim.time() >= *s.duration - 1e-6 * sim.params().time_step;
  };
  const std::uint64_t every =
      s.output.every      ? *s.output.every
      : s.output.interval ? std::max<std::uint64_t>(1, std::llround(*s.output.interval / dt))
                          : std::max<std::uint64_t>(1, steps / 100);
  std::filesystem::create_directories(out_dir);
  const std::string output_files[3] = {(out_dir / "states.csv").string(), (out_dir / "walls.csv").string(),
                                       (out_dir / "breakage.csv").string()};
  if (resuming)  // cut off what a killed run wrote after its checkpoint, then append
    for (std::size_t k = 0; k < at.output_bytes.size() && k < 3; ++k)
      if (at.output_bytes[k] > 0) cli::cut_output(output_files[k], at.output_bytes[k]);
  const auto mode = resuming ? sbfdem::io::csv_writer::mode::append : sbfdem::io::csv_writer::mode::create;
  std::optional<sbfdem::io::csv_writer> states;
  if (s.output.states)
    states.emplace(output_files[0],
                   std::vector<std::string>{"step", "time", "id", "x", "y", "angle", "vx", "vy",
                                            "omega", "fx", "fy", "torque", "material"}, mode);
  sbfdem::io::csv_writer walls(output_files[1],
                               {"step", "time", "id", "ax", "ay", "bx", "by", "vx", "vy", "fx",
                                "fy", "normal_force", "contacts"}, mode);
  const sbfdem::dem::energy_account<double> e0 = at.e0;
  const double area0 = at.area0;
  std::shared_ptr<sbfdem::io::breakage_log> log;
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>) {
    if (s.breakage->log) {
      log = std::make_shared<sbfdem::io::breakage_log>(output_files[2], mode);
      sim.breakage().observers().push_back([&sim, log](const br::breakage_event& e) { log->write(sim, e); });
    }
  }
  const auto write = [&](std::uint64_t step) {
    sbfdem::check_finite_state(sim, step);  // nothing written from a non-finite state (exit 1)
    if (states) write_states(*states, sim, step);
    write_walls(walls, sim, step);
  };
  // A checkpoint after step i: the outputs flushed and their lengths kept with it.
  cli::checkpoint_schedule schedule(ck.options);
  std::uint64_t checkpointed = 0;
  const auto save = [&](std::uint64_t i) {
    if (states) states->flush();
    walls.flush();
    if (log) log->flush();
    at.step = i;
    at.output_bytes = {states ? std::filesystem::file_size(output_files[0]) : 0, std::filesystem::file_size(output_files[1]),
                       log ? std::filesystem::file_size(output_files[2]) : 0};
    sbfdem::io::save_checkpoint(sim, ck_path, cli::named_section("run", cli::encode_run_progress(at)));
    schedule.written();
    checkpointed = i;
  };
  const std::string resume_command = "sbfdem run " + ck.scene_path + " --out " + out_dir.string() + " --resume " + ck_path;
  try {
    if (!resuming) write(0);
    for (std::uint64_t i = at.step + 1;; ++i) {
      sim.step();
      if (done(i)) {
        write(i);
        break;
      }
      if (i % every == 0) write(i);
      if (cli::stop_requested()) {
        save(i);
        std::cout << "stopped by " << cli::stop_signal_name() << " after step " << i << "; checkpoint " << ck_path
                  << "\nresume with: " << resume_command << "\n";
        return std::nullopt;
      }
      if (schedule.due(i)) save(i);
    }
    if (states) states->close();
    walls.close();
    if (log) log->close();
  } catch (const sbfdem::io_error& e) {
    if (checkpointed == 0) throw;
    throw sbfdem::io_error(std::string(e.what()) + "; the last checkpoint (step " + std::to_string(checkpointed) +
                           ") is " + ck_path + ": after freeing space resume with: " + resume_command);
  }
  json summary = summary_json(sim, e0, dt);
  if constexpr (!std::is_same_v<typename Traits::breakage_model, sbfdem::no_breakage>)
    summary["breakage"] = breakage_json(sim.breakage().stats(), area0, total_area(sim), log.get());
  sbfdem::cli::require_finite_numbers(summary, "summary");
  {
    std::ofstream out(out_dir / "summary.json");
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) throw sbfdem::io_error("failed writing '" + (out_dir / "summary.json").string() + "'");
  }
  return summary;
}

inline std::optional<json> run(const scene& s, const std::filesystem::path& out_dir, const run_checkpoints& ck) {
  if (s.breakage)
    return run_scene<breakage_traits>(s, out_dir, make_breakage_model(*s.breakage), ck);
  return run_scene<rigid_traits>(s, out_dir, sbfdem::no_breakage{}, ck);
}

inline int command(int argc, char** argv) {
  std::string scene_path, out;
  bool check = false;  // read and check the scene, print "ok", run nothing
  run_checkpoints ck;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout
          << "usage: sbfdem run SCENE.json [--out DIR] [--check] " << sbfdem::cli::checkpoint_usage << "\n"
             "  runs the scene; writes DIR/states.csv, DIR/walls.csv, DIR/summary.json (and\n"
             "  DIR/breakage.csv when the scene has a breakage block) and prints the summary\n"
             "  (DIR defaults to SCENE_out; format: README, Scene runner); checkpoints go to\n"
             "  DIR/checkpoint.sbfck\n"
          << sbfdem::cli::checkpoint_help("FILE", "DIR/checkpoint.sbfck, with the same SCENE.json and --out DIR");
      return 0;
    }
    if (sbfdem::cli::parse_checkpoint_option(argc, argv, i, ck.options)) continue;
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--check")
      check = true;
    else if (!a.empty() && a[0] != '-' && scene_path.empty())
      scene_path = a;
    else {
      std::cerr << "sbfdem run: unexpected argument '" << a
                << "' (usage: sbfdem run SCENE.json [--out DIR] [--check])\n";
      return 2;
    }
  }
  if (scene_path.empty()) {
    std::cerr << "sbfdem run: missing SCENE.json (usage: sbfdem run SCENE.json [--out DIR])\n";
    return 2;
  }
  const scene s = read_scene(scene_path);
  if (check) {
    check_scene(s);
    std::cout << "ok\n";
    return 0;
  }
  const std::filesystem::path dir =
      out.empty() ? std::filesystem::path(scene_path).stem().string() + "_out" : out;
  ck.scene_path = scene_path;
  sbfdem::cli::install_stop_handlers();
  const std::optional<json> summary = run(s, dir, ck);
  if (!summary) return sbfdem::cli::stopped_status();
  std::cout << summary->dump(2) << "\n";
  return 0;
}

}  // namespace sbfdem_cli::run
