#pragma once
// The bytes of a simulation's state (simulation/state.hpp) in a checkpoint: the sections
// "simulation" (encode_state / decode_state), "breakage" (encode_model_state /
// decode_model_state) and "body" (encode_body_state / decode_body_state), each a field list per state struct read and written by the same function
// (checkpoint_fields.hpp). Numbers are stored exactly (IEEE bits, little-endian). A decode refuses
// (checkpoint_error naming the source and the section) a section that is truncated, holds a value
// no writer writes (a flag that is neither 0 nor 1, an unknown kind, a polygon of fewer than 3
// vertices) or has bytes left over; whether the decoded state is consistent is the host's check
// (basic_simulation::restore_state). io/checkpoint.hpp puts the sections in a file.
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/io/binary_codec.hpp"
#include "sbfdem/io/checkpoint_fields.hpp"

namespace sbfdem::io {

namespace detail {

// Each field list below takes its struct const to write and mutable to read.

template <class C, class Grain>
void grain_fields(C& c, Grain& g) {
  c(g.id);
  c.polygon(g.body_shape,
            [&](std::size_t n) { return "grain " + std::to_string(g.id) + " has " + std::to_string(n) + " vertices"; });
  c(g.position), c(g.angle), c(g.velocity), c(g.angular_velocity);
  c(g.density), c(g.mass), c(g.inertia), c(g.material_id), c(g.radius), c(g.inradius);
  c(g.force), c(g.torque), c(g.acceleration), c(g.angular_acceleration);
  c(g.external_force), c(g.external_torque);
}

template <class C, class Wall>
void wall_fields(C& c, Wall& w) {
  c(w.id);
  c.choice(w.kind, 2, "a wall kind");
  c(w.a), c(w.b);
  c.choice(w.control, 2, "a wall control");
  c(w.velocity);
  c(w.servo.target_stress), c(w.servo.stress_length), c(w.servo.gain), c(w.servo.max_speed);
  c(w.friction_coefficient), c(w.force), c(w.normal_force), c(w.contacts);
}

template <class C, class History>
void history_fields(C& c, History& h) {
  c(h.spring), c(h.point), c(h.touching);
}

template <class C, class Body>
void body_fields(C& c, Body& b) {
  c.choice(b.kind, 2, "a contact body kind");
  c(b.id);
}

template <class C, class Contact>
void contact_fields(C& c, Contact& x) {
  body_fields(c, x.first);
  body_fields(c, x.second);
  c(x.point), c(x.normal), c(x.normal_force), c(x.tangential_force);
  c(x.overlap), c(x.length), c(x.stiffness), c(x.engulfed);
}

// The energy account's terms and the host's counters, in declaration order.
template <class C, class Energy>
void energy_fields(C& c, Energy& e) {
  for (auto* x : {&e.kinetic_translational, &e.kinetic_rotational, &e.elastic_normal, &e.elastic_tangential,
                  &e.work_gravity, &e.work_walls, &e.work_external, &e.dissipated_friction, &e.dissipated_damping})
    c(*x);
}
template <class C, class Stats>
void stats_fields(C& c, Stats& s) {
  for (auto* x :
       {&s.steps, &s.force_evaluations, &s.broad_phase_rebuilds, &s.narrow_phase_tests, &s.candidate_pairs, &s.contacts,
        &s.engulfed_contacts, &s.engulfed_pushes, &s.grains_added, &s.grains_removed, &s.time_step_reductions})
    c(*x);
}
template <class C, class Stats>
void breakage_stats_fields(C& c, Stats& s) {
  for (auto* x : {&s.checks, &s.elements_built, &s.element_failures, &s.stress_evaluations, &s.criterion_hits,
                  &s.events, &s.no_cut, &s.refused_time_step, &s.time_step_reductions, &s.marked_unbreakable})
    c(*x);
  c(s.refused), c(s.rule_refused), c(s.splits_by_cut);
}

// simulation_params: the host's own fields, then the contact model's described ones.
template <class C, class Params>
void params_fields(C& c, Params& p) {
  c(p.time_step), c(p.gravity), c(p.skin), c(p.time_step_safety), c(p.auto_time_step);
  c.described(p.contact);
}

// The pair list's state (simulation/pair_list.hpp).
template <class C, class Pairs>
void pairs_fields(C& c, Pairs& s) {
  using S = decltype(s.skin);
  c.list(s.grain_pairs, 16, [](auto& cc, auto& p) {
    cc(p.key), cc(p.first), cc(p.second);
    history_fields(cc, p.history);
  });
  c.list(s.wall_histories, 8, [](auto& cc, auto& h) {
    cc(h.key);
    history_fields(cc, h.history);
  });
  c(s.wall_candidates), c(s.wall_candidate_begin);
  c.list(s.wall_poses, 7 * sizeof(S), [](auto& cc, auto& p) { cc(p.a), cc(p.b), cc(p.normal), cc(p.reach); });
  c(s.skin), c(s.stale);
}

// The whole simulation_state but the breakage model's (its own section).
template <class C, class State>
void state_fields(C& c, State& s) {
  params_fields(c, s.params);
  c(s.time), c(s.max_moved), c(s.forces_valid);
  stats_fields(c, s.stats);
  energy_fields(c, s.energy);
  c.list(s.grains.grains, 64, [](auto& cc, auto& g) { grain_fields(cc, g); });
  c(s.grains.reference_positions), c(s.grains.reference_angles), c(s.grains.next_id), c(s.grains.max_vertices);
  c.list(s.walls, 64, [](auto& cc, auto& w) { wall_fields(cc, w); });
  pairs_fields(c, s.pairs);
  c.list(s.contacts, 32, [](auto& cc, auto& x) { contact_fields(cc, x); });
}

// stress_breakage::state_type (breakage/model.hpp).
template <class C, class ModelState>
void model_state_fields(C& c, ModelState& m) {
  c(m.steps);
  breakage_stats_fields(c, m.stats);
  c(m.unbreakable), c(m.with_elements);
}

// body::deformable::state_type (body/deformable.hpp): each grain's deformation, the released energy.
template <class C, class BodyState>
void body_state_fields(C& c, BodyState& b) {
  c.list(b.grains, 28, [](auto& cc, auto& g) { cc(g.id), cc(g.displacement), cc(g.velocity), cc(g.acceleration); });
  c(b.released_strain), c(b.released_kinetic);
}

}  // namespace detail

// The "simulation" section of a state.
template <class State>
std::vector<unsigned char> encode_state(const State& s) {
  return encode_section(s, [](auto& c, auto& v) { detail::state_fields(c, v); });
}
// Throws checkpoint_error naming `source` for bytes that are not such a section.
template <class State>
State decode_state(const std::vector<unsigned char>& bytes, const std::string& source) {
  return decode_section<State>(bytes, "checkpoint '" + source + "' section simulation",
                               [](auto& c, auto& v) { detail::state_fields(c, v); });
}

// The "breakage" section: a breakage model's state.
template <class ModelState>
std::vector<unsigned char> encode_model_state(const ModelState& m) {
  return encode_section(m, [](auto& c, auto& v) { detail::model_state_fields(c, v); });
}
template <class ModelState>
ModelState decode_model_state(const std::vector<unsigned char>& bytes, const std::string& source) {
  return decode_section<ModelState>(bytes, "checkpoint '" + source + "' section breakage",
                                    [](auto& c, auto& v) { detail::model_state_fields(c, v); });
}

// The "body" section: a body model's state (deformable grains).
template <class BodyState>
std::vector<unsigned char> encode_body_state(const BodyState& b) {
  return encode_section(b, [](auto& c, auto& v) { detail::body_state_fields(c, v); });
}
template <class BodyState>
BodyState decode_body_state(const std::vector<unsigned char>& bytes, const std::string& source) {
  return decode_section<BodyState>(bytes, "checkpoint '" + source + "' section body",
                                   [](auto& c, auto& v) { detail::body_state_fields(c, v); });
}

}  // namespace sbfdem::io
