#pragma once
// The vocabulary shared by criterion and split rule: does the grain break, where, how (principal
// stresses and failure mode give the direction) and by how much the criterion is exceeded.
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::breakage {

// Which branch of a criterion is active.
enum class failure_mode { none, tensile, shear };

template <class Scalar = double>
struct decision {
  bool breaks = false;
  // Criterion value: demand over strength, 1 on the failure surface (for a stress scaled by a
  // factor f the value scales by f where the surface is a cone, e.g. Rankine, Mohr–Coulomb).
  Scalar value = 0;
  failure_mode mode = failure_mode::none;
  point2<Scalar> point = point2<Scalar>::Zero();  // where it was evaluated, world frame [m]
  principal_stress<Scalar> stress;                // principal stresses there [Pa]
  // Angle between a shear fracture and the major compression direction [rad]: pi/4 unless the
  // criterion knows better (Mohr–Coulomb: pi/4 - phi/2).
  Scalar shear_angle = Scalar(sbfdem::pi) / Scalar(4);

  // How far beyond the failure surface, as a fraction (negative: still intact).
  Scalar exceedance() const { return value - Scalar(1); }
};

// A decision for a criterion evaluated at `point` (world) with principal stresses `p` there.
template <class Scalar>
decision<Scalar> decide_at(const point2<Scalar>& point, const principal_stress<Scalar>& p, Scalar value,
                           failure_mode mode) {
  decision<Scalar> d;
  d.breaks = value >= Scalar(1);
  d.value = value;
  d.mode = mode;
  d.point = point;
  d.stress = p;
  return d;
}

// A decision for a criterion evaluated at the scaling centre of `g`.
template <class Scalar>
decision<Scalar> decide_at_centre(const loaded_grain<Scalar>& g, const principal_stress<Scalar>& p, Scalar value,
                                  failure_mode mode) {
  return decide_at(g.centre, p, value, mode);
}

}  // namespace sbfdem::breakage
