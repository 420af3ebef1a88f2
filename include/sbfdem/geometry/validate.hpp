#pragma once
// Validation of a polygon's vertex ring, with tolerances relative to the polygon's size.
//
// Every length test uses  tol * L + rounding(M)  where L is the polygon size (twice the largest
// vertex distance from the vertex mean) and rounding(M) = 8 eps M is the representation error of
// coordinates of magnitude M: a grain of size 1e-3 at 1e6 is judged on what its coordinates can
// resolve, not rejected for their rounding. Differences are taken from a local origin (vertex 0).
//
// The checks run from the cheapest cause to the subtlest, so that a message names the real defect:
// count, finiteness, representable scale (no overflow or underflow of the size, the area or the
// second moments), coincident vertices, zero area (collinear, or a self-intersecting ring whose
// lobes cancel), then turns and winding; a self-intersection is reported as the crossing edges.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::geometry {

// Relative tolerances, as fractions of the polygon size L (see above).
template <class Scalar = double>
struct polygon_tolerances {
  Scalar coincident = Scalar(1e-10);  // adjacent vertices closer than coincident*L are one vertex
  Scalar convexity = Scalar(1e-10);   // a vertex more than convexity*L inside the chord of its
                                      // neighbours makes a reflex turn (non-convex)
};

// The largest coordinate magnitude a polygon may have: the fourth powers of coordinate differences
// (second moments of area, docs/method.md) stay finite, (2 max)^4 < the largest Scalar.
template <class Scalar = double>
Scalar max_coordinate() {
  return std::sqrt(std::sqrt(std::numeric_limits<Scalar>::max())) / Scalar(16);
}

// The smallest polygon extent (largest coordinate difference) accepted: its fourth power is a
// normal Scalar, so size, area and second moments neither underflow nor lose their precision.
template <class Scalar = double>
Scalar min_polygon_extent() {
  return std::sqrt(std::sqrt(std::numeric_limits<Scalar>::min())) * Scalar(16);
}

namespace detail {
template <class Scalar>
std::string describe_vertex(std::string_view label, std::size_t i, const point2<Scalar>& p) {
  std::ostringstream s;
  s.precision(17);
  s << label << ": vertex " << i << " (" << p.x() << ", " << p.y() << ")";
  return s.str();
}

template <class Scalar>
std::string to_string(Scalar x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// Twice the signed area, computed relative to the first vertex to limit cancellation.
template <class Scalar>
Scalar twice_signed_area(const point2<Scalar>* v, std::size_t n) {
  Scalar a(0);
  for (std::size_t i = 1; i + 1 < n; ++i) a += cross<Scalar>(v[i] - v[0], v[i + 1] - v[0]);
  return a;
}

// The length scales of a ring: size L (twice the largest distance from the vertex mean, which lies
// between the diameter and twice it) and the rounding error of its coordinates.
template <class Scalar>
struct ring_scale {
  Scalar size = Scalar(0);
  Scalar rounding = Scalar(0);
  // The absolute length tolerance for a relative tolerance `rel`.
  Scalar length(Scalar rel) const { return rel * size + rounding; }
};

template <class Scalar>
ring_scale<Scalar> scale_of(const point2<Scalar>* v, std::size_t n) {
  point2<Scalar> mean = point2<Scalar>::Zero();
  Scalar magnitude(0);
  for (std::size_t i = 0; i < n; ++i) {
    mean += v[i] - v[0];
    magnitude = std::max(magnitude, v[i].cwiseAbs().maxCoeff());
  }
  mean /= Scalar(n);
  Scalar r(0);
  for (std::size_t i = 0; i < n; ++i) r = std::max(r, (v[i] - v[0] - mean).norm());
  return {Scalar(2) * r, Scalar(8) * std::numeric_limits<Scalar>::epsilon() * magnitude};
}

template <class Scalar>
void check_count_and_finite(const std::vector<point2<Scalar>>& v, std::string_view label) {
  if (v.size() < 3) {
    throw invalid_polygon(std::string(label) + ": needs at least 3 vertices, got " + std::to_string(v.size()));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i].x()) || !std::isfinite(v[i].y())) {
      throw invalid_polygon(describe_vertex(label, i, v[i]) + " is not finite");
    }
  }
}

// Refuses coordinates beyond max_coordinate() (naming the vertex) and an extent below
// min_polygon_extent(), before any length is squared. The extent is a max of absolute differences,
// which cannot overflow or underflow here.
template <class Scalar>
void check_representable_scale(const std::vector<point2<Scalar>>& v, std::string_view label) {
  const Scalar max_c = max_coordinate<Scalar>();
  Scalar extent(0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i].cwiseAbs().maxCoeff() <= max_c)) {
      throw invalid_polygon(describe_vertex(label, i, v[i]) + " is too far out: coordinates must lie within +-" +
                            to_string(max_c) + " for the area and second moments to stay finite");
    }
    extent = std::max(extent, (v[i] - v[0]).cwiseAbs().maxCoeff());
  }
  if (!(extent >= min_polygon_extent<Scalar>())) {
    throw invalid_polygon(std::string(label) + ": the polygon is too small: its extent " + to_string(extent) +
                          " (largest coordinate difference) is below " + to_string(min_polygon_extent<Scalar>()) +
                          ", the least for which its area and second moments are representable");
  }
}

