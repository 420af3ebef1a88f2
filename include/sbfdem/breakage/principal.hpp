#pragma once
// Principal stresses as every criterion sees them: the in-plane pair (core/principal.hpp) and the
// extremes with sigma_z in plane strain.
#include <algorithm>
#include <optional>

#include "sbfdem/core/principal.hpp"

namespace sbfdem::breakage {

// The principal stresses of core/principal.hpp, in the criteria's namespace.
using sbfdem::principal;
using sbfdem::principal_stress;

// The largest and smallest principal stress: the in-plane ones, plus sigma_z when it is given
// (plane strain); in plane stress only the in-plane stresses are judged (issue 5).
template <class Scalar>
struct principal_range {
  Scalar max;
  Scalar min;
};

template <class Scalar>
principal_range<Scalar> principal_extremes(const principal_stress<Scalar>& p, const std::optional<Scalar>& sigma_z) {
  if (!sigma_z) return {p.sigma1, p.sigma2};
  return {std::max(p.sigma1, *sigma_z), std::min(p.sigma2, *sigma_z)};
}

}  // namespace sbfdem::breakage
