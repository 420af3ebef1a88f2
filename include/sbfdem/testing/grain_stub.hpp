#pragma once
// A grain stub with a prescribed geometry and stress, so a breakage criterion or split rule can be
// unit-tested without a simulation or an S-element; and the simple shapes tests build scenes from.
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::testing {

// A grain of shape `shape` (world frame) whose centre and average stress are both `stress`
// (Voigt xx, yy, xy [Pa], tension positive), with sigma_z in plane strain; add contacts with
// `.contacts.push_back(...)`.
template <class Scalar>
breakage::loaded_grain<Scalar> grain_stub(const geometry::convex_polygon<Scalar>& shape, const voigt3<Scalar>& stress,
                                          std::size_t id = 0, std::optional<Scalar> sigma_z = std::nullopt) {
  breakage::loaded_grain<Scalar> g;
  g.id = id;
  g.shape = shape;
  g.centre = geometry::centroid(shape);
  g.size = geometry::equivalent_diameter(shape);
  g.centre_stress = stress;
  g.average_stress = stress;
  g.out_of_plane_stress = sigma_z;
  return g;
}

// Regular n-gon of circumradius `radius` [m] centred at `centre`, first vertex at angle `phase`.
template <class Scalar = double>
geometry::convex_polygon<Scalar> regular_polygon(std::size_t n, Scalar radius, Scalar phase = 0,
                                                 const point2<Scalar>& centre = point2<Scalar>::Zero()) {
  std::vector<point2<Scalar>> v(n);
  const Scalar step = Scalar(2) * Scalar(sbfdem::pi) / Scalar(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Scalar t = phase + step * Scalar(i);
    v[i] = centre + radius * point2<Scalar>(std::cos(t), std::sin(t));
  }
  return geometry::convex_polygon<Scalar>(std::move(v), "regular polygon");
}

// Rectangle of half-sizes (half_x, half_y) centred at `centre`, turned by `angle` [rad].
template <class Scalar = double>
geometry::convex_polygon<Scalar> rectangle(const point2<Scalar>& centre, Scalar half_x, Scalar half_y,
                                           Scalar angle = 0) {
  const Eigen::Matrix<Scalar, 2, 2> r = rotation(angle);
  std::vector<point2<Scalar>> v = {{-half_x, -half_y}, {half_x, -half_y}, {half_x, half_y}, {-half_x, half_y}};
  for (point2<Scalar>& p : v) p = point2<Scalar>(centre + r * p);
  return geometry::convex_polygon<Scalar>(std::move(v), "rectangle");
}

}  // namespace sbfdem::testing
