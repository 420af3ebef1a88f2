#pragma once
// Broad phase: candidate pairs whose (skin-inflated) bounding boxes overlap. Policies: brute_force
// (O(N^2), the reference), cell_grid (spatial hash of cell size = largest box, O(N); Munjiza 2004,
// NBS search), hierarchical_grid (one hashed grid per power-of-two size class, for wide size
// ranges such as fragments next to intact grains) and sort_and_sweep (O(N log N)).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::dem {

template <class Scalar>
struct aabb {
  point2<Scalar> lo, hi;
};

template <class Scalar>
bool overlaps(const aabb<Scalar>& a, const aabb<Scalar>& b) {
  return a.lo.x() <= b.hi.x() && b.lo.x() <= a.hi.x() && a.lo.y() <= b.hi.y() && b.lo.y() <= a.hi.y();
}

// A candidate pair of dense grain indices, first < second.
using index_pair = std::pair<std::uint32_t, std::uint32_t>;

// Requirement: `bp.find_pairs(const std::vector<aabb<S>>&, std::vector<index_pair>&)` replaces the
// output with every pair (i < j) of overlapping boxes, each once, in any order.
template <class BroadPhase, class Scalar>
using find_pairs_t = decltype(std::declval<BroadPhase&>().find_pairs(std::declval<const std::vector<aabb<Scalar>>&>(),
                                                                     std::declval<std::vector<index_pair>&>()));
template <class BroadPhase, class Scalar>
inline constexpr bool is_broad_phase_v = is_detected_v<find_pairs_t, BroadPhase, Scalar>;

// Every pair tested: the reference for tests, fine for a handful of grains.
struct brute_force {
  template <class Scalar>
  void find_pairs(const std::vector<aabb<Scalar>>& boxes, std::vector<index_pair>& out) const {
    out.clear();
    const auto n = static_cast<std::uint32_t>(boxes.size());
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j)
        if (overlaps(boxes[i], boxes[j])) out.emplace_back(i, j);
  }
};

// Uniform grid hashed into 2N buckets, cell size = the largest box side, each box binned by its
// centre; a box meets only boxes in the 3x3 cells around its own (Munjiza 2004, ch. 3, NBS).
// Buffers are kept between calls, so a rebuild does not allocate once warm.
class cell_grid {
 public:
  template <class Scalar>
  void find_pairs(const std::vector<aabb<Scalar>>& boxes, std::vector<index_pair>& out) {
    out.clear();
    const std::size_t n = boxes.size();
    if (n < 2) return;
    Scalar cell(0);
    point2<Scalar> origin = boxes[0].lo;
    for (const aabb<Scalar>& b : boxes) {
      cell = std::max({cell, b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y()});
      origin = origin.cwiseMin(b.lo);
    }
    if (!(cell > 0)) cell = Scalar(1);
    bin(boxes, origin, cell);
    for (std::uint32_t i = 0; i < n; ++i) scan_neighbours(boxes, i, out);
  }

 private:
  std::vector<std::int64_t> cx_, cy_;
  std::vector<std::uint32_t> start_, items_;
  std::size_t mask_ = 0;

  std::size_t bucket(std::int64_t x, std::int64_t y) const {
    const auto h = static_cast<std::uint64_t>(x) * 73856093u ^ static_cast<std::uint64_t>(y) * 19349663u;
    return static_cast<std::size_t>(h) & mask_;
  }

  template <class Scalar>
  void bin(const std::vector<aabb<Scalar>>& boxes, const point2<Scalar>& origin, Scalar cell) {
    const std::size_t n = boxes.size();
    std::size_t table = 1;
    while (table < 2 * n) table <<= 1;
    mask_ = table - 1;
    cx_.resize(n);
    cy_.resize(n);
    start_.assign(table + 1, 0);
    items_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const point2<Scalar> c = (boxes[i].lo + boxes[i].hi) / Scalar(2) - origin;
      cx_[i] = static_cast<std::int64_t>(std::floor(c.x() / cell));
      cy_[i] = static_cast<std::int64_t>(std::floor(c.y() / cell));
      ++start_[bucket(cx_[i], cy_[i]) + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    std::vector<std::uint32_t>& fill = scratch_;
    fill.assign(start_.begin(), start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) items_[fill[bucket(cx_[i], cy_[i])]++] = i;
  }

  template <class Scalar>
  void scan_neighbours(const std::vector<aabb<Scalar>>& boxes, std::uint32_t i, std::vector<index_pair>& out) const {
    std::array<std::size_t, 9> b{};
    std::size_t m = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) b[m++] = bucket(cx_[i] + dx, cy_[i] + dy);
    std::sort(b.begin(), b.end());
    const std::size_t nb = static_cast<std::size_t>(std::unique(b.begin(), b.end()) - b.begin());
    for (std::size_t k = 0; k < nb; ++k)
      for (std::uint32_t s = start_[b[k]]; s < start_[b[k] + 1]; ++s) {
        const std::uint32_t j = items_[s];
        if (j > i && overlaps(boxes[i], boxes[j])) out.emplace_back(i, j);
      }
  }

  std::vector<std::uint32_t> scratch_;
};

