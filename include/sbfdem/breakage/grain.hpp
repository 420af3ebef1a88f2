#pragma once
// What a breakage criterion and a split rule see of one grain at a stress check: its shape, its
// stress (tension positive, world frame) and the contact forces that load it.
#include <cstddef>
#include <optional>
#include <vector>

#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"

namespace sbfdem::breakage {

// One contact force acting on the grain.
template <class Scalar = double>
struct contact_load {
  point2<Scalar> point = point2<Scalar>::Zero();  // contact point, world frame [m]
  point2<Scalar> force = point2<Scalar>::Zero();  // force on the grain, world frame [N/m]
};

// The stress at one point of the grain.
template <class Scalar = double>
struct stress_sample {
  point2<Scalar> point = point2<Scalar>::Zero();   // world frame [m]
  voigt3<Scalar> stress = voigt3<Scalar>::Zero();  // world frame [Pa]
};

template <class Scalar = double>
struct loaded_grain {
  std::size_t id = 0;                                      // grain id in the simulation
  geometry::convex_polygon<Scalar> shape;                  // world frame [m]
  point2<Scalar> centre = point2<Scalar>::Zero();          // scaling centre (centroid), world [m]
  Scalar size = 0;                                         // equivalent diameter sqrt(4A/pi) [m]
  voigt3<Scalar> centre_stress = voigt3<Scalar>::Zero();   // stress at the scaling centre [Pa]
  voigt3<Scalar> average_stress = voigt3<Scalar>::Zero();  // volume-average stress [Pa]
  std::optional<Scalar> out_of_plane_stress;               // sigma_z in plane strain [Pa]
  std::vector<contact_load<Scalar>> contacts;              // the loads, in the simulation's order
  // Stresses at the centre and on each sector's mid-line at the criterion's sample_levels() (xi);
  // empty unless the criterion declares them (criterion.hpp).
  std::vector<stress_sample<Scalar>> samples;
};

}  // namespace sbfdem::breakage
