#pragma once
// Displacement and stress recovery inside an S-element from its boundary displacements: at any
// point, at the scaling centre, the volume average (Love formula), and a sampled field for
// breakage criteria (principal stresses: core/principal.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/core/principal.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/element.hpp"

namespace sbfdem::sbfem {

// Where a point lies in the S-element: the sector (boundary element), xi in [0,1], eta in [-1,1].
struct sector_point {
  int element = 0;
  double xi = 0.0;
  double eta = 0.0;
};

namespace detail {

// xi^(T - shift I) c for the block T of the higher modes: in closed form for decoupled blocks
// (eigen strategy: xi^(a-s) [[cos, sin], [-sin, cos]](b ln xi)), else as the matrix exponential
// exp((T - shift I) ln xi) (Schur strategy; Eigen's Pade scaling and squaring, Higham 2005).
SBFDEM_KERNEL Eigen::VectorXd higher_power(const s_element& el, double xi, double shift, const Eigen::VectorXd& c);

SBFDEM_KERNEL Eigen::VectorXd element_dofs(const s_element& el, int e, const Eigen::VectorXd& v);

SBFDEM_KERNEL Eigen::MatrixXd element_rows(const s_element& el, int e, const Eigen::MatrixXd& m);

SBFDEM_KERNEL void check_displacements(const s_element& el, const Eigen::VectorXd& u, const char* what);

}  // namespace detail

// The sector of a point given in global coordinates, with xi = (p x (x2 - x1)) / (x1 x2)
// (docs/method.md §1). Throws invalid_parameter for a point outside the element.
SBFDEM_KERNEL sector_point locate(const s_element& el, const vec2& point);

// Strain at a located point: the exact constant strain of the lambda = 1 modes plus
// sum_i c_i xi^(lambda_i - 1) psi_i(eta), psi = B1 phi lambda + B2 phi (docs/method.md §1), written with
// the block T of the higher modes as (B1 Phi T + B2 Phi) xi^(T - I) c.
SBFDEM_KERNEL voigt3<double> strain_at(const s_element& el, const Eigen::VectorXd& u, const sector_point& sp);

// Stress (sxx, syy, sxy) at a point in global coordinates, from boundary displacements u.
SBFDEM_KERNEL voigt3<double> stress_at(const s_element& el, const Eigen::VectorXd& u, const vec2& point);

// Stress at the scaling centre: only the lambda = 1 modes survive (docs/method.md §1).
SBFDEM_KERNEL voigt3<double> stress_at_centre(const s_element& el, const Eigen::VectorXd& u);

// Displacement at a point: u(xi, eta) = N(eta) [E xi^D c_E + Phi xi^T c] (Song 2018, ch. 2).
SBFDEM_KERNEL vec2 displacement_at(const s_element& el, const Eigen::VectorXd& u, const vec2& point);

// Volume-average stress = Love formula of the nodal forces f = K u: (1/A) sum_a sym(x_a (x) f_a)
// (docs/method.md §1).
SBFDEM_KERNEL voigt3<double> love_stress(const s_element& el, const Eigen::VectorXd& f);

SBFDEM_KERNEL voigt3<double> average_stress(const s_element& el, const Eigen::VectorXd& u);

struct stress_sample {
  vec2 point = vec2::Zero();
  voigt3<double> stress = voigt3<double>::Zero();
};

// The stress at the centre and, for every boundary element, on its sector's mid-line (eta = 0)
// at each xi level in (0, 1].
SBFDEM_KERNEL std::vector<stress_sample> sampled_stresses(const s_element& el, const Eigen::VectorXd& u,
                                                          const std::vector<double>& xi_levels = {0.5, 1.0});

}  // namespace sbfdem::sbfem

#if !defined(SBFDEM_SEPARATE_COMPILATION)
#include "sbfdem/sbfem/impl/stress.ipp"
#endif
