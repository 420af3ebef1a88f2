#pragma once
// Grain stress kernels (grain_stress.hpp). Included by grain_stress.hpp (header-only) or compiled
// once by <sbfdem/src.hpp> (SBFDEM_SEPARATE_COMPILATION, see core/config.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::breakage {

SBFDEM_KERNEL_DEF void validate(const grain_discretisation& d) {
  const std::string at = "breakage.discretisation.";
  if (d.element_order < 1 || d.element_order > sbfem::max_element_order) {
    throw invalid_parameter(at + "element_order = " + std::to_string(d.element_order) + " is invalid (must be 1.." +
                            std::to_string(sbfem::max_element_order) + ")");
  }
  if (d.choice == grain_discretisation::rule::uniform && (d.elements_per_edge < 1 || d.elements_per_edge > 64)) {
    throw invalid_parameter(at + "elements_per_edge = " + std::to_string(d.elements_per_edge) +
                            " is invalid (must be 1..64)");
  }
  if (d.choice == grain_discretisation::rule::corner_graded &&
      (d.layers < 0 || d.layers > 8 || !(d.ratio > 0.0 && d.ratio < 1.0))) {
    throw invalid_parameter(at + "layers must be 0..8 and ratio in (0, 1) (got " + std::to_string(d.layers) + ", " +
                            std::to_string(d.ratio) + ")");
  }
  if (d.choice != grain_discretisation::rule::resolved) return;
  const sbfem::resolved_edges& r = d.resolved;
  if (!(r.tolerance > 0.0 && r.tolerance < 1.0)) {
    throw invalid_parameter(at + "resolved.tolerance = " + std::to_string(r.tolerance) +
                            " is invalid (must be in (0, 1))");
  }
  if (r.min_order < 1 || r.max_order > sbfem::max_element_order || r.min_order > r.max_order) {
    throw invalid_parameter(at + "resolved.min_order, max_order must satisfy 1 <= min_order <= max_order <= " +
                            std::to_string(sbfem::max_element_order) + " (got " + std::to_string(r.min_order) + ", " +
                            std::to_string(r.max_order) + ")");
  }
  if (r.max_nodes < 3 * r.min_order || r.max_nodes > 4096) {
    throw invalid_parameter(at + "resolved.max_nodes = " + std::to_string(r.max_nodes) +
                            " is invalid (must be 3 x min_order..4096)");
  }
}

SBFDEM_KERNEL_DEF sbfem::edge_layout grain_layout(const geometry::polygon& shape, const grain_discretisation& d) {
  validate(d);
  switch (d.choice) {
    case grain_discretisation::rule::resolved: {
      sbfem::resolved_edges r = d.resolved;
      r.max_nodes = std::max(r.max_nodes, static_cast<int>(shape.size()) * r.min_order);  // every edge one element
      return sbfem::resolved_layout(shape, geometry::centroid(shape), r);
    }
    case grain_discretisation::rule::corner_graded:
      return sbfem::layout_of(sbfem::corner_graded_edges{d.element_order, d.layers, d.ratio}, shape);
    case grain_discretisation::rule::uniform:
      break;
  }
  return sbfem::layout_of(sbfem::runtime_edges{d.element_order, d.elements_per_edge}, shape);
}

SBFDEM_KERNEL_DEF sbfem::s_element make_grain_element(const geometry::polygon& shape, const sbfem::material& mat,
                                                      const grain_discretisation& d,
                                                      const sbfem::element_options& opt) {
  if (shape.size() < 3) throw invalid_polygon(std::string(opt.label) + ": the polygon has fewer than 3 vertices");
  return sbfem::make_element(shape, mat, sbfem::fixed_layout{grain_layout(shape, d)}, sbfem::automatic_decomposition{},
                             std::nullopt, opt);
}

