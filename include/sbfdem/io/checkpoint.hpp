#pragma once
// Checkpoints of a simulation: save_checkpoint(sim, path) writes the host's whole state
// (basic_simulation::save_state, simulation/state.hpp) to one file; load_checkpoint(sim, path)
// reads it back into a simulation of the same traits, and the run continues bit for bit as if it
// had never stopped (the same state_hash() at its end). The file is checkpoint_file.hpp's container
// (magic, format version, build, checksum; written to PATH.tmp and renamed) holding the section
// "simulation", "breakage" when the breakage model has state, and any sections of the program's own
// (a driver's loop counters, its output offsets), returned by load_checkpoint.
//
//   sbfdem::io::save_checkpoint(sim, "run.sbfck");
//   sbfdem::simulation resumed(sbfdem::default_simulation_params());  // breakage model as before
//   sbfdem::io::load_checkpoint(resumed, "run.sbfck");                // throws checkpoint_error
//
// Numbers are stored exactly (IEEE bits, little-endian); S-elements are not stored (rebuilt on
// use, benchmarks/RESULTS.md "Checkpoint"). The breakage model's configuration (criterion, split
// rule, parameters) is the loading simulation's own; the file holds its state. A load reads and
// checks the whole file into a temporary state before anything of `sim` changes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#if __has_include(<cxxabi.h>)
#include <cxxabi.h>

#include <cstdlib>
#endif

#include "sbfdem/breakage/stats.hpp"
#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/io/binary_codec.hpp"
#include "sbfdem/io/checkpoint_file.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem::io {

namespace detail {

// A readable type name (demangled where the compiler offers it).
inline std::string type_name(const std::type_info& t) {
#if __has_include(<cxxabi.h>)
  int status = 0;
  char* d = abi::__cxa_demangle(t.name(), nullptr, nullptr, &status);
  if (status == 0 && d) {
    std::string s(d);
    std::free(d);
    return s;
  }
#endif
  return t.name();
}

template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_std_optional : std::false_type {};
template <class T>
struct is_std_optional<std::optional<T>> : std::true_type {};

// Writes every described field (core/describe.hpp) of a parameter struct exactly: numbers by
// type (floating point as IEEE bits, integers as 64 bits), flags, texts, points, lists with their
// length, choices as their value.
class described_writer {
 public:
  explicit described_writer(byte_writer& w) : w_(w) {}
  template <class T>
  void field(const char*, T& value, const field_info&) {
    put(value);
  }
  template <class E>
  void choice(const char*, E& value, const choice_list<E>&, const char*) {
    w_.u64(static_cast<std::uint64_t>(value));  // an enumeration's or an index's value
  }
  template <class Sub>
  void object(const char*, Sub& sub) {
    describe(*this, sub);
  }

 private:
  template <class T>
  void put(T& v) {
    if constexpr (std::is_same_v<T, bool>)
      w_.boolean(v);
    else if constexpr (std::is_floating_point_v<T>)
      w_.real(v);
    else if constexpr (std::is_integral_v<T>)
      w_.u64(static_cast<std::uint64_t>(v));
    else if constexpr (std::is_same_v<T, std::string>)
      w_.text(v);
    else if constexpr (std::is_same_v<T, point2<double>>)
      w_.real(v.x()), w_.real(v.y());
    else if constexpr (is_std_vector<T>::value) {
      w_.u64(v.size());
      for (auto& x : v) put(x);
    } else if constexpr (is_std_optional<T>::value) {
      w_.boolean(v.has_value());
      if (v) put(*v);
    } else {
      describe(*this, v);
    }
  }
  byte_writer& w_;
};

// Reads what described_writer wrote into a parameter struct; a choice must be one of its values.
class described_reader {
 public:
  explicit described_reader(byte_reader& r) : r_(r) {}
  template <class T>
  void field(const char*, T& value, const field_info&) {
    get(value);
  }
  template <class E>
  void choice(const char* name, E& value, const choice_list<E>& names, const char*) {
    const std::uint64_t x = r_.u64();
    for (const auto& item : names)
      if (static_cast<std::uint64_t>(item.second) == x) {
        value = item.second;
        return;
      }
    r_.fail(std::string("parameter choice '") + name + "' has no value " + std::to_string(x));
  }
  template <class Sub>
  void object(const char*, Sub& sub) {
    describe(*this, sub);
  }

