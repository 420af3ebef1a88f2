// Grain stress from contact forces through an S-element: the default discretisation's centre stress
// against independent FEM values (docs/reference-values.md R1, R2), d'Alembert load, and the
// average stress against the Love formula of the contact forces.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model.hpp"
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

// Centre stress of a force fa at a and -fa at b through a stress element and the breakage model's
// load mapping (add_point_load, add_dalembert_load, stress_from_loads).
voigt3<double> centre_stress_of_pair(const b::stress_element& e, const vec2& a, const vec2& b_, const vec2& fa) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(e.element.dof_count());
  const vec2 c = e.element.scaling_centre();
  b::add_point_load(e.element.mesh(), a - c, fa, f, 0);
  b::add_point_load(e.element.mesh(), b_ - c, -fa, f, 0);
  b::add_dalembert_load(e, 0.0, f);
  return b::stress_from_loads(e, f).centre;
}

const s::material unit_material{1.0, 0.25, 1.0, s::plane::stress};

// The same through the breakage model's default S-element (make_grain_element), for the polygon
// scaled by `scale` and moved by `shift`; the loads (a diametral pair, +-fa at +-a) are given for
// the unscaled polygon.
voigt3<double> default_centre_stress(const sbfdem::geometry::polygon& unit, double scale, const vec2& shift,
                                     const vec2& a, const vec2& fa) {
  std::vector<vec2> v;
  for (const vec2& x : unit) v.push_back(scale * x + shift);
  const sbfdem::geometry::polygon poly(v);
  const b::stress_element e =
      b::make_stress_element(b::make_grain_element(poly, unit_material, b::default_model_params().discretisation));
  return centre_stress_of_pair(e, scale * a + shift, -scale * a + shift, fa);
}

// An independent, refined solve of the same pair: element ends at both load points with a
// geometric patch of ends around them and corner grading, order 5 (the level-A reference of
// benchmarks/bench_load_mapping.cpp, within 1e-4 of order 7 there).
voigt3<double> refined_centre_stress(const sbfdem::geometry::polygon& poly, const vec2& a, const vec2& b_,
                                     const vec2& fa) {
  const s::point_refined_edges d{5, 1, {a, b_}, 2, 0.1, 0.3, 1e-9, 1, 0.2};
  return centre_stress_of_pair(b::make_stress_element(s::make_element(poly, unit_material, d)), a, b_, fa);
}

double relative_error(const voigt3<double>& s, const voigt3<double>& ref) { return (s - ref).norm() / ref.norm(); }
}  // namespace

