#pragma once
// The stress in a rigid grain from its contact forces (docs/method.md §1, quasi-static load): contact
// forces become consistent nodal forces on the S-element boundary, the d'Alembert load of the
// rigid acceleration they cause makes the set self-equilibrated, and the precomputed 3 x 2n map
// gives the stress at the scaling centre. Everything here is in the grain's body frame, relative
// to the scaling centre.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/sbfem/edge_divisions.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::breakage {

// How a grain's S-element is discretised for its stress checks (docs/method.md §1.8, load mapping;
// the choice is measured in benchmarks/RESULTS.md, "Load mapping (issue 11)"). The contact forces
// are mapped as consistent nodal loads N_i(s) F at their exact place along the edge (add_point_load).
//  - resolved (the default): order and element ends chosen per polygon so that every element
//    resolves the centre-stress influence function (sbfem::resolved_layout, parameters in
//    `resolved`): few-sided polygons and edges close to the centroid get more nodes, many-sided
//    ones fewer (a hexagon at the default tolerance 1e-3: two order-3 elements per edge, 36 nodes).
//  - corner_graded (grain_discretisation::corner_graded()): order `element_order` (3) elements,
//    graded toward both corners of every edge (ends at ratio^k / 2 of the edge, k = 1..layers;
//    layers 1, ratio 0.2): 4 elements per edge, 12 nodes per edge (a hexagon has 72).
//  - uniform: `elements_per_edge` equal elements of order `element_order` (1 and 1 is the
//    pre-issue-11 default: a mid-face force then reaches only the two corners, so a tensile
//    criterion at the centre misses the splitting tension; see docs/method.md §1.8).
struct grain_discretisation {
  enum class rule { resolved, corner_graded, uniform };
  rule choice = rule::resolved;
  int element_order = 1;             // uniform, corner_graded
  int elements_per_edge = 1;         // uniform only
  int layers = 1;                    // corner_graded only
  double ratio = 0.2;                // corner_graded only
  sbfem::resolved_edges resolved{};  // resolved only

  // Cubic elements graded toward the corners (1 layer, ratio 0.2).
  static grain_discretisation corner_graded() { return {rule::corner_graded, 3, 1, 1, 0.2, {}}; }
  // `elements_per_edge` equal elements of order `order` (1, 1: the pre-issue-11 default).
  static grain_discretisation uniform(int order = 1, int elements_per_edge = 1) {
    return {rule::uniform, order, elements_per_edge, 1, 0.2, {}};
  }
};

// "resolved" / "corner_graded" / "uniform".
inline const char* to_string(grain_discretisation::rule r) {
  switch (r) {
    case grain_discretisation::rule::resolved:
      return "resolved";
    case grain_discretisation::rule::corner_graded:
      return "corner_graded";
    case grain_discretisation::rule::uniform:
      break;
  }
  return "uniform";
}

// The layout (order and element ends per edge) of discretisation `d` on a grain shape, about its
// centroid (the scaling centre of make_grain_element).
SBFDEM_KERNEL sbfem::edge_layout grain_layout(const geometry::polygon& shape, const grain_discretisation& d);

// Throws invalid_parameter naming the field (prefix "breakage.discretisation").
SBFDEM_KERNEL void validate(const grain_discretisation& d);

// The S-element of a grain shape with discretisation `d` (centre: the centroid).
SBFDEM_KERNEL sbfem::s_element make_grain_element(const geometry::polygon& shape, const sbfem::material& mat,
                                                  const grain_discretisation& d,
                                                  const sbfem::element_options& opt = {});

// What add_contact reads of one boundary node, in one 64-byte row: the node (body frame, about the
// scaling centre) and its two columns of the 3 x 2n centre map (the centre stress per unit nodal
// force in x and in y). A check then reads a few adjacent rows per contact instead of the map and
// the mesh in two places of a large element.
struct contact_row {
  vec2 node = vec2::Zero();
  voigt3<double> per_fx = voigt3<double>::Zero(), per_fy = voigt3<double>::Zero();
};

// An S-element with what a stress check needs from its mass matrix: the inertia loads of the four
// rigid acceleration fields (translations x, y; angular acceleration; centripetal), M [tx ty r⊥ r],
// and their centre and average stresses (for stress_from_contacts), and the rows of add_contact
// with the elements' end nodes (the search for a contact's element reads these 16 bytes per element
// instead of a 64-byte row each).
struct stress_element {
  sbfem::s_element element;
  Eigen::Matrix<double, Eigen::Dynamic, 4> inertia_loads;
  double mass = 0;     // tx' M tx = rho A [kg/m]
  double inertia = 0;  // r⊥' M r⊥ = rho J [kg m^2/m]
  Eigen::Matrix<double, 3, 4> centre_per_acceleration = Eigen::Matrix<double, 3, 4>::Zero();   // S M [tx ty r⊥ r]
  Eigen::Matrix<double, 3, 4> average_per_acceleration = Eigen::Matrix<double, 3, 4>::Zero();  // Love of the same
  std::vector<contact_row> rows{};  // one per boundary node, in node order
  std::vector<vec2>
      element_ends{};  // element e runs from element_ends[e] to element_ends[e + 1] (the last is the first)
};