 private:
  template <class T>
  void get(T& v) {
    if constexpr (std::is_same_v<T, bool>)
      v = r_.boolean();
    else if constexpr (std::is_floating_point_v<T>)
      v = r_.real<T>();
    else if constexpr (std::is_integral_v<T>)
      v = static_cast<T>(r_.u64());
    else if constexpr (std::is_same_v<T, std::string>)
      v = r_.text();
    else if constexpr (std::is_same_v<T, point2<double>>) {
      const double x = r_.real<double>();
      v = point2<double>(x, r_.real<double>());
    } else if constexpr (is_std_vector<T>::value) {
      v.resize(r_.count(1));
      for (auto& x : v) get(x);
    } else if constexpr (is_std_optional<T>::value) {
      if (r_.boolean()) {
        typename T::value_type x{};
        get(x);
        v = std::move(x);
      } else {
        v.reset();
      }
    } else {
      describe(*this, v);
    }
  }
  byte_reader& r_;
};

// ---- the parts of the host's state --------------------------------------------------------------

template <class S>
void put_point(byte_writer& w, const point2<S>& p) {
  w.real(p.x());
  w.real(p.y());
}
template <class S>
point2<S> get_point(byte_reader& r) {
  const S x = r.real<S>();
  return point2<S>(x, r.real<S>());
}
template <class E>
E get_enum(byte_reader& r, std::uint8_t count, const char* what) {
  const std::uint8_t x = r.u8();
  if (x >= count) r.fail(std::string(what) + " is " + std::to_string(x) + " (of " + std::to_string(count) + " kinds)");
  return static_cast<E>(x);
}

template <class S>
void put_grain(byte_writer& w, const dem::grain<S>& g) {
  w.u32(g.id);
  w.list(g.body_shape.vertices(), [&](const point2<S>& v) { put_point(w, v); });
  put_point(w, g.position);
  w.real(g.angle);
  put_point(w, g.velocity);
  w.real(g.angular_velocity);
  w.real(g.density);
  w.real(g.mass);
  w.real(g.inertia);
  w.i64(g.material_id);
  w.real(g.radius);
  w.real(g.inradius);
  put_point(w, g.force);
  w.real(g.torque);
  put_point(w, g.acceleration);
  w.real(g.angular_acceleration);
  put_point(w, g.external_force);
  w.real(g.external_torque);
}
template <class S>
dem::grain<S> get_grain(byte_reader& r) {
  dem::grain<S> g;
  g.id = r.u32();
  std::vector<point2<S>> v = r.list<point2<S>>(2 * sizeof(S), [&] { return get_point<S>(r); });
  if (v.size() < 3) r.fail("grain " + std::to_string(g.id) + " has " + std::to_string(v.size()) + " vertices");
  g.body_shape = geometry::convex_polygon<S>::from_valid_ccw(std::move(v));
  g.position = get_point<S>(r);
  g.angle = r.real<S>();
  g.velocity = get_point<S>(r);
  g.angular_velocity = r.real<S>();
  g.density = r.real<S>();
  g.mass = r.real<S>();
  g.inertia = r.real<S>();
  g.material_id = static_cast<int>(r.i64());
  g.radius = r.real<S>();
  g.inradius = r.real<S>();
  g.force = get_point<S>(r);
  g.torque = r.real<S>();
  g.acceleration = get_point<S>(r);
  g.angular_acceleration = r.real<S>();
  g.external_force = get_point<S>(r);
  g.external_torque = r.real<S>();
  return g;
}

template <class S>
void put_wall(byte_writer& w, const dem::wall<S>& x) {
  w.u32(x.id);
  w.u8(static_cast<std::uint8_t>(x.kind));
  put_point(w, x.a);
  put_point(w, x.b);
  w.u8(static_cast<std::uint8_t>(x.control));
  put_point(w, x.velocity);
  w.real(x.servo.target_stress);
  w.real(x.servo.stress_length);
  w.real(x.servo.gain);
  w.real(x.servo.max_speed);
  w.real(x.friction_coefficient);
  put_point(w, x.force);
  w.real(x.normal_force);
  w.i64(x.contacts);
}
template <class S>
dem::wall<S> get_wall(byte_reader& r) {
  dem::wall<S> x;
  x.id = r.u32();
  x.kind = get_enum<dem::wall_kind>(r, 2, "a wall kind");
  x.a = get_point<S>(r);
  x.b = get_point<S>(r);
  x.control = get_enum<dem::wall_control>(r, 2, "a wall control");
  x.velocity = get_point<S>(r);
  x.servo.target_stress = r.real<S>();
  x.servo.stress_length = r.real<S>();
  x.servo.gain = r.real<S>();
  x.servo.max_speed = r.real<S>();
  x.friction_coefficient = r.real<S>();
  x.force = get_point<S>(r);
  x.normal_force = r.real<S>();
  x.contacts = static_cast<int>(r.i64());
  return x;
}

template <class S>
void put_history(byte_writer& w, const dem::contact_history<S>& h) {
  put_point(w, h.spring);
  put_point(w, h.point);
  w.boolean(h.touching);
}
template <class S>
dem::contact_history<S> get_history(byte_reader& r) {
  dem::contact_history<S> h;
  h.spring = get_point<S>(r);
  h.point = get_point<S>(r);
  h.touching = r.boolean();
  return h;
}

inline void put_body(byte_writer& w, const dem::body_ref& b) {
  w.u8(static_cast<std::uint8_t>(b.kind));
  w.u32(b.id);
}
inline dem::body_ref get_body(byte_reader& r) {
  dem::body_ref b;
  b.kind = get_enum<dem::body_kind>(r, 2, "a contact body kind");
  b.id = r.u32();
  return b;
}

template <class S>
void put_contact(byte_writer& w, const dem::contact<S>& c) {
  put_body(w, c.first);
  put_body(w, c.second);
  put_point(w, c.point);
  put_point(w, c.normal);
  put_point(w, c.normal_force);
  put_point(w, c.tangential_force);
  w.real(c.overlap);
  w.real(c.length);
  w.real(c.stiffness);
  w.boolean(c.engulfed);
}
template <class S>
dem::contact<S> get_contact(byte_reader& r) {
  dem::contact<S> c;
  c.first = get_body(r);
  c.second = get_body(r);
  c.point = get_point<S>(r);
  c.normal = get_point<S>(r);
  c.normal_force = get_point<S>(r);
  c.tangential_force = get_point<S>(r);
  c.overlap = r.real<S>();
  c.length = r.real<S>();
  c.stiffness = r.real<S>();
  c.engulfed = r.boolean();
  return c;
}

// The energy account's terms and the host's counters, in declaration order.
template <class S, class F>
void energy_terms(dem::energy_account<S>& e, F f) {
  for (S* x : {&e.kinetic_translational, &e.kinetic_rotational, &e.elastic_normal, &e.elastic_tangential,
               &e.work_gravity, &e.work_walls, &e.work_external, &e.dissipated_friction, &e.dissipated_damping})
    f(*x);
}
template <class F>
void stats_terms(simulation_stats& s, F f) {
  for (unsigned long long* x :
       {&s.steps, &s.force_evaluations, &s.broad_phase_rebuilds, &s.narrow_phase_tests, &s.candidate_pairs, &s.contacts,
        &s.engulfed_contacts, &s.engulfed_pushes, &s.grains_added, &s.grains_removed, &s.time_step_reductions})
    f(*x);
}
template <class F>
void breakage_stats_terms(breakage::breakage_stats& s, F f) {
  for (auto* x : {&s.checks, &s.elements_built, &s.element_failures, &s.stress_evaluations, &s.criterion_hits,
                  &s.events, &s.no_cut, &s.refused_time_step, &s.time_step_reductions, &s.marked_unbreakable})
    f(*x);
  for (auto& x : s.refused) f(x);
  for (auto& x : s.rule_refused) f(x);
  for (auto& x : s.splits_by_cut) f(x);
}

template <class S, class Params>
void put_params(byte_writer& w, const Params& p) {
  w.real(p.time_step);
  put_point(w, p.gravity);
  w.real(p.skin);
  w.real(p.time_step_safety);
  w.boolean(p.auto_time_step);
  auto contact = p.contact;  // describe() takes a mutable reference
  described_writer dw(w);
  describe(dw, contact);
}
template <class S, class Params>
Params get_params(byte_reader& r) {
  Params p;
  p.time_step = r.real<S>();
  p.gravity = get_point<S>(r);
  p.skin = r.real<S>();
  p.time_step_safety = r.real<S>();
  p.auto_time_step = r.boolean();
  described_reader dr(r);
  describe(dr, p.contact);
  return p;
}

template <class State>
std::vector<unsigned char> encode_state(const State& s) {
  using S = decltype(s.time);
  byte_writer w;
  put_params<S>(w, s.params);
  w.real(s.time);
  w.real(s.max_moved);
  w.boolean(s.forces_valid);
  simulation_stats stats = s.stats;
  stats_terms(stats, [&](unsigned long long x) { w.u64(x); });
  dem::energy_account<S> e = s.energy;
  energy_terms(e, [&](S x) { w.real(x); });
  w.list(s.grains.grains, [&](const dem::grain<S>& g) { put_grain(w, g); });
  w.list(s.grains.reference_positions, [&](const point2<S>& p) { put_point(w, p); });
  w.list(s.grains.reference_angles, [&](S a) { w.real(a); });
  w.u32(s.grains.next_id);
  w.u64(s.grains.max_vertices);
  w.list(s.walls, [&](const dem::wall<S>& x) { put_wall(w, x); });
  w.list(s.pairs.grain_pairs, [&](const auto& p) {
    w.u64(p.key);
    w.u32(p.first);
    w.u32(p.second);
    put_history(w, p.history);
  });
  w.list(s.pairs.wall_histories, [&](const auto& h) {
    w.u64(h.key);
    put_history(w, h.history);
  });
  w.list(s.pairs.wall_candidates, [&](std::uint32_t i) { w.u32(i); });
  w.list(s.pairs.wall_candidate_begin, [&](std::size_t k) { w.u64(k); });
  w.list(s.pairs.wall_poses, [&](const auto& p) {
    put_point(w, p.a);
    put_point(w, p.b);
    put_point(w, p.normal);
    w.real(p.reach);
  });
  w.real(s.pairs.skin);
  w.boolean(s.pairs.stale);
  w.list(s.contacts, [&](const dem::contact<S>& c) { put_contact(w, c); });
  return w.take();
}

template <class State>
State decode_state(const std::vector<unsigned char>& bytes, const std::string& source) {
  using S = decltype(std::declval<State&>().time);
  using pairs_type = decltype(std::declval<State&>().pairs);
  byte_reader r(bytes, "checkpoint '" + source + "' section simulation");
  State s;
  s.params = get_params<S, decltype(s.params)>(r);
  s.time = r.real<S>();
  s.max_moved = r.real<S>();
  s.forces_valid = r.boolean();
  stats_terms(s.stats, [&](unsigned long long& x) { x = r.u64(); });
  energy_terms(s.energy, [&](S& x) { x = r.real<S>(); });
  s.grains.grains = r.template list<dem::grain<S>>(64, [&] { return get_grain<S>(r); });
  s.grains.reference_positions = r.template list<point2<S>>(2 * sizeof(S), [&] { return get_point<S>(r); });
  s.grains.reference_angles = r.template list<S>(sizeof(S), [&] { return r.real<S>(); });
  s.grains.next_id = r.u32();
  s.grains.max_vertices = static_cast<std::size_t>(r.u64());
  s.walls = r.template list<dem::wall<S>>(64, [&] { return get_wall<S>(r); });
  using grain_pair = typename decltype(pairs_type::grain_pairs)::value_type;
  using keyed = typename decltype(pairs_type::wall_histories)::value_type;
  s.pairs.grain_pairs = r.template list<grain_pair>(16, [&] {
    grain_pair p;
    p.key = r.u64();
    p.first = r.u32();
    p.second = r.u32();
    p.history = get_history<S>(r);
    return p;
  });
  s.pairs.wall_histories = r.template list<keyed>(8, [&] {
    keyed h;
    h.key = r.u64();
    h.history = get_history<S>(r);
    return h;
  });
  s.pairs.wall_candidates = r.template list<std::uint32_t>(4, [&] { return r.u32(); });
  s.pairs.wall_candidate_begin = r.template list<std::size_t>(8, [&] { return static_cast<std::size_t>(r.u64()); });
  using wall_pose = typename decltype(pairs_type::wall_poses)::value_type;
  s.pairs.wall_poses = r.template list<wall_pose>(7 * sizeof(S), [&] {
    wall_pose p;
    p.a = get_point<S>(r);
    p.b = get_point<S>(r);
    p.normal = get_point<S>(r);
    p.reach = r.real<S>();
    return p;
  });
  s.pairs.skin = r.real<S>();
  s.pairs.stale = r.boolean();
  s.contacts = r.template list<dem::contact<S>>(32, [&] { return get_contact<S>(r); });
  r.expect_end();
  return s;
}

template <class ModelState>
std::vector<unsigned char> encode_model_state(const ModelState& m) {
  byte_writer w;
  w.u64(m.steps);
  breakage::breakage_stats stats = m.stats;
  breakage_stats_terms(stats, [&](unsigned long long x) { w.u64(x); });
  w.list(m.unbreakable, [&](dem::grain_id id) { w.u32(id); });
  w.list(m.with_elements, [&](dem::grain_id id) { w.u32(id); });
  return w.take();
}
template <class ModelState>
ModelState decode_model_state(const std::vector<unsigned char>& bytes, const std::string& source) {
  byte_reader r(bytes, "checkpoint '" + source + "' section breakage");
  ModelState m;
  m.steps = r.u64();
  breakage_stats_terms(m.stats, [&](unsigned long long& x) { x = r.u64(); });
  m.unbreakable = r.list<dem::grain_id>(4, [&] { return r.u32(); });
  m.with_elements = r.list<dem::grain_id>(4, [&] { return r.u32(); });
  r.expect_end();
  return m;
}

inline bool reserved_section(const std::string& name) { return name == "simulation" || name == "breakage"; }

}  // namespace detail

