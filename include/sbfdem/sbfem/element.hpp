#pragma once
// One convex polygon as one scaled boundary finite element (S-element): stiffness, mass,
// eigenvalues and the data for stress recovery, from one decomposition of Z.
//
// Method (Song 2018, ch. 2-3; docs/method.md §1), with one refinement: the six modes known in closed
// form (two translations, lambda = 0; three constant strains and the rotation, lambda = 1) are
// deflated exactly from Z before the decomposition, so only the remaining 2n-6 modes are
// computed, and the centre stress comes from the exact constant-strain modes. The kernels are in
// impl/element.ipp (see core/config.hpp for compiling them once).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/decomposition.hpp"
#include "sbfdem/sbfem/edge_divisions.hpp"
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
  // The full mass matrix (mass(), critical_time_step()). Without it the build computes only M times
  // the four rigid fields (rigid_inertia_loads(): all that the d'Alembert and body loads need), from
  // six columns of the Lyapunov solution instead of all 2n (docs/method.md §1.6).
  bool mass_matrix = true;
  // The full pseudo-inverse K^+ (flexibility(): displacements, sampled stresses). Without it only
  // the 3 x 2n centre-stress map D eps_c K^+ is computed, from three solves instead of 2n.
  bool flexibility = true;
};

namespace detail {
struct z_matrix;
struct modal_basis;
// The strategy make_element was asked for.
enum class requested_strategy { eigen, schur, sylvester, automatic };
}  // namespace detail

class s_element;

namespace detail {
// The body of make_element (impl/element.ipp), for a validated discretisation.
SBFDEM_KERNEL s_element build_element(const geometry::polygon& poly, const material& mat, const edge_layout& layout,
                                      requested_strategy requested, double max_condition,
                                      const std::optional<vec2>& centre, const element_options& opt);
}  // namespace detail

