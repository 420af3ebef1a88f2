#pragma once
// Macroscopic measures of a granular specimen in a rectangular cell (docs/method.md §4):
// principal stresses from the wall forces, deviator q, mean stress p, mobilised friction angle,
// strains from the cell dimensions, coordination number and the inertial number.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "sbfdem/core/error.hpp"

namespace sbfdem::experiments {

// The stress state of a biaxial cell, compression positive [Pa] (2D, per unit thickness).
struct stress_state {
  double sigma1 = 0;  // axial: mean platen force / cell width
  double sigma3 = 0;  // lateral: mean side-wall force / cell height
  double q() const { return sigma1 - sigma3; }
  double p() const { return 0.5 * (sigma1 + sigma3); }
  // sin(phi_mob) = q / (sigma1 + sigma3), in degrees (docs/method.md §4.1).
  double friction_angle_deg() const {
    const double s = sigma1 + sigma3;
    return s > 0 ? std::asin(std::clamp(q() / s, -1.0, 1.0)) * 57.29577951308232 : 0.0;
  }
};

// Stresses from the compressive normal forces on the walls [N/m] and the cell size [m].
inline stress_state cell_stress(double top, double bottom, double left, double right, double width, double height) {
  if (!(width > 0 && height > 0)) throw numerical_error("cell_stress: the cell has collapsed");
  return {0.5 * (top + bottom) / width, 0.5 * (left + right) / height};
}

// Axial strain eps_a = (H0 - H)/H0 and volumetric strain eps_v = (A0 - A)/A0, compression positive.
inline double axial_strain(double h0, double h) { return (h0 - h) / h0; }
inline double volumetric_strain(double w0, double h0, double w, double h) { return (w0 * h0 - w * h) / (w0 * h0); }

// Mean coordination number 2 N_c / N_g of grain-grain contacts (walls not counted).
inline double coordination_number(std::size_t grain_grain_contacts, std::size_t grains) {
  return grains ? 2.0 * double(grain_grain_contacts) / double(grains) : 0.0;
}

// Inertial number I = strain_rate d sqrt(rho / p) (GDR MiDi 2004); I < 1e-3 is quasi-static.
inline double inertial_number(double strain_rate, double d_mean, double density, double p) {
  return p > 0 ? std::abs(strain_rate) * d_mean * std::sqrt(density / p) : 0.0;
}

}  // namespace sbfdem::experiments