SBFDEM_KERNEL stress_element make_stress_element(sbfem::s_element element);

// The breakage model's stress element of a grain shape: make_grain_element without the full mass
// matrix (the d'Alembert load needs only M times the rigid fields) and, unless `flexibility`
// (a criterion that samples stresses away from the centre), without K^+: the same centre stress
// for less than the full build (benchmarks/RESULTS.md, "Cost of the resolved S-element").
SBFDEM_KERNEL stress_element make_grain_stress_element(const geometry::polygon& shape, const sbfem::material& mat,
                                                       const grain_discretisation& d, sbfem::element_options opt = {},
                                                       bool flexibility = false);

// Adds the consistent nodal forces of a point force `f` acting at `p` (body frame, relative to the
// scaling centre) to `loads`. Unlike sbfem::add_point_force (a point on the boundary), `p` may lie
// inside the grain (a DEM contact point): it is moved along the ray from the centre onto the boundary
// (the scaled boundary coordinate xi = 1) and the force is shared by the shape functions there
// (docs/method.md §1: (1-s)F and sF for a 2-node element). A point at the centre is moved along
// -f instead (its line of action: the same resultant and moment); a zero force adds nothing (a grain
// wholly in a wall's solid, docs/method.md §2.2). Throws numerical_error naming `grain` for a point
// or force that is not finite.
SBFDEM_KERNEL void add_point_load(const sbfem::boundary_mesh& mesh, const vec2& p, const vec2& f,
                                  Eigen::VectorXd& loads, std::size_t grain);

// Adds the d'Alembert load -M a_rigid (docs/method.md §1) of the rigid acceleration that the loads cause
// (a = F/m, angular acceleration T/I about the centre) and of the centripetal field -omega^2 r, so
// the total is self-equilibrated. Same load as sbfem::inertia_load, in O(n) from the precomputed
// inertia_loads instead of a 2n x 2n product per call.
SBFDEM_KERNEL void add_dalembert_load(const stress_element& s, double angular_velocity, Eigen::VectorXd& loads);

// Centre and volume-average stress of the grain for self-equilibrated nodal loads (body frame).
struct stress_pair {
  voigt3<double> centre = voigt3<double>::Zero();
  voigt3<double> average = voigt3<double>::Zero();
};

// Centre: the precomputed 3 x 2n map; average: the Love formula of the nodal forces
// (sbfem::love_stress, docs/method.md §1). Equal to sbfem::quasi_static_solve for self-equilibrated
// loads, without its displacement solve.
SBFDEM_KERNEL stress_pair stress_from_loads(const stress_element& s, const Eigen::VectorXd& loads);

// The running sums of a grain's contact forces (body frame, relative to the scaling centre) for
// stress_from_contacts: sum of S N_i(s) F (S the centre map), of x_b (x) F (x_b = sum N_i x_i, the
// force's place on the boundary; Love), the net force and the net moment about the centre.
struct contact_sums {
  voigt3<double> centre = voigt3<double>::Zero();
  voigt3<double> love = voigt3<double>::Zero();
  vec2 force = vec2::Zero();
  double moment = 0;
};

// Adds the force `f` at `p` (placed on the boundary as add_point_load does) to `sums`: O(order)
// after the element is found, instead of touching all 2n nodal loads.
SBFDEM_KERNEL void add_contact(const stress_element& s, const vec2& p, const vec2& f, contact_sums& sums,
                               std::size_t grain);

// Centre and average stress of the summed contacts plus their d'Alembert load: the same as
// add_point_load for each contact, add_dalembert_load and stress_from_loads (linear in the loads),
// in O(1) from centre_per_acceleration and average_per_acceleration.
SBFDEM_KERNEL stress_pair stress_from_contacts(const stress_element& s, const contact_sums& sums,
                                               double angular_velocity);

// A Voigt stress given in a frame rotated by the rotation matrix `r`, expressed in the fixed
// frame: R sigma R'.
inline voigt3<double> rotate_stress(const voigt3<double>& s, const mat2& r) {
  mat2 t;
  t << s[0], s[2], s[2], s[1];
  const mat2 w = r * t * r.transpose();
  return voigt3<double>(w(0, 0), w(1, 1), w(0, 1));
}

// The same for a frame rotated by `angle` [rad].
inline voigt3<double> rotate_stress(const voigt3<double>& s, double angle) {
  return rotate_stress(s, mat2(rotation(angle)));
}

}  // namespace sbfdem::breakage

#if !defined(SBFDEM_SEPARATE_COMPILATION)
#include "sbfdem/breakage/impl/grain_stress.ipp"
#endif