SBFDEM_KERNEL_DEF stress_element make_stress_element(sbfem::s_element element) {
  const Eigen::Index n = element.dof_count();
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(n), r_perp(n);
  for (Eigen::Index i = 0; i < n / 2; ++i) {
    const vec2& x = element.relative_nodes()[static_cast<std::size_t>(i)];
    tx(2 * i) = 1;
    r_perp.segment<2>(2 * i) << -x.y(), x.x();
  }
  stress_element s{std::move(element), {}, 0, 0};
  s.inertia_loads = s.element.rigid_inertia_loads();
  s.mass = tx.dot(s.inertia_loads.col(0));
  s.inertia = r_perp.dot(s.inertia_loads.col(2));
  s.centre_per_acceleration = s.element.centre_stress_per_force() * s.inertia_loads;
  for (Eigen::Index k = 0; k < 4; ++k) {
    s.average_per_acceleration.col(k) = sbfem::love_stress(s.element, Eigen::VectorXd(s.inertia_loads.col(k)));
  }
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& map = s.element.centre_stress_per_force();
  s.rows.resize(s.element.mesh().nodes.size());
  for (std::size_t k = 0; k < s.rows.size(); ++k) {
    const Eigen::Index c = 2 * static_cast<Eigen::Index>(k);
    s.rows[k] = {s.element.mesh().nodes[k], map.col(c), map.col(c + 1)};
  }
  const sbfem::boundary_mesh& mesh = s.element.mesh();
  for (int e = 0; e < mesh.element_count(); ++e) s.element_ends.push_back(mesh.nodes[std::size_t(mesh.node(e, 0))]);
  s.element_ends.push_back(mesh.nodes[0]);
  return s;
}

SBFDEM_KERNEL_DEF stress_element make_grain_stress_element(const geometry::polygon& shape, const sbfem::material& mat,
                                                           const grain_discretisation& d, sbfem::element_options opt,
                                                           bool flexibility) {
  opt.mass_matrix = false;
  opt.flexibility = flexibility;
  return make_stress_element(make_grain_element(shape, mat, d, opt));
}

namespace detail {
// Where a force at p (body frame) acts on the boundary: the element whose sector holds p and the
// parameter t in [0, 1] of p / xi(p) along it (docs/method.md §1).
struct boundary_place {
  int element = 0;
  double t = 0;
};

SBFDEM_KERNEL [[noreturn]] void refuse_contact_point(const vec2& p, const vec2& f, std::size_t grain, const char* why) {
  std::ostringstream m;
  m << "grain " << grain << ": the contact point (" << p.x() << ", " << p.y() << ") relative to the scaling centre, "
    << "force (" << f.x() << ", " << f.y() << "), " << why;
  throw numerical_error(m.str());
}

// Whether the force f at p adds anything: false for a zero force (a grain wholly in a wall's solid
// feels nothing); a non-finite point or force is refused.
SBFDEM_KERNEL bool acts(const vec2& p, const vec2& f, std::size_t grain) {
  if (!(p.allFinite() && f.allFinite())) refuse_contact_point(p, f, grain, "is not finite");
  return !(f.x() == 0 && f.y() == 0);
}

// A point at the centre (within round-off of the element's size) has no ray of its own: the force's
// line of action passes the centre and meets the boundary where the force enters the grain, along
// -f (statically equivalent: the same resultant and moment). A deep overlap puts it there: a
// fragment pushed wholly into another body gets the push-out force through its centroid.
// `end_at(e)`: the first node of element e (e < elements), end_at(elements) the first of element 0.
template <class EndAt>
boundary_place place_on_boundary(int elements, const EndAt& end_at, const vec2& p, const vec2& f, std::size_t grain) {
  const double size = end_at(0).norm();
  const vec2 q = p.norm() <= 1e-12 * size ? vec2(-size * f.stableNormalized()) : p;
  for (int e = 0; e < elements; ++e) {  // element e runs from end_at(e) to end_at(e + 1)
    const vec2& a = end_at(e);
    const vec2& b = end_at(e + 1);
    if (cross<double>(a, q) < 0 || cross<double>(q, b) < 0) continue;
    const double xi = cross<double>(q, b - a) / cross<double>(a, b);  // docs/method.md §1
    if (!(xi > 0) || !std::isfinite(xi)) break;
    return {e, (q / xi - a).dot(b - a) / (b - a).squaredNorm()};
  }
  refuse_contact_point(p, f, grain, "cannot be placed on the S-element boundary");
}
}  // namespace detail

