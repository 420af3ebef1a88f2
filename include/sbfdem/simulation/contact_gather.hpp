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

// Adds a pair's energy terms (a contact_result or pair_energy): its elastic energy to the
// account's (zeroed by the caller before the gather: they hold the energy stored now), its
// dissipation to the running totals.
template <class S, class Terms>
void add_energy(dem::energy_account<S>& e, const Terms& r) {
  e.dissipated_friction += r.dissipated_friction;
  e.dissipated_damping += r.dissipated_damping;
  e.elastic_normal += r.elastic_normal;
  e.elastic_tangential += r.elastic_tangential;
}

// What the grain-by-grain gather reads of a pair's result (40 bytes of the 176 of a
// contact_result): the force on the first grain and the torques.
template <class S>
struct pair_force {
  point2<S> force = point2<S>::Zero();
  S torque_first = 0, torque_second = 0;
  bool touching = false;
};

// A touching pair's energy terms, as contact_result holds them.
template <class S>
struct pair_energy {
  S elastic_normal = 0, elastic_tangential = 0, dissipated_friction = 0, dissipated_damping = 0;
};

// One block of the pair list on more than one thread: its touching pairs' records and energy
// terms, in list order, and how many of them are engulfed contacts.
template <class S>
struct pair_block_output {
  std::vector<dem::contact<S>> records;
  std::vector<pair_energy<S>> energies;
  std::size_t engulfed = 0;
  void clear() {
    records.clear();
    energies.clear();
    engulfed = 0;
  }
  void add(const dem::contact_result<S>& r) {
    records.push_back(r.record);
    energies.push_back({r.elastic_normal, r.elastic_tangential, r.dissipated_friction, r.dissipated_damping});
    engulfed += r.record.engulfed ? 1 : 0;
  }
};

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
// starts from gravity and its user force (as contact_pass does on one thread) and adds the forces
// of its own pairs in list order (pair_list::incidence), the same operations in the same order as
// that and gather_grain_pairs, so the same bits; grains are independent, so any range of
// them runs on its own thread. forces[k] belongs to the k-th pair.
template <class S>
void gather_grain_forces(const typename pair_list<S>::incidence& incident, std::size_t begin, std::size_t end,
                         const pair_force<S>* forces, const point2<S>& gravity, std::vector<dem::grain<S>>& grains) {
  for (std::size_t i = begin; i < end; ++i) {
    dem::grain<S>& g = grains[i];
    point2<S> force = g.mass * gravity + g.external_force;
    S torque = g.external_torque;
    for (std::uint32_t j = incident.begin[i]; j < incident.begin[i + 1]; ++j) {
      const std::uint32_t entry = incident.pairs[j];
      const pair_force<S>& r = forces[entry >> 1];
      if (!r.touching) continue;
      if ((entry & 1) == 0) {  // grain i is the pair's first
        force += r.force;
        torque += r.torque_first;
      } else {
        force -= r.force;
        torque += r.torque_second;
      }
    }
    g.force = force;
    g.torque = torque;
  }
}

// Each of the first `count` blocks' first place in the contact list, offsets[b] for blocks[b] (the
// total at offsets[count]); returns their engulfed contacts.
template <class S>
std::size_t block_offsets(const std::vector<pair_block_output<S>>& blocks, std::size_t count,
                          std::vector<std::size_t>& offsets) {
  offsets.resize(count + 1);
  offsets[0] = 0;
  std::size_t engulfed = 0;
  for (std::size_t b = 0; b < count; ++b) {
    offsets[b + 1] = offsets[b] + blocks[b].records.size();
    engulfed += blocks[b].engulfed;
  }
  return engulfed;
}

// The energies of gather_grain_pairs for the first `count` blocks, in list order (block by block).
template <class S>
void sum_block_energies(const std::vector<pair_block_output<S>>& blocks, std::size_t count,
                        dem::energy_account<S>& energy) {
  for (std::size_t b = 0; b < count; ++b)
    for (const pair_energy<S>& e : blocks[b].energies) add_energy(energy, e);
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
