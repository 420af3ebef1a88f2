#pragma once
// The whole state of a simulation host as a value (basic_simulation::save_state), from which
// restore_state() continues bit for bit as if never stopped: the parameters (Δt as the host last
// set it), time, counters, energy account, the grain store, the walls with their servo state, the
// pair list with every contact's friction history, the contacts of the last evaluation, the
// breakage model's state and the body model's (deformable grains' deformations). io/checkpoint.hpp writes it to a file. Everything else of the host
// (world vertices, the critical-step cache, scratch) is derived from these on restore; observers
// and the profiler are not state (the program registers its observers again). restore_parts
// rebuilds the host's parts from a state aside, each checked, for an all-or-nothing restore.
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/simulation/grain_store.hpp"
#include "sbfdem/simulation/observers.hpp"
#include "sbfdem/simulation/pair_list.hpp"
#include "sbfdem/simulation/wall_set.hpp"

namespace sbfdem {

// The state of a breakage model that has none (no_breakage, or a model without save_state()).
struct no_model_state {};

namespace detail {
template <class M>
using model_state_type_t = typename M::state_type;
template <class M, bool = is_detected_v<model_state_type_t, M>>
struct model_state_of {
  using type = no_model_state;
};
template <class M>
struct model_state_of<M, true> {
  using type = typename M::state_type;
};
}  // namespace detail

// M::state_type for a breakage model with state (save_state() / restore_state()), else
// no_model_state.
template <class M>
using model_state_t = typename detail::model_state_of<M>::type;
template <class M>
inline constexpr bool has_model_state_v = !std::is_same_v<model_state_t<M>, no_model_state>;

// BodyState: the body model's (body::deformable::state_type for deformable grains; no_model_state
// for rigid ones).
template <class S, class Params, class ModelState, class BodyState = no_model_state>
struct simulation_state {
  Params params{};
  S time = 0;
  S max_moved = 0;            // the most any grain may have moved since the last pair rebuild
  bool forces_valid = false;  // false: the next step evaluates the forces first
  simulation_stats stats{};
  dem::energy_account<S> energy{};  // running work and dissipation, elastic energy of the last evaluation
  typename grain_store<S>::state grains{};
  std::vector<dem::wall<S>> walls;
  typename pair_list<S>::state pairs{};
  std::vector<dem::contact<S>> contacts;  // of the last evaluation (read by breakage and output)
  ModelState breakage{};
  BodyState body{};
};

// The host's parts with state of their own, rebuilt from a simulation_state.
template <class S>
struct simulation_parts {
  grain_store<S> grains;
  pair_list<S> pairs;
  wall_set<S> walls;
};

// The parts of `s` (its grains, pairs and walls moved out of it), each checked: throws
// invalid_parameter for an inconsistent state, before anything of the host changes.
template <class S, class Params, class ModelState, class BodyState>
simulation_parts<S> restore_parts(simulation_state<S, Params, ModelState, BodyState>& s) {
  simulation_parts<S> parts;
  parts.grains.restore(std::move(s.grains));
  parts.pairs.restore(std::move(s.pairs), parts.grains.size());
  parts.walls.restore(std::move(s.walls));
  return parts;
}

}  // namespace sbfdem