// Builds the S-element of a convex polygon with any division policy (line_element.hpp,
// edge_divisions.hpp). The scaling centre is the centroid unless given.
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
  // Throws invalid_parameter when the element was built without it (element_options::mass_matrix).
  const Eigen::MatrixXd& mass() const {
    if (!has_mass_matrix()) throw invalid_parameter(label_ + ": built without its mass matrix (element_options)");
    return m_;
  }
  bool has_mass_matrix() const noexcept { return m_.size() > 0 || dof_count() == 0; }
  // M [tx ty r_perp r] (2n x 4): the inertia loads of unit rigid accelerations, translations x and y,
  // angular acceleration about the centre (r_perp = e_z x r) and the centripetal field (r).
  const Eigen::Matrix<double, Eigen::Dynamic, 4>& rigid_inertia_loads() const noexcept { return rigid_inertia_; }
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
  // Pseudo-inverse of K (rigid modes removed): u = K^+ f is orthogonal to the rigid modes. Throws
  // invalid_parameter when the element was built without it (element_options::flexibility).
  const Eigen::MatrixXd& flexibility() const {
    if (k_plus_.size() == 0 && dof_count() > 0)
      throw invalid_parameter(label_ + ": built without its flexibility K^+ (element_options)");
    return k_plus_;
  }
  // Orthonormal basis of the three rigid modes (translations x, y; rotation about the centre).
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& rigid_modes() const noexcept { return rigid_; }

  // Modal data for stress recovery away from the centre (physical units): displacements of the
  // non-trivial modes (2n x r), their Z-block t (r x r, eigenvalues Re > 1), and the map from
  // boundary displacements to their coefficients (r x 2n).
  const Eigen::MatrixXd& higher_modes() const noexcept { return phi_r_; }
  const Eigen::MatrixXd& higher_block() const noexcept { return t_r_; }
  const Eigen::MatrixXd& higher_coefficients() const noexcept { return c_r_; }
  // Sizes of the diagonal blocks of higher_block(); with the eigen strategy the blocks are
  // decoupled ([[a, b], [-b, a]] for lambda = a + ib), with Schur or Sylvester quasi-triangular.
  const std::vector<int>& higher_block_sizes() const noexcept { return higher_blocks_; }
  // Map from boundary displacements to the coefficients of the six exact modes (translations x,
  // y; unit eps_x, eps_y, gamma_xy; unit rotation), after spectral separation (6 x 2n).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& exact_coefficients() const noexcept { return exact_coefficients_; }

  // Critical time step 2/omega_max with omega_max^2 the largest eigenvalue of (K, M); infinite
  // for a massless element.
  SBFDEM_KERNEL double critical_time_step() const;

  // Self-weight nodal loads M * (g at every node) for a body acceleration g [m/s^2].
  SBFDEM_KERNEL Eigen::VectorXd body_load(const vec2& g) const;

 private:
  SBFDEM_KERNEL_FRIEND s_element detail::build_element(const geometry::polygon&, const material&, const edge_layout&,
                                                       detail::requested_strategy, double, const std::optional<vec2>&,
                                                       const element_options&);

  // K, M and the stress-recovery data from the modal basis Z W = W T (docs/method.md §1, steps 5-6).
  SBFDEM_KERNEL void assemble(const detail::modal_basis& b, const detail::z_matrix& zm, const Eigen::MatrixXd& m0,
                              const element_options& opt);

  // Spectral separation D Y - Y T22 = -T12 so that [E, R + E Y] block-diagonalises T; the
  // coefficients of the exact modes then give the centre strain (docs/method.md §1, stress recovery).
  SBFDEM_KERNEL void separate_modes(const detail::modal_basis& b, const Eigen::MatrixXd& wu, const Eigen::MatrixXd& c,
                                    const Eigen::VectorXd& p);

  // K^+ = (K + a R R')^-1 - R R'/a for the orthonormal rigid modes R (when `full`), and the
  // centre-stress map D eps_c K^+.
  SBFDEM_KERNEL void make_flexibility(bool full);

  // M, or only M [tx ty r_perp r] (docs/method.md §1.6), from the Lyapunov equation of the basis.
  SBFDEM_KERNEL void make_mass(const detail::modal_basis& b, const Eigen::MatrixXd& wu, const Eigen::MatrixXd& wu_inv,
                               const Eigen::MatrixXd& m0_scaled, const Eigen::VectorXd& pinv, bool full);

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
  Eigen::Matrix<double, Eigen::Dynamic, 4> rigid_inertia_;
  std::string label_;
  Eigen::MatrixXd phi_r_, t_r_, c_r_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> exact_coefficients_;
  std::vector<int> higher_blocks_;
};

template <class Discretisation, class Strategy>
s_element make_element(const geometry::polygon& poly, const material& mat, const Discretisation& disc,
                       const Strategy& strat, const std::optional<vec2>& centre, const element_options& opt) {
  static_assert(std::is_same_v<Strategy, eigen_decomposition> || std::is_same_v<Strategy, schur_decomposition> ||
                    std::is_same_v<Strategy, sylvester_decomposition> ||
                    std::is_same_v<Strategy, automatic_decomposition>,
                "make_element: the strategy must be eigen_decomposition, schur_decomposition, "
                "sylvester_decomposition or automatic_decomposition");
  if (poly.size() < 3) throw invalid_polygon(std::string(opt.label) + ": the polygon has fewer than 3 vertices");
  const edge_layout layout = layout_of(disc, poly);
  if constexpr (std::is_same_v<Strategy, automatic_decomposition>) {
    return detail::build_element(poly, mat, layout, detail::requested_strategy::automatic, strat.max_condition, centre,
                                 opt);
  } else {
    const detail::requested_strategy r =
        std::is_same_v<Strategy, eigen_decomposition>       ? detail::requested_strategy::eigen
        : std::is_same_v<Strategy, sylvester_decomposition> ? detail::requested_strategy::sylvester
                                                            : detail::requested_strategy::schur;
    return detail::build_element(poly, mat, layout, r, 0.0, centre, opt);
  }
}

}  // namespace sbfdem::sbfem

#if !defined(SBFDEM_SEPARATE_COMPILATION)
#include "sbfdem/sbfem/impl/element.ipp"
#endif
