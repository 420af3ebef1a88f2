#pragma once
// Where the line elements of an S-element end along each polygon edge: the division policies that
// make_element takes besides the uniform ones of line_element.hpp (order p, elements_per_edge),
// and the layout (element order + breakpoints per edge) that every policy reduces to.
//
// Policies (docs/method.md §1, load mapping; measured in benchmarks/RESULTS.md, load mapping):
//  - lagrange_edges<P>, runtime_edges (line_element.hpp): `elements_per_edge` equal elements;
//  - corner_graded_edges: elements graded geometrically toward both corners of every edge;
//  - point_refined_edges: an element end at each given boundary point (the "point-load rule"),
//    with an optional geometric patch of element ends around it and optional corner grading.
#include <algorithm>
#include <cmath>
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
      if (out.empty() || t - out.back() > gap) out.push_back(t);
      else if (t == 1.0) out.back() = 1.0;  // a point within gap of the end vertex is the vertex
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

template <class D>
using divisions_t = decltype(std::declval<const D&>().divisions(std::declval<const geometry::polygon&>(),
                                                                std::size_t{0}));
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
