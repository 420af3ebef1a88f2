#pragma once
// The evaluation stage of the host: every pair of the pair list on its own (dem/pair_contact.hpp),
// each writing only its own result and history, so the loops below run on any range of pairs and
// the host splits them among threads (a scratch buffer per thread, parallel/serial_threads.hpp);
// contact_gather.hpp then sums the results in order.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "sbfdem/dem/friction.hpp"
#include "sbfdem/dem/integrator.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/simulation/grain_store.hpp"
#include "sbfdem/simulation/pair_list.hpp"

namespace sbfdem {

// A grain's motion at the force evaluation (the integrator's velocity estimate at dt).
template <class S, class Integrator>
dem::body_motion<S> motion_of(const dem::grain<S>& g, const Integrator& integrator, S dt) {
  const dem::velocity_pair<S> e = integrator.velocity_estimate(g, dt);
  return {g.position, g.velocity, e.linear, g.angular_velocity, e.angular, g.mass};
}

// Every grain's motion_of, by dense index.
template <class S, class Integrator>
void grain_motions(const grain_store<S>& store, const Integrator& integrator, S dt,
                   std::vector<dem::body_motion<S>>& out) {
  out.resize(store.size());
  for (std::size_t i = 0; i < store.size(); ++i) out[i] = motion_of(store[i], integrator, dt);
}

// One result per candidate grain pair of pairs[begin, end): results[k - begin] for pairs[k].
template <class S, class Model>
void evaluate_grain_pairs(const Model& model, const grain_store<S>& store,
                          const std::vector<dem::body_motion<S>>& motions,
                          std::vector<typename pair_list<S>::grain_pair>& pairs, std::size_t begin, std::size_t end,
                          dem::overlap_scratch<S>& scratch, S dt, dem::contact_result<S>* results) {
  for (std::size_t k = begin; k < end; ++k) {
    auto& p = pairs[k];
    dem::contact_result<S>& r = results[k - begin];
    if (!dem::evaluate_grain_pair(model, store.view(p.first), store.view(p.second), motions[p.first], motions[p.second],
                                  p.history, scratch, dt, r))
      continue;
    r.record.first = {dem::body_kind::grain, store[p.first].id};
    r.record.second = {dem::body_kind::grain, store[p.second].id};
  }
}

// One result per grain–wall pair k of list.wall_pairs()[begin, end): results[k] (the caller sizes
// `results` to every wall pair). A wall of its own friction coefficient (>= 0) uses the model's
// friction with that coefficient.
template <class S, class Model>
void evaluate_wall_pairs(const Model& model, const grain_store<S>& store, const std::vector<dem::wall<S>>& walls,
                         const std::vector<dem::body_motion<S>>& motions, pair_list<S>& list, std::size_t begin,
                         std::size_t end, dem::overlap_scratch<S>& scratch, S dt,
                         std::vector<dem::contact_result<S>>& results) {
  auto& pairs = list.wall_pairs();
  for (std::size_t k = begin; k < end;) {  // the pairs of one wall at a time
    const std::size_t w = pairs[k].wall, stop = std::min(end, list.wall_begin(w + 1));
    const dem::wall<S>& wall = walls[w];
    const dem::wall_view<S> wv = wall.view();
    const dem::body_motion<S> wm{wall.a, wall.velocity, wall.velocity, S(0), S(0), S(0)};
    const auto friction = wall.friction_coefficient >= 0
                              ? dem::with_friction_coefficient(model.friction, wall.friction_coefficient)
                              : model.friction;
    for (; k < stop; ++k) {
      auto& p = pairs[k];
      dem::contact_result<S>& r = results[k];
      if (!dem::evaluate_grain_wall(model, friction, store.view(p.grain), wv, motions[p.grain], wm, p.history, scratch,
                                    dt, r))
        continue;
      r.record.first = {dem::body_kind::grain, store[p.grain].id};
      r.record.second = {dem::body_kind::wall, wall.id};
    }
  }
}

}  // namespace sbfdem