// Whether the open segments p0-p1 and q0-q1 cross properly: each one's end points lie strictly on
// either side of the other's line, by more than `tol` (a length).
template <class Scalar>
bool segments_cross(const point2<Scalar>& p0, const point2<Scalar>& p1, const point2<Scalar>& q0,
                    const point2<Scalar>& q1, Scalar tol) {
  const auto side = [tol](const point2<Scalar>& a, const point2<Scalar>& b, const point2<Scalar>& c) {
    const Scalar d = cross<Scalar>(b - a, c - a), margin = tol * (b - a).norm();
    return d > margin ? 1 : (d < -margin ? -1 : 0);
  };
  const int s1 = side(p0, p1, q0), s2 = side(p0, p1, q1), s3 = side(q0, q1, p0), s4 = side(q0, q1, p1);
  return s1 * s2 < 0 && s3 * s4 < 0;
}

// Rings up to this many vertices are searched for a pair of crossing edges when they fail a check
// (quadratic, only on the way to an error); larger ones get the check's own message.
inline constexpr std::size_t crossing_search_limit = 1024;

// Throws naming two edges that cross, if the ring (small enough to search) has such a pair.
template <class Scalar>
void throw_if_edges_cross(const std::vector<point2<Scalar>>& v, std::string_view label, Scalar tol) {
  const std::size_t n = v.size();
  if (n > crossing_search_limit) return;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const std::size_t i1 = i + 1, j1 = (j + 1) % n;
      if (segments_cross<Scalar>(v[i] - v[0], v[i1] - v[0], v[j] - v[0], v[j1] - v[0], tol)) {
        throw invalid_polygon(std::string(label) + ": the boundary is self-intersecting: edge from vertex " +
                              std::to_string(i) + " to " + std::to_string(i1) + " crosses edge from vertex " +
                              std::to_string(j) + " to " + std::to_string(j1));
      }
    }
  }
}

template <class Scalar>
void check_no_coincident(const std::vector<point2<Scalar>>& v, std::string_view label, const ring_scale<Scalar>& sc,
                         Scalar rel) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if ((v[j] - v[i]).norm() <= sc.length(rel)) {
      throw invalid_polygon(describe_vertex(label, j, v[j]) + " coincides with vertex " + std::to_string(i) +
                            " (closer than " + to_string(rel) + " of the polygon size " + to_string(sc.size) + ")");
    }
  }
}

// Every turn must follow the ring's orientation (+1 counter-clockwise, -1 clockwise) or be
// collinear within tolerance, none may fold back, and the boundary must wind exactly once: then the
// ring is convex and simple. Checked in the input order, so that vertex numbers are the caller's.
template <class Scalar>
void check_convex_simple(const std::vector<point2<Scalar>>& v, std::string_view label, const ring_scale<Scalar>& sc,
                         Scalar rel, Scalar orientation) {
  const std::size_t n = v.size();
  const Scalar tol = sc.length(rel);
  Scalar winding(0);
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar> e1 = v[i] - v[(i + n - 1) % n], e2 = v[(i + 1) % n] - v[i];
    const Scalar turn = orientation * cross<Scalar>(e1, e2), chord = (e1 + e2).norm();
    const Scalar dot = e1.dot(e2);
    if (dot < 0 && std::abs(turn) <= tol * chord) {
      throw invalid_polygon(describe_vertex(label, i, v[i]) +
                            ": the boundary folds back on itself (self-intersection)");
    }
    if (turn < -tol * chord) {
      throw_if_edges_cross(v, label, tol);
      throw invalid_polygon(
          describe_vertex(label, i, v[i]) + " makes a reflex turn (" +
          (orientation > 0 ? "clockwise in a counter-clockwise" : "counter-clockwise in a clockwise") +
          " ring): the polygon is not convex");
    }
    winding += std::atan2(turn, dot);
  }
  // A convex ring turns once; a self-intersecting ring with only left turns turns more.
  const Scalar two_pi = Scalar(2) * Scalar(sbfdem::pi);
  if (std::abs(winding - two_pi) > Scalar(1e-6)) {
    throw invalid_polygon(std::string(label) + ": the boundary is self-intersecting (it winds " +
                          to_string(winding / two_pi) + " times around)");
  }
}
}  // namespace detail

// Checks that `v` is a convex polygon and reverses it if it is clockwise. Throws invalid_polygon
// naming `label` and the offending vertex.
template <class Scalar>
void validate_convex_ring(std::vector<point2<Scalar>>& v, std::string_view label,
                          const polygon_tolerances<Scalar>& tol = {}) {
  if (!(tol.coincident >= 0) || !(tol.convexity >= 0)) {
    throw invalid_parameter(std::string(label) + ": polygon tolerances must be >= 0");
  }
  detail::check_count_and_finite(v, label);
  detail::check_representable_scale(v, label);
  const detail::ring_scale<Scalar> sc = detail::scale_of(v.data(), v.size());
  detail::check_no_coincident(v, label, sc, tol.coincident);
  const Scalar a2 = detail::twice_signed_area(v.data(), v.size());
  if (!(std::abs(a2) > sc.length(tol.convexity) * sc.size)) {
    // A ring whose lobes cancel (a bow tie) has zero area without being collinear.
    detail::throw_if_edges_cross(v, label, sc.length(tol.convexity));
    throw invalid_polygon(std::string(label) + ": zero area (all " + std::to_string(v.size()) +
                          " vertices lie on one line within the tolerance)");
  }
  detail::check_convex_simple(v, label, sc, tol.convexity, a2 < 0 ? Scalar(-1) : Scalar(1));
  if (a2 < 0) std::reverse(v.begin(), v.end());
}

}  // namespace sbfdem::geometry
