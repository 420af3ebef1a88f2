// Grain stress from contact forces through an S-element: consistent nodal loads, d'Alembert load,
// centre stress from the precomputed map against the element's own displacement solution, and the
// average stress against the Love formula of the contact forces.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/quasi_static.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace s = sbfdem::sbfem;
using sbfdem::vec2;
using sbfdem::voigt3;

namespace {
using sbfdem::pi;

b::stress_element element_of(const sbfdem::geometry::polygon& p, double density = 2650) {
  return b::make_stress_element(s::make_element(p, s::material{30e9, 0.25, density, s::plane::stress}));
}

// Resultant force and moment about the centre of nodal loads.
std::pair<vec2, double> resultant(const b::stress_element& e, const Eigen::VectorXd& f) {
  vec2 force = vec2::Zero();
  double moment = 0;
  for (Eigen::Index i = 0; i < f.size() / 2; ++i) {
    force += f.segment<2>(2 * i);
    moment += sbfdem::cross<double>(e.element.relative_nodes()[static_cast<std::size_t>(i)], f.segment<2>(2 * i));
  }
  return {force, moment};
}

// The S-element's own path: u = K^+ f, centre strain from the displacement map, sigma = D eps.
voigt3<double> centre_stress_by_displacements(const b::stress_element& e, const Eigen::VectorXd& f) {
  const Eigen::VectorXd u = e.element.flexibility() * f;
  return e.element.elasticity() * (e.element.centre_strain_map() * u);
}
}  // namespace

TEST_CASE("Brazilian 16-gon: centre stress from two contact forces matches the reference within 5 %") {
  const auto poly = sbfdem::testing::regular_polygon<double>(16, 1.0, pi / 2);
  const b::stress_element e = element_of(poly);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(e.element.dof_count());
  b::add_point_load(e.element.mesh(), vec2(0, 1), vec2(0, -1), f, 0);
  b::add_point_load(e.element.mesh(), vec2(0, -1), vec2(0, 1), f, 0);
  const b::stress_pair st = b::stress_from_loads(e, f);
  // FreeFem++ converged values (shared/reference/brazilian-ngon.md); one linear element per edge
  // is a discretisation with an error of a few per cent at N = 16.
  CHECK(st.centre[0] == doctest::Approx(0.3191625).epsilon(0.05));
  CHECK(st.centre[1] == doctest::Approx(-0.9579551).epsilon(0.05));
  CHECK(std::abs(st.centre[2]) < 1e-12);
  const voigt3<double> by_u = centre_stress_by_displacements(e, f);
  for (int k = 0; k < 3; ++k) CHECK(st.centre[k] == doctest::Approx(by_u[k]).epsilon(1e-9).scale(1.0));
}

TEST_CASE("average stress of contact loads on the boundary equals the Love formula of the contacts") {
  const sbfdem::geometry::polygon poly({{0, 0}, {2, -0.2}, {2.6, 1.1}, {1.2, 2.0}, {-0.3, 1.2}});
  const b::stress_element e = element_of(poly);
  const vec2 c = sbfdem::geometry::centroid(poly);
  // Two pairs of opposite contacts on four edges, each pair pressing along its chord (a balanced set).
  const std::vector<vec2> pts = {0.3 * poly[0] + 0.7 * poly[1], 0.5 * poly[2] + 0.5 * poly[3],
                                 0.8 * poly[3] + 0.2 * poly[4], 0.4 * poly[1] + 0.6 * poly[2]};
  const vec2 d0 = 1.5 * (pts[1] - pts[0]), d1 = 0.8 * (pts[3] - pts[2]);
  const std::vector<vec2> forces = {d0, -d0, d1, -d1};
  Eigen::VectorXd f = Eigen::VectorXd::Zero(e.element.dof_count());
  for (std::size_t i = 0; i < pts.size(); ++i) b::add_point_load(e.element.mesh(), pts[i] - c, forces[i], f, 3);
  // Love formula of the contact forces themselves (independent of the nodal loads).
  sbfdem::mat2 sum = sbfdem::mat2::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) sum += (pts[i] - c) * forces[i].transpose();
  const sbfdem::mat2 love = 0.5 * (sum + sum.transpose()) / sbfdem::geometry::area(poly);
  b::add_dalembert_load(e, 0.0, f);  // balanced already: adds only round-off
  const auto [force, moment] = resultant(e, f);
  CHECK(force.norm() < 1e-14);
  CHECK(std::abs(moment) < 1e-14);
  const b::stress_pair st = b::stress_from_loads(e, f);
  CHECK(st.average[0] == doctest::Approx(love(0, 0)).epsilon(1e-12));
  CHECK(st.average[1] == doctest::Approx(love(1, 1)).epsilon(1e-12));
  CHECK(st.average[2] == doctest::Approx(love(0, 1)).epsilon(1e-12));
  // ... and the S-element's average from its own displacement solution, (1/A) sum sym(x (K u)).
  const Eigen::VectorXd ku = e.element.stiffness() * (e.element.flexibility() * f);
  CHECK((ku - f).norm() < 1e-9 * f.norm());
  const voigt3<double> by_u = centre_stress_by_displacements(e, f);
  for (int k = 0; k < 3; ++k) CHECK(st.centre[k] == doctest::Approx(by_u[k]).epsilon(1e-9).scale(1.0));
}

