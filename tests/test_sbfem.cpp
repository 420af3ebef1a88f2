// Tests of the S-element (sbfem module): Song's book values, identities, patch tests,
// independent routes (constant-strain triangle, the plain eigenvector route of the book,
// numerical integration of the stress field), convergence with asserted rates, hard cases and
// every invalid input. Tolerances are stated at each check.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "sanitizer.hpp"
#include "sbfdem/sbfem/sbfem.hpp"

using namespace sbfdem;
using namespace sbfdem::sbfem;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
using sbfdem::pi;

geometry::polygon regular(int n, double r, double phase = 0.5 * pi, vec2 offset = vec2::Zero()) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * pi * i / n;
    v.push_back(offset + r * vec2(std::cos(t), std::sin(t)));
  }
  return geometry::polygon(v);
}

geometry::polygon poly(std::vector<vec2> v) { return geometry::polygon(std::move(v)); }

double rel(const MatrixXd& a, const MatrixXd& b) { return (a - b).norm() / b.norm(); }

const material book{10.0, 0.0, 2.0, plane::stress};

// Nodal displacements of rigid motions about the scaling centre (absolute translation, rotation).
MatrixXd rigid(const s_element& el) {
  MatrixXd r(el.dof_count(), 3);
  for (std::size_t i = 0; i < el.relative_nodes().size(); ++i) {
    const vec2& x = el.relative_nodes()[i];
    r.row(2 * i) << 1, 0, -x.y();
    r.row(2 * i + 1) << 0, 1, x.x();
  }
  return r;
}

// Polar moment of area about the scaling centre.
double polar_about_centre(const geometry::polygon& p, const s_element& el) {
  return geometry::polar_moment(p) + geometry::area(p) * (geometry::centroid(p) - el.scaling_centre()).squaredNorm();
}

// K symmetric, K * rigid = 0, sum of x-x mass = rho A, r'Mr = rho J_O (all relative to `tol`).
void check_identities(const geometry::polygon& p, const s_element& el, double tol) {
  const MatrixXd& k = el.stiffness();
  CHECK((k - k.transpose()).norm() / k.norm() <= tol);
  const MatrixXd r = rigid(el);
  CHECK((k * r).norm() / (k.norm() * r.norm()) <= tol);
  const double rho = el.material_data().density;
  double mx = 0;
  for (Eigen::Index i = 0; i < k.rows(); i += 2)
    for (Eigen::Index j = 0; j < k.rows(); j += 2) mx += el.mass()(i, j);
  CHECK(std::abs(mx - rho * geometry::area(p)) <= tol * rho * geometry::area(p));
  const VectorXd rot = r.col(2);
  const double jo = rho * polar_about_centre(p, el);
  CHECK(std::abs(rot.dot(el.mass() * rot) - jo) <= tol * jo);
  // Eigenvalues: the non-trivial ones lie strictly right of 1 (book convention, Song 2018 ch. 3).
  const Eigen::Index n = el.dof_count();
  CHECK(el.eigenvalues().size() == n);
  CHECK(el.eigenvalues()(n - 1) == std::complex<double>(0.0));
  if (n > 6) CHECK(el.eigenvalue_gap() > 1.0);
}

// A linear field u = A x + b on the boundary gives sigma = D eps(A) everywhere (to `tol` relative);
// at the centre, as the average, and at up to `points` points off the sector mid-lines.
void patch_test(const s_element& el, double tol, std::size_t points = 1000) {
  Eigen::Matrix2d a;
  a << 1.0e-3, 2.0e-3, -0.5e-3, 3.0e-3;
  const vec2 b(0.3, -0.7);
  const std::vector<vec2> nodes = el.boundary_nodes();
  VectorXd u(el.dof_count());
  for (std::size_t i = 0; i < nodes.size(); ++i) u.segment<2>(2 * i) = a * nodes[i] + b;
  const voigt3<double> exact = el.elasticity() * voigt3<double>(a(0, 0), a(1, 1), a(0, 1) + a(1, 0));
  const double scale = exact.norm();
  CHECK((stress_at_centre(el, u) - exact).norm() <= tol * scale);
  CHECK((average_stress(el, u) - exact).norm() <= tol * scale);
  if (points >= nodes.size()) {
    for (const stress_sample& s : sampled_stresses(el, u, {0.1, 0.5, 1.0})) {
      CHECK((s.stress - exact).norm() <= tol * scale);
    }
  }
  // Points off the sector mid-lines, and the displacement there.
  for (std::size_t i = 0; i < std::min(points, nodes.size()); ++i) {
    const vec2 q = el.scaling_centre() + 0.7 * (0.3 * (nodes[i] - el.scaling_centre()) +
                                                0.7 * (nodes[(i + 1) % nodes.size()] - el.scaling_centre()));
    CHECK((stress_at(el, u, q) - exact).norm() <= tol * scale);
    CHECK((displacement_at(el, u, q) - (a * q + b)).norm() <= tol * (a * q + b).norm());
  }
}

// The book's route (Song 2018 ch. 3, docs/method.md §1 steps 1-6): EigenSolver on the full Z,
// the 2n largest real parts, zero modes replaced by translations, modal mass formula.
// Z assembled here from the element's coefficient matrices, preconditioned with P = diag(E0)^-1/2
// (E_s = P E P; docs/method.md §1, steps 1-2), independently of the element's own Z.
struct independent_z {
  coefficient_matrices c;
  VectorXd p;
  MatrixXd e0, e1, z;
};

independent_z assemble_z(const s_element& el) {
  independent_z r{coefficients(el.mesh(), el.elasticity(), el.material_data().density), {}, {}, {}, {}};
  const Eigen::Index n = r.c.e0.rows();
  r.p = r.c.e0.diagonal().cwiseSqrt().cwiseInverse();
  r.e0 = r.p.asDiagonal() * r.c.e0 * r.p.asDiagonal();
  r.e1 = r.p.asDiagonal() * r.c.e1 * r.p.asDiagonal();
  const MatrixXd e2 = r.p.asDiagonal() * r.c.e2 * r.p.asDiagonal();
  const MatrixXd e0i = r.e0.inverse();
  r.z.resize(2 * n, 2 * n);
  r.z << -e0i * r.e1.transpose(), e0i, -r.e1 * e0i * r.e1.transpose() + e2, r.e1 * e0i;
  return r;
}

void plain_route(const s_element& el, MatrixXd& k, MatrixXd& m, Eigen::VectorXcd& lam) {
  const independent_z iz = assemble_z(el);
  const coefficient_matrices& c = iz.c;
  const VectorXd& p = iz.p;
  const Eigen::Index n = c.e0.rows();
  const Eigen::EigenSolver<MatrixXd> es(iz.z);
  std::vector<Eigen::Index> idx(2 * n);
  for (Eigen::Index i = 0; i < 2 * n; ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(),
            [&](Eigen::Index a, Eigen::Index b) { return es.eigenvalues()(a).real() > es.eigenvalues()(b).real(); });
  Eigen::MatrixXcd v(2 * n, n);
  lam.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    v.col(j) = es.eigenvectors().col(idx[j]);
    lam(j) = es.eigenvalues()(idx[j]);
  }
  v.rightCols(2).setZero();
  lam.tail(2).setZero();
  for (Eigen::Index i = 0; i < n; i += 2) {
    v(i, n - 2) = 1.0 / p(i);
    v(i + 1, n - 1) = 1.0 / p(i + 1);
  }
  const Eigen::MatrixXcd vu = v.topRows(n), vi = vu.inverse();
  k = p.cwiseInverse().asDiagonal() * (v.bottomRows(n) * vi).real() * p.cwiseInverse().asDiagonal();
  Eigen::MatrixXcd mm = vu.transpose() * (p.asDiagonal() * c.m0 * p.asDiagonal()) * vu;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) mm(i, j) /= 2.0 + lam(i) + lam(j);
  m = p.cwiseInverse().asDiagonal() * (vi.transpose() * mm * vi).real() * p.cwiseInverse().asDiagonal();
}

