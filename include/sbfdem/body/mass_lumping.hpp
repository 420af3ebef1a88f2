#pragma once
// How a deformable grain's S-element mass enters its explicit dynamics (docs/method.md §5.3): the
// consistent mass of the S-element (Song 2018, ch. 3), or a diagonal made from it, by row sums or
// by HRZ scaling of the diagonal (Hinton, Rock & Zienkiewicz 1976). The choice was measured
// (docs/method.md §5.3): first-mode frequency error against a p-refined consistent reference, and
// the stable step.
#include <Eigen/Core>
#include <sstream>
#include <string>

#include "sbfdem/core/error.hpp"

namespace sbfdem::body {

enum class mass_scheme { consistent, row_sum, hrz };

// "consistent" / "row_sum" / "hrz".
inline const char* to_string(mass_scheme s) {
  switch (s) {
    case mass_scheme::consistent:
      return "consistent";
    case mass_scheme::row_sum:
      return "row_sum";
    case mass_scheme::hrz:
      break;
  }
  return "hrz";
}

// The diagonal of a lumped mass from the consistent mass `m` (dofs ordered x1, y1, x2, y2, ...):
// row sums, or the diagonal scaled per direction so that each direction keeps the total mass
// t_x' M t_x (HRZ). Throws numerical_error naming `label` when an entry is not positive (row sums
// of higher-order elements can be).
inline Eigen::VectorXd lumped_mass(const Eigen::Ref<const Eigen::MatrixXd>& m, mass_scheme scheme,
                                   const std::string& label) {
  const Eigen::Index n = m.rows();
  Eigen::VectorXd d(n);
  if (scheme == mass_scheme::row_sum) {
    d = m.rowwise().sum();
  } else {
    for (Eigen::Index k = 0; k < 2; ++k) {
      double total = 0, diagonal = 0;
      for (Eigen::Index i = k; i < n; i += 2) {
        for (Eigen::Index j = k; j < n; j += 2) total += m(i, j);
        diagonal += m(i, i);
      }
      for (Eigen::Index i = k; i < n; i += 2) d(i) = m(i, i) * total / diagonal;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (d(i) > 0) continue;
    std::ostringstream s;
    s << label << ": the " << to_string(scheme) << " lumped mass of dof " << i << " is " << d(i)
      << " (not positive); use another mass scheme";
    throw numerical_error(s.str());
  }
  return d;
}

}  // namespace sbfdem::body
