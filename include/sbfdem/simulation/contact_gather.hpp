#pragma once
// The gather after the per-pair evaluation (dem/pair_contact.hpp): the results are summed in one
// fixed order, grain pairs in pair-list order, then wall pairs wall by wall, into the grains'
// forces and torques, the walls' forces, the contact energies and the public contact list. The
// order of every floating-point sum is that of the lists, never that of the evaluation, so results
// are bitwise the same however the evaluation is scheduled.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/simulation/pair_list.hpp"

namespace sbfdem {

// Adds a pair's energy terms: its elastic energy to the account's (zeroed by the caller before
// the gather: they hold the energy stored now), its dissipation to the running totals.
template <class S>
void add_energy(dem::energy_account<S>& e, const dem::contact_result<S>& r) {
  e.dissipated_friction += r.dissipated_friction;
  e.dissipated_damping += r.dissipated_damping;
  e.elastic_normal += r.elastic_normal;
  e.elastic_tangential += r.elastic_tangential;
}

// Grain pairs[begin, end): results[k - begin] belongs to pairs[k].
template <class S>
void gather_grain_pairs(const std::vector<typename pair_list<S>::grain_pair>& pairs, std::size_t begin, std::size_t end,
                        const dem::contact_result<S>* results, std::vector<dem::grain<S>>& grains,
                        dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
  for (std::size_t k = begin; k < end; ++k) {
    const dem::contact_result<S>& r = results[k - begin];
    if (!r.touching) continue;
    dem::grain<S>& a = grains[pairs[k].first];
    dem::grain<S>& b = grains[pairs[k].second];
    const point2<S> f = r.record.force();
    a.force += f;
    a.torque += r.torque_first;
    b.force -= f;
    b.torque += r.torque_second;
    add_energy(energy, r);
    contacts.push_back(r.record);
  }
}

// The grains' side of gather_grain_pairs, grain by grain (dense indices [begin, end)): each grain
// adds the results of its own pairs in list order (pair_list::incidence), the same operations in
// the same order as gather_grain_pairs, so the same bits; grains are independent, so any range of
// them runs on its own thread. results[k] belongs to pairs[k].
template <class S>
void gather_grain_forces(const std::vector<typename pair_list<S>::grain_pair>& pairs,
                         const typename pair_list<S>::incidence& incident, std::size_t begin, std::size_t end,
                         const dem::contact_result<S>* results, std::vector<dem::grain<S>>& grains) {
  for (std::size_t i = begin; i < end; ++i) {
    dem::grain<S>& g = grains[i];
    for (std::uint32_t j = incident.begin[i]; j < incident.begin[i + 1]; ++j) {
      const std::uint32_t k = incident.pairs[j];
      const dem::contact_result<S>& r = results[k];
      if (!r.touching) continue;
      if (pairs[k].first == i) {
        g.force += r.record.force();
        g.torque += r.torque_first;
      } else {
        g.force -= r.record.force();
        g.torque += r.torque_second;
      }
    }
  }
}

// The rest of gather_grain_pairs, in list order: the energies and the contact list.
template <class S>
void gather_grain_records(std::size_t count, const dem::contact_result<S>* results, dem::energy_account<S>& energy,
                          std::vector<dem::contact<S>>& contacts) {
  for (std::size_t k = 0; k < count; ++k) {
    const dem::contact_result<S>& r = results[k];
    if (!r.touching) continue;
    add_energy(energy, r);
    contacts.push_back(r.record);
  }
}

// Wall pairs: result k belongs to list.wall_pairs()[k]; each wall's force, normal force and
// contact count are set afresh.
template <class S>
void gather_wall_pairs(const pair_list<S>& list, const std::vector<dem::contact_result<S>>& results,
                       std::vector<dem::grain<S>>& grains, std::vector<dem::wall<S>>& walls,
                       dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
  for (std::size_t w = 0; w < walls.size(); ++w) {
    dem::wall<S>& wall = walls[w];
    wall.force.setZero();
    wall.contacts = 0;
    for (std::size_t k = list.wall_begin(w); k < list.wall_begin(w + 1); ++k) {
      const dem::contact_result<S>& r = results[k];
      if (!r.touching) continue;
      dem::grain<S>& g = grains[list.wall_pairs()[k].grain];
      const point2<S> f = r.record.force();
      g.force += f;
      g.torque += r.torque_first;
      wall.force -= f;
      ++wall.contacts;
      add_energy(energy, r);
      contacts.push_back(r.record);
    }
    wall.normal_force = -wall.force.dot(wall.normal());
  }
}

}  // namespace sbfdem
