#pragma once
// Area, centroid and second moments of a convex polygon (exact for straight edges); sizes:
// bounding box and radius, equivalent diameter, Feret widths and the sieve size.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"

namespace sbfdem::geometry {

// Area (positive for the counter-clockwise storage); shoelace formula relative to vertex 0.
template <class Scalar>
Scalar area(const convex_polygon<Scalar>& p) {
  const auto& v = p.vertices();
  Scalar a2(0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) a2 += cross<Scalar>(v[i] - v[0], v[i + 1] - v[0]);
  return a2 / Scalar(2);
}

// Centroid: area-weighted centroids of the fan triangles from vertex 0 (Bourke 1988). Throws
// invalid_polygon for an empty or zero-area polygon (e.g. an empty clip()), never a NaN.
template <class Scalar>
point2<Scalar> centroid(const convex_polygon<Scalar>& p) {
  const auto& v = p.vertices();
  if (v.size() < 3) throw invalid_polygon("centroid of a polygon with fewer than 3 vertices");
  point2<Scalar> s = point2<Scalar>::Zero();
  Scalar a2(0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const point2<Scalar> e1 = v[i] - v[0], e2 = v[i + 1] - v[0];
    const Scalar t = cross<Scalar>(e1, e2);
    a2 += t;
    s += t * (e1 + e2);
  }
  if (!(a2 > 0)) throw invalid_polygon("centroid of a polygon with zero area");
  return v[0] + s / (Scalar(3) * a2);
}

// Second moment of area tensor about the centroid, [[Ixx, Ixy], [Ixy, Iyy]] with
// Ixx = ∫ x² dA, Iyy = ∫ y² dA, Ixy = ∫ x y dA (x, y measured from the centroid).
template <class Scalar>
Eigen::Matrix<Scalar, 2, 2> second_moment(const convex_polygon<Scalar>& p) {
  const auto& v = p.vertices();
  const point2<Scalar> c = centroid(p);
  Scalar ixx(0), iyy(0), ixy(0);
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Triangle (c, a, b): ∫x² = A/6 (ax² + ax bx + bx²) with A = cross/2 (vertex c at origin).
    const point2<Scalar> a = v[i] - c, b = v[(i + 1) % n] - c;
    const Scalar t = cross<Scalar>(a, b);
    ixx += t * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x());
    iyy += t * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y());
    ixy += t * (Scalar(2) * a.x() * a.y() + a.x() * b.y() + b.x() * a.y() + Scalar(2) * b.x() * b.y());
  }
  Eigen::Matrix<Scalar, 2, 2> m;
  m << ixx / Scalar(12), ixy / Scalar(24), ixy / Scalar(24), iyy / Scalar(12);
  return m;
}

// Polar second moment about the centroid, J = Ixx + Iyy.
template <class Scalar>
Scalar polar_moment(const convex_polygon<Scalar>& p) {
  return second_moment(p).trace();
}

// Mass per unit thickness for a density [kg/m^3]: rho * A.
template <class Scalar>
Scalar mass(const convex_polygon<Scalar>& p, Scalar density) {
  return density * area(p);
}

// Rotational inertia about the centroid per unit thickness: rho * J.
template <class Scalar>
Scalar rotational_inertia(const convex_polygon<Scalar>& p, Scalar density) {
  return density * polar_moment(p);
}

// Axis-aligned bounding box (Eigen::AlignedBox: min(), max(), sizes(), intersects(), ...).
template <class Scalar>
Eigen::AlignedBox<Scalar, 2> bounding_box(const convex_polygon<Scalar>& p) {
  Eigen::AlignedBox<Scalar, 2> box;
  for (const point2<Scalar>& v : p) box.extend(v);
  return box;
}

// Bounding radius about the centroid: the largest vertex distance from it.
template <class Scalar>
Scalar bounding_radius(const convex_polygon<Scalar>& p) {
  const point2<Scalar> c = centroid(p);
  Scalar r2(0);
  for (const point2<Scalar>& v : p) r2 = std::max(r2, (v - c).squaredNorm());
  return std::sqrt(r2);
}

// Diameter of the circle of the same area, sqrt(4 A / pi).
template <class Scalar>
Scalar equivalent_diameter(const convex_polygon<Scalar>& p) {
  return std::sqrt(Scalar(4) * area(p) / Scalar(sbfdem::pi));
}

// Minimum and maximum Feret (caliper) widths.
template <class Scalar>
struct feret_widths {
  Scalar min = Scalar(0);    // the smallest distance between two parallel supporting lines
  Scalar max = Scalar(0);    // the largest, equal to the diameter (largest vertex distance)
  std::size_t min_edge = 0;  // the edge (vertex i to i+1) flush with a caliper at the minimum
};

// Feret widths by rotating calipers, O(n) (Shamos 1978; Toussaint 1983, "Solving geometric
// problems with the rotating calipers"): the minimum width has one caliper flush with an edge, the
// maximum is attained at an antipodal vertex pair.
template <class Scalar>
feret_widths<Scalar> feret(const convex_polygon<Scalar>& p) {
  const std::size_t n = p.size();
  feret_widths<Scalar> w;
  if (n < 3) return w;
  w.min = std::numeric_limits<Scalar>::infinity();
  Scalar max2(0);
  // Start from the true antipode of edge 0, so that a vertex within tolerance of collinear (a
  // slightly reflex turn) cannot stop the caliper at a false local maximum.
  std::size_t j = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (cross<Scalar>(p[1] - p[0], p[k] - p[0]) > cross<Scalar>(p[1] - p[0], p[j] - p[0])) j = k;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar> e = p.vertex(i + 1) - p[i];
    const Scalar len = e.norm();
    // Advance j to the vertex farthest from the line of edge i (the antipode).
    for (std::size_t k = 0; k < n && cross<Scalar>(e, p.vertex(j + 1) - p.vertex(j)) > 0; ++k) ++j;
    const point2<Scalar>& q = p.vertex(j);
    max2 = std::max({max2, (q - p[i]).squaredNorm(), (q - p.vertex(i + 1)).squaredNorm()});
    if (len > 0) {
      const Scalar h = cross<Scalar>(e, q - p[i]) / len;
      if (h < w.min) {
        w.min = h;
        w.min_edge = i;
      }
    }
  }
  w.max = std::sqrt(max2);
  return w;
}

// Sieve size: the minimum Feret width. A 2D grain free to rotate passes between two parallel bars
// (a slot of a sieve mesh) exactly when the gap is at least its minimum width, so this is the
// aperture that retains it; it is the definition used for the grading curves (docs/method.md §4.4).
template <class Scalar>
Scalar sieve_size(const convex_polygon<Scalar>& p) {
  return feret(p).min;
}

}  // namespace sbfdem::geometry
