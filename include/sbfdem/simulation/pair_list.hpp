#pragma once
// The pair list of the host: the candidate grain pairs of the broad phase (a Verlet list: boxes
// inflated by the skin, rebuilt when a grain may have moved half the skin or grains were added or
// removed), each with its contact history, carried over a rebuild by key; the grain–wall pairs of
// the step (every grain whose bounding circle reaches a wall, searched among the wall's
// candidates of the last rebuild: the grains within the skin of it), their histories kept while
// they touch; and the hand-over of a split grain's histories to its children. A rebuild changes no
// result: every pair that touches is a candidate, and the pairs are kept in key order.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/simulation/grain_store.hpp"

namespace sbfdem {

template <class S>
class pair_list {
 public:
  using grain_id = dem::grain_id;
  using history_type = dem::contact_history<S>;

  // A candidate pair of grains (dense indices, first = the lower id) and its history.
  struct grain_pair {
    std::uint64_t key = 0;
    std::uint32_t first = 0, second = 0;
    history_type history{};
  };
  // A grain near a wall this step (dense indices) and its history.
  struct wall_pair {
    std::uint64_t key = 0;
    std::uint32_t wall = 0, grain = 0;
    history_type history{};
  };

  // A touching grain–wall pair's history, by key, kept from one step to the next.
  struct keyed_history {
    std::uint64_t key = 0;
    history_type history{};
  };
  // A wall's pose at the rebuild, and the farthest grain centre from its ends then.
  struct wall_pose {
    point2<S> a, b, normal;
    S reach = 0;
  };
  // What a checkpoint keeps (io/checkpoint.hpp): the candidate pairs with their histories, the
  // touching wall histories, the walls' candidates and poses of the last rebuild (a resumed run
  // rebuilds when the original did), the skin and whether a rebuild is due. The rest is per-step
  // scratch.
  struct state {
    std::vector<grain_pair> grain_pairs;
    std::vector<keyed_history> wall_histories;
    std::vector<std::uint32_t> wall_candidates;  // wall k's: [candidate_begin[k], candidate_begin[k + 1])
    std::vector<std::size_t> wall_candidate_begin{0};
    std::vector<wall_pose> wall_poses;  // one per wall of the rebuild
    S skin = 0;
    bool stale = true;
  };
  state save() const {
    return {pairs_, touching_walls_, candidates_of_walls_, candidate_begin_, wall_poses_, skin_, stale_};
  }
  // Replaces the list by `s`, whose dense indices refer to a store of `grains` grains; throws
  // invalid_parameter, leaving the list unchanged, when `s` is inconsistent.
  void restore(state s, std::size_t grains) {
    for (const grain_pair& p : s.grain_pairs)
      if (p.first >= grains || p.second >= grains)
        throw invalid_parameter("pair list state: a pair refers to grain index " +
                                std::to_string(std::max(p.first, p.second)) + " of " + std::to_string(grains));
    if (!std::is_sorted(s.grain_pairs.begin(), s.grain_pairs.end(), by_key<grain_pair>) ||
        !std::is_sorted(s.wall_histories.begin(), s.wall_histories.end(), by_key<keyed_history>))
      throw invalid_parameter("pair list state: pairs not sorted by key");
    check_wall_candidates(s, grains);
    pairs_ = std::move(s.grain_pairs);
    touching_walls_ = std::move(s.wall_histories);
    candidates_of_walls_ = std::move(s.wall_candidates);
    candidate_begin_ = std::move(s.wall_candidate_begin);
    wall_poses_ = std::move(s.wall_poses);
    skin_ = s.skin;
    stale_ = s.stale;
    wall_pairs_.clear();
    wall_begin_.assign(1, 0);
    incidence_stale_ = true;
  }

  // Grains were added or removed: the next update rebuilds.
  void invalidate() noexcept { stale_ = true; }
  // True when the list must be rebuilt: invalidated, a grain may have moved half the skin, or a
  // wall may have (or walls were added).
  bool stale(S max_moved, const std::vector<dem::wall<S>>& walls) const {
    return stale_ || 2 * max_moved > skin_ || 2 * walls_moved(walls) > skin_;
  }
  S skin() const noexcept { return skin_; }