// Hierarchical hashed grid (Mirtich 1996; Ericson 2005, §7.2): a box of side up to c0 2^l lives
// in level l, binned by its centre; it meets boxes of its own and of every coarser level in the
// 3x3 cells around its centre there. All levels share one hash table of 2N buckets.
class hierarchical_grid {
 public:
  template <class Scalar>
  void find_pairs(const std::vector<aabb<Scalar>>& boxes, std::vector<index_pair>& out) {
    out.clear();
    const std::size_t n = boxes.size();
    if (n < 2) return;
    Scalar smallest = std::numeric_limits<Scalar>::infinity();
    origin_ = boxes[0].lo.template cast<double>();
    for (const aabb<Scalar>& b : boxes) {
      smallest = std::min(smallest, extent(b));
      origin_ = origin_.cwiseMin(b.lo.template cast<double>());
    }
    c0_ = smallest > 0 ? double(smallest) : 1.0;
    level_.resize(n);
    top_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      int l = 0;
      while (c0_ * std::ldexp(1.0, l) < double(extent(boxes[i]))) ++l;
      level_[i] = l;
      top_ = std::max(top_, l);
    }
    used_.assign(static_cast<std::size_t>(top_) + 1, 0);
    for (int l : level_) used_[static_cast<std::size_t>(l)] = 1;
    bin(boxes);
    for (std::uint32_t i = 0; i < n; ++i)
      for (int m = level_[i]; m <= top_; ++m)
        if (used_[static_cast<std::size_t>(m)]) scan(boxes, i, m, out);
  }

 private:
  std::vector<int> level_;
  std::vector<char> used_;  // levels holding at least one box
  std::vector<std::uint32_t> start_, items_, fill_;
  point2<double> origin_ = point2<double>::Zero();
  double c0_ = 1;
  int top_ = 0;
  std::size_t mask_ = 0;

  template <class Scalar>
  static Scalar extent(const aabb<Scalar>& b) {
    return std::max(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y());
  }
  template <class Scalar>
  std::array<std::int64_t, 2> cell(const aabb<Scalar>& b, int level) const {
    const point2<double> c = ((b.lo + b.hi).template cast<double>() / 2.0 - origin_) / (c0_ * std::ldexp(1.0, level));
    return {static_cast<std::int64_t>(std::floor(c.x())), static_cast<std::int64_t>(std::floor(c.y()))};
  }
  std::size_t bucket(int level, std::int64_t x, std::int64_t y) const {
    const auto h = static_cast<std::uint64_t>(x) * 73856093u ^ static_cast<std::uint64_t>(y) * 19349663u ^
                   static_cast<std::uint64_t>(level) * 83492791u;
    return static_cast<std::size_t>(h) & mask_;
  }
  template <class Scalar>
  void bin(const std::vector<aabb<Scalar>>& boxes) {
    const std::size_t n = boxes.size();
    std::size_t table = 1;
    while (table < 2 * n) table <<= 1;
    mask_ = table - 1;
    start_.assign(table + 1, 0);
    items_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = cell(boxes[i], level_[i]);
      ++start_[bucket(level_[i], c[0], c[1]) + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto c = cell(boxes[i], level_[i]);
      items_[fill_[bucket(level_[i], c[0], c[1])]++] = i;
    }
  }
  template <class Scalar>
  void scan(const std::vector<aabb<Scalar>>& boxes, std::uint32_t i, int m, std::vector<index_pair>& out) const {
    const auto c = cell(boxes[i], m);
    std::array<std::size_t, 9> b{};
    std::size_t k = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) b[k++] = bucket(m, c[0] + dx, c[1] + dy);
    std::sort(b.begin(), b.end());
    const auto nb = static_cast<std::size_t>(std::unique(b.begin(), b.end()) - b.begin());
    for (std::size_t u = 0; u < nb; ++u)
      for (std::uint32_t s = start_[b[u]]; s < start_[b[u] + 1]; ++s) {
        const std::uint32_t j = items_[s];
        // Same level: each pair once (j > i); coarser level: found from the finer box only.
        if (level_[j] != m || (m == level_[i] && j <= i)) continue;
        if (overlaps(boxes[i], boxes[j])) out.emplace_back(std::min(i, j), std::max(i, j));
      }
  }
};

// Sort by the lower x bound, sweep forward while the x-intervals overlap (Baraff 1992).
class sort_and_sweep {
 public:
  template <class Scalar>
  void find_pairs(const std::vector<aabb<Scalar>>& boxes, std::vector<index_pair>& out) {
    out.clear();
    order_.resize(boxes.size());
    std::iota(order_.begin(), order_.end(), 0u);
    std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
      return boxes[a].lo.x() < boxes[b].lo.x() || (boxes[a].lo.x() == boxes[b].lo.x() && a < b);
    });
    for (std::size_t s = 0; s < order_.size(); ++s) {
      const aabb<Scalar>& a = boxes[order_[s]];
      for (std::size_t t = s + 1; t < order_.size() && boxes[order_[t]].lo.x() <= a.hi.x(); ++t) {
        const aabb<Scalar>& b = boxes[order_[t]];
        if (a.lo.y() <= b.hi.y() && b.lo.y() <= a.hi.y())
          out.emplace_back(std::min(order_[s], order_[t]), std::max(order_[s], order_[t]));
      }
    }
  }

 private:
  std::vector<std::uint32_t> order_;
};

}  // namespace sbfdem::dem
