#pragma once
// A deformable grain's S-element prepared for explicit dynamics (docs/method.md §5): stiffness K
// and consistent mass M of the S-element (sbfem/element.hpp), the mass the integrator uses
// (consistent or lumped, mass_lumping.hpp) and its inverse, the rigid modes R = [t_x, t_y, r⊥] and
// M R for the projection that keeps the deformation free of rigid-body content, the nodal positions
// X (the centrifugal field), the boundary node of each polygon vertex (the contact polygon) and the
// stable step of the element. Everything is in the grain's body frame, relative to the scaling
// centre, which is the grain's centroid (the origin of its body frame).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "sbfdem/body/mass_lumping.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"

namespace sbfdem::body {

// The boundary mesh of a deformable grain: `elements_per_edge` equal line elements of order
// `element_order` on every edge (sbfem::runtime_edges). The default, one linear element per edge,
// makes the boundary nodes the polygon's vertices (docs/method.md §5.3 for the measured choice).
struct body_discretisation {
  int element_order = 1;      // 1..sbfem::max_element_order
  int elements_per_edge = 1;  // 1..16
};

// Throws invalid_parameter naming the field ("body.discretisation.element_order").
inline void validate(const body_discretisation& d) {
  if (d.element_order < 1 || d.element_order > sbfem::max_element_order)
    throw invalid_parameter("body.discretisation.element_order = " + std::to_string(d.element_order) +
                            " is invalid (must be 1.." + std::to_string(sbfem::max_element_order) + ")");
  if (d.elements_per_edge < 1 || d.elements_per_edge > 16)
    throw invalid_parameter("body.discretisation.elements_per_edge = " + std::to_string(d.elements_per_edge) +
                            " is invalid (must be 1..16)");
}

struct deformable_element {
  using matrix_n3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;

  sbfem::s_element element;  // K, consistent M, mesh, stress recovery
  mass_scheme scheme = mass_scheme::hrz;
  Eigen::VectorXd lumped;                                        // the diagonal mass (lumped schemes), else empty
  Eigen::MatrixXd inverse;                                       // M^-1 (consistent scheme), else empty
  matrix_n3 rigid;                                               // R = [t_x, t_y, r⊥] at the nodes
  matrix_n3 mass_rigid;                                          // M R with the mass the integrator uses
  Eigen::Matrix3d rigid_gram_inverse = Eigen::Matrix3d::Zero();  // (R' M R)^-1
  Eigen::VectorXd positions;      // X: the nodes relative to the centre (the centrifugal field)
  std::vector<int> corner_nodes;  // the boundary node at each polygon vertex, in vertex order
  double critical_step = std::numeric_limits<double>::infinity();  // 2 / omega_max of (K, M used)