  // New candidates from the broad phase on the boxes inflated by the skin (`skin` < 0: 0.1 x the
  // largest bounding radius); pairs that stay candidates keep their history.
  // The walls' candidates are found at the same time.
  template <class BroadPhase>
  void rebuild(grain_store<S>& store, BroadPhase& broad_phase, S skin, const std::vector<dem::wall<S>>& walls) {
    S rmax(0);
    for (const dem::grain<S>& g : store.grains()) rmax = std::max(rmax, g.radius);
    skin_ = skin >= 0 ? skin : S(0.1) * rmax;
    const point2<S> h = point2<S>::Constant(skin_ / S(2));
    inflated_.resize(store.size());
    for (std::size_t i = 0; i < store.size(); ++i) inflated_[i] = {store.box(i).lo - h, store.box(i).hi + h};
    broad_phase.find_pairs(inflated_, candidates_);
    buffer_.clear();
    for (const dem::index_pair& p : candidates_) {
      const bool swap = store[p.first].id > store[p.second].id;
      grain_pair s;
      s.first = swap ? p.second : p.first;
      s.second = swap ? p.first : p.second;
      s.key = pair_key(store[s.first].id, store[s.second].id);
      buffer_.push_back(s);
    }
    std::sort(buffer_.begin(), buffer_.end(), by_key<grain_pair>);
    // Carry the history of pairs that stay candidates (both lists sorted by key).
    std::size_t j = 0;
    for (grain_pair& s : buffer_) {
      while (j < pairs_.size() && pairs_[j].key < s.key) ++j;
      if (j < pairs_.size() && pairs_[j].key == s.key) s.history = pairs_[j].history;
    }
    pairs_.swap(buffer_);
    incidence_stale_ = true;
    find_wall_candidates(store, walls);
    store.set_reference();
    stale_ = false;
  }

  std::vector<grain_pair>& grain_pairs() noexcept { return pairs_; }
  const std::vector<grain_pair>& grain_pairs() const noexcept { return pairs_; }

  // Each grain's candidate pairs, for a gather grain by grain: the pairs of dense index i are
  // grain_pairs()[pairs[k] >> 1] for k in [begin[i], begin[i + 1]), in list order; the low bit of
  // pairs[k] is 0 when grain i is the pair's first, 1 when it is its second.
  struct incidence {
    std::vector<std::uint32_t> begin{0};
    std::vector<std::uint32_t> pairs;
  };
  // The incidence of the current list over `grains` dense indices (rebuilt after the list changed:
  // O(pairs + grains), a counting sort).
  const incidence& grain_incidence(std::size_t grains) {
    if (incidence_stale_ || incidence_.begin.size() != grains + 1) build_incidence(grains);
    return incidence_;
  }

  // This step's grain–wall pairs, wall by wall, grains in storage order: a grain is a candidate
  // when its bounding circle reaches the wall's solid. Each starts with the history it had while
  // touching the wall at the last step (or none). Only the wall's candidates are tested: a grain
  // that reaches a wall now was within the skin of it at the rebuild (stale() bounds the motions).
  void find_wall_pairs(const grain_store<S>& store, const std::vector<dem::wall<S>>& walls) {
    wall_pairs_.clear();
    wall_begin_.assign(1, 0);
    for (std::uint32_t k = 0; k < walls.size(); ++k) {
      const dem::wall<S>& w = walls[k];
      for (std::size_t j = candidate_begin_[k]; j < candidate_begin_[k + 1]; ++j) {
        const std::uint32_t i = candidates_of_walls_[j];
        if (!reaches(w, store.circles()[i], S(0))) continue;
        wall_pair p;
        p.key = wall_key(w.id, store[i].id);
        p.wall = k;
        p.grain = i;
        p.history = touching_history(p.key);
        wall_pairs_.push_back(p);
      }
      wall_begin_.push_back(wall_pairs_.size());
    }
  }
  std::vector<wall_pair>& wall_pairs() noexcept { return wall_pairs_; }
  const std::vector<wall_pair>& wall_pairs() const noexcept { return wall_pairs_; }
  // The wall pairs of wall k are wall_pairs()[wall_begin(k) .. wall_begin(k + 1)).
  std::size_t wall_begin(std::size_t k) const { return wall_begin_[k]; }

