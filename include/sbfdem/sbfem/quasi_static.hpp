#pragma once
// Quasi-static load of a free S-element: nodal loads of point forces on the boundary, the
// d'Alembert load of a rigid-body acceleration, and the solve with the rigid modes removed.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::sbfem {

// Rigid-body motion of the grain: acceleration of the scaling centre [m/s^2], angular
// acceleration [rad/s^2] and angular velocity [rad/s] (centripetal term) about it.
struct rigid_acceleration {
  vec2 linear = vec2::Zero();
  double angular = 0.0;
  double angular_velocity = 0.0;
};

struct quasi_static_result {
  Eigen::VectorXd displacements;  // orthogonal to the rigid modes
  voigt3<double> centre_stress = voigt3<double>::Zero();
  voigt3<double> average_stress = voigt3<double>::Zero();
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();  // net (Fx, Fy, Mz about the centre) of the load
  double relative_residual = 0.0;                      // |(Fx, Fy, Mz / R)| / sum_a |f_a|, R = half the element size
};

// Adds the nodal loads of a point force F at a boundary point (global coordinates): N_i(eta) F,
// i.e. (1 - s) F and s F for a 2-node element (docs/method.md §1). Throws invalid_parameter when the
// point is farther than tolerance * size from the boundary.
SBFDEM_KERNEL void add_point_force(const s_element& el, const vec2& point, const vec2& force, Eigen::VectorXd& f,
                                   double tolerance = 1e-6);

SBFDEM_KERNEL Eigen::VectorXd point_force_loads(const s_element& el, const vec2& point, const vec2& force,
                                                double tolerance = 1e-6);

// d'Alembert load -M a of the rigid acceleration a_i = a + alpha e_z x r_i - omega^2 r_i at node i.
SBFDEM_KERNEL Eigen::VectorXd inertia_load(const s_element& el, const rigid_acceleration& acc);

// Net force and moment (about the scaling centre) of nodal loads.
SBFDEM_KERNEL Eigen::Vector3d net_load(const s_element& el, const Eigen::VectorXd& f);

// Solves K u = f - M a with the rigid modes removed (u = K^+ (f - M a)). An unequilibrated load is
// reported in the result; with strict = true a relative residual above `tolerance` throws
// invalid_parameter instead.
SBFDEM_KERNEL quasi_static_result quasi_static_solve(const s_element& el, const Eigen::VectorXd& forces,
                                                     const rigid_acceleration& acc = {}, bool strict = false,
                                                     double tolerance = 1e-8);

}  // namespace sbfdem::sbfem

#if !defined(SBFDEM_SEPARATE_COMPILATION)
#include "sbfdem/sbfem/impl/quasi_static.ipp"
#endif
