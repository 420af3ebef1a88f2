#pragma once
// What `sbfdem run` reports: the summary (steps, time step decisions, contacts, energy account and
// balance, momentum, walls, warnings, breakage counts, state hash) and the rows of states.csv and
// walls.csv (README, "Scene runner").
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "breakage_input.hpp"
#include "hash_text.hpp"
#include "sbfdem/breakage/model.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/io/breakage_log.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/simulation/simulation.hpp"
#include "threads_option.hpp"

namespace sbfdem_cli::run {

using json = nlohmann::ordered_json;  // keeps the summary in the order written
using sbfdem::vec2;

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
// `deformation`: the deformable grains' energy now, with the released (0 for rigid grains, which
// start and stay undeformed).
inline json balance_json(const sbfdem::dem::energy_account<double>& e0, const sbfdem::dem::energy_account<double>& e,
                         double deformation = 0) {
  const double scale = e0.kinetic() + e0.elastic() + e.kinetic() + e.elastic() + std::abs(e.work_gravity) +
                       std::abs(e.work_walls) + std::abs(e.work_external) + e.dissipated_friction +
                       e.dissipated_damping + deformation;
  const double total = e.total() + deformation, err = total - e0.total();
  return {{"initial_total", e0.total()},
          {"final_total", total},
          {"error", err},
          {"relative_error", scale > 0 ? err / scale : 0.0}};
}

template <class Sim>
void write_states(sbfdem::io::csv_writer& out, const Sim& sim, std::uint64_t step) {
  for (const auto& g : sim.grains())
    out.row({double(step), sim.time(), double(g.id), g.position.x(), g.position.y(), g.angle, g.velocity.x(),
             g.velocity.y(), g.angular_velocity, g.force.x(), g.force.y(), g.torque, double(g.material_id)});
}

template <class Sim>
void write_walls(sbfdem::io::csv_writer& out, const Sim& sim, std::uint64_t step) {
  for (const auto& w : sim.walls())
    out.row({double(step), sim.time(), double(w.id), w.a.x(), w.a.y(), w.b.x(), w.b.y(), w.velocity.x(), w.velocity.y(),
             w.force.x(), w.force.y(), w.normal_force, double(w.contacts)});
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
  static const char* const reasons[] = {"split",     "below_comminution_limit", "misses", "sliver", "sharp_angle",
                                        "short_edge"};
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

// A deformable scene's deformation (docs/method.md §5.4): the grains' strain and deformation kinetic
// energy, what splits and removals released, and the energy balance with them.
template <class Sim>
json deformation_json(const Sim& sim, const sbfdem::dem::energy_account<double>& e0) {
  const sbfdem::deformation_energy d = sim.body_energy(), r = sim.body().released_energy();
  return {{"strain_energy", d.strain},
          {"kinetic_energy", d.kinetic},
          {"released_energy", r.total()},
          {"energy_balance", balance_json(e0, sim.energy(), d.total() + r.total())}};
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
  json summary = {{"steps", sim.stats().steps},
                  {"threads", sbfdem::cli::threads_in_use()},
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
  if constexpr (Sim::deformable) summary["deformation"] = deformation_json(sim, e0);
  return summary;
}

}  // namespace sbfdem_cli::run
