#pragma once
// Principal stresses of a 2D Voigt stress (tension positive), the view every criterion starts from.
#include <algorithm>
#include <cmath>
#include <optional>

#include "sbfdem/core/math.hpp"

namespace sbfdem::breakage {

// In-plane principal stresses sigma1 >= sigma2 and the angle of the sigma1 direction.
template <class Scalar = double>
struct principal_stress {
  Scalar sigma1 = 0;  // major (most tensile) in-plane principal stress [Pa]
  Scalar sigma2 = 0;  // minor (most compressive) in-plane principal stress [Pa]
  Scalar theta = 0;   // angle of the sigma1 direction from the x axis [rad]

  // Unit vector along sigma1.
  point2<Scalar> major_direction() const { return point2<Scalar>(std::cos(theta), std::sin(theta)); }
  // Unit vector along sigma2, the major compression direction (sigma1 direction turned by +90°).
  point2<Scalar> compression_direction() const { return perp<Scalar>(major_direction()); }
};

// sigma_{1,2} = (sx+sy)/2 ± sqrt(((sx-sy)/2)^2 + txy^2), theta = atan2(2 txy, sx-sy)/2 (method.md §1).
template <class Scalar>
principal_stress<Scalar> principal(const voigt3<Scalar>& s) {
  const Scalar mean = (s[0] + s[1]) / Scalar(2);
  const Scalar radius = std::hypot((s[0] - s[1]) / Scalar(2), s[2]);
  return {mean + radius, mean - radius, std::atan2(Scalar(2) * s[2], s[0] - s[1]) / Scalar(2)};
}

// The largest and smallest principal stress: the in-plane ones, plus sigma_z when it is given
// (plane strain); in plane stress only the in-plane stresses are judged (issue 5).
template <class Scalar>
struct principal_range {
  Scalar max;
  Scalar min;
};

template <class Scalar>
principal_range<Scalar> principal_extremes(const principal_stress<Scalar>& p,
                                           const std::optional<Scalar>& sigma_z) {
  if (!sigma_z) return {p.sigma1, p.sigma2};
  return {std::max(p.sigma1, *sigma_z), std::min(p.sigma2, *sigma_z)};
}

}  // namespace sbfdem::breakage
