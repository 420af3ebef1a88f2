#pragma once
// The S-element kernels (element.hpp): Z from the coefficient matrices, deflation of the six known
// modes, decomposition, K, M and the stress-recovery data. Included by element.hpp (header-only)
// or compiled once by <sbfdem/src.hpp> (SBFDEM_SEPARATE_COMPILATION, see core/config.hpp).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/impl/decomposition.ipp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::sbfem {

namespace detail {

// The preconditioned Z matrix (docs/method.md §1, steps 1-2) and the scaling p with E_k <- P E_k P.
struct z_matrix {
  Eigen::MatrixXd z, e0, e1;
  Eigen::VectorXd p;
};

SBFDEM_KERNEL z_matrix build_z(const coefficient_matrices& c) {
  const Eigen::Index n = c.e0.rows();
  z_matrix r{Eigen::MatrixXd(2 * n, 2 * n), {}, {}, c.e0.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse()};
  const auto p = r.p.asDiagonal();
  r.e0 = p * c.e0 * p;
  r.e1 = p * c.e1 * p;
  const Eigen::MatrixXd e2 = p * c.e2 * p;
  const Eigen::LLT<Eigen::MatrixXd> llt(r.e0);
  if (llt.info() != Eigen::Success) throw numerical_error("S-element: E0 is not positive definite");
  const Eigen::MatrixXd e0inv = llt.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd e0inv_e1t = e0inv * r.e1.transpose();
  r.z.topLeftCorner(n, n) = -e0inv_e1t;
  r.z.topRightCorner(n, n) = e0inv;
  r.z.bottomLeftCorner(n, n) = e2 - r.e1 * e0inv_e1t;
  r.z.bottomRightCorner(n, n) = e0inv_e1t.transpose();  // E1 E0^-1 (E0 symmetric)
  return r;
}

// The six exact modes [u; q] in scaled variables: translations (lambda = 0, q = 0), and the
// linear fields with unit eps_x, eps_y, gamma_xy and the unit rotation (lambda = 1,
// q = (E0 + E1') phi, Song 2018, ch. 2).
SBFDEM_KERNEL Eigen::Matrix<double, Eigen::Dynamic, 6> known_modes(const boundary_mesh& mesh, const z_matrix& zm) {
  const Eigen::Index n = mesh.dof_count();
  Eigen::Matrix<double, Eigen::Dynamic, 6> phi = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(n, 6);
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    const Eigen::Index r = 2 * static_cast<Eigen::Index>(i);
    const double x = mesh.nodes[i].x(), y = mesh.nodes[i].y();
    phi.row(r) << 1.0, 0.0, x, 0.0, 0.5 * y, -y;
    phi.row(r + 1) << 0.0, 1.0, 0.0, y, 0.5 * x, x;
  }
  const Eigen::Matrix<double, Eigen::Dynamic, 6> us = zm.p.cwiseInverse().asDiagonal() * phi;
  Eigen::Matrix<double, Eigen::Dynamic, 6> e(2 * n, 6);
  e.topRows(n) = us;
  e.bottomRows(n) = (zm.e0 + zm.e1.transpose()) * us;
  e.bottomRows(n).leftCols(2).setZero();
  return e;
}

// Everything after the decomposition: W = [E, Q3 Y], T = [[D, T12], [0, T22]] with Z W = W T.
struct modal_basis {
  Eigen::MatrixXd w, t;
  std::vector<int> blocks;
  double zt21 = 0.0;  // |Q2' Z Q1, Q3' Z Q1, Q2' Z Q3| / |Z|: how exactly the known modes are invariant
};