// Timoshenko cantilever (plane stress, fixed at x = 0, end shear P at x = L), exact
// displacement and stress (Timoshenko & Goodier 1970, sec. 21; Augarde & Deeks 2008).
struct cantilever {
  double l = 4, d = 1, p = 1, e = 1000, nu = 0.3;
  double inertia() const { return d * d * d / 12; }
  vec2 u(const vec2& x) const {
    const double i = inertia(), X = x.x(), Y = x.y();
    return vec2(-p * Y / (6 * e * i) * ((6 * l - 3 * X) * X + (2 + nu) * (Y * Y - d * d / 4)),
                p / (6 * e * i) * (3 * nu * Y * Y * (l - X) + (4 + 5 * nu) * d * d * X / 4 + (3 * l - X) * X * X));
  }
  voigt3<double> sigma(const vec2& x) const {
    const double i = inertia();
    return voigt3<double>(-p * (l - x.x()) * x.y() / i, 0.0, p / (2 * i) * (d * d / 4 - x.y() * x.y()));
  }
  // Strain energy of the exact field: integral of sigma : eps / 2 (Gauss, exact for polynomials).
  double energy() const {
    Eigen::VectorXd gx, gw;
    sbfem::detail::gauss_legendre(8, gx, gw);
    double w = 0;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        const voigt3<double> s = sigma(vec2(0.5 * l * (1 + gx(i)), 0.5 * d * gx(j)));
        w += gw(i) * gw(j) * (s(0) * s(0) / e + 2 * (1 + nu) / e * s(2) * s(2)) / 2;
      }
    return w * 0.25 * l * d;
  }
  geometry::polygon shape() const { return poly({vec2(0, -d / 2), vec2(l, -d / 2), vec2(l, d / 2), vec2(0, d / 2)}); }
};

double observed_rate(double e1, double e2, double h1, double h2) { return std::log(e1 / e2) / std::log(h1 / h2); }

}  // namespace