  Eigen::Index dof_count() const noexcept { return positions.size(); }
  // out = M x (the mass the integrator uses).
  void mass_times(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const {
    if (scheme == mass_scheme::consistent)
      out.noalias() = element.mass() * x;
    else
      out = lumped.cwiseProduct(x);
  }
  // out = M^-1 x (`out` and `x` distinct).
  void mass_solve(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const {
    if (scheme == mass_scheme::consistent)
      out.noalias() = inverse * x;
    else
      out = x.cwiseQuotient(lumped);
  }
  // The M-orthogonal projection off the rigid modes: x <- x - R (R' M R)^-1 (M R)' x, so that
  // R' M x = 0 afterwards (docs/method.md §5.1).
  void project(Eigen::Ref<Eigen::VectorXd> x) const {
    const Eigen::Vector3d c = rigid_gram_inverse * (mass_rigid.transpose() * x);
    x.noalias() -= rigid * c;
  }
  // 1/2 v' M v and 1/2 u' K u.
  double kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& v) const {
    if (scheme == mass_scheme::consistent) return 0.5 * v.dot(element.mass() * v);
    return 0.5 * v.dot(lumped.cwiseProduct(v));
  }
  double strain_energy(const Eigen::Ref<const Eigen::VectorXd>& u) const {
    return 0.5 * u.dot(element.stiffness() * u);
  }
};

namespace detail {
// 2 / omega_max for K and a diagonal mass d: omega_max^2 the largest eigenvalue of D^-1/2 K D^-1/2.
// A template so that only the translation units that build deformable elements instantiate the
// eigensolver (as an inline function it cost every includer about 7 s of compile CPU).
template <class Matrix>
double lumped_critical_step(const Matrix& k, const Eigen::VectorXd& d) {
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = s.asDiagonal() * k * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (a + a.transpose()), Eigen::EigenvaluesOnly);
  return 2.0 / std::sqrt(es.eigenvalues().maxCoeff());
}

// The node of `mesh` nearest to each vertex of `shape` (the vertices are nodes of every layout).
inline std::vector<int> corner_nodes_of(const geometry::polygon& shape, const std::vector<vec2>& nodes) {
  std::vector<int> out;
  for (const vec2& v : shape.vertices()) {
    int best = 0;
    for (std::size_t i = 1; i < nodes.size(); ++i)
      if ((nodes[i] - v).squaredNorm() < (nodes[static_cast<std::size_t>(best)] - v).squaredNorm())
        best = static_cast<int>(i);
    out.push_back(best);
  }
  return out;
}
}  // namespace detail

// The deformable element of a grain shape given in its body frame (about its centroid, which is the
// scaling centre), of material `mat` (its density is the grain's). A template so that only the
// translation units that use it compile the S-element kernels (core/config.hpp). Throws
// invalid_parameter naming `label` for a material without density or an invalid discretisation,
// numerical_error for a mass that is not positive definite.
template <class S>
deformable_element make_deformable_element(const geometry::convex_polygon<S>& body_shape, const sbfem::material& mat,
                                           const body_discretisation& disc, mass_scheme scheme,
                                           const std::string& label) {
  static_assert(std::is_same_v<S, double>, "deformable grains use double precision");
  sbfem::validate(mat, label);
  if (!(mat.density > 0)) throw invalid_parameter(label + ": a deformable grain needs a positive density");
  validate(disc);
  sbfem::element_options opt;
  opt.label = label;
  opt.flexibility = false;
  deformable_element d;
  d.element = sbfem::make_element(body_shape, mat, sbfem::runtime_edges{disc.element_order, disc.elements_per_edge},
                                  sbfem::automatic_decomposition{}, std::optional<vec2>(vec2::Zero()), opt);
  d.scheme = scheme;
  const Eigen::Index n = d.element.dof_count();
  const std::vector<vec2>& x = d.element.relative_nodes();
  d.positions.resize(n);
  d.rigid.setZero(n, 3);
  for (Eigen::Index i = 0; i < n / 2; ++i) {
    const vec2& p = x[static_cast<std::size_t>(i)];
    d.positions.segment<2>(2 * i) = p;
    d.rigid(2 * i, 0) = 1;
    d.rigid(2 * i + 1, 1) = 1;
    d.rigid(2 * i, 2) = -p.y();
    d.rigid(2 * i + 1, 2) = p.x();
  }
  const Eigen::MatrixXd& m = d.element.mass();
  if (scheme == mass_scheme::consistent) {
    const Eigen::LLT<Eigen::MatrixXd> llt(m);
    if (llt.info() != Eigen::Success) throw numerical_error(label + ": the mass matrix is not positive definite");
    d.inverse = llt.solve(Eigen::MatrixXd::Identity(n, n));
    d.mass_rigid = m * d.rigid;
    d.critical_step = d.element.critical_time_step();
  } else {
    d.lumped = lumped_mass(m, scheme, label);
    d.mass_rigid = d.lumped.asDiagonal() * d.rigid;
    d.critical_step = detail::lumped_critical_step(d.element.stiffness(), d.lumped);
  }
  d.rigid_gram_inverse = (d.rigid.transpose() * d.mass_rigid).inverse();
  d.corner_nodes = detail::corner_nodes_of(body_shape, x);
  return d;
}

}  // namespace sbfdem::body