// Z is Hamiltonian (J Z symmetric, J = [[0, I], [-I, 0]]), so J e is a left eigenvector for -lambda
// of every right eigenvector e for lambda: the six known modes E also give the left invariant
// subspace J E of the unwanted 0 (x2) and -1 (x4), orthogonal to E (the modes are isotropic,
// u_i' q_j = q_i' u_j). With Q = [Q1, Q2, Q3] from the QR of [E, J E], Q' Z Q has zero blocks
// Q2' Z Q1, Q3' Z Q1 and Q2' Z Q3, and only the (2n - 12) x (2n - 12) block Q3' Z Q3 is decomposed.
struct deflated_z {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;  // of [E, J E]
  Eigen::MatrixXd zt;                        // Q' Z Q
  double leak = 0.0;                         // |Q2' Z Q1, Q3' Z Q1, Q2' Z Q3| / |Z|
  Eigen::Index size() const noexcept { return zt.rows() - 12; }
  Eigen::Ref<const Eigen::MatrixXd> block() const { return zt.bottomRightCorner(size(), size()); }
};

SBFDEM_KERNEL deflated_z deflate_known_modes(const z_matrix& zm, const Eigen::Matrix<double, Eigen::Dynamic, 6>& e) {
  const Eigen::Index n4 = zm.z.rows(), n = n4 / 2;
  Eigen::Matrix<double, Eigen::Dynamic, 12> ej(n4, 12);
  ej.leftCols<6>() = e;
  ej.topRightCorner(n, 6) = e.bottomRows(n);  // J e = [q; -u]
  ej.bottomRightCorner(n, 6) = -e.topRows(n);
  deflated_z d{Eigen::HouseholderQR<Eigen::MatrixXd>(ej), zm.z, 0.0};
  d.zt.applyOnTheLeft(d.qr.householderQ().transpose());
  d.zt.applyOnTheRight(d.qr.householderQ());
  d.leak = std::hypot(d.zt.bottomLeftCorner(n4 - 6, 6).norm(), d.zt.block(6, 12, 6, n4 - 12).norm()) / zm.z.norm();
  return d;
}

// W = [E, Q3 Y] and T for the invariant subspace Y of the deflated block (positive_subspace).
SBFDEM_KERNEL modal_basis basis_of(const deflated_z& d, const Eigen::Matrix<double, Eigen::Dynamic, 6>& e,
                                   const invariant_subspace& sub) {
  const Eigen::Index n = d.zt.rows() / 2, m = d.size(), r = n - 6;
  const Eigen::Matrix<double, 6, 6> r1 = d.qr.matrixQR().topLeftCorner<6, 6>().triangularView<Eigen::Upper>();
  modal_basis b{Eigen::MatrixXd(2 * n, n), Eigen::MatrixXd::Zero(n, n), {1, 1, 1, 1, 1, 1}, d.leak};
  b.w.leftCols<6>() = e;
  b.t.diagonal().segment<4>(2).setOnes();
  if (r > 0) {  // a 3-node (triangle) element has only the six known modes
    b.w.rightCols(r).topRows<12>().setZero();
    b.w.rightCols(r).bottomRows(m) = sub.basis;
    b.w.rightCols(r).applyOnTheLeft(d.qr.householderQ());  // Q3 Y
    b.t.topRightCorner(6, r) =
        r1.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd(d.zt.topRightCorner(6, m) * sub.basis));
    b.t.bottomRightCorner(r, r) = sub.t;
  }
  b.blocks.insert(b.blocks.end(), sub.blocks.begin(), sub.blocks.end());
  return b;
}

