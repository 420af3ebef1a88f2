#pragma once
// Cleanup of a convex ring: merge near-coincident vertices and drop near-collinear ones, so that
// fragments made by repeated splitting stay well-conditioned S-elements and valid grains.
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/validate.hpp"

namespace sbfdem::geometry {

// Relative tolerances, as fractions of the polygon size L (twice the largest vertex distance from
// the vertex mean, see validate.hpp), plus the rounding error of the coordinates. Both are 10x the
// validation tolerances, so a cleaned polygon always passes validation. Removing a vertex changes
// the area by at most collinear * L * (its chord), i.e. by about 1e-9 of L^2 per vertex.
template <class Scalar = double>
struct cleanup_tolerances {
  Scalar merge = Scalar(1e-9);      // adjacent vertices closer than merge*L become one (the first)
  Scalar collinear = Scalar(1e-9);  // a vertex closer than collinear*L to the chord of its
                                    // neighbours (on either side) is dropped
};

namespace detail {
// Drops vertices within `tol` of the previous kept vertex (the ring closes: the last is compared
// with the first). Returns whether anything was removed.
template <class Scalar>
bool merge_coincident(std::vector<point2<Scalar>>& v, Scalar tol) {
  std::vector<point2<Scalar>> out;
  out.reserve(v.size());
  for (const point2<Scalar>& p : v) {
    if (out.empty() || (p - out.back()).norm() > tol) out.push_back(p);
  }
  while (out.size() > 1 && (out.back() - out.front()).norm() <= tol) out.pop_back();
  const bool changed = out.size() != v.size();
  v.swap(out);
  return changed;
}

// Drops the vertices within `tol` of the chord joining their neighbours, one at a time (the most
// collinear first would cost O(n log n); one pass in ring order removes runs correctly because each
// test uses the current neighbours). Returns whether anything was removed.
template <class Scalar>
bool drop_collinear(std::vector<point2<Scalar>>& v, Scalar tol) {
  bool changed = false;
  for (std::size_t i = 0; v.size() > 3 && i < v.size();) {
    const std::size_t n = v.size();
    const point2<Scalar>& a = v[(i + n - 1) % n];
    const point2<Scalar>& c = v[(i + 1) % n];
    const point2<Scalar> chord = c - a;
    const Scalar len = chord.norm();
    const Scalar dist = len > 0 ? cross<Scalar>(chord, v[i] - a) / len : Scalar(0);
    if (std::abs(dist) <= tol) {
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
      changed = true;
    } else {
      ++i;
    }
  }
  return changed;
}
}  // namespace detail

// A copy of `p` with near-coincident vertices merged and near-collinear vertices dropped, repeated
// until nothing changes; the result is validated (throws invalid_polygon naming `label` if fewer
// than 3 vertices survive, e.g. for a needle thinner than the tolerance).
template <class Scalar>
convex_polygon<Scalar> cleaned(const convex_polygon<Scalar>& p, const cleanup_tolerances<Scalar>& tol = {},
                               std::string_view label = "polygon") {
  if (!(tol.merge >= 0) || !(tol.collinear >= 0)) {
    throw invalid_parameter(std::string(label) + ": cleanup tolerances must be >= 0");
  }
  std::vector<point2<Scalar>> v(p.begin(), p.end());
  if (v.size() < 3) detail::check_count_and_finite(v, label);
  const detail::ring_scale<Scalar> sc = detail::scale_of(v.data(), v.size());
  const Scalar merge_tol = sc.length(tol.merge), line_tol = sc.length(tol.collinear);
  bool changed = true;
  while (changed) {
    changed = detail::merge_coincident(v, merge_tol);
    if (v.size() < 3) break;
    changed = detail::drop_collinear(v, line_tol) || changed;
  }
  if (v.size() < 3) {
    throw invalid_polygon(std::string(label) + ": cleanup leaves " + std::to_string(v.size()) +
                          " vertices (the polygon is thinner than the tolerance)");
  }
  return convex_polygon<Scalar>(std::move(v), label);
}

}  // namespace sbfdem::geometry