TEST_CASE("d'Alembert load: a single force gives a = F/m and alpha = T/I and balances exactly") {
  const auto poly = sbfdem::testing::regular_polygon<double>(7, 0.01, 0.3);
  const double rho = 2650;
  const b::stress_element e = element_of(poly, rho);
  CHECK(e.mass == doctest::Approx(rho * sbfdem::geometry::area(poly)).epsilon(1e-12));
  CHECK(e.inertia == doctest::Approx(rho * sbfdem::geometry::polar_moment(poly)).epsilon(1e-12));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(e.element.dof_count());
  const vec2 p = poly[2] - sbfdem::geometry::centroid(poly);
  b::add_point_load(e.element.mesh(), p, vec2(3.0, -1.0), f, 0);
  const Eigen::VectorXd contact_only = f;
  b::add_dalembert_load(e, 40.0, f);  // with a centripetal field, omega = 40 rad/s
  const auto [force, moment] = resultant(e, f);
  CHECK(force.norm() < 1e-13 * 3.2);
  CHECK(std::abs(moment) < 1e-13 * 3.2 * 0.01);
  // The same load from sbfem's own d'Alembert term with a = F/m, alpha = T/I (rho A, rho J exact).
  const double m = rho * sbfdem::geometry::area(poly), inertia = rho * sbfdem::geometry::polar_moment(poly);
  const double torque = sbfdem::cross<double>(p, vec2(3.0, -1.0));
  const s::rigid_acceleration acc{vec2(3.0, -1.0) / m, torque / inertia, 40.0};
  const Eigen::VectorXd reference = contact_only + s::inertia_load(e.element, acc);
  CHECK((f - reference).norm() < 1e-12 * reference.norm());
  // ... and sbfem's quasi-static solve of it gives the same centre stress, with no residual.
  const s::quasi_static_result q = s::quasi_static_solve(e.element, contact_only, acc, true);
  const b::stress_pair st = b::stress_from_loads(e, f);
  for (int k = 0; k < 3; ++k) CHECK(st.centre[k] == doctest::Approx(q.centre_stress[k]).epsilon(1e-9).scale(q.centre_stress.norm()));
  for (int k = 0; k < 3; ++k) CHECK(st.average[k] == doctest::Approx(q.average_stress[k]).epsilon(1e-9).scale(q.average_stress.norm()));
}

TEST_CASE("rotate_stress turns the principal directions by the frame angle") {
  const voigt3<double> body(2.0, -1.0, 0.5);
  const double a = 0.7;
  const b::principal_stress<double> p0 = b::principal(body), p1 = b::principal(b::rotate_stress(body, a));
  CHECK(p1.sigma1 == doctest::Approx(p0.sigma1).epsilon(1e-14));
  CHECK(p1.sigma2 == doctest::Approx(p0.sigma2).epsilon(1e-14));
  CHECK(p1.theta == doctest::Approx(p0.theta + a).epsilon(1e-14));
}