// Sorted eigenvalues: 0 (x2), 1 (x4) and those of the quasi-triangular block.
SBFDEM_KERNEL Eigen::VectorXcd collect_eigenvalues(const modal_basis& b) {
  std::vector<std::complex<double>> lam(2, 0.0);
  lam.insert(lam.end(), 4, 1.0);
  Eigen::Index o = 0;
  for (const int s : b.blocks) {
    if (s == 1) {
      if (o >= 6) lam.emplace_back(b.t(o, o));
    } else {
      const double a = b.t(o, o), d = b.t(o + 1, o + 1), bc = b.t(o, o + 1) * b.t(o + 1, o);
      const std::complex<double> disc = std::sqrt(std::complex<double>(0.25 * (a - d) * (a - d) + bc));
      lam.push_back(0.5 * (a + d) + disc);
      lam.push_back(0.5 * (a + d) - disc);
    }
    o += s;
  }
  std::sort(lam.begin(), lam.end(), [](const std::complex<double>& x, const std::complex<double>& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return Eigen::Map<const Eigen::VectorXcd>(lam.data(), static_cast<Eigen::Index>(lam.size()));
}

// 1-norm condition number of wu with unit columns, from its inverse.
SBFDEM_KERNEL double basis_condition(const Eigen::MatrixXd& wu, const Eigen::MatrixXd& wu_inv) {
  const Eigen::VectorXd norms = wu.colwise().norm().transpose();
  const double a = (wu * norms.cwiseInverse().asDiagonal()).cwiseAbs().colwise().sum().maxCoeff();
  const double b = (norms.asDiagonal() * wu_inv).cwiseAbs().colwise().sum().maxCoeff();
  return a * b;
}

SBFDEM_KERNEL_DEF s_element build_element(const geometry::polygon& poly, const material& mat, const edge_layout& layout,
                                          requested_strategy requested, double max_condition,
                                          const std::optional<vec2>& centre, const element_options& opt) {
  validate(mat, opt.label);
  if (poly.size() < 3) throw invalid_polygon(std::string(opt.label) + ": the polygon has fewer than 3 vertices");
  s_element el;
  el.centre_ = centre ? *centre : geometry::centroid(poly);
  if (!std::isfinite(el.centre_.x()) || !std::isfinite(el.centre_.y())) {
    throw invalid_parameter(std::string(opt.label) + ": the scaling centre is not finite");
  }
  check_scaling_centre(poly, el.centre_, opt.min_centre_distance, opt.label);
  el.mesh_ = make_boundary_mesh(poly, el.centre_, layout);
  el.material_ = mat;
  el.d_ = elasticity_matrix(mat);
  el.area_ = geometry::area(poly);
  el.size_ = element_size(poly, el.centre_);
  const coefficient_matrices c = coefficients(el.mesh_, el.d_, mat.density);
  const z_matrix zm = build_z(c);
  const Eigen::Matrix<double, Eigen::Dynamic, 6> e = known_modes(el.mesh_, zm);
  const deflated_z d = deflate_known_modes(zm, e);
  const int r = el.dof_count() - 6;
  const schur_form f = r > 0 ? real_schur(d.block()) : schur_form{};  // shared by both routes
  const auto basis = [&](strategy s) {
    if (r == 0) return basis_of(d, e, invariant_subspace{});
    switch (s) {
      case strategy::eigen:
        return basis_of(d, e, positive_subspace(f, r, eigen_decomposition{}));
      case strategy::sylvester:
        return basis_of(d, e, positive_subspace(f, r, sylvester_decomposition{}));
      case strategy::schur:
        break;
    }
    return basis_of(d, e, positive_subspace(f, r, schur_decomposition{}));
  };
  if (requested == requested_strategy::automatic) {
    try {
      el.strategy_ = strategy::sylvester;
      el.assemble(basis(strategy::sylvester), zm, c.m0, opt);
      if (el.conditioning_ <= max_condition) return el;
    } catch (const numerical_error&) {}
    el.strategy_ = strategy::schur;
    el.assemble(basis(strategy::schur), zm, c.m0, opt);
  } else {
    el.strategy_ = requested == requested_strategy::eigen       ? strategy::eigen
                   : requested == requested_strategy::sylvester ? strategy::sylvester
                                                                : strategy::schur;
    el.assemble(basis(el.strategy_), zm, c.m0, opt);
  }
  return el;
}

}  // namespace detail

SBFDEM_KERNEL_DEF double s_element::critical_time_step() const {
  if (material_.density == 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd& m = mass();
  const Eigen::MatrixXd ks = 0.5 * (k_ + k_.transpose()), ms = 0.5 * (m + m.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(ks, ms, Eigen::EigenvaluesOnly);
  if (ges.info() != Eigen::Success) {
    throw numerical_error("S-element: the mass matrix is not positive definite");
  }
  return 2.0 / std::sqrt(ges.eigenvalues().maxCoeff());  // Song 2018, ch. 3; docs/method.md §1
}

SBFDEM_KERNEL_DEF Eigen::VectorXd s_element::body_load(const vec2& g) const {
  if (!has_mass_matrix()) return rigid_inertia_.leftCols<2>() * g;  // M [tx ty] g
  Eigen::VectorXd a(dof_count());
  for (Eigen::Index i = 0; i < a.size() / 2; ++i) a.segment<2>(2 * i) = g;
  return m_ * a;  // docs/method.md §1: body loads as M times the translation mode
}

SBFDEM_KERNEL_DEF void s_element::assemble(const detail::modal_basis& b, const detail::z_matrix& zm,
                                           const Eigen::MatrixXd& m0, const element_options& opt) {
  const Eigen::Index n = dof_count(), r = n - 6;
  const Eigen::MatrixXd wu = b.w.topRows(n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(wu);
  const Eigen::MatrixXd wu_inv = lu.inverse();
  conditioning_ = detail::basis_condition(wu, wu_inv);
  if (!(conditioning_ <= opt.max_condition) || !(b.zt21 < 1e-6)) {
    throw numerical_error(std::string(opt.label) + ": the " + to_string(strategy_) +
                          " decomposition is untrustworthy (condition number of the mode basis " +
                          std::to_string(conditioning_) + ", invariance error of the exact modes " +
                          std::to_string(b.zt21) + ")");
  }
  const Eigen::VectorXd pinv = zm.p.cwiseInverse();
  // K = Phi_q Phi_u^-1, undoing the preconditioning (docs/method.md §1, step 5)
  k_ = pinv.asDiagonal() * (b.w.bottomRows(n) * wu_inv) * pinv.asDiagonal();
  make_mass(b, wu, wu_inv, zm.p.asDiagonal() * m0 * zm.p.asDiagonal(), pinv, opt.mass_matrix);
  eigenvalues_ = detail::collect_eigenvalues(b);
  gap_ = r > 0 ? eigenvalues_(r - 1).real() : std::numeric_limits<double>::infinity();
  higher_blocks_.assign(b.blocks.begin() + 6, b.blocks.end());
  separate_modes(b, wu, wu_inv * pinv.asDiagonal(), zm.p);
  make_flexibility(opt.flexibility);
  label_ = std::string(opt.label);
}

SBFDEM_KERNEL_DEF void s_element::make_mass(const detail::modal_basis& b, const Eigen::MatrixXd& wu,
                                            const Eigen::MatrixXd& wu_inv, const Eigen::MatrixXd& m0_scaled,
                                            const Eigen::VectorXd& pinv, bool full) {
  const Eigen::Index n = dof_count();
  // Wu' M Wu = X with (T+I)' X + X (T+I) = Wu' M0 Wu (Song 2018, ch. 3, in a non-modal basis)
  const Eigen::MatrixXd a = b.t + Eigen::MatrixXd::Identity(n, n);
  if (full) {
    const Eigen::MatrixXd x = detail::solve_lyapunov(a, b.blocks, wu.transpose() * m0_scaled * wu);
    m_ = pinv.asDiagonal() * (wu_inv.transpose() * x * wu_inv) * pinv.asDiagonal();
    Eigen::Matrix<double, Eigen::Dynamic, 4> fields(n, 4);
    for (Eigen::Index i = 0; i < n / 2; ++i) {
      const vec2& x_i = mesh_.nodes[static_cast<std::size_t>(i)];
      fields.row(2 * i) << 1, 0, -x_i.y(), x_i.x();
      fields.row(2 * i + 1) << 0, 1, x_i.x(), x_i.y();
    }
    rigid_inertia_ = m_ * fields;
    return;
  }
  // The rigid fields are known modes: P^-1 [tx ty r_perp r] = Wu [e0, e1, e5, e2 + e3] (known_modes),
  // so M [tx ty r_perp r] = P^-1 Wu^-T X [e0, e1, e5, e2 + e3] needs only X's six leading columns.
  const Eigen::MatrixXd x6 = detail::solve_lyapunov(a, b.blocks, wu.transpose() * (m0_scaled * wu.leftCols<6>()));
  Eigen::Matrix<double, Eigen::Dynamic, 4> xs(n, 4);
  xs << x6.col(0), x6.col(1), x6.col(5), x6.col(2) + x6.col(3);
  rigid_inertia_ = pinv.asDiagonal() * (wu_inv.transpose() * xs);
  m_.resize(0, 0);
}

SBFDEM_KERNEL_DEF void s_element::separate_modes(const detail::modal_basis& b, const Eigen::MatrixXd& wu,
                                                 const Eigen::MatrixXd& c, const Eigen::VectorXd& p) {
  const Eigen::Index n = dof_count(), r = n - 6;
  Eigen::MatrixXd y(6, r);
  if (r > 0) {
    const Eigen::MatrixXd t22 = b.t.bottomRightCorner(r, r), t12 = b.t.topRightCorner(6, r);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu0(t22.transpose());
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu1(Eigen::MatrixXd::Identity(r, r) - t22.transpose());
    y.topRows<2>() = lu0.solve(Eigen::MatrixXd(t12.topRows<2>().transpose())).transpose();
    y.bottomRows<4>() = -lu1.solve(Eigen::MatrixXd(t12.bottomRows<4>().transpose())).transpose();
    t_r_ = t22;
  } else {
    t_r_.resize(0, 0);
  }
  const Eigen::MatrixXd ce = c.topRows<6>() - y * c.bottomRows(r);
  exact_coefficients_ = ce;
  centre_strain_ = ce.middleRows<3>(2);
  c_r_ = c.bottomRows(r);
  phi_r_ = p.asDiagonal() * (wu.rightCols(r) + wu.leftCols<6>() * y);
}

SBFDEM_KERNEL_DEF void s_element::make_flexibility(bool full) {
  const Eigen::Index n = dof_count();
  Eigen::Matrix<double, Eigen::Dynamic, 3> rigid(n, 3);
  for (Eigen::Index i = 0; i < n / 2; ++i) {
    const vec2& x = mesh_.nodes[static_cast<std::size_t>(i)];
    rigid.row(2 * i) << 1.0, 0.0, -x.y();
    rigid.row(2 * i + 1) << 0.0, 1.0, x.x();
  }
  rigid_ = Eigen::HouseholderQR<Eigen::MatrixXd>(rigid).householderQ() * Eigen::MatrixXd::Identity(n, 3);
  const Eigen::MatrixXd ks = 0.5 * (k_ + k_.transpose());
  const double alpha = ks.trace() / static_cast<double>(n);
  const Eigen::MatrixXd rr = rigid_ * rigid_.transpose();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(ks + alpha * rr);
  if (full) {
    k_plus_ = ldlt.solve(Eigen::MatrixXd::Identity(n, n)) - rr / alpha;
    centre_stress_force_ = d_ * centre_strain_ * k_plus_;
    return;
  }
  // D eps_c K^+ = ((K + a R R')^-1 (D eps_c)')' - (D eps_c R) R' / a, both inverses symmetric.
  const Eigen::Matrix<double, 3, Eigen::Dynamic> s = d_ * centre_strain_;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> g =
      ldlt.solve(Eigen::Matrix<double, Eigen::Dynamic, 3>(s.transpose()));
  centre_stress_force_ = g.transpose() - (s * rigid_) * rigid_.transpose() / alpha;
  k_plus_.resize(0, 0);
}

}  // namespace sbfdem::sbfem