TEST_CASE("material: elasticity matrices and validation naming the field") {
  const Eigen::Matrix3d ds = elasticity_matrix({2.0, 0.25, 0.0, plane::stress});
  const double c = 2.0 / (1 - 0.0625);
  CHECK(ds(0, 0) == doctest::Approx(c).epsilon(1e-15));
  CHECK(ds(0, 1) == doctest::Approx(0.25 * c).epsilon(1e-15));
  CHECK(ds(2, 2) == doctest::Approx(0.375 * c).epsilon(1e-15));
  const Eigen::Matrix3d dn = elasticity_matrix({2.0, 0.25, 0.0, plane::strain});
  const double cn = 2.0 / (1.25 * 0.5);
  CHECK(dn(0, 0) == doctest::Approx(0.75 * cn).epsilon(1e-15));
  CHECK(dn(1, 0) == doctest::Approx(0.25 * cn).epsilon(1e-15));
  CHECK(dn(2, 2) == doctest::Approx(0.25 * cn).epsilon(1e-15));
  CHECK_THROWS_WITH_AS(validate({0.0, 0.2, 1.0, plane::stress}, "grain 7"),
                       "grain 7: material youngs_modulus must be finite and > 0 [Pa], got 0", invalid_parameter);
  CHECK_THROWS_WITH_AS(validate({1.0, 0.5, 1.0, plane::stress}),
                       "material.poisson_ratio: must be in (-1, 0.5), got 0.5", invalid_parameter);
  CHECK_THROWS_WITH_AS(validate({1.0, -1.0, 1.0, plane::stress}), doctest::Contains("poisson_ratio"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(validate({1.0, 0.2, -1.0, plane::stress}), doctest::Contains("density"), invalid_parameter);
  CHECK_THROWS_WITH_AS(validate({std::nan(""), 0.2, 1.0, plane::stress}), doctest::Contains("youngs_modulus"),
                       invalid_parameter);
  CHECK_THROWS_AS(make_element(regular(4, 1), material{1.0, 0.7, 1.0, plane::stress}), invalid_parameter);
}

TEST_CASE("line elements: Gauss-Lobatto nodes, Gauss quadrature, shape functions") {
  // GLL nodes: order 3 -> +-1/sqrt(5), order 4 -> 0, +-sqrt(3/7) (Abramowitz & Stegun 25.4.32).
  CHECK(line_shape(3).nodes()(1) == doctest::Approx(-1 / std::sqrt(5.0)).epsilon(1e-15));
  CHECK(line_shape(4).nodes()(1) == doctest::Approx(-std::sqrt(3.0 / 7)).epsilon(1e-15));
  CHECK(std::abs(line_shape(4).nodes()(2)) < 1e-15);
  for (int n = 1; n <= 11; ++n) {
    VectorXd x, w;
    sbfem::detail::gauss_legendre(n, x, w);
    // n points integrate x^(2n-2) exactly: 2/(2n-1).
    double s = 0;
    for (int i = 0; i < n; ++i) s += w(i) * std::pow(x(i), 2 * n - 2);
    CHECK(s == doctest::Approx(2.0 / (2 * n - 1)).epsilon(1e-14));
  }
  for (int p = 1; p <= 6; ++p) {
    const line_shape sh(p);
    for (int i = 0; i <= p; ++i) {
      const VectorXd v = sh.values(sh.nodes()(i));
      CHECK((v - VectorXd::Unit(p + 1, i)).norm() < 1e-13);
    }
    CHECK(sh.values(0.3).sum() == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(std::abs(sh.derivatives(0.3).sum()) < 1e-12);
    // d/deta of eta^p interpolated exactly: sum N_i' eta_i^p = p eta^(p-1).
    double d = 0;
    for (int i = 0; i <= p; ++i) d += sh.derivatives(0.3)(i) * std::pow(sh.nodes()(i), p);
    CHECK(d == doctest::Approx(p * std::pow(0.3, p - 1)).epsilon(1e-12));
  }
  // The allocation-free form (barycentric weights) equals the Lagrange products, up to order 10.
  for (int p = 1; p <= max_element_order; ++p) {
    const line_shape sh(p);
    double v[max_element_order + 1];
    for (const double eta : {-1.0, -0.37, 0.0, 0.81}) {
      sh.values(eta, v);
      CHECK((Eigen::Map<const VectorXd>(v, p + 1) - sh.values(eta)).norm() < 1e-13);
    }
  }
  CHECK_THROWS_WITH_AS(make_element(regular(4, 1), book, runtime_edges{0, 1}), doctest::Contains("element order"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(make_element(regular(4, 1), book, runtime_edges{1, 0}), doctest::Contains("elements_per_edge"),
                       invalid_parameter);
}

TEST_CASE("Song 2018 Examples 2.3 and 2.4: coefficient matrices of single 2-node elements") {
  auto single = [](vec2 a, vec2 b) {
    boundary_mesh m{{a, b}, {0}, line_shape(1)};
    return m;
  };
  // Example 2.3: element 2 of the square, E = 12, nu = 0 (printed as integers).
  const coefficient_matrices c23 =
      coefficients(single(vec2(1, -1), vec2(1, 1)), elasticity_matrix({12, 0, 1, plane::stress}), 1.0);
  MatrixXd e0(4, 4), e1(4, 4), e2(4, 4), m0(4, 4);
  e0 << 8, 0, 4, 0, 0, 4, 0, 2, 4, 0, 8, 0, 0, 2, 0, 4;
  e1 << -2, -3, 2, -3, 0, -1, 0, 1, 2, 3, -2, 3, 0, 1, 0, -1;
  e2 << 5, 0, -5, 0, 0, 7, 0, -7, -5, 0, 5, 0, 0, -7, 0, 7;
  m0 << 2, 0, 1, 0, 0, 2, 0, 1, 1, 0, 2, 0, 0, 1, 0, 2;
  CHECK((c23.e0 - e0).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((c23.e1 - e1).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((c23.e2 - e2).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((c23.m0 - m0 / 3).cwiseAbs().maxCoeff() < 1e-13);
  // Example 2.4: elements 1 and 2 with E = 10 (printed to 8 decimals: tolerance 5e-9).
  const Eigen::Matrix3d d = elasticity_matrix(book);
  const coefficient_matrices c1 = coefficients(single(vec2(-1, -1), vec2(1, -1)), d, 2.0);
  MatrixXd a0(4, 4), a1(4, 4), a2(4, 4);
  a0 << 3.33333333, 0, 1.66666667, 0, 0, 6.66666667, 0, 3.33333333, 1.66666667, 0, 3.33333333, 0, 0, 3.33333333, 0,
      6.66666667;
  a1 << -0.83333333, 0, 0.83333333, 0, 2.5, -1.66666667, 2.5, 1.66666667, 0.83333333, 0, -0.83333333, 0, -2.5,
      1.66666667, -2.5, -1.66666667;
  a2 << 5.83333333, 0, -5.83333333, 0, 0, 4.16666667, 0, -4.16666667, -5.83333333, 0, 5.83333333, 0, 0, -4.16666667, 0,
      4.16666667;
  CHECK((c1.e0 - a0).cwiseAbs().maxCoeff() < 5e-9);
  CHECK((c1.e1 - a1).cwiseAbs().maxCoeff() < 5e-9);
  CHECK((c1.e2 - a2).cwiseAbs().maxCoeff() < 5e-9);
  const coefficient_matrices c2 = coefficients(single(vec2(1, -1), vec2(1, 1)), d, 2.0);
  MatrixXd b1(4, 4);
  b1 << -1.66666667, -2.5, 1.66666667, -2.5, 0, -0.83333333, 0, 0.83333333, 1.66666667, 2.5, -1.66666667, 2.5, 0,
      0.83333333, 0, -0.83333333;
  CHECK((c2.e1 - b1).cwiseAbs().maxCoeff() < 5e-9);
  CHECK(c2.e2(1, 1) == doctest::Approx(5.83333333).epsilon(1e-9));
}

TEST_CASE("Song 2018 Examples 2.5 and 3.1: the square S-element") {
  const geometry::polygon sq = poly({vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)});
  const s_element el = make_element(sq, book, linear_edges{}, eigen_decomposition{});
  const coefficient_matrices c = coefficients(el.mesh(), el.elasticity(), 2.0);
  // Example 2.5, printed to 2 decimals (tolerance 0.005).
  MatrixXd e0(8, 8), e1(8, 8), e2(8, 8);
  e0 << 10, 0, 1.67, 0, 0, 0, 3.33, 0, 0, 10, 0, 3.33, 0, 0, 0, 1.67, 1.67, 0, 10, 0, 3.33, 0, 0, 0, 0, 3.33, 0, 10, 0,
      1.67, 0, 0, 0, 0, 3.33, 0, 10, 0, 1.67, 0, 0, 0, 0, 1.67, 0, 10, 0, 3.33, 3.33, 0, 0, 0, 1.67, 0, 10, 0, 0, 1.67,
      0, 0, 0, 3.33, 0, 10;
  e1 << -2.5, 2.5, 0.83, 0, 0, 0, 1.67, 2.5, 2.5, -2.5, 2.5, 1.67, 0, 0, 0, 0.83, 0.83, 0, -2.5, -2.5, 1.67, -2.5, 0, 0,
      -2.5, 1.67, -2.5, -2.5, 0, 0.83, 0, 0, 0, 0, 1.67, 2.5, -2.5, 2.5, 0.83, 0, 0, 0, 0, 0.83, 2.5, -2.5, 2.5, 1.67,
      1.67, -2.5, 0, 0, 0.83, 0, -2.5, -2.5, 0, 0.83, 0, 0, -2.5, 1.67, -2.5, -2.5;
  e2 << 10, 0, -5.83, 0, 0, 0, -4.17, 0, 0, 10, 0, -4.17, 0, 0, 0, -5.83, -5.83, 0, 10, 0, -4.17, 0, 0, 0, 0, -4.17, 0,
      10, 0, -5.83, 0, 0, 0, 0, -4.17, 0, 10, 0, -5.83, 0, 0, 0, 0, -5.83, 0, 10, 0, -4.17, -4.17, 0, 0, 0, -5.83, 0,
      10, 0, 0, -5.83, 0, 0, 0, -4.17, 0, 10;
  CHECK((c.e0 - e0).cwiseAbs().maxCoeff() < 0.005);
  CHECK((c.e1 - e1).cwiseAbs().maxCoeff() < 0.005);
  CHECK((c.e2 - e2).cwiseAbs().maxCoeff() < 0.005);
  // Example 3.1: eigenvalues 1.914854 (x2), 1 (x4), 0 (x2) to the printed 6 decimals; K to 4.
  for (int i = 0; i < 2; ++i) CHECK(std::abs(el.eigenvalues()(i) - 1.914854) < 5e-7);
  for (int i = 2; i < 6; ++i) CHECK(std::abs(el.eigenvalues()(i) - 1.0) < 1e-15);
  const MatrixXd& k = el.stiffness();
  CHECK(std::abs(k(0, 0) - 4.8936) < 5e-5);
  CHECK(std::abs(k(0, 1) - 1.25) < 5e-5);
  CHECK(std::abs(k(0, 2) + 2.3936) < 5e-5);
  CHECK(std::abs(k(0, 4) + 2.6064) < 5e-5);
  CHECK(std::abs(k(0, 6) - 0.1064) < 5e-5);
  check_identities(sq, el, 1e-12);
  // Time step from (K, M) against an independent generalized eigen solve of the same matrices.
  const Eigen::EigenSolver<MatrixXd> es(el.mass().inverse() * el.stiffness());
  const double w2 = es.eigenvalues().real().maxCoeff();
  CHECK(el.critical_time_step() == doctest::Approx(2.0 / std::sqrt(w2)).epsilon(1e-12));
}

TEST_CASE("Song 2018 Example 3.2: the regular pentagon against the book's plain eigenvector route") {
  std::vector<vec2> v;
  for (int i = 0; i < 5; ++i)
    v.push_back(vec2(std::cos((-126 + 72 * i) * pi / 180), std::sin((-126 + 72 * i) * pi / 180)));
  const geometry::polygon pent(v);
  for (const bool schur : {false, true}) {
    const s_element el = schur ? make_element(pent, book, linear_edges{}, schur_decomposition{}, vec2(0, 0))
                               : make_element(pent, book, linear_edges{}, eigen_decomposition{}, vec2(0, 0));
    MatrixXd k, m;
    Eigen::VectorXcd lam;
    plain_route(el, k, m, lam);
    CHECK(rel(el.stiffness(), k) < 1e-12);
    CHECK(rel(el.mass(), m) < 1e-12);
    for (Eigen::Index i = 0; i < 8; ++i) CHECK(std::abs(el.eigenvalues()(i) - lam(i)) < 1e-10);
    check_identities(pent, el, 1e-12);
    patch_test(el, 1e-12);
  }
}

TEST_CASE("a triangle S-element is the constant-strain triangle (K and consistent mass)") {
  const geometry::polygon tri = poly({vec2(0.1, 0.2), vec2(2.3, -0.4), vec2(0.9, 1.7)});
  const material mat{7.0, 0.3, 3.0, plane::strain};
  for (const bool schur : {false, true}) {
    const s_element el = schur ? make_element(tri, mat, linear_edges{}, schur_decomposition{})
                               : make_element(tri, mat, linear_edges{}, eigen_decomposition{});
    const std::vector<vec2> x = el.boundary_nodes();
    const double a = geometry::area(tri);
    Eigen::Matrix<double, 3, 6> b = Eigen::Matrix<double, 3, 6>::Zero();
    for (int i = 0; i < 3; ++i) {
      const vec2& p = x[(i + 1) % 3];
      const vec2& q = x[(i + 2) % 3];
      const double bi = p.y() - q.y(), ci = q.x() - p.x();  // Zienkiewicz, CST
      b(0, 2 * i) = bi / (2 * a);
      b(1, 2 * i + 1) = ci / (2 * a);
      b(2, 2 * i) = ci / (2 * a);
      b(2, 2 * i + 1) = bi / (2 * a);
    }
    const MatrixXd kcst = a * b.transpose() * elasticity_matrix(mat) * b;
    MatrixXd mcst = MatrixXd::Zero(6, 6);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        mcst.block<2, 2>(2 * i, 2 * j) = Eigen::Matrix2d::Identity() * 3.0 * a / 12 * (i == j ? 2 : 1);
    CHECK(rel(el.stiffness(), kcst) < 1e-12);
    CHECK(rel(el.mass(), mcst) < 1e-12);
    check_identities(tri, el, 1e-12);
    patch_test(el, 1e-12);
  }
}

TEST_CASE("eigen, Schur and Sylvester strategies agree; identities and patch test on random convex polygons") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  // Under the sanitizer (tests/sanitizer.hpp) the 3- to 5-gons only: three strategies of the 6- to
  // 8-gons' largest elements made this case 34 s there.
  const int trials = sbfdem_test::sanitized ? 3 : 6;
  for (int trial = 0; trial < trials; ++trial) {
    const int nv = 3 + trial;
    std::vector<vec2> v;
    for (int i = 0; i < nv; ++i) {
      const double t = 2 * pi * (i + 0.4 * jitter(rng)) / nv;
      v.push_back(vec2(2.0 * std::cos(t), 1.2 * std::sin(t)) + vec2(jitter(rng), jitter(rng)) * 0.2);
    }
    const geometry::polygon p(v);
    const material mat{3.0, 0.2 + 0.1 * trial / 6, 1.5, trial % 2 ? plane::strain : plane::stress};
    for (const runtime_edges disc :
         {runtime_edges{1, 1}, runtime_edges{1, 3}, runtime_edges{2, 1}, runtime_edges{3, 2}, runtime_edges{5, 1}}) {
      CAPTURE(trial);
      CAPTURE(disc.element_order);
      CAPTURE(disc.elements_per_edge);
      const s_element a = make_element(p, mat, disc, eigen_decomposition{});
      const s_element b = make_element(p, mat, disc, schur_decomposition{});
      const s_element c = make_element(p, mat, disc, sylvester_decomposition{});
      CHECK(b.strategy_used() == strategy::schur);
      CHECK(c.strategy_used() == strategy::sylvester);
      CHECK(rel(a.stiffness(), b.stiffness()) < 1e-11);
      CHECK(rel(c.stiffness(), b.stiffness()) < 1e-11);
      CHECK(rel(c.mass(), b.mass()) < 1e-11);
      CHECK(rel(c.centre_stress_per_force(), b.centre_stress_per_force()) < 1e-10);
      CHECK((c.eigenvalues() - b.eigenvalues()).norm() / b.eigenvalues().norm() < 1e-10);
      check_identities(p, c, 1e-11);
      patch_test(c, 1e-10);
      CHECK(rel(a.mass(), b.mass()) < 1e-11);
      CHECK((a.eigenvalues() - b.eigenvalues()).norm() / a.eigenvalues().norm() < 1e-10);
      CHECK(rel(a.centre_stress_per_force(), b.centre_stress_per_force()) < 1e-10);
      check_identities(p, a, 1e-11);
      check_identities(p, b, 1e-11);
      patch_test(b, 1e-10);
      if (disc.element_order == 1 && disc.elements_per_edge == 1) {
        MatrixXd k, m;
        Eigen::VectorXcd lam;
        plain_route(a, k, m, lam);
        CHECK(rel(a.stiffness(), k) < 1e-11);
        CHECK(rel(a.mass(), m) < 1e-11);
      }
    }
  }
}

// element_options::mass_matrix / flexibility = false (the breakage model's stress checks): M times
// the four rigid fields from six columns of the Lyapunov solution, and the centre-stress map from
// three solves, against the full M and K^+ of the same element; the full matrices are refused.
TEST_CASE("an element built without M and K^+: the rigid inertia loads and the centre map of the full build") {
  const geometry::polygon p = poly({{0, 0}, {2, -0.2}, {2.6, 1.1}, {1.2, 2.0}, {-0.3, 1.2}});
  const material mat{3.0, 0.3, 1.5, plane::strain};
  element_options lean;
  lean.mass_matrix = false;
  lean.flexibility = false;
  for (const runtime_edges disc : {runtime_edges{1, 1}, runtime_edges{3, 2}, runtime_edges{5, 1}}) {
    CAPTURE(disc.element_order);
    const s_element full = make_element(p, mat, disc);
    const s_element part = make_element(p, mat, disc, automatic_decomposition{}, std::nullopt, lean);
    MatrixXd fields(full.dof_count(), 4);
    for (std::size_t i = 0; i < full.relative_nodes().size(); ++i) {
      const vec2& x = full.relative_nodes()[i];
      fields.row(2 * i) << 1, 0, -x.y(), x.x();
      fields.row(2 * i + 1) << 0, 1, x.x(), x.y();
    }
    // Measured: 2.9e-16 .. 3.4e-15 (inertia loads), 2.9e-16 .. 3.6e-16 (centre map), 2.4e-16 .. 2.9e-15
    // (body and d'Alembert loads); K and the full path's inertia loads are the same bits.
    CHECK(rel(part.rigid_inertia_loads(), full.mass() * fields) < 7e-15);
    CHECK(rel(full.rigid_inertia_loads(), full.mass() * fields) == 0.0);
    CHECK(rel(part.centre_stress_per_force(), full.centre_stress_per_force()) < 1e-15);
    CHECK(rel(part.stiffness(), full.stiffness()) == 0.0);
    CHECK(rel(part.body_load(vec2(0.3, -9.8)), full.body_load(vec2(0.3, -9.8))) < 6e-15);
    const rigid_acceleration acc{vec2(0.4, -0.7), 1.3, 0.9};
    CHECK(rel(inertia_load(part, acc), inertia_load(full, acc)) < 6e-15);
    CHECK_FALSE(part.has_mass_matrix());
    CHECK_THROWS_AS((void)part.mass(), invalid_parameter);
    CHECK_THROWS_AS((void)part.flexibility(), invalid_parameter);
    CHECK_THROWS_AS((void)part.critical_time_step(), invalid_parameter);
  }
}

TEST_CASE("stress field: the volume integral of the recovered stress equals the Love formula of K u") {
  const geometry::polygon p = poly({vec2(0, 0), vec2(2, -0.3), vec2(2.6, 1.0), vec2(1.2, 2.0), vec2(-0.4, 1.1)});
  const s_element el = make_element(p, material{5.0, 0.3, 1.0, plane::stress}, runtime_edges{2, 2});
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 1e-3);
  VectorXd u(el.dof_count());
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = nd(rng);
  // Integral over sectors: dA = xi |J| dxi deta; Gauss in eta (exact) and 60 points in xi.
  VectorXd gx, gw, hx, hw;
  sbfem::detail::gauss_legendre(6, gx, gw);
  sbfem::detail::gauss_legendre(60, hx, hw);
  voigt3<double> integral = voigt3<double>::Zero();
  for (int e = 0; e < el.mesh().element_count(); ++e) {
    const Eigen::Matrix2Xd x = element_coordinates(el.mesh(), e);
    for (int i = 0; i < gx.size(); ++i) {
      const double jac = b_matrices(el.mesh().shape, x, gx(i)).jacobian;
      for (int j = 0; j < hx.size(); ++j) {
        const double xi = 0.5 * (1 + hx(j));
        integral += gw(i) * 0.5 * hw(j) * xi * jac * (el.elasticity() * strain_at(el, u, {e, xi, gx(i)}));
      }
    }
  }
  const voigt3<double> avg = average_stress(el, u);
  CHECK((integral / el.area() - avg).norm() <= 1e-8 * avg.norm());
  // The field at a boundary point is the strain of the interpolated boundary displacement in
  // the tangential direction: d(u.t)/ds at the element's midpoint.
  const sector_point sp{1, 1.0, 0.0};
  const voigt3<double> eps = strain_at(el, u, sp);
  const Eigen::Matrix2Xd x = element_coordinates(el.mesh(), 1);
  const vec2 t = (x.col(x.cols() - 1) - x.col(0)).normalized();
  const double len = (x.col(x.cols() - 1) - x.col(0)).norm();
  const VectorXd ue = sbfem::detail::element_dofs(el, 1, u);
  const VectorXd dn = el.mesh().shape.derivatives(0.0);
  vec2 du = vec2::Zero();
  for (Eigen::Index j = 0; j < dn.size(); ++j) du += dn(j) * ue.segment<2>(2 * j) * 2.0 / len;
  const double ett = t.x() * t.x() * eps(0) + t.y() * t.y() * eps(1) + t.x() * t.y() * eps(2);
  CHECK(std::abs(ett - t.dot(du)) <= 1e-10 * du.norm());
  // Principal stresses: invariants and the direction.
  const sbfdem::principal_stress<double> ps = sbfdem::principal(voigt3<double>(3.0, -1.0, 2.0));
  CHECK(ps.sigma1 + ps.sigma2 == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(ps.sigma1 * ps.sigma2 == doctest::Approx(-3.0 - 4.0).epsilon(1e-14));
  const vec2 n = ps.major_direction();
  Eigen::Matrix2d s;
  s << 3, 2, 2, -1;
  CHECK((s * n - ps.sigma1 * n).norm() < 1e-14);
}

TEST_CASE("quasi-static solve: equilibrated loads, d'Alembert loads, residual reporting") {
  const geometry::polygon p = regular(8, 1.0);
  const s_element el = make_element(p, material{1.0, 0.25, 2.0, plane::stress}, linear_edges{2});
  // Point forces: (1 - s) F and s F on a 2-node element.
  const VectorXd f1 = point_force_loads(el, 0.75 * p.vertex(0) + 0.25 * p.vertex(1), vec2(0.0, -4.0));
  CHECK(f1(1) == doctest::Approx(-2.0).epsilon(1e-12));  // 1/4 of the edge = 1/2 of its first element
  CHECK(f1(3) == doctest::Approx(-2.0).epsilon(1e-12));
  CHECK(std::abs(f1.sum() + 4.0) < 1e-12);
  CHECK_THROWS_WITH_AS(point_force_loads(el, vec2(0.2, 0.1), vec2(1, 0)),
                       doctest::Contains("not on the element boundary"), invalid_parameter);
  // Diametral load: equilibrated, K u = f, centre stress = map * f = stress from u.
  VectorXd f = point_force_loads(el, p.vertex(0), vec2(0, -1)) + point_force_loads(el, p.vertex(4), vec2(0, 1));
  const quasi_static_result r = quasi_static_solve(el, f, {}, true);
  CHECK(r.relative_residual < 1e-15);
  CHECK((el.stiffness() * r.displacements - f).norm() < 1e-12 * f.norm());
  CHECK((rigid(el).transpose() * r.displacements).norm() < 1e-12 * r.displacements.norm());
  CHECK((r.centre_stress - stress_at_centre(el, r.displacements)).norm() < 1e-12 * r.centre_stress.norm());
  CHECK((r.average_stress - love_stress(el, f)).norm() < 1e-12 * r.centre_stress.norm());
  CHECK(r.centre_stress(0) > 0);  // tension across the load line (Brazilian test)
  CHECK(r.centre_stress(1) < 0);
  // An unbalanced force is reported, and refused in strict mode.
  const VectorXd g = point_force_loads(el, p.vertex(0), vec2(0, -1));
  const quasi_static_result rg = quasi_static_solve(el, g);
  CHECK(rg.residual(1) == doctest::Approx(-1.0).epsilon(1e-14));
  CHECK(rg.relative_residual > 0.5);
  CHECK_THROWS_WITH_AS(quasi_static_solve(el, g, {}, true), doctest::Contains("not self-equilibrated"),
                       invalid_parameter);
  // The same force balanced by the d'Alembert load of a = F/m: equilibrated.
  const double mass = 2.0 * geometry::area(p);
  rigid_acceleration acc;
  acc.linear = vec2(0, -1.0 / mass);
  acc.angular = cross<double>(p.vertex(0) - el.scaling_centre(), vec2(0, -1)) / (2.0 * polar_about_centre(p, el));
  const quasi_static_result ra = quasi_static_solve(el, g, acc, true);
  CHECK(ra.relative_residual < 1e-12);
  // Self-weight balanced by the same acceleration gives no stress.
  rigid_acceleration fall;
  fall.linear = vec2(0, -9.81);
  const quasi_static_result rw = quasi_static_solve(el, el.body_load(vec2(0, -9.81)), fall, true);
  CHECK(rw.centre_stress.norm() < 1e-12 * 9.81 * 2.0);
  CHECK(rw.average_stress.norm() < 1e-12 * 9.81 * 2.0);
  // A spin about the centroid: the centrifugal load M w^2 r is self-equilibrated and, by the
  // 8-fold symmetry, gives equal biaxial tension at the centre; its average is the Love formula of
  // rho w^2 r over the area, rho w^2 J_O / (2 A) in each direction (exact: M is exact for r'Mr).
  rigid_acceleration spin;
  spin.angular_velocity = 3.0;
  const quasi_static_result rs = quasi_static_solve(el, VectorXd::Zero(el.dof_count()), spin, true);
  CHECK(rs.relative_residual < 1e-12);
  CHECK(rs.centre_stress(0) > 0);
  CHECK(std::abs(rs.centre_stress(0) - rs.centre_stress(1)) < 1e-10 * rs.centre_stress(0));
  CHECK(std::abs(rs.centre_stress(2)) < 1e-10 * rs.centre_stress(0));
  const double love = 2.0 * 9.0 * polar_about_centre(p, el) / (2.0 * geometry::area(p));
  CHECK(rs.average_stress(0) == doctest::Approx(love).epsilon(1e-12));
  CHECK(el.body_load(vec2(0, -9.81)).sum() == doctest::Approx(-9.81 * mass).epsilon(1e-12));
  CHECK_THROWS_WITH_AS(quasi_static_solve(el, VectorXd::Zero(3)), doctest::Contains("expected 32 values"),
                       invalid_parameter);
  // Loads near the largest double: the residual is formed in units of the largest load, so an
  // unbalanced one is refused (its norms overflowed to inf / inf = NaN, which passed), a balanced
  // one keeps its relative residual, and a solution that overflows (E = 1 Pa) is refused.
  const VectorXd huge_g = 1e300 * g;  // its squared norms overflow, the solution does not
  CHECK(quasi_static_solve(el, huge_g).relative_residual == doctest::Approx(rg.relative_residual).epsilon(1e-14));
  CHECK_THROWS_WITH_AS(quasi_static_solve(el, huge_g, {}, true), doctest::Contains("not self-equilibrated"),
                       invalid_parameter);
  const VectorXd huge_f = 1e308 * f;
  CHECK_THROWS_WITH_AS(quasi_static_solve(el, huge_f, {}, true),
                       doctest::Contains("the displacements or stresses overflow"), sbfdem::numerical_error);
  rigid_acceleration push;
  push.linear = vec2(-1e300, 0);  // its d'Alembert load, added to the largest double, overflows
  CHECK_THROWS_WITH_AS(
      quasi_static_solve(el, std::numeric_limits<double>::max() * VectorXd::Ones(el.dof_count()), push),
      "quasi_static_solve: the nodal forces plus the d'Alembert load overflow", invalid_parameter);
}

TEST_CASE("higher-order nodal loads of a point force use the shape functions") {
  const geometry::polygon sq = poly({vec2(0, 0), vec2(2, 0), vec2(2, 2), vec2(0, 2)});
  const s_element el = make_element(sq, book, lagrange_edges<3>{});
  const vec2 at(0.6, 0.0);  // eta = -0.4 on the first element
  const VectorXd f = point_force_loads(el, at, vec2(1.0, 2.0));
  const VectorXd n = el.mesh().shape.values(-0.4);
  for (int j = 0; j < 4; ++j) CHECK(f(2 * j) == doctest::Approx(n(j)).epsilon(1e-14));
  // Work equivalence: f . u = F . u(at) for a quadratic boundary field interpolated exactly.
  VectorXd u(el.dof_count());
  const std::vector<vec2> x = el.boundary_nodes();
  for (std::size_t i = 0; i < x.size(); ++i) u.segment<2>(2 * i) = vec2(x[i].x() * x[i].x(), x[i].x() * x[i].y());
  CHECK(f.dot(u) == doctest::Approx(1.0 * 0.36 + 2.0 * 0.0).epsilon(1e-13));
}

TEST_CASE("centre stress of a disc-like N-gon under diametral load converges to the reference (h and p)") {
  // Reference: docs/reference-values.md, R1 (FreeFem++ P3, N = 16).
  const double sxx_ref = 0.3191625, syy_ref = -0.9579551;
  const geometry::polygon p = regular(16, 1.0);
  const material mat{1.0, 0.25, 0.0, plane::stress};
  auto error = [&](const s_element& el) {
    const VectorXd f = point_force_loads(el, p.vertex(0), vec2(0, -1)) + point_force_loads(el, p.vertex(8), vec2(0, 1));
    const voigt3<double> s = el.centre_stress_per_force() * f;
    return std::hypot(s(0) - sxx_ref, s(1) - syy_ref) / std::hypot(sxx_ref, syy_ref);
  };
  // h-refinement with linear elements: monotone, rate >= 1.2 between k = 2 and 8 (reference: ~1.3-1.6).
  std::vector<double> eh;
  for (const int k : {1, 2, 4, 8}) eh.push_back(error(make_element(p, mat, linear_edges{k})));
  for (std::size_t i = 1; i < eh.size(); ++i) CHECK(eh[i] < eh[i - 1]);
  CHECK(eh[0] < 0.05);                                         // "a few per cent" at one element per edge
  CHECK(observed_rate(eh[1], eh[3], 1.0 / 2, 1.0 / 8) > 1.4);  // measured 1.62
  // p-refinement on one element per edge: falls from order 1 to 3 (measured 2.7e-2, 6.7e-3,
  // 3.3e-4); order 4 (1.3e-3) is not better than order 3: the point loads limit it.
  std::vector<double> ep;
  for (const int order : {1, 2, 3, 4}) ep.push_back(error(make_element(p, mat, runtime_edges{order, 1})));
  CHECK(ep[1] < ep[0]);
  CHECK(ep[2] < ep[1]);
  CHECK(ep[3] < ep[1]);
  MESSAGE("N-gon centre-stress errors, h: " << eh[0] << " " << eh[1] << " " << eh[2] << " " << eh[3]);
  MESSAGE("N-gon centre-stress errors, p: " << ep[0] << " " << ep[1] << " " << ep[2] << " " << ep[3]);
}

TEST_CASE("Timoshenko cantilever with the exact boundary displacement: energy and centre stress converge") {
  const cantilever cb;
  const material mat{cb.e, cb.nu, 0.0, plane::stress};
  const double w_exact = cb.energy();
  auto errors = [&](const s_element& el) {
    VectorXd u(el.dof_count());
    const std::vector<vec2> x = el.boundary_nodes();
    for (std::size_t i = 0; i < x.size(); ++i) u.segment<2>(2 * i) = cb.u(x[i]);
    const double w = 0.5 * u.dot(el.stiffness() * u);
    const voigt3<double> sc = stress_at_centre(el, u), se = cb.sigma(el.scaling_centre());
    return Eigen::Vector2d(std::abs(w - w_exact) / w_exact, (sc - se).norm() / se.norm());
  };
  // h-refinement: energy error ~ h^(2p) for order p, pre-asymptotic on these meshes: asserted as
  // > 1.5 (p = 1) and > 3.3 (p = 2) between k = 4 and 8; measured 1.66 and 3.58. Monotone.
  for (const int order : {1, 2}) {
    std::vector<Eigen::Vector2d> e;
    for (const int k : {2, 4, 8}) e.push_back(errors(make_element(cb.shape(), mat, runtime_edges{order, k})));
    CAPTURE(order);
    CHECK(e[1](0) < e[0](0));
    CHECK(e[2](0) < e[1](0));
    CHECK(observed_rate(e[1](0), e[2](0), 1.0 / 4, 1.0 / 8) > (order == 1 ? 1.5 : 3.3));
    CHECK(e[1](1) < e[0](1));
    CHECK(e[2](1) < e[1](1));
    MESSAGE("cantilever p=" << order << " energy errors " << e[0](0) << " " << e[1](0) << " " << e[2](0)
                            << "; centre stress " << e[0](1) << " " << e[1](1) << " " << e[2](1));
  }
  // p-refinement: the cubic field is reproduced exactly from order 3 on (u is a cubic polynomial).
  std::vector<double> ep;
  for (const int order : {1, 2, 3}) ep.push_back(errors(make_element(cb.shape(), mat, runtime_edges{order, 2}))(0));
  CHECK(ep[1] < ep[0]);
  CHECK(ep[2] < 1e-10);  // the cubic field lies in the trial space of cubic elements
}

TEST_CASE("hard cases: identities and patch test, or a clear error") {
  const material mat{2.0, 0.3, 1.0, plane::stress};
  SUBCASE("regular polygons with repeated eigenvalues (6, 16, 64 vertices)") {
    // Under the sanitizer (tests/sanitizer.hpp) without the 64-gon (128 DOF, three strategies: most
    // of this case's 63 s there); the 6- and 16-gon have repeated eigenvalues too.
    for (const int n : {6, 16, 64}) {
      if (sbfdem_test::sanitized && n == 64) continue;
      CAPTURE(n);
      const geometry::polygon p = regular(n, 1.0);
      const s_element a = make_element(p, mat, linear_edges{}, eigen_decomposition{});
      const s_element b = make_element(p, mat, linear_edges{}, schur_decomposition{});
      const s_element c = make_element(p, mat, linear_edges{}, sylvester_decomposition{});
      CHECK(rel(a.stiffness(), b.stiffness()) < 1e-10);
      CHECK(rel(a.mass(), b.mass()) < 1e-10);
      CHECK(rel(c.stiffness(), b.stiffness()) < 1e-10);
      CHECK(rel(c.mass(), b.mass()) < 1e-10);
      check_identities(p, c, 1e-11);
      patch_test(c, 1e-10);
      check_identities(p, b, 1e-11);
      patch_test(b, 1e-10);
      patch_test(a, 1e-10);
      // Rotational symmetry: rotating the nodal pattern by one vertex leaves K unchanged.
      const Eigen::Matrix2d rot = sbfdem::rotation(2 * pi / n);
      MatrixXd t = MatrixXd::Zero(2 * n, 2 * n);
      for (int i = 0; i < n; ++i) t.block<2, 2>(2 * ((i + 1) % n), 2 * i) = rot;
      CHECK(rel(t * b.stiffness() * t.transpose(), b.stiffness()) < 1e-10);
    }
  }
  SUBCASE("repeated complex eigenvalue pairs (regular 7-gon, order 4): the eigen route is refused, Sylvester is not") {
    // Back substitution loses the invariant subspace for a repeated complex pair: before the
    // guard the eigen route gave this element a stiffness 44 % off the Schur route's (relative
    // residual 1.4e-4 of Z's invariance, condition number only 195), and a centre-stress error of
    // 5 % for a vertex load with the breakage model's default layout. The Sylvester route never
    // divides by the difference of two wanted eigenvalues, so the repeated pair does not harm it.
    const geometry::polygon p = regular(7, 1.0);
    CHECK_THROWS_WITH_AS(make_element(p, mat, runtime_edges{4, 1}, eigen_decomposition{}),
                         doctest::Contains("do not span an invariant subspace"), numerical_error);
    const s_element a = make_element(p, mat, runtime_edges{4, 1});
    const s_element b = make_element(p, mat, runtime_edges{4, 1}, schur_decomposition{});
    CHECK(a.strategy_used() == strategy::sylvester);
    CHECK(rel(a.stiffness(), a.stiffness().transpose()) < 1e-12);
    CHECK(rel(a.stiffness(), b.stiffness()) < 1e-12);
    CHECK(rel(a.mass(), b.mass()) < 1e-12);
    CHECK(rel(a.centre_stress_per_force(), b.centre_stress_per_force()) < 1e-12);
    check_identities(p, a, 1e-11);
    patch_test(a, 1e-10);
  }
  SUBCASE("sliver of aspect ratio 1e3") {
    const geometry::polygon p = poly({vec2(0, 0), vec2(1000, 0), vec2(1000, 1), vec2(0, 1)});
    const s_element el = make_element(p, mat);
    check_identities(p, el, 1e-10);
    patch_test(el, 1e-9);
    const geometry::polygon t = poly({vec2(0, 0), vec2(1000, 0), vec2(500, 1)});
    const s_element et = make_element(t, mat);
    check_identities(t, et, 1e-10);
    patch_test(et, 1e-9);
  }
  SUBCASE("an edge 1e-6 of the polygon size, and a nearly collinear vertex") {
    const geometry::polygon p = poly({vec2(0, 0), vec2(1, 0), vec2(1, 1 - 1e-6), vec2(1 - 1e-6, 1), vec2(0, 1)});
    const s_element el = make_element(p, mat);
    check_identities(p, el, 1e-10);
    patch_test(el, 1e-7);  // 1e-8..3e-8 measured in the 1e-6-wide sector (1/J amplifies round-off)
    const geometry::polygon q = poly({vec2(0, 0), vec2(0.5, -1e-9), vec2(1, 0), vec2(1, 1), vec2(0, 1)});
    const s_element eq = make_element(q, mat);
    check_identities(q, eq, 1e-10);
    patch_test(eq, 1e-9);
  }
  SUBCASE("coordinates offset by 1e6") {
    const geometry::polygon p = regular(7, 1.0, 0.3, vec2(1e6, -1e6));
    const geometry::polygon p0 = regular(7, 1.0, 0.3);
    const s_element el = make_element(p, mat), e0 = make_element(p0, mat);
    CHECK(rel(el.stiffness(), e0.stiffness()) < 1e-8);  // the centroid of the offset ring carries ~1e-10 error
    check_identities(p, el, 1e-9);
    patch_test(el, 1e-8);
  }
  SUBCASE("nu = 0.4999 in plane strain") {
    const material nearly{2.0, 0.4999, 1.0, plane::strain};
    const geometry::polygon p = regular(9, 1.0);
    const s_element el = make_element(p, nearly, linear_edges{2});
    check_identities(p, el, 1e-10);
    patch_test(el, 1e-9);
  }
  SUBCASE("256 boundary nodes (128 under the sanitizers: tests/sanitizer.hpp)") {
    const geometry::polygon p = regular(64, 1.0);
    const int per_edge = sbfdem_test::sanitized ? 2 : 4;
    const s_element el = make_element(p, mat, linear_edges{per_edge}, schur_decomposition{});
    CHECK(el.dof_count() == 2 * 64 * per_edge);
    check_identities(p, el, 1e-10);
    patch_test(el, 1e-9, 0);  // centre and average (a point costs an expm of the 506 x 506 block)
  }
  SUBCASE("scaling centre near an edge: accepted at 1e-3 of the size, refused below 1e-6") {
    const geometry::polygon p = regular(6, 1.0, 0.0);
    const double h = std::cos(pi / 6);  // apothem; the edge between vertices 4 and 5 is at y = -h
    const s_element el = make_element(p, mat, linear_edges{}, automatic_decomposition{}, vec2(0.0, -h + 2e-3));
    check_identities(p, el, 1e-10);
    patch_test(el, 1e-9);
    CHECK_THROWS_WITH_AS(make_element(p, mat, linear_edges{}, automatic_decomposition{}, vec2(0.0, -h + 1e-7)),
                         doctest::Contains("does not see edge 4"), invalid_polygon);
    CHECK_THROWS_WITH_AS(make_element(p, mat, linear_edges{}, automatic_decomposition{}, vec2(0.0, -2.0)),
                         doctest::Contains("does not see edge"), invalid_polygon);
  }
}

// What a stress check needs (element_options without M and K^+: the breakage model's build), from
// the Sylvester route against the ordered Schur route as the independent computation, on the
// resolved default layout of the hard shapes: a regular hexagon and 7-gon (repeated eigenvalues),
// a slender obtuse triangle, a vertex 1e-9 off the line of its neighbours, an edge 1e-6 of the
// size, and a 40:1 sliver. The last two have an ill-conditioned K (its asymmetry is 2.3e-6 with
// the edge 1e-6, from either route), which K^+ passes on to the centre map, so there the routes
// agree only to that conditioning; both still map a linear field to its exact strain and stress.
TEST_CASE("the Sylvester route gives a stress check's K, centre map and inertia loads of the Schur route") {
  const material mat{50e9, 0.25, 2650, plane::strain};
  element_options lean;
  lean.mass_matrix = false;
  lean.flexibility = false;
  struct hard_shape {
    geometry::polygon p;
    double agree;  // of the centre map and the inertia loads; about twice the measured difference
  };
  // Measured differences (centre map, inertia loads): hexagon 4.1e-15, 3.0e-15; 7-gon 4.9e-15,
  // 3.5e-15; triangle 7.4e-14 (3.9e-13 in this test's build), 2.0e-14; collinear vertex 6.8e-15,
  // 5.0e-15; edge 1e-6 9.7e-7, 1.3e-7; sliver 3.0e-9, 1.5e-12. K itself: at most 6.7e-13.
  const std::vector<hard_shape> shapes = {
      {regular(6, 1.0), 1e-12},
      {regular(7, 1.0), 1e-12},
      {poly({vec2(0, 0), vec2(3, 0), vec2(0.5, 1)}), 1e-12},
      {poly({vec2(0, 0), vec2(0.5, -1e-9), vec2(1, 0), vec2(1, 1), vec2(0, 1)}), 1e-12},
      {poly({vec2(0, 0), vec2(1, 0), vec2(1, 1 - 1e-6), vec2(1 - 1e-6, 1), vec2(0, 1)}), 2e-6},
      {poly({vec2(0, 0), vec2(40, 0), vec2(40, 1), vec2(0, 1)}), 6e-9}};
  Eigen::Matrix2d g;  // a symmetric displacement gradient: a pure strain, no rotation
  g << 1.0e-3, 2.0e-3, 2.0e-3, 3.0e-3;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    if (sbfdem_test::sanitized && (k == 2 || k == 5)) continue;  // the two largest (128, 120 DOF)
    CAPTURE(k);
    const geometry::polygon& p = shapes[k].p;
    const fixed_layout layout{resolved_layout(p, geometry::centroid(p), resolved_edges{})};
    const s_element a = make_element(p, mat, layout, automatic_decomposition{}, std::nullopt, lean);
    const s_element b = make_element(p, mat, layout, schur_decomposition{}, std::nullopt, lean);
    CHECK(a.strategy_used() == strategy::sylvester);
    CHECK(rel(a.stiffness(), b.stiffness()) < 2e-12);
    CHECK(rel(a.centre_stress_per_force(), b.centre_stress_per_force()) < shapes[k].agree);
    CHECK(rel(a.rigid_inertia_loads(), b.rigid_inertia_loads()) < shapes[k].agree);
    // The linear field u = g x: centre strain exactly eps(g) (measured <= 1.2e-13), and the centre
    // stress of its nodal forces K u exactly D eps(g) (<= 1.1e-13).
    VectorXd u(a.dof_count());
    for (std::size_t i = 0; i < a.relative_nodes().size(); ++i) u.segment<2>(2 * i) = g * a.relative_nodes()[i];
    const Eigen::Vector3d eps(g(0, 0), g(1, 1), 2 * g(0, 1));
    CHECK((a.centre_strain_map() * u - eps).norm() < 3e-13 * eps.norm());
    const Eigen::Vector3d sigma = a.elasticity() * eps;
    CHECK((a.centre_stress_per_force() * (a.stiffness() * u) - sigma).norm() < 3e-13 * sigma.norm());
  }
}

TEST_CASE("invalid input is refused with a clear error") {
  const s_element el = make_element(regular(5, 1.0), book);
  CHECK_THROWS_WITH_AS(stress_at(el, VectorXd::Zero(el.dof_count()), vec2(3.0, 0.0)), doctest::Contains("outside"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(stress_at_centre(el, VectorXd::Zero(4)), doctest::Contains("expected 10 values"),
                       invalid_parameter);
  VectorXd bad = VectorXd::Zero(el.dof_count());
  bad(3) = std::nan("");
  CHECK_THROWS_WITH_AS(average_stress(el, bad), doctest::Contains("not finite"), invalid_parameter);
  CHECK_THROWS_WITH_AS(sampled_stresses(el, VectorXd::Zero(el.dof_count()), {1.5}), doctest::Contains("xi level"),
                       invalid_parameter);
  CHECK_THROWS_AS(make_element(regular(5, 1.0), book, linear_edges{}, automatic_decomposition{}, vec2(std::nan(""), 0)),
                  invalid_parameter);
  // A massless element has no finite critical time step.
  CHECK(std::isinf(make_element(regular(5, 1.0), material{1.0, 0.2, 0.0, plane::stress}).critical_time_step()));
  // The automatic strategy takes the Sylvester route on an ordinary polygon.
  CHECK(el.strategy_used() == strategy::sylvester);
  CHECK(el.conditioning() < 1e3);
}

TEST_CASE("the six known modes satisfy Z phi = lambda phi (lambda = 0 x2, 1 x4) and the rest of the spectrum is Z's") {
  // Z is built here from the coefficient matrices (checked against Song 2018 above), not taken
  // from the element; the modes come from the node coordinates: translations (lambda = 0, q = 0),
  // unit eps_x, eps_y, gamma_xy and the rotation (lambda = 1, q = (E0 + E1') u; Song 2018, ch. 2).
  const material mat{2.0, 0.3, 1.0, plane::stress};
  const geometry::polygon pent = poly({vec2(0, 0), vec2(2, -0.3), vec2(2.6, 1.1), vec2(1.1, 2.1), vec2(-0.4, 1.2)});
  double worst_residual = 0, worst_eigenvalue = 0;
  const auto check = [&](const s_element& el) {
    const independent_z iz = assemble_z(el);
    const VectorXd& p = iz.p;
    const MatrixXd& e0 = iz.e0;
    const MatrixXd& e1 = iz.e1;
    const MatrixXd& z = iz.z;
    const Eigen::Index n = iz.c.e0.rows();
    for (int mode = 0; mode < 6; ++mode) {
      VectorXd u(n);
      for (Eigen::Index i = 0; i < n / 2; ++i) {
        const vec2 x = el.relative_nodes()[static_cast<std::size_t>(i)];
        const vec2 v = mode == 0   ? vec2(1, 0)
                       : mode == 1 ? vec2(0, 1)
                       : mode == 2 ? vec2(x.x(), 0)
                       : mode == 3 ? vec2(0, x.y())
                       : mode == 4 ? vec2(0.5 * x.y(), 0.5 * x.x())
                                   : vec2(-x.y(), x.x());
        u.segment<2>(2 * i) = v;
      }
      const double lambda = mode < 2 ? 0.0 : 1.0;
      VectorXd phi(2 * n);
      phi.head(n) = p.cwiseInverse().asDiagonal() * u;  // scaled variables: E_s = P E P
      phi.tail(n) = (lambda * e0 + e1.transpose()) * phi.head(n);
      const double residual = (z * phi - lambda * phi).norm() / (z.norm() * phi.norm());
      CAPTURE(mode);
      CAPTURE(el.dof_count());
      worst_residual = std::max(worst_residual, residual);
      CHECK(residual < 4e-16);  // measured <= 1.1e-16 (GCC 12, Release) over the four elements
    }
    // The element's other eigenvalues are those of Z with real part > 1 (an independent EigenSolver).
    const Eigen::EigenSolver<MatrixXd> es(z, false);
    std::vector<double> re;
    int at_one = 0;
    for (Eigen::Index i = 0; i < 2 * n; ++i) {
      if (std::abs(es.eigenvalues()(i) - 1.0) < 1e-6)
        ++at_one;
      else if (es.eigenvalues()(i).real() > 1.0)
        re.push_back(es.eigenvalues()(i).real());
    }
    CHECK(at_one == 4);
    std::sort(re.rbegin(), re.rend());
    REQUIRE(re.size() == static_cast<std::size_t>(n - 6));
    for (std::size_t i = 0; i < re.size(); ++i) {
      const double d = std::abs(el.eigenvalues()(static_cast<Eigen::Index>(i)).real() - re[i]) / re[i];
      worst_eigenvalue = std::max(worst_eigenvalue, d);
      CHECK(d < 3e-12);  // measured <= 1.1e-12
    }
  };
  check(make_element(pent, mat, linear_edges{}));
  check(make_element(pent, mat, runtime_edges{2, 1}));
  check(make_element(pent, mat, corner_graded_edges{3, 1, 0.2}));
  check(make_element(poly({vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)}), mat, runtime_edges{3, 1}));
  MESSAGE("known modes: worst relative residual " << worst_residual << ", worst eigenvalue difference "
                                                  << worst_eigenvalue);
}

TEST_CASE("division policies: corner grading, element ends at load points, bad breakpoints refused") {
  const material mat{1.0, 0.25, 1.0, plane::stress};
  const geometry::polygon sq = poly({vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)});
  const s_element g = make_element(sq, mat, corner_graded_edges{2, 1, 0.2});
  CHECK(g.mesh().element_count() == 16);
  CHECK(g.dof_count() == 2 * 32);
  CHECK((g.boundary_nodes()[2] - vec2(-0.8, -1)).norm() < 1e-14);  // the first element end at 0.1 of edge 0
  // An element end at each load point: (0.3 of edge 0) and its mirror image on edge 2.
  const point_refined_edges at_loads{1, 1, {vec2(-0.4, -1), vec2(0.4, 1)}, 0, 0.1, 0.3, 1e-9};
  const s_element e = make_element(sq, mat, at_loads);
  CHECK(e.mesh().element_count() == 6);
  const std::vector<vec2> nodes = e.boundary_nodes();
  CHECK(std::count_if(nodes.begin(), nodes.end(), [](const vec2& x) { return (x - vec2(-0.4, -1)).norm() < 1e-14; }) ==
        1);
  CHECK(std::count_if(nodes.begin(), nodes.end(), [](const vec2& x) { return (x - vec2(0.4, 1)).norm() < 1e-14; }) ==
        1);
  // A point within 1e-3 of a corner merges with the corner (no sliver element).
  CHECK(make_element(sq, mat, point_refined_edges{1, 1, {vec2(-1 + 1e-4, -1)}, 0, 0.1, 0.3, 1e-9})
            .mesh()
            .element_count() == 4);
  CHECK_THROWS_WITH_AS(make_element(sq, mat, corner_graded_edges{2, 1, 1.5}),
                       doctest::Contains("edge 0: the element ends"), invalid_parameter);
  CHECK_THROWS_WITH_AS(make_element(sq, mat, corner_graded_edges{0, 1, 0.2}), doctest::Contains("element order"),
                       invalid_parameter);
}

// The resolved layout (edge_divisions.hpp, docs/method.md §1.8): for a regular N-gon with one
// element per edge the near-singularity of the centre-stress influence function sits at
// z = i cot(pi/N), so rho = cot(pi/(2N)) in closed form, and the order is the lowest p whose bound
// 2 rho^-p / (rho - 1) is within the tolerance, unless splitting gives fewer nodes.
TEST_CASE("resolved layout: element bound within the tolerance, fewest nodes, capped") {
  const resolved_edges r{};
  for (const int n : {3, 4, 6, 16}) {
    CAPTURE(n);
    const geometry::polygon p = regular(n, 1.0);
    const edge_layout l = resolved_layout(p, vec2::Zero(), r);
    const double rho = 1.0 / std::tan(pi / (2.0 * n));
    CHECK(sbfem::detail::near_singularity_ratio(-0.5, 0.5, 0.5 / std::tan(pi / n)) ==
          doctest::Approx(rho).epsilon(1e-12));
    // Every element of every edge meets the bound, at the element's own rho.
    const double d = 0.5 / std::tan(pi / n);  // centre-to-edge distance over the edge length
    for (const std::vector<double>& t : l.breaks) {
      for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        CHECK(sbfem::detail::resolves(sbfem::detail::near_singularity_ratio(t[k] - 0.5, t[k + 1] - 0.5, d), l.order,
                                      r.tolerance));
      }
    }
    // No order with one element per edge and fewer nodes meets it.
    const int nodes = l.order * l.element_count();
    for (int q = r.min_order; q <= r.max_order && q * n < nodes; ++q)
      CHECK_FALSE(sbfem::detail::resolves(rho, q, r.tolerance));
  }
  // The hexagon: rho = 2 + sqrt(3); with one element per edge p = 5 gives 1.01e-3 > 1e-3 and p = 6
  // gives 2.7e-4 (36 nodes); split at the foot, order 3 meets it with the same 36 nodes, and the
  // lower order wins. The triangle (rho = sqrt(3)) splits every edge at its middle (the foot).
  const edge_layout hex = resolved_layout(regular(6, 1.0), vec2::Zero(), r);
  CHECK(hex.order == 3);
  CHECK(hex.element_count() == 12);
  const edge_layout tri = resolved_layout(regular(3, 1.0), vec2::Zero(), r);
  CHECK(tri.element_count() == 6);
  CHECK(tri.breaks[0][1] == doctest::Approx(0.5).epsilon(1e-12));
  // A sliver (centroid close to its long edge) is capped at max_nodes by loosening the tolerance.
  const geometry::polygon sliver = poly({vec2(0, 0), vec2(10, 0), vec2(5, 0.2)});
  const edge_layout s = resolved_layout(sliver, geometry::centroid(sliver), r);
  CHECK(s.order * s.element_count() <= r.max_nodes);
  CHECK(make_element(sliver, material{1.0, 0.25, 1.0, plane::stress}, fixed_layout{s}).dof_count() ==
        2 * s.order * s.element_count());
  CHECK_THROWS_AS(resolved_layout(sliver, vec2::Zero(), resolved_edges{2.0, 2, 8, 64}), invalid_parameter);
}
