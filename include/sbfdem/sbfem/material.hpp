#pragma once
// Isotropic linear elastic material for an S-element: plane stress or plane strain, per unit
// thickness, SI units (E in Pa, density in kg/m^3).
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

#include "sbfdem/core/error.hpp"

namespace sbfdem::sbfem {

enum class plane { stress, strain };

struct material {
  double youngs_modulus = 1.0;  // E [Pa], > 0
  double poisson_ratio = 0.0;   // nu, -1 < nu < 0.5
  double density = 0.0;         // rho [kg/m^3], >= 0
  plane condition = plane::stress;
};

namespace detail {
// A label that is a dotted path names the field as core/describe.hpp does
// ("breakage.material.youngs_modulus: must be finite and > 0 [Pa], got -1"); any other label
// ("grain 7") is followed by the field ("grain 7: material youngs_modulus must be ...").
[[noreturn]] inline void bad_material(std::string_view label, std::string_view field, double value,
                                      std::string_view rule) {
  std::ostringstream s;
  s.precision(17);
  if (label.find(' ') == std::string_view::npos)
    s << label << "." << field << ": must be ";
  else
    s << label << ": material " << field << " must be ";
  s << rule << ", got " << value;
  throw invalid_parameter(s.str());
}
}  // namespace detail

// Throws invalid_parameter naming `label` and the offending field. Every comparison is written so
// that NaN fails it.
inline void validate(const material& m, std::string_view label = "material") {
  if (!std::isfinite(m.youngs_modulus) || !(m.youngs_modulus > 0.0)) {
    detail::bad_material(label, "youngs_modulus", m.youngs_modulus, "finite and > 0 [Pa]");
  }
  if (!(m.poisson_ratio > -1.0) || !(m.poisson_ratio < 0.5)) {
    detail::bad_material(label, "poisson_ratio", m.poisson_ratio, "in (-1, 0.5)");
  }
  if (!std::isfinite(m.density) || !(m.density >= 0.0)) {
    detail::bad_material(label, "density", m.density, "finite and >= 0 [kg/m^3]");
  }
  if (m.condition != plane::stress && m.condition != plane::strain) {
    throw invalid_parameter(std::string(label) + ".condition: neither plane stress nor plane strain");
  }
}

// Elasticity matrix D for strains (eps_x, eps_y, gamma_xy) (Song 2018, ch. 2; docs/method.md §1).
inline Eigen::Matrix3d elasticity_matrix(const material& m) {
  const double e = m.youngs_modulus, nu = m.poisson_ratio;
  Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
  if (m.condition == plane::stress) {
    const double c = e / (1.0 - nu * nu);
    d << c, c * nu, 0.0, c * nu, c, 0.0, 0.0, 0.0, c * (1.0 - nu) / 2.0;
  } else {
    const double c = e / ((1.0 + nu) * (1.0 - 2.0 * nu));
    d << c * (1.0 - nu), c * nu, 0.0, c * nu, c * (1.0 - nu), 0.0, 0.0, 0.0, c * (1.0 - 2.0 * nu) / 2.0;
  }
  return d;
}

}  // namespace sbfdem::sbfem
