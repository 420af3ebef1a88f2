#pragma once
// Where the line elements of an S-element end along each polygon edge: the division policies that
// make_element takes besides the uniform ones of line_element.hpp (order p, elements_per_edge),
// and the layout (element order + breakpoints per edge) that every policy reduces to.
//
// Policies (docs/method.md §1, load mapping; measured in benchmarks/RESULTS.md, load mapping):
//  - lagrange_edges<P>, runtime_edges (line_element.hpp): `elements_per_edge` equal elements;
//  - corner_graded_edges: elements graded geometrically toward both corners of every edge;
//  - point_refined_edges: an element end at each given boundary point (the "point-load rule"),
//    with an optional geometric patch of element ends around it and optional corner grading;
//  - resolved_edges / resolved_layout: order and element ends per polygon chosen so that every
//    element resolves the centre-stress influence function (its near-singularity seen from the
//    scaling centre), fixed_layout: a precomputed layout as a policy.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/sbfem/line_element.hpp"

namespace sbfdem::sbfem {

// The element order and, for every polygon edge, the parameters 0 = t_0 < ... < t_m = 1 of its
// element ends (t along the edge from vertex i to vertex i + 1).
struct edge_layout {
  int order = 1;
  std::vector<std::vector<double>> breaks;
  int element_count() const noexcept {
    std::size_t n = 0;
    for (const std::vector<double>& b : breaks) n += b.size() - 1;
    return static_cast<int>(n);
  }
};

// m equal elements: t_k = k / m.
inline std::vector<double> uniform_breaks(int m) {
  std::vector<double> t(static_cast<std::size_t>(m) + 1);
  for (int k = 0; k <= m; ++k) t[static_cast<std::size_t>(k)] = static_cast<double>(k) / m;
  return t;
}

// Order-`element_order` elements graded toward both corners of each edge: element ends at
// t = ratio^k / 2 (k = 1..layers) from each end and at the middle, so 2 (layers + 1) elements.
struct corner_graded_edges {
  int element_order = 2;
  int layers = 1;
  double ratio = 0.2;
  int order() const noexcept { return element_order; }
  std::vector<double> divisions(const geometry::polygon& /*poly*/, std::size_t /*edge*/) const {
    std::vector<double> t{0.0};
    for (int k = layers; k >= 1; --k) t.push_back(0.5 * std::pow(ratio, k));
    t.push_back(0.5);
    for (int k = 1; k <= layers; ++k) t.push_back(1.0 - 0.5 * std::pow(ratio, k));
    t.push_back(1.0);
    return t;
  }
};

// `elements_per_edge` equal elements of order `element_order`, plus an element end at every point
// of `points` (absolute coordinates, on the boundary within tolerance x edge length), and around
// each such point `patch_layers` further ends at distances patch_size x patch_ratio^k (k = 0..,
// in units of the edge length), and `corner_layers` ends graded toward both corners as in
// corner_graded_edges (at corner_ratio^k / 2). Ends closer than 1e-3 of the edge merge (the point wins), so a
// point near a corner or near another point does not make a sliver element.
struct point_refined_edges {
  int element_order = 1;
  int elements_per_edge = 1;
  std::vector<vec2> points;
  int patch_layers = 0;
  double patch_size = 0.1;
  double patch_ratio = 0.3;
  double tolerance = 1e-6;
  int corner_layers = 0;
  double corner_ratio = 0.2;
  int order() const noexcept { return element_order; }
  std::vector<double> divisions(const geometry::polygon& poly, std::size_t edge) const {
    const vec2 a = poly.vertex(edge), b = poly.vertex(edge + 1);
    const double len2 = (b - a).squaredNorm();
    std::vector<double> fixed, extra = uniform_breaks(elements_per_edge);
    for (int k = 1; k <= corner_layers; ++k) {
      extra.push_back(0.5 * std::pow(corner_ratio, k));
      extra.push_back(1.0 - 0.5 * std::pow(corner_ratio, k));
    }
    if (corner_layers > 0) extra.push_back(0.5);
    for (const vec2& p : points) {
      const double t = std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0);
      if (!((a + t * (b - a) - p).norm() <= tolerance * std::sqrt(len2))) continue;
      fixed.push_back(t);
      for (int k = 0; k < patch_layers; ++k) {
        const double d = patch_size * std::pow(patch_ratio, k);
        extra.push_back(t - d);
        extra.push_back(t + d);
      }
    }
    return merged_breaks(std::move(fixed), std::move(extra), 1e-3);
  }