SBFDEM_KERNEL_DEF void add_point_load(const sbfem::boundary_mesh& mesh, const vec2& p, const vec2& f,
                                      Eigen::VectorXd& loads, std::size_t grain) {
  if (!detail::acts(p, f, grain)) return;
  const int order = mesh.shape.order();
  const int elements = mesh.element_count();
  const detail::boundary_place at = detail::place_on_boundary(
      elements,
      [&](int e) -> const vec2& { return mesh.nodes[static_cast<std::size_t>(e < elements ? e * order : 0)]; }, p, f,
      grain);
  const double t = at.t;
  if (order == 1) {  // 2-node element: (1-s)F and sF without building the shape functions
    loads.segment<2>(2 * mesh.node(at.element, 0)) += (1 - t) * f;
    loads.segment<2>(2 * mesh.node(at.element, 1)) += t * f;
    return;
  }
  double n[sbfem::max_element_order + 1];
  mesh.shape.values(2 * t - 1, n);
  for (int j = 0; j <= order; ++j) loads.segment<2>(2 * mesh.node(at.element, j)) += n[j] * f;
}

SBFDEM_KERNEL_DEF void add_contact(const stress_element& s, const vec2& p, const vec2& f, contact_sums& sums,
                                   std::size_t grain) {
  const sbfem::boundary_mesh& mesh = s.element.mesh();
  if (!detail::acts(p, f, grain)) return;
  const int order = mesh.shape.order();
  const detail::boundary_place at = detail::place_on_boundary(
      static_cast<int>(s.element_ends.size()) - 1,
      [&](int e) -> const vec2& { return s.element_ends[static_cast<std::size_t>(e)]; }, p, f, grain);
  double n[sbfem::max_element_order + 1] = {1 - at.t, at.t};
  if (order > 1) mesh.shape.values(2 * at.t - 1, n);
  vec2 xb = vec2::Zero();
  const std::size_t first = static_cast<std::size_t>(at.element * order);
  for (int j = 0; j <= order; ++j) {
    const std::size_t k = first + static_cast<std::size_t>(j);  // mesh.node(at.element, j) without the modulo
    const contact_row& row = s.rows[k < s.rows.size() ? k : 0];
    sums.centre += n[j] * (row.per_fx * f.x() + row.per_fy * f.y());
    xb += n[j] * row.node;
  }
  sums.love += voigt3<double>(xb.x() * f.x(), xb.y() * f.y(), 0.5 * (xb.x() * f.y() + xb.y() * f.x()));
  sums.force += f;
  sums.moment += cross<double>(xb, f);
}

SBFDEM_KERNEL_DEF stress_pair stress_from_contacts(const stress_element& s, const contact_sums& sums,
                                                   double angular_velocity) {
  const Eigen::Vector4d acc(sums.force.x() / s.mass, sums.force.y() / s.mass, sums.moment / s.inertia,
                            -angular_velocity * angular_velocity);
  return {sums.centre - s.centre_per_acceleration * acc,
          sums.love / s.element.area() - s.average_per_acceleration * acc};
}

SBFDEM_KERNEL_DEF void add_dalembert_load(const stress_element& s, double angular_velocity, Eigen::VectorXd& loads) {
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

SBFDEM_KERNEL_DEF stress_pair stress_from_loads(const stress_element& s, const Eigen::VectorXd& loads) {
  return {s.element.centre_stress_per_force() * loads, sbfem::love_stress(s.element, loads)};
}

}  // namespace sbfdem::breakage
