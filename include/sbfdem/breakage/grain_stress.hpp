#pragma once
// The stress in a rigid grain from its contact forces (method.md §1, quasi-static load): contact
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
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::breakage {

// An S-element with what a stress check needs from its mass matrix: the inertia loads of the four
// rigid acceleration fields (translations x, y; angular acceleration; centripetal), M [tx ty r⊥ r].
struct stress_element {
  sbfem::s_element element;
  Eigen::Matrix<double, Eigen::Dynamic, 4> inertia_loads;
  double mass = 0;     // tx' M tx = rho A [kg/m]
  double inertia = 0;  // r⊥' M r⊥ = rho J [kg m^2/m]
};

inline stress_element make_stress_element(sbfem::s_element element) {
  const Eigen::Index n = element.dof_count();
  Eigen::Matrix<double, Eigen::Dynamic, 4> fields(n, 4);
  for (Eigen::Index i = 0; i < n / 2; ++i) {
    const vec2& x = element.relative_nodes()[static_cast<std::size_t>(i)];
    fields.row(2 * i) << 1, 0, -x.y(), x.x();
    fields.row(2 * i + 1) << 0, 1, x.x(), x.y();
  }
  stress_element s{std::move(element), {}, 0, 0};
  s.inertia_loads = s.element.mass() * fields;
  s.mass = fields.col(0).dot(s.inertia_loads.col(0));
  s.inertia = fields.col(2).dot(s.inertia_loads.col(2));
  return s;
}

// Adds the consistent nodal forces of a point force `f` acting at `p` (body frame, relative to the
// scaling centre) to `loads`. Unlike sbfem::add_point_force (a point on the boundary), `p` may lie
// inside the grain (a DEM contact point): it is moved along the ray from the centre onto the boundary
// (the scaled boundary coordinate xi = 1) and the force is shared by the shape functions there
// (method.md §1: (1-s)F and sF for a 2-node element). `grain` names the grain in errors.
inline void add_point_load(const sbfem::boundary_mesh& mesh, const vec2& p, const vec2& f,
                           Eigen::VectorXd& loads, std::size_t grain) {
  const int order = mesh.shape.order();
  for (int e = 0; e < mesh.element_count(); ++e) {
    const int ia = mesh.node(e, 0), ib = mesh.node(e, order);
    const vec2& a = mesh.nodes[static_cast<std::size_t>(ia)];
    const vec2& b = mesh.nodes[static_cast<std::size_t>(ib)];
    if (cross<double>(a, p) < 0 || cross<double>(p, b) < 0) continue;
    const double xi = cross<double>(p, b - a) / cross<double>(a, b);  // method.md §1
    if (!(xi > 0) || !std::isfinite(xi)) break;
    const double t = (p / xi - a).dot(b - a) / (b - a).squaredNorm();
    if (order == 1) {  // 2-node element: (1-s)F and sF without building the shape functions
      loads.segment<2>(2 * ia) += (1 - t) * f;
      loads.segment<2>(2 * ib) += t * f;
      return;
    }
    const Eigen::VectorXd n = mesh.shape.values(2 * t - 1);
    for (int j = 0; j <= order; ++j) loads.segment<2>(2 * mesh.node(e, j)) += n(j) * f;
    return;
  }
  throw numerical_error("grain " + std::to_string(grain) +
                        ": a contact point lies at the scaling centre or outside every sector; "
                        "it cannot be placed on the S-element boundary");
}

// Adds the d'Alembert load -M a_rigid (method.md §1) of the rigid acceleration that the loads cause
// (a = F/m, angular acceleration T/I about the centre) and of the centripetal field -omega^2 r, so
// the total is self-equilibrated. Same load as sbfem::inertia_load, in O(n) from the precomputed
// inertia_loads instead of a 2n x 2n product per call.
inline void add_dalembert_load(const stress_element& s, double angular_velocity, Eigen::VectorXd& loads) {
  vec2 force = vec2::Zero();
  double torque = 0;
  for (Eigen::Index i = 0; i < loads.size() / 2; ++i) {
    const vec2 fi = loads.segment<2>(2 * i);
    force += fi;
    torque += cross<double>(s.element.relative_nodes()[static_cast<std::size_t>(i)], fi);
  }
  const Eigen::Vector4d acc(force.x() / s.mass, force.y() / s.mass, torque / s.inertia,
                            -angular_velocity * angular_velocity);
  loads.noalias() -= s.inertia_loads * acc;
}

// Centre and volume-average stress of the grain for self-equilibrated nodal loads (body frame).
struct stress_pair {
  voigt3<double> centre = voigt3<double>::Zero();
  voigt3<double> average = voigt3<double>::Zero();
};

// Centre: the precomputed 3 x 2n map; average: the Love formula of the nodal forces
// (sbfem::love_stress, method.md §1). Equal to sbfem::quasi_static_solve for self-equilibrated
// loads, without its displacement solve.
inline stress_pair stress_from_loads(const stress_element& s, const Eigen::VectorXd& loads) {
  return {s.element.centre_stress_per_force() * loads, sbfem::love_stress(s.element, loads)};
}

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
