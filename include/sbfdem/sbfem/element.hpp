#pragma once
// One convex polygon as one scaled boundary finite element (S-element): stiffness, mass,
// eigenvalues and the data for stress recovery, from one decomposition of Z.
//
// Method (Song 2018, ch. 2-3; method.md §1), with one refinement: the six modes known in closed
// form (two translations, lambda = 0; three constant strains and the rotation, lambda = 1) are
// deflated exactly from Z before the decomposition, so only the remaining 2n-6 modes are
// computed, and the centre stress comes from the exact constant-strain modes.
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
#include <string_view>
#include <type_traits>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/decomposition.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::sbfem {

// Run-time options of make_element.
struct element_options {
  // The scaling centre must lie at least this fraction of the element size from every edge line.
  double min_centre_distance = 1e-6;
  // Refuse (numerical_error) when the conditioning measure of the used basis exceeds this.
  double max_condition = 1e13;
  std::string_view label = "S-element";
};

namespace detail {

// The preconditioned Z matrix (method.md §1, steps 1-2) and the scaling p with E_k <- P E_k P.
struct z_matrix {
  Eigen::MatrixXd z, e0, e1;
  Eigen::VectorXd p;
};

inline z_matrix build_z(const coefficient_matrices& c) {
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
inline Eigen::Matrix<double, Eigen::Dynamic, 6> known_modes(const boundary_mesh& mesh, const z_matrix& zm) {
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

inline std::vector<vec2> relative_vertices(const geometry::polygon& poly, const vec2& centre) {
  std::vector<vec2> v;
  for (const vec2& p : poly) v.push_back(p - centre);
  return v;
}

// Everything after the decomposition: W = [E, Q2 Y], T = [[D, T12], [0, T22]] with Z W = W T.
struct modal_basis {
  Eigen::MatrixXd w, t;
  std::vector<int> blocks;
  double zt21 = 0.0;  // |Q2' Z Q1| / |Z|: how exactly the known modes are invariant
};

template <class Strategy>
modal_basis decompose(const z_matrix& zm, const Eigen::Matrix<double, Eigen::Dynamic, 6>& e, const Strategy& s) {
  const Eigen::Index n4 = zm.z.rows(), m = n4 - 6, r = n4 / 2 - 6;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(e);
  Eigen::MatrixXd zt = zm.z;  // Q' Z Q with the six Householder reflectors of Q = [Q1, Q2]
  zt.applyOnTheLeft(qr.householderQ().transpose());
  zt.applyOnTheRight(qr.householderQ());
  const Eigen::Matrix<double, 6, 6> r1 = qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
  modal_basis b{Eigen::MatrixXd(n4, n4 / 2), Eigen::MatrixXd::Zero(n4 / 2, n4 / 2), {1, 1, 1, 1, 1, 1},
                zt.bottomLeftCorner(m, 6).norm() / zm.z.norm()};
  const invariant_subspace sub =
      r > 0 ? positive_subspace(zt.bottomRightCorner(m, m), static_cast<int>(r), s) : invariant_subspace{};
  b.w.leftCols<6>() = e;
  b.t.diagonal().segment<4>(2).setOnes();
  if (r > 0) {  // a 3-node (triangle) element has only the six known modes
    b.w.rightCols(r).topRows<6>().setZero();
    b.w.rightCols(r).bottomRows(m) = sub.basis;
    b.w.rightCols(r).applyOnTheLeft(qr.householderQ());  // Q2 Y
    b.t.topRightCorner(6, r) =
        r1.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd(zt.topRightCorner(6, m) * sub.basis));
    b.t.bottomRightCorner(r, r) = sub.t;
  }
  b.blocks.insert(b.blocks.end(), sub.blocks.begin(), sub.blocks.end());
  return b;
}

// Sorted eigenvalues: 0 (x2), 1 (x4) and those of the quasi-triangular block.
inline Eigen::VectorXcd collect_eigenvalues(const modal_basis& b) {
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
inline double basis_condition(const Eigen::MatrixXd& wu, const Eigen::MatrixXd& wu_inv) {
  const Eigen::VectorXd norms = wu.colwise().norm().transpose();
  const double a = (wu * norms.cwiseInverse().asDiagonal()).cwiseAbs().colwise().sum().maxCoeff();
  const double b = (norms.asDiagonal() * wu_inv).cwiseAbs().colwise().sum().maxCoeff();
  return a * b;
}

}  // namespace detail

class s_element;

// Builds the S-element of a convex polygon. The scaling centre is the centroid unless given.
// Throws invalid_parameter (material, discretisation), invalid_polygon (an edge that does not see
// the centre) or numerical_error (an untrustworthy decomposition).
template <class Discretisation = linear_edges, class Strategy = automatic_decomposition>
s_element make_element(const geometry::polygon& poly, const material& mat, const Discretisation& disc = {},
                       const Strategy& strat = {}, const std::optional<vec2>& centre = std::nullopt,
                       const element_options& opt = {});

// A built S-element. Boundary nodes are counter-clockwise; boundary_nodes() are absolute
// coordinates, relative_nodes() are relative to the scaling centre. DOFs are ordered
// (u1x, u1y, u2x, u2y, ...). Stresses are (sxx, syy, sxy), tension positive.
class s_element {
 public:
  const vec2& scaling_centre() const noexcept { return centre_; }
  std::vector<vec2> boundary_nodes() const {
    std::vector<vec2> out;
    for (const vec2& p : mesh_.nodes) out.push_back(p + centre_);
    return out;
  }
  const std::vector<vec2>& relative_nodes() const noexcept { return mesh_.nodes; }
  const boundary_mesh& mesh() const noexcept { return mesh_; }
  int dof_count() const noexcept { return mesh_.dof_count(); }
  const material& material_data() const noexcept { return material_; }
  const Eigen::Matrix3d& elasticity() const noexcept { return d_; }
  double area() const noexcept { return area_; }
  double size() const noexcept { return size_; }

  // All 2n eigenvalues lambda of the bounded S-element (book convention u = xi^lambda phi),
  // sorted by descending real part: ..., 1 (x4), 0 (x2).
  const Eigen::VectorXcd& eigenvalues() const noexcept { return eigenvalues_; }
  const Eigen::MatrixXd& stiffness() const noexcept { return k_; }
  const Eigen::MatrixXd& mass() const noexcept { return m_; }
  // Which decomposition was used, and the 1-norm condition number of the column-normalised
  // displacement-mode basis it produced (a large value means untrustworthy K and M).
  strategy strategy_used() const noexcept { return strategy_; }
  double conditioning() const noexcept { return conditioning_; }
  // Smallest real part of the eigenvalues other than the exact 0 and 1 (> 1 for a convex
  // polygon; close to 1 means the separation from the constant-strain modes is poor).
  double eigenvalue_gap() const noexcept { return gap_; }

  // 3 x 2n maps: boundary displacements -> strain at the centre, and self-equilibrated nodal
  // forces -> stress at the centre (D L K^+, precomputed so a per-step evaluation is one mat-vec).
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& centre_strain_map() const noexcept { return centre_strain_; }
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& centre_stress_per_force() const noexcept {
    return centre_stress_force_;
  }
  // Pseudo-inverse of K (rigid modes removed): u = K^+ f is orthogonal to the rigid modes.
  const Eigen::MatrixXd& flexibility() const noexcept { return k_plus_; }
  // Orthonormal basis of the three rigid modes (translations x, y; rotation about the centre).
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& rigid_modes() const noexcept { return rigid_; }

  // Modal data for stress recovery away from the centre (physical units): displacements of the
  // non-trivial modes (2n x r), their Z-block t (r x r, eigenvalues Re > 1), and the map from
  // boundary displacements to their coefficients (r x 2n).
  const Eigen::MatrixXd& higher_modes() const noexcept { return phi_r_; }
  const Eigen::MatrixXd& higher_block() const noexcept { return t_r_; }
  const Eigen::MatrixXd& higher_coefficients() const noexcept { return c_r_; }
  // Sizes of the diagonal blocks of higher_block(); with the eigen strategy the blocks are
  // decoupled ([[a, b], [-b, a]] for lambda = a + ib), with Schur the block is quasi-triangular.
  const std::vector<int>& higher_block_sizes() const noexcept { return higher_blocks_; }
  // Map from boundary displacements to the coefficients of the six exact modes (translations x,
  // y; unit eps_x, eps_y, gamma_xy; unit rotation), after spectral separation (6 x 2n).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& exact_coefficients() const noexcept {
    return exact_coefficients_;
  }

  // Critical time step 2/omega_max with omega_max^2 the largest eigenvalue of (K, M); infinite
  // for a massless element.
  double critical_time_step() const {
    if (material_.density == 0.0) return std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd ks = 0.5 * (k_ + k_.transpose()), ms = 0.5 * (m_ + m_.transpose());
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(ks, ms, Eigen::EigenvaluesOnly);
    if (ges.info() != Eigen::Success) {
      throw numerical_error("S-element: the mass matrix is not positive definite");
    }
    return 2.0 / std::sqrt(ges.eigenvalues().maxCoeff());  // Song 2018, ch. 3; method.md §1
  }

  // Self-weight nodal loads M * (g at every node) for a body acceleration g [m/s^2].
  Eigen::VectorXd body_load(const vec2& g) const {
    Eigen::VectorXd a(dof_count());
    for (Eigen::Index i = 0; i < a.size() / 2; ++i) a.segment<2>(2 * i) = g;
    return m_ * a;  // method.md §1: body loads as M times the translation mode
  }

 private:
  template <class Discretisation, class Strategy>
  friend s_element make_element(const geometry::polygon&, const material&, const Discretisation&,
                                const Strategy&, const std::optional<vec2>&, const element_options&);

  // K, M and the stress-recovery data from the modal basis Z W = W T (method.md §1, steps 5-6).
  void assemble(const detail::modal_basis& b, const detail::z_matrix& zm, const Eigen::MatrixXd& m0,
                const element_options& opt) {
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
    // K = Phi_q Phi_u^-1, undoing the preconditioning (method.md §1, step 5)
    k_ = pinv.asDiagonal() * (b.w.bottomRows(n) * wu_inv) * pinv.asDiagonal();
    // Wu' M Wu = X with (T+I)' X + X (T+I) = Wu' M0 Wu (Song 2018, ch. 3, in a non-modal basis)
    const Eigen::MatrixXd a = b.t + Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd x = detail::solve_lyapunov(
        a, b.blocks, wu.transpose() * (zm.p.asDiagonal() * m0 * zm.p.asDiagonal()) * wu);
    m_ = pinv.asDiagonal() * (wu_inv.transpose() * x * wu_inv) * pinv.asDiagonal();
    eigenvalues_ = detail::collect_eigenvalues(b);
    gap_ = r > 0 ? eigenvalues_(r - 1).real() : std::numeric_limits<double>::infinity();
    higher_blocks_.assign(b.blocks.begin() + 6, b.blocks.end());
    separate_modes(b, wu, wu_inv * pinv.asDiagonal(), zm.p);
    make_flexibility();
  }

  // Spectral separation D Y - Y T22 = -T12 so that [E, R + E Y] block-diagonalises T; the
  // coefficients of the exact modes then give the centre strain (method.md §1, stress recovery).
  void separate_modes(const detail::modal_basis& b, const Eigen::MatrixXd& wu, const Eigen::MatrixXd& c,
                      const Eigen::VectorXd& p) {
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

  // K^+ = (K + a R R')^-1 - R R'/a for the orthonormal rigid modes R, and the centre-stress map.
  void make_flexibility() {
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
    k_plus_ = ldlt.solve(Eigen::MatrixXd::Identity(n, n)) - rr / alpha;
    centre_stress_force_ = d_ * centre_strain_ * k_plus_;
  }

  vec2 centre_ = vec2::Zero();
  boundary_mesh mesh_;
  material material_{};
  Eigen::Matrix3d d_ = Eigen::Matrix3d::Zero();
  double area_ = 0.0, size_ = 0.0;
  Eigen::VectorXcd eigenvalues_;
  Eigen::MatrixXd k_, m_, k_plus_;
  strategy strategy_ = strategy::eigen;
  double conditioning_ = 0.0, gap_ = 0.0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> centre_strain_, centre_stress_force_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> rigid_;
  Eigen::MatrixXd phi_r_, t_r_, c_r_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> exact_coefficients_;
  std::vector<int> higher_blocks_;
};


template <class Discretisation, class Strategy>
s_element make_element(const geometry::polygon& poly, const material& mat, const Discretisation& disc,
                       const Strategy& strat, const std::optional<vec2>& centre, const element_options& opt) {
  static_assert(std::is_same_v<Strategy, eigen_decomposition> || std::is_same_v<Strategy, schur_decomposition> ||
                    std::is_same_v<Strategy, automatic_decomposition>,
                "make_element: the strategy must be eigen_decomposition, schur_decomposition or "
                "automatic_decomposition");
  validate(mat, opt.label);
  validate_discretisation(disc);
  if (poly.size() < 3) throw invalid_polygon(std::string(opt.label) + ": the polygon has fewer than 3 vertices");
  s_element el;
  el.centre_ = centre ? *centre : geometry::centroid(poly);
  if (!std::isfinite(el.centre_.x()) || !std::isfinite(el.centre_.y())) {
    throw invalid_parameter(std::string(opt.label) + ": the scaling centre is not finite");
  }
  detail::check_scaling_centre(poly, el.centre_, opt.min_centre_distance, opt.label);
  el.mesh_ = make_boundary_mesh(poly, el.centre_, disc.order(), disc.elements_per_edge);
  el.material_ = mat;
  el.d_ = elasticity_matrix(mat);
  el.area_ = geometry::area(poly);
  el.size_ = detail::element_size(poly, el.centre_);
  const coefficient_matrices c = coefficients(el.mesh_, el.d_, mat.density);
  const detail::z_matrix zm = detail::build_z(c);
  const Eigen::Matrix<double, Eigen::Dynamic, 6> e = detail::known_modes(el.mesh_, zm);
  if constexpr (std::is_same_v<Strategy, automatic_decomposition>) {
    try {
      el.strategy_ = strategy::eigen;
      el.assemble(detail::decompose(zm, e, eigen_decomposition{}), zm, c.m0, opt);
      if (el.conditioning_ <= strat.max_condition) return el;
    } catch (const numerical_error&) {
    }
    el.strategy_ = strategy::schur;
    el.assemble(detail::decompose(zm, e, schur_decomposition{}), zm, c.m0, opt);
  } else {
    el.strategy_ = std::is_same_v<Strategy, eigen_decomposition> ? strategy::eigen : strategy::schur;
    el.assemble(detail::decompose(zm, e, strat), zm, c.m0, opt);
  }
  return el;
}

}  // namespace sbfdem::sbfem
