#pragma once
// Area, centroid and second moments of a convex polygon (exact for straight edges).
#include <cstddef>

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

// Centroid: area-weighted centroids of the fan triangles from vertex 0.
template <class Scalar>
point2<Scalar> centroid(const convex_polygon<Scalar>& p) {
  const auto& v = p.vertices();
  point2<Scalar> s = point2<Scalar>::Zero();
  Scalar a2(0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const point2<Scalar> e1 = v[i] - v[0], e2 = v[i + 1] - v[0];
    const Scalar t = cross<Scalar>(e1, e2);
    a2 += t;
    s += t * (e1 + e2);
  }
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

}  // namespace sbfdem::geometry