// docs/reference-values.md R1 and R2 (FreeFem++, converged): the default discretisation of the
// breakage model against an independent solve, also scaled by 0.01 (stress x 100) and far from the
// origin (the stress of a traction problem depends on neither place nor, per unit force, E).
TEST_CASE("default breakage discretisation: R2 square mid-edge and hexagon vertex, R1 16-gon") {
  const sbfdem::geometry::polygon square({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  const auto hexagon = sbfdem::testing::regular_polygon<double>(6, 1.0, pi / 2);
  const auto sixteen = sbfdem::testing::regular_polygon<double>(16, 1.0, pi / 2);
  const voigt3<double> r2_square(0.3151628, -0.9625046, 0), r2_hexagon(0.3282614, -1.0052688, 0),
      r1_sixteen(0.3191625, -0.9579551, 0);
  for (const double scale : {1.0, 0.01}) {
    for (const vec2& shift : {vec2(0, 0), vec2(3.7e4, -1.2e4)}) {
      CAPTURE(scale);
      CAPTURE(shift.x());
      // Measured errors (benchmarks/RESULTS.md, load mapping, tolerance 1e-3): 2.8e-4 and 4.1e-3.
      CHECK(relative_error(default_centre_stress(square, scale, shift, vec2(0, -1), vec2(0, 1)) * scale, r2_square) <
            5e-4);
      CHECK(relative_error(default_centre_stress(hexagon, scale, shift, vec2(0, 1), vec2(0, -1)) * scale, r2_hexagon) <
            8e-3);
    }
  }
  // Measured 3.3e-4.
  CHECK(relative_error(default_centre_stress(sixteen, 1.0, vec2(0, 0), vec2(0, 1), vec2(0, -1)), r1_sixteen) < 7e-4);
  // The pre-issue-11 default (one linear element per edge) misses the square's splitting tension
  // entirely: sxx = 0 exactly (the forces land on the corners).
  const b::stress_element lin = element_of(square, 1.0);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(lin.element.dof_count());
  b::add_point_load(lin.element.mesh(), vec2(0, -1), vec2(0, 1), f, 0);
  b::add_point_load(lin.element.mesh(), vec2(0, 1), vec2(0, -1), f, 0);
  CHECK(std::abs(b::stress_from_loads(lin, f).centre[0]) < 1e-12);
}

// Loads off the nodes, where the interpolation of the load mapping matters: the equilateral triangle
// (the hardest measured polygon) at 0.3 of an edge and 5 % of an edge from a corner, and an
// irregular pentagon at 0.3 of an edge, each against an independent refined solve. The pair
// presses along the line through the centroid; measured errors in the comments.
TEST_CASE("default breakage discretisation: loads off the nodes against a refined solve") {
  const auto triangle = sbfdem::testing::regular_polygon<double>(3, 1.0, pi / 2);
  const sbfdem::geometry::polygon pentagon({{0, 0}, {2, -0.2}, {2.6, 1.1}, {1.2, 2.0}, {-0.3, 1.2}});
  struct load_case {
    const sbfdem::geometry::polygon* poly;
    double t;    // where along edge 0 the first force acts
    double tol;  // about twice the measured error
  };
  // Measured with the layout tolerance 2e-3: 7.0e-4, 1.8e-3, 1.7e-3; with 1e-3 the triangle cases
  // give 6.9e-4 and 1.8e-3 against bench_load_mapping's reference.
  std::vector<load_case> cases{load_case{&triangle, 0.3, 1.5e-3}, load_case{&triangle, 0.05, 4e-3},
                               load_case{&pentagon, 0.3, 3.5e-3}};
  // Under the sanitizers (tests/sanitizer.hpp) only the triangle at 5 % of an edge, on the same code
  // paths and with the same tolerance: the three refined solves took 93 % of this test program
  // there (ASan + UBSan: 67.3 s of CPU, 21.5 s with the one case); Release runs all three.
  if (sbfdem_test::sanitized) cases = {cases[1]};
  for (const load_case& lc : cases) {
    const sbfdem::geometry::polygon& poly = *lc.poly;
    const vec2 a = poly[0] + lc.t * (poly[1] - poly[0]), c = sbfdem::geometry::centroid(poly);
    // The other force where the line from a through the centroid leaves the polygon.
    vec2 b_ = a;
    for (std::size_t i = 1; i + 1 <= poly.size(); ++i) {
      const vec2 p = poly.vertex(i), q = poly.vertex(i + 1), d = c - a;
      const double den = sbfdem::cross<double>(d, q - p);
      if (std::abs(den) < 1e-14) continue;
      const double t = sbfdem::cross<double>(p - a, q - p) / den, u = sbfdem::cross<double>(p - a, d) / den;
      if (t > 1 && u >= 0 && u <= 1) b_ = a + t * d;
    }
    const vec2 fa = (b_ - a).normalized();
    const b::stress_element e =
        b::make_stress_element(b::make_grain_element(poly, unit_material, b::default_model_params().discretisation));
    CAPTURE(lc.t);
    CAPTURE(poly.size());
    CHECK(relative_error(centre_stress_of_pair(e, a, b_, fa), refined_centre_stress(poly, a, b_, fa)) < lc.tol);
  }
}

// The breakage model's path (make_grain_stress_element, add_contact, stress_from_contacts: no mass
// matrix, no K^+, O(contacts) per check) against the full element and the nodal loads
// (add_point_load, add_dalembert_load, stress_from_loads), for contacts inside the grain on several
// elements and a spinning grain.
TEST_CASE("stress from contact sums equals the nodal-load path of the full element") {
  const sbfdem::geometry::polygon pentagon({{0, 0}, {2, -0.2}, {2.6, 1.1}, {1.2, 2.0}, {-0.3, 1.2}});
  const auto hexagon = sbfdem::testing::regular_polygon<double>(6, 1.0, pi / 2);
  for (const sbfdem::geometry::polygon* poly : {&pentagon, &hexagon}) {
    const b::grain_discretisation d = b::default_model_params().discretisation;
    const s::material mat{30e9, 0.25, 2650, s::plane::strain};
    const b::stress_element full = b::make_stress_element(b::make_grain_element(*poly, mat, d));
    const b::stress_element lean = b::make_grain_stress_element(*poly, mat, d);
    CHECK_FALSE(lean.element.has_mass_matrix());
    CHECK(lean.mass == doctest::Approx(full.mass).epsilon(1e-14));
    CHECK(lean.inertia == doctest::Approx(full.inertia).epsilon(1e-14));
    const vec2 c = full.element.scaling_centre();
    // Contacts just inside the boundary (in the overlap), at several places, not in equilibrium.
    std::vector<std::pair<vec2, vec2>> contacts;
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const vec2 p = poly->vertex(i) + (0.15 + 0.13 * double(i)) * (poly->vertex(i + 1) - poly->vertex(i));
      contacts.push_back({0.98 * (p - c), vec2(std::cos(1.0 + double(i)), std::sin(2.0 * double(i)))});
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(full.element.dof_count());
    b::contact_sums sums;
    for (const auto& [p, force] : contacts) {
      b::add_point_load(full.element.mesh(), p, force, f, 0);
      b::add_contact(lean, p, force, sums, 0);
    }
    b::add_dalembert_load(full, 3.7, f);
    const b::stress_pair ref = b::stress_from_loads(full, f), got = b::stress_from_contacts(lean, sums, 3.7);
    // Measured: 3.0e-16 .. 1.5e-14 (round-off of the two summation orders).
    CHECK(relative_error(got.centre, ref.centre) < 5e-14);
    CHECK(relative_error(got.average, ref.average) < 5e-14);
  }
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
  for (int k = 0; k < 3; ++k)
    CHECK(st.centre[k] == doctest::Approx(q.centre_stress[k]).epsilon(1e-9).scale(q.centre_stress.norm()));
  for (int k = 0; k < 3; ++k)
    CHECK(st.average[k] == doctest::Approx(q.average_stress[k]).epsilon(1e-9).scale(q.average_stress.norm()));
}

TEST_CASE("a contact point at the scaling centre loads the boundary where its force enters the grain") {
  // A fragment pushed wholly into another body gets the push-out force through its centroid: the
  // load goes along its line of action to the boundary point it enters by (along -f). For a force
  // towards the centre from vertex 2 that point is vertex 2 itself (statically equivalent).
  const auto poly = sbfdem::testing::regular_polygon<double>(6, 0.01, 0.2);
  const b::stress_element e = element_of(poly);
  const vec2 c = e.element.scaling_centre(), v2 = poly[2] - c, f = -4.0 * v2 / v2.norm();
  Eigen::VectorXd at_centre = Eigen::VectorXd::Zero(e.element.dof_count()), at_vertex = at_centre;
  b::add_point_load(e.element.mesh(), vec2::Zero(), f, at_centre, 5);
  b::add_point_load(e.element.mesh(), v2, f, at_vertex, 5);
  CHECK((at_centre - at_vertex).norm() < 1e-12 * f.norm());
  const auto [force, moment] = resultant(e, at_centre);
  CHECK((force - f).norm() < 1e-12 * f.norm());
  CHECK(std::abs(moment) < 1e-12 * f.norm() * 0.01);
  // A zero force adds nothing, wherever it is; a point that is not finite is refused naming the grain.
  Eigen::VectorXd none = Eigen::VectorXd::Zero(e.element.dof_count());
  b::add_point_load(e.element.mesh(), vec2::Zero(), vec2::Zero(), none, 5);
  CHECK(none.norm() == 0);
  const vec2 nan_point(std::nan(""), 0.0);
  CHECK_THROWS_WITH_AS(b::add_point_load(e.element.mesh(), nan_point, f, none, 5),
                       doctest::Contains("grain 5: the contact point (nan, 0) relative to the scaling centre, force ("),
                       sbfdem::numerical_error);
  CHECK_THROWS_WITH_AS(b::add_point_load(e.element.mesh(), v2, vec2(std::nan(""), 1.0), none, 5),
                       doctest::Contains("), is not finite"), sbfdem::numerical_error);
}

TEST_CASE("rotate_stress turns the principal directions by the frame angle") {
  const voigt3<double> body(2.0, -1.0, 0.5);
  const double a = 0.7;
  const b::principal_stress<double> p0 = b::principal(body), p1 = b::principal(b::rotate_stress(body, a));
  CHECK(p1.sigma1 == doctest::Approx(p0.sigma1).epsilon(1e-14));
  CHECK(p1.sigma2 == doctest::Approx(p0.sigma2).epsilon(1e-14));
  CHECK(p1.theta == doctest::Approx(p0.theta + a).epsilon(1e-14));
}