  // After the step's evaluation: the touching wall pairs' histories are kept for the next step.
  void keep_touching_walls() {
    touching_walls_.clear();
    for (const wall_pair& p : wall_pairs_)
      if (p.history.touching) touching_walls_.push_back({p.key, p.history});
    std::sort(touching_walls_.begin(), touching_walls_.end(), by_key<keyed_history>);
  }

  // A grain split: each touching history of `parent` goes to the child holding its contact point
  // (the child the point lies deepest in).
  void hand_over(grain_id parent, const std::vector<grain_id>& children, const grain_store<S>& store) {
    const auto owner = [&](const point2<S>& x) {
      grain_id best = children.front();
      S best_depth = -std::numeric_limits<S>::infinity();
      for (grain_id c : children) {
        const std::vector<point2<S>>& v = store.world(store.index(c));
        S d = std::numeric_limits<S>::infinity();
        for (std::size_t k = 0; k < v.size(); ++k) {
          const point2<S> e = v[(k + 1) % v.size()] - v[k];
          d = std::min(d, cross<S>(e, x - v[k]) / e.norm());
        }
        if (d > best_depth) best_depth = d, best = c;
      }
      return best;
    };
    for (grain_pair& s : pairs_) {
      const grain_id a = grain_id(s.key >> 32), b = grain_id(s.key & 0xffffffffu);
      if ((a != parent && b != parent) || !s.history.touching) continue;
      const grain_id other = a == parent ? b : a, child = owner(s.history.point);
      // The spring is the displacement of the lower id relative to the higher: keep its sense.
      if ((parent < other) != (child < other)) s.history.spring = -s.history.spring;
      s.key = pair_key(child, other);
    }
    for (keyed_history& s : touching_walls_) {
      const grain_id g = grain_id(s.key & 0xffffffffu);
      if (g == parent) s.key = (s.key & ~std::uint64_t(0xffffffffu)) | owner(s.history.point);
    }
    std::sort(pairs_.begin(), pairs_.end(), by_key<grain_pair>);
    std::sort(touching_walls_.begin(), touching_walls_.end(), by_key<keyed_history>);
    incidence_stale_ = true;
  }

 private:
  void build_incidence(std::size_t grains) {
    if (pairs_.size() >= (std::size_t(1) << 31))
      throw numerical_error("pair list: " + std::to_string(pairs_.size()) +
                            " candidate pairs, more than the incidence's 2^31 (a pair and its side in 32 bits)");
    std::vector<std::uint32_t>& begin = incidence_.begin;
    begin.assign(grains + 1, 0);
    for (const grain_pair& p : pairs_) ++begin[p.first + 1], ++begin[p.second + 1];
    for (std::size_t i = 0; i < grains; ++i) begin[i + 1] += begin[i];
    incidence_.pairs.resize(begin.back());
    next_.assign(begin.begin(), begin.end() - 1);
    for (std::uint32_t k = 0; k < pairs_.size(); ++k) {
      incidence_.pairs[next_[pairs_[k].first]++] = 2 * k;
      incidence_.pairs[next_[pairs_[k].second]++] = 2 * k + 1;
    }
    incidence_stale_ = false;
  }

  static std::uint64_t pair_key(grain_id a, grain_id b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  }
  static std::uint64_t wall_key(dem::wall_id w, grain_id g) {
    return (std::uint64_t(1) << 63) | (std::uint64_t(w) << 32) | g;
  }
  template <class T>
  static bool by_key(const T& a, const T& b) {
    return a.key < b.key;
  }

  // Refuses wall candidates that are not ranges of grain indices, one per wall pose.
  static void check_wall_candidates(const state& s, std::size_t grains) {
    const std::vector<std::size_t>& b = s.wall_candidate_begin;
    if (b.size() != s.wall_poses.size() + 1 || b.front() != 0 || b.back() != s.wall_candidates.size() ||
        !std::is_sorted(b.begin(), b.end()))
      throw invalid_parameter("pair list state: wall candidate ranges do not match the " +
                              std::to_string(s.wall_poses.size()) + " walls of the rebuild");
    for (const std::uint32_t i : s.wall_candidates)
      if (i >= grains)
        throw invalid_parameter("pair list state: a wall candidate refers to grain index " + std::to_string(i) +
                                " of " + std::to_string(grains));
  }

