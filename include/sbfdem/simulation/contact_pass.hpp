#pragma once
// The contact stage of a step as the host runs it: every pair of the pair list evaluated on its own
// (contact_evaluation.hpp) under the threading policy (parallel/serial_threads.hpp), then the
// results gathered in list order (contact_gather.hpp). contact_pass owns what that needs between
// steps: one narrow-phase scratch per thread and the per-pair result slots. Each pair writes only
// its own slot and history, and every sum is taken in the gather, in list order, so the results are
// bitwise the same for any number of threads.
#include <algorithm>
#include <array>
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
    for (thread_scratch& s : scratch_) s.narrow.reserve(2 * store.max_vertices());
  }

  // The grain pairs: evaluated, then gathered in list order into the grains' forces and torques
  // (started from gravity and their user forces), `energy` and `contacts` (replaced). On one
  // thread a block of `evaluation_block` pairs at a time, gathered at once (its results stay in
  // the L1 cache). On more, in one pass on the threads, each block of `pair_block` pairs is
  // evaluated the same way, keeping per pair only what the force gather reads (pair_force) and
  // its touching pairs' records and energies in the block's own buffers; then in
  // a second pass on the threads each grain sums its own pairs in list order (the same sums) while
  // the blocks' records are copied into `contacts` and the energies summed in list order.
  template <class Model, class Threads>
  void grain_pairs(const Model& model, const Threads& threads, grain_store<S>& store,
                   const std::vector<dem::body_motion<S>>& motions, pair_list<S>& list, const point2<S>& gravity, S dt,
                   dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
    auto& pairs = list.grain_pairs();
    engulfed_ = 0;
    if (thread_count_ == 1) {
      for (dem::grain<S>& g : store.grains()) start_force(g, gravity);
      contacts.clear();
      thread_scratch& t = scratch_[0];
      for (std::size_t b = 0; b < pairs.size(); b += evaluation_block) {
        const std::size_t e = std::min(pairs.size(), b + evaluation_block);
        evaluate_grain_pairs(model, store, motions, pairs, b, e, t.narrow, dt, t.results.data());
        gather_grain_pairs(pairs, b, e, t.results.data(), store.grains(), energy, contacts);
        engulfed_ += count_engulfed(t.results.data(), e - b);
      }
      return;
    }
    const std::size_t blocks = (pairs.size() + pair_block - 1) / pair_block;
    forces_.resize(pairs.size());
    if (blocks_.size() < blocks) blocks_.resize(blocks);
    threads.for_blocks(pairs.size(), pair_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      evaluate_block(model, store, motions, pairs, begin, end, scratch_[thread], dt, blocks_[begin / pair_block]);
    });
    engulfed_ = block_offsets(blocks_, blocks, offsets_);
    contacts.resize(offsets_[blocks]);
    const typename pair_list<S>::incidence& incident = list.grain_incidence(store.size());
    // Work items: 0 sums the energies (in list order, one chain), [1, 1 + grain_blocks) gather
    // blocks of grains, then one per pair block copies its records.
    const std::size_t grain_blocks = (store.size() + grain_block - 1) / grain_block;
    threads.for_blocks(1 + grain_blocks + blocks, 1, [&](std::size_t item, std::size_t, std::size_t) {
      if (item == 0) {
        sum_block_energies(blocks_, blocks, energy);
      } else if (item <= grain_blocks) {
        const std::size_t begin = (item - 1) * grain_block;
        gather_grain_forces(incident, begin, std::min(store.size(), begin + grain_block), forces_.data(), gravity,
                            store.grains());
      } else {
        const std::size_t b = item - 1 - grain_blocks;
        std::copy(blocks_[b].records.begin(), blocks_[b].records.end(), contacts.begin() + offsets_[b]);
      }
    });
  }

  // The engulfed contacts (dem::contact::engulfed) of the last grain_pairs and wall_pairs.
  std::size_t engulfed_contacts() const noexcept { return engulfed_; }

  // The grain–wall pairs of this step (found here, pair_list::find_wall_pairs): evaluated, gathered
  // wall by wall into the grains' and the walls' forces, `energy` and `contacts`; the touching ones'
  // histories are kept for the next step.
  template <class Model, class Threads>
  void wall_pairs(const Model& model, const Threads& threads, grain_store<S>& store, std::vector<dem::wall<S>>& walls,
                  const std::vector<dem::body_motion<S>>& motions, pair_list<S>& list, S dt,
                  dem::energy_account<S>& energy, std::vector<dem::contact<S>>& contacts) {
    list.find_wall_pairs(store, walls);
    wall_results_.resize(list.wall_pairs().size());
    threads.for_blocks(wall_results_.size(), wall_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      evaluate_wall_pairs(model, store, walls, motions, list, begin, end, scratch_[thread].narrow, dt, wall_results_);
    });
    gather_wall_pairs(list, wall_results_, store.grains(), walls, energy, contacts);
    engulfed_ += count_engulfed(wall_results_.data(), wall_results_.size());
    list.keep_touching_walls();
  }

 private:
  // On one thread, grain pairs evaluated before their results are gathered: few enough that the
  // results stay in the L1 cache. Measured on the DEM pile (bench_dem step/1000, callgrind, D1
  // misses): 72.7e6 (8), 73.5e6 (16), 75.7e6 (32), 80.1e6 (64) and 89.4e6 (all at once); 16 has
  // the fewest instructions of the first three. On more threads, the same within each pair block.
  static constexpr std::size_t evaluation_block = 16;
  // The pairs per block the threads share (parallel/serial_threads.hpp).
  static constexpr std::size_t pair_block = 256;
  // The wall pairs per block: a pile or a box has a few hundred, too few for blocks of 256 to
  // reach a second thread (0.6 % of a 2-thread step at N = 1e4 ran on one, benchmarks/RESULTS.md).
  static constexpr std::size_t wall_block = 32;
  // The grains per block of the gather.
  static constexpr std::size_t grain_block = 512;

  // One thread's scratch, on cache lines of its own (no false sharing between threads).
  struct alignas(64) thread_scratch {
    dem::overlap_scratch<S> narrow;
    std::array<dem::contact_result<S>, evaluation_block> results;
  };

  static std::size_t count_engulfed(const dem::contact_result<S>* results, std::size_t n) {
    std::size_t c = 0;
    for (std::size_t k = 0; k < n; ++k) c += results[k].touching && results[k].record.engulfed ? 1 : 0;
    return c;
  }

  static void start_force(dem::grain<S>& g, const point2<S>& gravity) {
    g.force = g.mass * gravity + g.external_force;
    g.torque = g.external_torque;
  }

  // Grain pairs [begin, end) on one thread: pair_force per pair into forces_, the touching pairs'
  // records and energies into `out`.
  template <class Model>
  void evaluate_block(const Model& model, const grain_store<S>& store, const std::vector<dem::body_motion<S>>& motions,
                      std::vector<typename pair_list<S>::grain_pair>& pairs, std::size_t begin, std::size_t end,
                      thread_scratch& t, S dt, pair_block_output<S>& out) {
    out.clear();
    for (std::size_t b = begin; b < end; b += evaluation_block) {
      const std::size_t e = std::min(end, b + evaluation_block);
      evaluate_grain_pairs(model, store, motions, pairs, b, e, t.narrow, dt, t.results.data());
      for (std::size_t k = b; k < e; ++k) {
        const dem::contact_result<S>& r = t.results[k - b];
        pair_force<S>& f = forces_[k];
        f.touching = r.touching;
        if (!r.touching) continue;
        f.force = r.record.force();
        f.torque_first = r.torque_first;
        f.torque_second = r.torque_second;
        out.add(r);
      }
    }
  }

  std::size_t thread_count_ = 1, engulfed_ = 0;
  std::vector<thread_scratch> scratch_;               // one per thread
  std::vector<pair_force<S>> forces_;                 // one per grain pair (more than one thread)
  std::vector<pair_block_output<S>> blocks_;          // one per pair block (more than one thread)
  std::vector<std::size_t> offsets_;                  // each block's first place in the contact list
  std::vector<dem::contact_result<S>> wall_results_;  // one per wall pair
};

}  // namespace sbfdem
