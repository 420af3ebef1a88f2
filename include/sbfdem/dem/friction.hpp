#pragma once
// Tangential contact: incremental spring with a Coulomb cap (Cundall & Strack 1979), history per
// contact pair, the spring rotated with the contact plane. Rolling resistance is not modelled.
#include <cmath>
#include <utility>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/params.hpp"

namespace sbfdem::dem {

template <class Scalar>
struct tangential_response {
  point2<Scalar> force = point2<Scalar>::Zero();  // on body a [N/m]
  Scalar energy = 0;                              // stored in the spring [J/m]
  Scalar dissipated = 0;                          // by slip during this step [J/m]
};

// Requirement: apply(spring, unit normal, tangential displacement of a relative to b this step,
// normal force magnitude, contact_params) -> tangential_response, updating `spring` (a vector,
// the history of the pair).
template <class F, class S>
using friction_apply_t = decltype(std::declval<const F&>().apply(
    std::declval<point2<S>&>(), std::declval<const point2<S>&>(), std::declval<const point2<S>&>(),
    S(), std::declval<const contact_params<S>&>()));

struct frictionless {
  template <class S>
  tangential_response<S> apply(point2<S>& spring, const point2<S>&, const point2<S>&, S,
                               const contact_params<S>&) const {
    spring.setZero();
    return {};
  }
};

struct coulomb_spring {
  template <class S>
  tangential_response<S> apply(point2<S>& spring, const point2<S>& n, const point2<S>& du, S fn,
                               const contact_params<S>& p) const {
    // Rotate the stored spring into the current tangent line, keeping its length.
    const S len = spring.norm();
    spring -= spring.dot(n) * n;
    const S len_t = spring.norm();
    if (len_t > 0) spring *= len / len_t;
    spring += du - du.dot(n) * n;
    tangential_response<S> r;
    const S k = p.tangential_stiffness, cap = p.friction_coefficient * std::max(fn, S(0));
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
};

}  // namespace sbfdem::dem
