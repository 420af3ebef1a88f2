#pragma once
// The contact stage of a step as the host runs it: every pair of the pair list evaluated on its own
// (contact_evaluation.hpp) under the threading policy (parallel/serial_threads.hpp), then the
// results gathered in list order (contact_gather.hpp). contact_pass owns what that needs between
// steps: one narrow-phase scratch per thread and the per-pair result slots. Each pair writes only
// its own slot and history, and every sum is taken in the gather, in list order, so the results are
// bitwise the same for any number of threads.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/simulation/contact_evaluation.hpp"
#include "sbfdem/simulation/contact_gather.hpp"
#include "sbfdem/simulation/grain_store.hpp"
#include "sbfdem/simulation/pair_list.hpp"

namespace sbfdem {

template <class S>
class contact_pass {
 public:
  // One scratch per thread of `threads`, each big enough for the largest pair of `store`.
  template <class Threads>
  void prepare(const Threads& threads, const grain_store<S>& store) {
    thread_count_ = threads.thread_count();
    if (scratch_.size() < thread_count_) scratch_.resize(thread_count_);
    for (dem::overlap_scratch<S>& s : scratch_) s.reserve(2 * store.max_vertices());
  }

  // The grain pairs: evaluated, then gathered in list order into the grains' forces and torques,
  // `energy` and `contacts`. On one thread a block of `evaluation_block` pairs at a time (its results
  // stay in the L1 cache); on more every pair first, then the forces grain by grain on the threads
  // (each grain its own pairs in list order: the same sums) and the energies and contact list.
  template <class Model, class Threads>
  void grain_pairs(const Model& model, const Threads& threads, grain_store<S>& store,
                   const std::vector<dem::body_motion<S>>& motions, pair_list<S>& list, S dt,
                   dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
    auto& pairs = list.grain_pairs();
    if (thread_count_ == 1) {
      grain_results_.resize(evaluation_block);
      for (std::size_t b = 0; b < pairs.size(); b += evaluation_block) {
        const std::size_t e = std::min(pairs.size(), b + evaluation_block);
        evaluate_grain_pairs(model, store, motions, pairs, b, e, scratch_[0], dt, grain_results_.data());
        gather_grain_pairs(pairs, b, e, grain_results_.data(), store.grains(), energy, contacts);
      }
      return;
    }
    grain_results_.resize(pairs.size());
    threads.for_blocks(pairs.size(), pair_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      evaluate_grain_pairs(model, store, motions, pairs, begin, end, scratch_[thread], dt,
                           grain_results_.data() + begin);
    });
    const typename pair_list<S>::incidence& incident = list.grain_incidence(store.size());
    threads.for_blocks(store.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      gather_grain_forces(pairs, incident, begin, end, grain_results_.data(), store.grains());
    });
    gather_grain_records(pairs.size(), grain_results_.data(), energy, contacts);
  }

  // The grain–wall pairs of this step (found here, pair_list::find_wall_pairs): evaluated, gathered
  // wall by wall into the grains' and the walls' forces, `energy` and `contacts`; the touching ones'
  // histories are kept for the next step.
  template <class Model, class Threads>
  void wall_pairs(const Model& model, const Threads& threads, grain_store<S>& store, std::vector<dem::wall<S>>& walls,
                  const std::vector<dem::body_motion<S>>& motions, pair_list<S>& list, S dt,
                  dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
    list.find_wall_pairs(store, walls);
    wall_results_.resize(list.wall_pairs().size());
    threads.for_blocks(wall_results_.size(), pair_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      evaluate_wall_pairs(model, store, walls, motions, list, begin, end, scratch_[thread], dt, wall_results_);
    });
    gather_wall_pairs(list, wall_results_, store.grains(), walls, energy, contacts);
    list.keep_touching_walls();
  }

 private:
  // On one thread, grain pairs evaluated before their results are gathered: few enough that the
  // results stay in the L1 cache. Measured on the DEM pile (bench_dem step/1000, callgrind, D1
  // misses): 72.7e6 (8), 73.5e6 (16), 75.7e6 (32), 80.1e6 (64) and 89.4e6 (all at once); 16 has
  // the fewest instructions of the first three. On more threads every pair is evaluated first.
  static constexpr std::size_t evaluation_block = 16;
  // The pairs per block the threads share (parallel/serial_threads.hpp).
  static constexpr std::size_t pair_block = 256;
  // The grains per block of the gather.
  static constexpr std::size_t grain_block = 512;

  std::size_t thread_count_ = 1;
  std::vector<dem::overlap_scratch<S>> scratch_;                      // one per thread
  std::vector<dem::contact_result<S>> grain_results_, wall_results_;  // one per pair
};

}  // namespace sbfdem
