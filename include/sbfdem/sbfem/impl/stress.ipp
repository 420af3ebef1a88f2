#pragma once
// Stress recovery kernels (stress.hpp). Included by stress.hpp (header-only) or compiled once by
// <sbfdem/src.hpp> (SBFDEM_SEPARATE_COMPILATION, see core/config.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>
#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::sbfem {

namespace detail {

SBFDEM_KERNEL_DEF Eigen::VectorXd higher_power(const s_element& el, double xi, double shift, const Eigen::VectorXd& c) {
  const Eigen::MatrixXd& t = el.higher_block();
  const double l = std::log(xi);
  if (el.strategy_used() != strategy::eigen) {  // quasi-triangular, not block-diagonal
    const Eigen::MatrixXd a = (t - shift * Eigen::MatrixXd::Identity(t.rows(), t.cols())) * l;
    return a.exp() * c;
  }
  Eigen::VectorXd out(c.size());
  Eigen::Index o = 0;
  for (const int size : el.higher_block_sizes()) {
    const double g = std::exp((t(o, o) - shift) * l);
    if (size == 1) {
      out(o) = g * c(o);
    } else {
      const double cs = std::cos(t(o, o + 1) * l), sn = std::sin(t(o, o + 1) * l);
      out(o) = g * (cs * c(o) + sn * c(o + 1));
      out(o + 1) = g * (-sn * c(o) + cs * c(o + 1));
    }
    o += size;
  }
  return out;
}

SBFDEM_KERNEL_DEF Eigen::VectorXd element_dofs(const s_element& el, int e, const Eigen::VectorXd& v) {
  const int k = el.mesh().shape.order() + 1;
  Eigen::VectorXd out(2 * k);
  for (int j = 0; j < k; ++j) out.segment<2>(2 * j) = v.segment<2>(2 * el.mesh().node(e, j));
  return out;
}

SBFDEM_KERNEL_DEF Eigen::MatrixXd element_rows(const s_element& el, int e, const Eigen::MatrixXd& m) {
  const int k = el.mesh().shape.order() + 1;
  Eigen::MatrixXd out(2 * k, m.cols());
  for (int j = 0; j < k; ++j) out.middleRows<2>(2 * j) = m.middleRows<2>(2 * el.mesh().node(e, j));
  return out;
}

SBFDEM_KERNEL_DEF void check_displacements(const s_element& el, const Eigen::VectorXd& u, const char* what) {
  if (u.size() != el.dof_count()) {
    throw invalid_parameter(std::string(what) + ": expected " + std::to_string(el.dof_count()) +
                            " values (one pair per boundary node), got " + std::to_string(u.size()));
  }
  if (!u.allFinite()) throw invalid_parameter(std::string(what) + ": a value is not finite");
}

}  // namespace detail

SBFDEM_KERNEL_DEF sector_point locate(const s_element& el, const vec2& point) {
  const vec2 p = point - el.scaling_centre();
  const double pn = p.norm();
  if (!std::isfinite(pn)) throw invalid_parameter("S-element: the point is not finite");
  if (pn <= 1e-14 * el.size()) return {};
  const boundary_mesh& mesh = el.mesh();
  const int order = mesh.shape.order();
  int best = 0;
  double best_score = -2.0;
  for (int e = 0; e < mesh.element_count(); ++e) {
    const vec2& a = mesh.nodes[static_cast<std::size_t>(mesh.node(e, 0))];
    const vec2& b = mesh.nodes[static_cast<std::size_t>(mesh.node(e, order))];
    const double score = std::min(cross<double>(a, p) / a.norm(), cross<double>(p, b) / b.norm()) / pn;
    if (score > best_score) {
      best_score = score;
      best = e;
    }
  }
  const vec2& a = mesh.nodes[static_cast<std::size_t>(mesh.node(best, 0))];
  const vec2& b = mesh.nodes[static_cast<std::size_t>(mesh.node(best, order))];
  const double xi = cross<double>(p, b - a) / cross<double>(a, b);
  if (!(xi <= 1.0 + 1e-9)) {
    std::ostringstream s;
    s.precision(17);
    s << "S-element: the point (" << point.x() << ", " << point.y() << ") lies outside the element (xi = " << xi
      << " in the sector of boundary element " << best << ")";
    throw invalid_parameter(s.str());
  }
  const double t = (p / xi - a).dot(b - a) / (b - a).squaredNorm();
  return {best, std::min(xi, 1.0), std::clamp(2.0 * t - 1.0, -1.0, 1.0)};
}

