// Part of the link test, compiled header-only like link_a.cpp and link_b.cpp: calls every kernel
// (core/config.hpp) once, so the header-only form of each (a function template) is instantiated,
// compiled and linked. Returns the largest relative error of a patch test: under the uniform
// strain eps, every stress the kernels recover is D eps and the displacement anywhere is eps x
// (Song 2018, ch. 2: the constant-strain modes are exact). Elsewhere the kernels are tested in
// the separate-compilation mode, against the book and analytical solutions (tests/test_sbfem.cpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sbfdem/sbfdem.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace {

namespace sb = sbfdem::sbfem;
using sbfdem::vec2;

double relative_error(const Eigen::Vector3d& got, const Eigen::Vector3d& expected) {
  return (got - expected).norm() / expected.norm();
}

}  // namespace

double sbfdem_link_kernels() {
  const sbfdem::geometry::polygon pentagon = sbfdem::testing::regular_polygon<double>(5, 1.0, 0.3);
  const sb::material mat{10.0, 0.25, 2.0, sb::plane::stress};
  const Eigen::Vector3d eps(1e-3, -2e-4, 5e-4);  // (eps_x, eps_y, gamma_xy)
  const auto field = [&](const vec2& x) {
    return vec2(eps(0) * x.x() + 0.5 * eps(2) * x.y(), 0.5 * eps(2) * x.x() + eps(1) * x.y());
  };
  double worst = 0.0;
  for (const bool schur : {false, true}) {
    const sb::s_element el = schur ? sb::make_element(pentagon, mat, sb::linear_edges{2}, sb::schur_decomposition{})
                                   : sb::make_element(pentagon, mat, sb::linear_edges{2}, sb::eigen_decomposition{});
    const Eigen::Vector3d sigma = el.elasticity() * eps;
    const std::vector<vec2> nodes = el.boundary_nodes();
    Eigen::VectorXd u(el.dof_count());
    for (std::size_t a = 0; a < nodes.size(); ++a) u.segment<2>(2 * static_cast<Eigen::Index>(a)) = field(nodes[a]);
    const Eigen::VectorXd f = el.stiffness() * u;
    const vec2 inside(0.2, -0.1);
    worst = std::max({worst, relative_error(sb::stress_at_centre(el, u), sigma),
                      relative_error(sb::stress_at(el, u, inside), sigma),
                      relative_error(sb::average_stress(el, u), sigma), relative_error(sb::love_stress(el, f), sigma),
                      (sb::displacement_at(el, u, inside) - field(inside)).norm() / field(inside).norm()});
    for (const sb::stress_sample& s : sb::sampled_stresses(el, u))
      worst = std::max(worst, relative_error(s.stress, sigma));
    const sb::quasi_static_result qs = sb::quasi_static_solve(el, f);
    worst = std::max({worst, relative_error(qs.centre_stress, sigma), relative_error(qs.average_stress, sigma)});
    const sbfdem::breakage::stress_element se = sbfdem::breakage::make_stress_element(el);
    Eigen::VectorXd loads = f;
    sbfdem::breakage::add_dalembert_load(se, 0.0, loads);  // f is self-equilibrated: adds ~0
    worst = std::max(worst, relative_error(sbfdem::breakage::stress_from_loads(se, loads).centre, sigma));
    // The load builders and the time step: finite, and a point load and its d'Alembert load balance.
    Eigen::VectorXd point = sb::point_force_loads(el, nodes[0], vec2(1.0, 0.5));
    point += sb::inertia_load(el, sb::rigid_acceleration{vec2(1.0, 0.5) / (mat.density * el.area()), 0.0, 0.0});
    sbfdem::breakage::add_point_load(el.mesh(), nodes[1] - el.scaling_centre(), vec2(0.0, 1.0), point, 0);
    sbfdem::breakage::add_point_load(el.mesh(), nodes[1] - el.scaling_centre(), vec2(0.0, -1.0), point, 0);
    worst =
        std::max({worst, sb::net_load(el, point).head<2>().norm(), el.body_load(vec2(0.0, -9.81)).hasNaN() ? 1.0 : 0.0,
                  std::isfinite(el.critical_time_step()) ? 0.0 : 1.0});
  }
  return worst;
}
