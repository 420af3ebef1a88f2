#pragma once
// Quasi-static load kernels (quasi_static.hpp). Included by quasi_static.hpp (header-only) or
// compiled once by <sbfdem/src.hpp> (SBFDEM_SEPARATE_COMPILATION, see core/config.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/sbfem/quasi_static.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::sbfem {

SBFDEM_KERNEL_DEF void add_point_force(const s_element& el, const vec2& point, const vec2& force, Eigen::VectorXd& f,
                                       double tolerance) {
  if (f.size() != el.dof_count()) {
    throw invalid_parameter("add_point_force: the load vector has " + std::to_string(f.size()) +
                            " entries, the element " + std::to_string(el.dof_count()) + " DOFs");
  }
  const boundary_mesh& mesh = el.mesh();
  const vec2 p = point - el.scaling_centre();
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity(), best_t = 0.0;
  for (int e = 0; e < mesh.element_count(); ++e) {
    const vec2& a = mesh.nodes[static_cast<std::size_t>(mesh.node(e, 0))];
    const vec2& b = mesh.nodes[static_cast<std::size_t>(mesh.node(e, mesh.shape.order()))];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const double d = (a + t * (b - a) - p).norm();
    if (d < best_d) {
      best_d = d;
      best = e;
      best_t = t;
    }
  }
  if (!(best_d <= tolerance * el.size()) || !force.allFinite()) {
    std::ostringstream s;
    s.precision(17);
    s << "add_point_force: the point (" << point.x() << ", " << point.y() << ") is "
      << (force.allFinite() ? "not on the element boundary (distance " + std::to_string(best_d) + ")"
                            : "loaded by a non-finite force");
    throw invalid_parameter(s.str());
  }
  const Eigen::VectorXd nv = mesh.shape.values(2.0 * best_t - 1.0);
  for (Eigen::Index j = 0; j < nv.size(); ++j) {
    f.segment<2>(2 * mesh.node(best, static_cast<int>(j))) += nv(j) * force;
  }
}

SBFDEM_KERNEL_DEF Eigen::VectorXd point_force_loads(const s_element& el, const vec2& point, const vec2& force,
                                                    double tolerance) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(el.dof_count());
  add_point_force(el, point, force, f, tolerance);
  return f;
}

SBFDEM_KERNEL_DEF Eigen::VectorXd inertia_load(const s_element& el, const rigid_acceleration& acc) {
  if (!el.has_mass_matrix()) {  // the same field from M [tx ty r_perp r]
    const Eigen::Vector4d w(acc.linear.x(), acc.linear.y(), acc.angular, -acc.angular_velocity * acc.angular_velocity);
    return -(el.rigid_inertia_loads() * w);
  }
  Eigen::VectorXd a(el.dof_count());
  for (std::size_t i = 0; i < el.relative_nodes().size(); ++i) {
    const vec2& r = el.relative_nodes()[i];
    a.segment<2>(2 * static_cast<Eigen::Index>(i)) =
        acc.linear + acc.angular * perp<double>(r) - acc.angular_velocity * acc.angular_velocity * r;
  }
  return -(el.mass() * a);
}

SBFDEM_KERNEL_DEF Eigen::Vector3d net_load(const s_element& el, const Eigen::VectorXd& f) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < el.relative_nodes().size(); ++i) {
    const vec2 fi = f.segment<2>(2 * static_cast<Eigen::Index>(i));
    s += Eigen::Vector3d(fi.x(), fi.y(), cross<double>(el.relative_nodes()[i], fi));
  }
  return s;
}

SBFDEM_KERNEL_DEF quasi_static_result quasi_static_solve(const s_element& el, const Eigen::VectorXd& forces,
                                                         const rigid_acceleration& acc, bool strict, double tolerance) {
  detail::check_displacements(el, forces, "quasi_static_solve: nodal forces");
  const Eigen::VectorXd f = forces + inertia_load(el, acc);
  if (!f.allFinite()) {
    throw invalid_parameter("quasi_static_solve: the nodal forces plus the d'Alembert load overflow");
  }
  // The residual in units of the largest load component, a power of two (an exact scaling), so
  // that neither the norms nor the net moment overflow: the relative residual is scale-free.
  const double largest = f.size() > 0 ? f.cwiseAbs().maxCoeff() : 0.0;
  const double unit = largest > 0.0 ? std::ldexp(1.0, std::ilogb(largest)) : 1.0;
  const Eigen::VectorXd g = f / unit;
  const Eigen::Vector3d net = net_load(el, g);
  quasi_static_result r;
  r.residual = net * unit;
  double scale = 0.0;
  for (Eigen::Index i = 0; i < g.size() / 2; ++i) scale += g.segment<2>(2 * i).norm();
  const Eigen::Vector3d res(net(0), net(1), net(2) / (0.5 * el.size()));
  r.relative_residual = scale > 0.0 ? res.norm() / scale : 0.0;
  // Written so that a NaN residual refuses.
  if (strict && !(r.relative_residual <= tolerance)) {
    std::ostringstream s;
    s << "quasi_static_solve: the load is not self-equilibrated: net force (" << r.residual(0) << ", " << r.residual(1)
      << "), net moment " << r.residual(2) << " (relative residual " << r.relative_residual << " > " << tolerance
      << ")";
    throw invalid_parameter(s.str());
  }
  r.displacements = el.flexibility() * f;
  r.centre_stress = el.centre_stress_per_force() * f;
  if (!r.displacements.allFinite() || !r.centre_stress.allFinite()) {
    std::ostringstream s;
    s << "quasi_static_solve: the displacements or stresses overflow (largest load component " << largest
      << " on an element of size " << el.size() << ")";
    throw numerical_error(s.str());
  }
  r.average_stress = average_stress(el, r.displacements);
  return r;
}

}  // namespace sbfdem::sbfem