  // 0 and 1, every `fixed` value, and each `extra` value in (0, 1) not within `gap` of a kept one.
  static std::vector<double> merged_breaks(std::vector<double> fixed, std::vector<double> extra, double gap) {
    fixed.push_back(0.0);
    fixed.push_back(1.0);
    std::sort(fixed.begin(), fixed.end());
    std::vector<double> out;
    for (const double t : fixed) {
      if (out.empty() || t - out.back() > gap)
        out.push_back(t);
      else if (t == 1.0)
        out.back() = 1.0;  // a point within gap of the end vertex is the vertex
    }
    if (out.size() < 2) out = {0.0, 1.0};
    for (const double t : extra) {
      if (!(t > 0.0 && t < 1.0)) continue;
      const auto it = std::lower_bound(out.begin(), out.end(), t);
      if ((it != out.end() && *it - t <= gap) || (it != out.begin() && t - *(it - 1) <= gap)) continue;
      out.insert(it, t);
    }
    return out;
  }
};

// A precomputed layout as a division policy (for make_element).
struct fixed_layout {
  edge_layout layout;
  int order() const noexcept { return layout.order; }
  std::vector<double> divisions(const geometry::polygon& /*poly*/, std::size_t edge) const {
    return edge < layout.breaks.size() ? layout.breaks[edge] : std::vector<double>{0.0, 1.0};
  }
};

// Elements that resolve the centre-stress influence function (docs/method.md §1.8, "resolved").
// By Betti's theorem the centre stress of a boundary force F at x is G(x) F, G the boundary trace
// of the field of a strain nucleus at the scaling centre O; along an edge at distance d from O,
// with s measured from the foot of the perpendicular, G behaves like functions of d^2 + s^2,
// analytic except near s = +-i d. On an element of length h whose middle lies at s_m, that
// near-singularity is at z = (-2 s_m + 2 i d) / h in the element's coordinate, and the order-p
// interpolation error is bounded by 2 rho^-p / (rho - 1) times the function's size, with
// rho = |z + sqrt(z^2 - 1)| (the larger root: the Bernstein ellipse through z; Trefethen,
// Approximation Theory and Approximation Practice, SIAM 2013, Thm 8.2). Each edge is split (first
// at the foot, then by halving) until every element's bound is <= tolerance, for every order
// min_order..max_order; the order with the fewest nodes wins (ties: the lower order). A polygon
// that would need more than max_nodes nodes gets its tolerance doubled until it fits. The
// tolerance is calibrated by measurement, not a guarantee: worst centre-stress error 0.62 % at
// 1e-3, 1.04 % at 2e-3 over 32 polygons x 4 load positions (benchmarks/RESULTS.md, load mapping).
struct resolved_edges {
  double tolerance = 1e-3;
  int min_order = 2;
  int max_order = 8;
  int max_nodes = 64;
};

namespace detail {
// rho of the element [s0, s1] (distances along the edge from its foot point) at distance d.
inline double near_singularity_ratio(double s0, double s1, double d) {
  const double h = s1 - s0;
  const std::complex<double> z(-(s0 + s1) / h, 2.0 * d / h);
  const std::complex<double> w = std::sqrt(z * z - 1.0);
  return std::max(std::abs(z + w), std::abs(z - w));
}

// Whether the order-p interpolation bound 2 rho^-p / (rho - 1) of an element is within tol.
inline bool resolves(double rho, int p, double tol) {
  return rho > 1.0 && 2.0 * std::pow(rho, -p) / (rho - 1.0) <= tol;
}

// Element ends t in [0, 1] of one edge (foot at t_f, distance d, both in units of the edge length)
// such that every order-p element resolves(); at most `cap` elements.
inline std::vector<double> resolved_breaks(double t_f, double d, int p, double tol, int cap) {
  std::vector<double> t{0.0, 1.0};
  if (resolves(near_singularity_ratio(-t_f, 1.0 - t_f, d), p, tol)) return t;
  if (t_f > 0.05 && t_f < 0.95) t.insert(t.begin() + 1, t_f);
  for (std::size_t k = 0; k + 1 < t.size() && static_cast<int>(t.size()) <= cap;) {
    if (resolves(near_singularity_ratio(t[k] - t_f, t[k + 1] - t_f, d), p, tol)) {
      ++k;
    } else {
      t.insert(t.begin() + static_cast<std::ptrdiff_t>(k) + 1, 0.5 * (t[k] + t[k + 1]));
    }
  }
  return t;
}
}  // namespace detail