SBFDEM_KERNEL_DEF voigt3<double> strain_at(const s_element& el, const Eigen::VectorXd& u, const sector_point& sp) {
  detail::check_displacements(el, u, "S-element displacements");
  voigt3<double> eps = el.centre_strain_map() * u;
  const Eigen::Index r = el.higher_block().rows();
  if (r == 0 || sp.xi <= 0.0) return eps;
  const Eigen::VectorXd f = detail::higher_power(el, sp.xi, 1.0, el.higher_coefficients() * u);
  const element_b b = b_matrices(el.mesh().shape, element_coordinates(el.mesh(), sp.element), sp.eta);
  const Eigen::MatrixXd phi = detail::element_rows(el, sp.element, el.higher_modes());
  eps += (b.b1 * phi * el.higher_block() + b.b2 * phi) * f;
  return eps;
}

SBFDEM_KERNEL_DEF voigt3<double> stress_at(const s_element& el, const Eigen::VectorXd& u, const vec2& point) {
  return el.elasticity() * strain_at(el, u, locate(el, point));
}

SBFDEM_KERNEL_DEF voigt3<double> stress_at_centre(const s_element& el, const Eigen::VectorXd& u) {
  detail::check_displacements(el, u, "S-element displacements");
  return el.elasticity() * (el.centre_strain_map() * u);
}

SBFDEM_KERNEL_DEF vec2 displacement_at(const s_element& el, const Eigen::VectorXd& u, const vec2& point) {
  detail::check_displacements(el, u, "S-element displacements");
  const sector_point sp = locate(el, point);
  const Eigen::Matrix<double, 6, 1> c = el.exact_coefficients() * u;
  const vec2 x = point - el.scaling_centre();
  vec2 out(c(0) + c(2) * x.x() + c(4) * 0.5 * x.y() - c(5) * x.y(),
           c(1) + c(3) * x.y() + c(4) * 0.5 * x.x() + c(5) * x.x());
  const Eigen::Index r = el.higher_block().rows();
  if (r == 0 || sp.xi <= 0.0) return out;
  const Eigen::VectorXd ub = el.higher_modes() * detail::higher_power(el, sp.xi, 0.0, el.higher_coefficients() * u);
  const element_b b = b_matrices(el.mesh().shape, element_coordinates(el.mesh(), sp.element), sp.eta);
  out += b.n * detail::element_dofs(el, sp.element, ub);
  return out;
}

SBFDEM_KERNEL_DEF voigt3<double> love_stress(const s_element& el, const Eigen::VectorXd& f) {
  voigt3<double> s = voigt3<double>::Zero();
  for (std::size_t a = 0; a < el.relative_nodes().size(); ++a) {
    const vec2& x = el.relative_nodes()[a];
    const vec2 fa = f.segment<2>(2 * static_cast<Eigen::Index>(a));
    s += voigt3<double>(x.x() * fa.x(), x.y() * fa.y(), 0.5 * (x.x() * fa.y() + x.y() * fa.x()));
  }
  return s / el.area();
}

SBFDEM_KERNEL_DEF voigt3<double> average_stress(const s_element& el, const Eigen::VectorXd& u) {
  detail::check_displacements(el, u, "S-element displacements");
  return love_stress(el, el.stiffness() * u);
}

SBFDEM_KERNEL_DEF std::vector<stress_sample> sampled_stresses(const s_element& el, const Eigen::VectorXd& u,
                                                              const std::vector<double>& xi_levels) {
  std::vector<stress_sample> out{{el.scaling_centre(), stress_at_centre(el, u)}};
  for (const double xi : xi_levels) {
    if (!(xi > 0.0 && xi <= 1.0)) {
      throw invalid_parameter("sampled_stresses: xi level " + std::to_string(xi) + " is outside (0, 1]");
    }
  }
  for (int e = 0; e < el.mesh().element_count(); ++e) {
    const Eigen::Matrix2Xd x = element_coordinates(el.mesh(), e);
    const vec2 mid = x * el.mesh().shape.values(0.0);
    for (const double xi : xi_levels) {
      out.push_back({el.scaling_centre() + xi * mid, el.elasticity() * strain_at(el, u, {e, xi, 0.0})});
    }
  }
  return out;
}

}  // namespace sbfdem::sbfem