// The build a checkpoint of basic_simulation<Traits> belongs to: the scalar size and the traits
// type. A file of another build is refused by name.
template <class Traits>
std::string checkpoint_build() {
  using S = typename Traits::scalar_type;
  return "scalar " + std::to_string(8 * sizeof(S)) + "-bit, traits " + detail::type_name(typeid(Traits));
}

// The whole file of `sim`'s state with the program's `extra` sections (names other than
// "simulation" and "breakage").
template <class Traits>
std::vector<unsigned char> checkpoint_bytes(const basic_simulation<Traits>& sim,
                                            const checkpoint_sections& extra = {}) {
  const auto state = sim.save_state();
  checkpoint_sections all;
  all.add("simulation", detail::encode_state(state));
  if constexpr (has_model_state_v<typename Traits::breakage_model>)
    all.add("breakage", detail::encode_model_state(state.breakage));
  for (const auto& [name, b] : extra.items()) {
    if (detail::reserved_section(name) || all.find(name))
      throw invalid_parameter("checkpoint section '" + name + "': reserved or given twice");
    all.add(name, b);
  }
  return encode_checkpoint(checkpoint_build<Traits>(), all);
}

// Writes `sim`'s state (and `extra`) to `path` through path.tmp and a rename: a crash while
// writing leaves a previous file at `path` as it was. Throws io_error naming the file.
template <class Traits>
void save_checkpoint(const basic_simulation<Traits>& sim, const std::string& path,
                     const checkpoint_sections& extra = {}) {
  write_file_atomically(path, checkpoint_bytes(sim, extra));
}