  // Whether a circle reaches within `margin` of the wall's solid.
  static bool reaches(const dem::wall<S>& w, const typename grain_store<S>::circle& c, S margin) {
    const dem::wall_view<S> wv = w.view();
    const S r = c.radius + margin;
    if (dem::depth(wv, c.centre) < -r) return false;
    if (!wv.bounded) return true;
    const S s = (c.centre - w.a).dot(wv.direction);
    return !(s < -r || s > (w.b - w.a).norm() + r);
  }

  // Each wall's candidates: the grains whose circle reaches within the skin of it (in storage
  // order), and the wall's pose, to bound how far it moves from there.
  void find_wall_candidates(const grain_store<S>& store, const std::vector<dem::wall<S>>& walls) {
    candidates_of_walls_.clear();
    candidate_begin_.assign(1, 0);
    wall_poses_.clear();
    point2<S> lo = point2<S>::Constant(std::numeric_limits<S>::infinity()), hi = -lo;
    for (const typename grain_store<S>::circle& c : store.circles())
      lo = lo.cwiseMin(c.centre), hi = hi.cwiseMax(c.centre);
    for (const dem::wall<S>& w : walls) {
      for (std::uint32_t i = 0; i < store.size(); ++i)
        if (reaches(w, store.circles()[i], skin_)) candidates_of_walls_.push_back(i);
      candidate_begin_.push_back(candidates_of_walls_.size());
      S reach(0);  // the farthest grain centre from the wall's ends
      if (store.size() > 0)
        for (const point2<S>& corner : {lo, hi, point2<S>(lo.x(), hi.y()), point2<S>(hi.x(), lo.y())})
          reach = std::max({reach, (corner - w.a).norm(), (corner - w.b).norm()});
      wall_poses_.push_back({w.a, w.b, w.normal(), reach});
    }
  }

  // The most any wall's solid may have moved at a grain centre since the rebuild: its ends'
  // displacement, and its turn over the farthest centre (infinite when walls were added).
  S walls_moved(const std::vector<dem::wall<S>>& walls) const {
    if (walls.size() != wall_poses_.size()) return std::numeric_limits<S>::infinity();
    S moved(0);
    for (std::size_t k = 0; k < walls.size(); ++k) {
      const wall_pose& p = wall_poses_[k];
      const S da = (walls[k].a - p.a).norm(), db = (walls[k].b - p.b).norm();
      const S turn = (walls[k].normal() - p.normal).norm() * (p.reach + da + db + skin_);
      moved = std::max(moved, std::max(da, db) + turn);
    }
    return moved;
  }

  // The spring a wall pair had when it last touched; its point and flag start afresh.
  history_type touching_history(std::uint64_t key) const {
    const auto old = std::lower_bound(touching_walls_.begin(), touching_walls_.end(), key,
                                      [](const keyed_history& x, std::uint64_t k) { return x.key < k; });
    history_type h;
    if (old != touching_walls_.end() && old->key == key) h.spring = old->history.spring;
    return h;
  }

  std::vector<grain_pair> pairs_, buffer_;  // buffers swap
  std::vector<wall_pair> wall_pairs_;
  std::vector<std::size_t> wall_begin_;
  std::vector<wall_pose> wall_poses_;
  std::vector<std::uint32_t> candidates_of_walls_;  // wall k's: [candidate_begin_[k], candidate_begin_[k + 1])
  std::vector<std::size_t> candidate_begin_{0};
  std::vector<keyed_history> touching_walls_;
  std::vector<dem::aabb<S>> inflated_;
  std::vector<dem::index_pair> candidates_;
  incidence incidence_;
  std::vector<std::uint32_t> next_;  // scratch of build_incidence
  S skin_ = 0;
  bool stale_ = true;
  bool incidence_stale_ = true;
};

}  // namespace sbfdem
