#pragma once
// Tangential contact: incremental spring with a Coulomb cap (Cundall & Strack 1979), history per
// contact pair, the spring rotated with the contact plane. Rolling resistance is not modelled.
// A friction policy is a value type that owns its parameters (with a describe() of them).
#include <algorithm>
#include <cmath>
#include <utility>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::dem {

template <class Scalar>
struct tangential_response {
  point2<Scalar> force = point2<Scalar>::Zero();  // on body a [N/m]
  Scalar energy = 0;                              // stored in the spring [J/m]
  Scalar dissipated = 0;                          // by slip during this step [J/m]
};

// Requirements: apply(spring, unit normal, tangential displacement of a relative to b this step,
// normal force magnitude) -> tangential_response, updating `spring` (a vector, the history of the
// pair), and stiffness() -> the tangential stiffness [N/m^2] that bounds the time step (0 when
// there is no spring).
template <class F, class S>
using friction_apply_t = decltype(std::declval<const F&>().apply(
    std::declval<point2<S>&>(), std::declval<const point2<S>&>(), std::declval<const point2<S>&>(), S()));
template <class F>
using friction_stiffness_t = decltype(double(std::declval<const F&>().stiffness()));

struct frictionless {
  template <class S>
  tangential_response<S> apply(point2<S>& spring, const point2<S>&, const point2<S>&, S) const {
    spring.setZero();
    return {};
  }
  double stiffness() const { return 0; }
};

template <class V>
void describe(V&, frictionless&) {}

struct coulomb_spring {
  double tangential_stiffness = 1e7;  // k_t of the tangential spring [N/m^2 = Pa]
  double friction_coefficient = 0.5;  // Coulomb μ [-]

  template <class S>
  tangential_response<S> apply(point2<S>& spring, const point2<S>& n, const point2<S>& du, S fn) const {
    // Rotate the stored spring into the current tangent line, keeping its length.
    const S len = spring.norm();
    spring -= spring.dot(n) * n;
    const S len_t = spring.norm();
    if (len_t > 0) spring *= len / len_t;
    spring += du - du.dot(n) * n;
    tangential_response<S> r;
    const S k(tangential_stiffness), cap = S(friction_coefficient) * std::max(fn, S(0));
    const S trial = k * spring.norm();
    if (trial > cap) {
      // Slip: the spring is cut back to the Coulomb limit; the cut length times the cap is lost.
      const S keep = cap / trial;
      r.dissipated = cap * (S(1) - keep) * spring.norm();
      spring *= keep;
    }
    r.force = -k * spring;
    r.energy = k * spring.squaredNorm() / S(2);
    return r;
  }
  double stiffness() const { return tangential_stiffness; }
};

template <class V>
void describe(V& v, coulomb_spring& f) {
  v.field("tangential_stiffness", f.tangential_stiffness,
          {"N/m^2", interval::non_negative(), "k_t of the tangential spring"});
  v.field("friction_coefficient", f.friction_coefficient, {"-", interval::non_negative(), "Coulomb μ: |F_t| <= μ F_n"});
}

namespace detail {
template <class F>
using friction_coefficient_t = decltype(std::declval<F&>().friction_coefficient = 0.0);
}  // namespace detail

// The friction of a contact with a wall of its own Coulomb coefficient `mu`: a copy of `f` with μ
// replaced (a policy without a coefficient is returned unchanged).
template <class F>
F with_friction_coefficient(F f, double mu) {
  if constexpr (is_detected_v<detail::friction_coefficient_t, F>) f.friction_coefficient = mu;
  return f;
}

}  // namespace sbfdem::dem