// The resolved layout of a convex polygon about its scaling centre `centre`.
inline edge_layout resolved_layout(const geometry::polygon& poly, const vec2& centre, const resolved_edges& r) {
  if (!(r.tolerance > 0.0 && r.tolerance < 1.0) || r.min_order < 1 || r.max_order > max_element_order ||
      r.min_order > r.max_order || r.max_nodes < static_cast<int>(poly.size()) * r.min_order) {
    throw invalid_parameter("resolved_edges: tolerance must be in (0, 1), 1 <= min_order <= max_order <= " +
                            std::to_string(max_element_order) + " and max_nodes >= edges x min_order");
  }
  std::vector<double> foot(poly.size()), dist(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const vec2 a = poly.vertex(i), e = poly.vertex(i + 1) - a;
    const double len2 = e.squaredNorm();
    foot[i] = (centre - a).dot(e) / len2;
    dist[i] = std::abs(cross<double>(e, centre - a)) / len2;
  }
  for (double tol = r.tolerance;; tol = std::min(2.0 * tol, 0.5)) {
    edge_layout best;
    int best_nodes = 0;
    for (int p = r.min_order; p <= r.max_order; ++p) {
      edge_layout l{p, {}};
      int nodes = 0;
      for (std::size_t i = 0; i < poly.size() && nodes <= r.max_nodes; ++i) {
        l.breaks.push_back(detail::resolved_breaks(foot[i], dist[i], p, tol, r.max_nodes));
        nodes += p * static_cast<int>(l.breaks.back().size() - 1);
      }
      if (nodes <= r.max_nodes && (best.breaks.empty() || nodes < best_nodes)) {
        best = std::move(l);
        best_nodes = nodes;
      }
    }
    if (!best.breaks.empty() || tol >= 0.5) {
      if (best.breaks.empty())
        best = edge_layout{r.min_order, std::vector<std::vector<double>>(poly.size(), {0.0, 1.0})};
      return best;
    }
  }
}

template <class D>
using divisions_t =
    decltype(std::declval<const D&>().divisions(std::declval<const geometry::polygon&>(), std::size_t{0}));
template <class D>
inline constexpr bool has_divisions_v = is_detected_v<divisions_t, D>;

// The layout of a discretisation policy on a polygon; throws invalid_parameter for an order outside
// 1..max_element_order, elements_per_edge outside 1..4096, or breakpoints that are not
// 0 = t_0 < ... < t_m = 1 with m <= 4096 (naming the edge).
template <class Discretisation>
edge_layout layout_of(const Discretisation& d, const geometry::polygon& poly) {
  static_assert(has_divisions_v<Discretisation> || is_discretisation_v<Discretisation>,
                "an S-element discretisation needs order() and either elements_per_edge or "
                "divisions(polygon, edge)");
  edge_layout layout{d.order(), {}};
  if (d.order() < 1 || d.order() > max_element_order) {
    throw invalid_parameter("element order = " + std::to_string(d.order()) + " is invalid (must be 1.." +
                            std::to_string(max_element_order) + ")");
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if constexpr (has_divisions_v<Discretisation>) {
      layout.breaks.push_back(d.divisions(poly, i));
    } else {
      if (i == 0) validate_discretisation(d);
      layout.breaks.push_back(uniform_breaks(d.elements_per_edge));
    }
    const std::vector<double>& t = layout.breaks.back();
    bool ok = t.size() >= 2 && t.size() <= 4097 && t.front() == 0.0 && t.back() == 1.0;
    for (std::size_t k = 1; ok && k < t.size(); ++k) ok = t[k] > t[k - 1];
    if (!ok) {
      throw invalid_parameter("edge " + std::to_string(i) +
                              ": the element ends must be 0 = t_0 < t_1 < ... < t_m = 1 with 1 <= m <= 4096");
    }
  }
  return layout;
}

}  // namespace sbfdem::sbfem