// Restores `sim` from a whole file's bytes (`source` names it); returns the program's sections.
// Throws checkpoint_error (sim unchanged) for a truncated, corrupted, other-version or other-build
// file, or an inconsistent state.
template <class Traits>
checkpoint_sections restore_checkpoint(basic_simulation<Traits>& sim, const std::vector<unsigned char>& file,
                                       const std::string& source) {
  using state_type = typename basic_simulation<Traits>::state_type;
  const checkpoint_sections all = decode_checkpoint(file, checkpoint_build<Traits>(), source);
  const auto section = [&](const char* name) -> const std::vector<unsigned char>& {
    const std::vector<unsigned char>* b = all.find(name);
    if (!b) throw checkpoint_error("checkpoint '" + source + "': no section '" + name + "'");
    return *b;
  };
  state_type s = detail::decode_state<state_type>(section("simulation"), source);
  if constexpr (has_model_state_v<typename Traits::breakage_model>)
    s.breakage =
        detail::decode_model_state<model_state_t<typename Traits::breakage_model>>(section("breakage"), source);
  try {
    sim.restore_state(std::move(s));
  } catch (const invalid_parameter& e) {
    throw checkpoint_error("checkpoint '" + source + "': inconsistent state: " + e.what());
  }
  checkpoint_sections extra;
  for (const auto& [name, b] : all.items())
    if (!detail::reserved_section(name)) extra.add(name, b);
  return extra;
}

// Reads `path` into `sim` (see restore_checkpoint); io_error when it cannot be read.
template <class Traits>
checkpoint_sections load_checkpoint(basic_simulation<Traits>& sim, const std::string& path) {
  return restore_checkpoint(sim, read_whole_file(path), path);
}

}  // namespace sbfdem::io
