#pragma once
// Validation of a polygon's vertex ring, with tolerances relative to the polygon's size.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::geometry {

// Relative tolerances, as fractions of the polygon's diameter L (largest vertex distance from the
// vertex mean).
template <class Scalar = double>
struct polygon_tolerances {
  Scalar coincident = Scalar(1e-10);  // two vertices closer than coincident*L are one vertex
  Scalar convexity = Scalar(1e-12);   // a turn (cross / L^2) below -convexity is non-convex
};

namespace detail {
template <class Scalar>
std::string describe_vertex(std::string_view label, std::size_t i, const point2<Scalar>& p) {
  std::ostringstream s;
  s.precision(17);
  s << label << ": vertex " << i << " (" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// Twice the signed area, computed relative to the first vertex to limit cancellation.
template <class Scalar>
Scalar twice_signed_area(const std::vector<point2<Scalar>>& v) {
  Scalar a(0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) a += cross<Scalar>(v[i] - v[0], v[i + 1] - v[0]);
  return a;
}
}  // namespace detail

// Checks that `v` is a convex polygon and reverses it if it is clockwise. Throws invalid_polygon
// naming `label` and the offending vertex.
template <class Scalar>
void validate_convex_ring(std::vector<point2<Scalar>>& v, std::string_view label,
                          const polygon_tolerances<Scalar>& tol = {}) {
  const std::size_t n = v.size();
  if (n < 3) {
    throw invalid_polygon(std::string(label) + ": needs at least 3 vertices, got " +
                          std::to_string(n));
  }
  point2<Scalar> mean = point2<Scalar>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i].x()) || !std::isfinite(v[i].y())) {
      throw invalid_polygon(detail::describe_vertex(label, i, v[i]) + " is not finite");
    }
    mean += v[i];
  }
  mean /= Scalar(n);
  Scalar size(0);
  for (const auto& p : v) size = std::max(size, (p - mean).norm());
  size *= 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if ((v[j] - v[i]).norm() <= tol.coincident * size) {
      throw invalid_polygon(detail::describe_vertex(label, j, v[j]) +
                            " coincides with vertex " + std::to_string(i) +
                            " (within the relative tolerance " + std::to_string(tol.coincident) +
                            " of the polygon size)");
    }
  }
  const Scalar a2 = detail::twice_signed_area(v);
  if (!(std::abs(a2) > tol.convexity * size * size)) {
    throw invalid_polygon(std::string(label) + ": zero area (all vertices on one line)");
  }
  if (a2 < 0) std::reverse(v.begin(), v.end());
  Scalar winding(0);
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar>& a = v[(i + n - 1) % n];
    const point2<Scalar>& b = v[i];
    const point2<Scalar>& c = v[(i + 1) % n];
    const Scalar turn = cross<Scalar>(b - a, c - b);
    if (turn < -tol.convexity * size * size) {
      throw invalid_polygon(detail::describe_vertex(label, i, b) +
                            " makes a reflex (clockwise) turn: the polygon is not convex");
    }
    winding += std::atan2(turn, (b - a).dot(c - b));
  }
  // A convex ring turns once; a self-intersecting star-shaped ring with only left turns turns more.
  const Scalar two_pi = Scalar(2) * Scalar(3.14159265358979323846);
  if (std::abs(winding - two_pi) > Scalar(1e-6)) {
    throw invalid_polygon(std::string(label) +
                          ": the boundary is self-intersecting (it winds " +
                          std::to_string(winding / two_pi) + " times around)");
  }
}

}  // namespace sbfdem::geometry
