// S-element speed against error: tables (markdown on stdout, CSV files in the directory given as
// the first argument, default benchmarks/results) for
//   1. the diametrally loaded regular N-gon (N = 16, 64; reference centre stress from
//      docs/reference-values.md, R1), h- and p-refinement;
//   2. the Timoshenko cantilever (L = 4, D = 1, exact boundary displacement), h- and p-refinement;
//   3. build time against boundary nodes 4..256, eigen against Schur, with the fitted exponent.
// Times are medians of repeated runs on one thread (std::chrono::steady_clock).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "sbfdem/sbfem/sbfem.hpp"

namespace sb = sbfdem::sbfem;
using Eigen::VectorXd;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

// Median wall time in seconds of f(), repeated until 0.3 s or 15 runs (at least 3).
double median_time(const std::function<void()>& f) {
  std::vector<double> t;
  double total = 0;
  while (t.size() < 3 || (total < 0.3 && t.size() < 15)) {
    const auto a = std::chrono::steady_clock::now();
    f();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    t.push_back(s);
    total += s;
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

sbfdem::geometry::polygon regular(int n, double phase) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) v.push_back(vec2(std::cos(phase + 2 * pi * i / n), std::sin(phase + 2 * pi * i / n)));
  return sbfdem::geometry::polygon(v);
}

struct row {
  int order, k, dofs;
  double build_ms, solve_us, stress_err, energy_err;
};

void print(const std::string& title, const std::vector<row>& rows, const std::string& csv) {
  std::printf(
      "\n%s\n\n| order | elements/edge | boundary DOF | build [ms] | solve [us] | centre-stress error | energy error "
      "|\n"
      "|---|---|---|---|---|---|---|\n",
      title.c_str());
  std::ofstream out(csv);
  out << "order,elements_per_edge,dofs,build_ms,solve_us,centre_stress_error,energy_error\n";
  for (const row& r : rows) {
    char e[32] = "n/a";
    if (r.energy_err >= 0) std::snprintf(e, sizeof e, "%.2e", r.energy_err);
    std::printf("| %d | %d | %d | %.3f | %.2f | %.2e | %s |\n", r.order, r.k, r.dofs, r.build_ms, r.solve_us,
                r.stress_err, e);
    out << r.order << "," << r.k << "," << r.dofs << "," << r.build_ms << "," << r.solve_us << "," << r.stress_err
        << "," << r.energy_err << "\n";
  }
}

// Regular N-gon, vertex at the top, F = -1 / +1 at top and bottom; error of the centre stress
// (sxx, syy) against the reference (2-norm, relative). The energy diverges with point loads: n/a.
row ngon(int n, int order, int k, double sxx_ref, double syy_ref) {
  const sbfdem::geometry::polygon p = regular(n, 0.5 * pi);
  const sb::material mat{1.0, 0.25, 0.0, sb::plane::stress};
  const sb::runtime_edges disc{order, k};
  const double tb = median_time([&] { sb::make_element(p, mat, disc); });
  const sb::s_element el = sb::make_element(p, mat, disc);
  sbfdem::voigt3<double> s;
  const double ts = median_time([&] {
    VectorXd f = VectorXd::Zero(el.dof_count());
    sb::add_point_force(el, p.vertex(0), vec2(0, -1), f);
    sb::add_point_force(el, p.vertex(n / 2), vec2(0, 1), f);
    s = el.centre_stress_per_force() * f;
  });
  const double err = std::hypot(s(0) - sxx_ref, s(1) - syy_ref) / std::hypot(sxx_ref, syy_ref);
  return {order, k, el.dof_count(), 1e3 * tb, 1e6 * ts, err, -1.0};
}

// Timoshenko cantilever, fixed at x = 0, end shear P = 1 at x = L (Augarde & Deeks 2008).
struct cantilever {
  double l = 4, d = 1, p = 1, e = 1000, nu = 0.3;
  double inertia() const { return d * d * d / 12; }
  vec2 u(const vec2& x) const {
    const double i = inertia(), X = x.x(), Y = x.y();
    return vec2(-p * Y / (6 * e * i) * ((6 * l - 3 * X) * X + (2 + nu) * (Y * Y - d * d / 4)),
                p / (6 * e * i) * (3 * nu * Y * Y * (l - X) + (4 + 5 * nu) * d * d * X / 4 + (3 * l - X) * X * X));
  }
  sbfdem::voigt3<double> sigma(const vec2& x) const {
    const double i = inertia();
    return sbfdem::voigt3<double>(-p * (l - x.x()) * x.y() / i, 0.0, p / (2 * i) * (d * d / 4 - x.y() * x.y()));
  }
  // Exact strain energy: W = integral of (sxx^2/E + txy^2/G)/2 = P^2 L^3/(6 E I) + P^2 L 6(1+nu)/(5 E D).
  double energy() const { return p * p * l * l * l / (6 * e * inertia()) + p * p * l * 6 * (1 + nu) / (5 * e * d); }
};

row beam(int order, int k) {
  const cantilever cb;
  const sbfdem::geometry::polygon p(
      std::vector<vec2>{vec2(0, -cb.d / 2), vec2(cb.l, -cb.d / 2), vec2(cb.l, cb.d / 2), vec2(0, cb.d / 2)});
  const sb::material mat{cb.e, cb.nu, 0.0, sb::plane::stress};
  const sb::runtime_edges disc{order, k};
  const double tb = median_time([&] { sb::make_element(p, mat, disc); });
  const sb::s_element el = sb::make_element(p, mat, disc);
  VectorXd u(el.dof_count());
  const std::vector<vec2> x = el.boundary_nodes();
  for (std::size_t i = 0; i < x.size(); ++i) u.segment<2>(2 * static_cast<Eigen::Index>(i)) = cb.u(x[i]);
  sbfdem::voigt3<double> s;
  double w = 0;
  const double ts = median_time([&] {
    s = sb::stress_at_centre(el, u);
    w = 0.5 * u.dot(el.stiffness() * u);
  });
  const sbfdem::voigt3<double> se = cb.sigma(el.scaling_centre());
  return {order,
          k,
          el.dof_count(),
          1e3 * tb,
          1e6 * ts,
          (s - se).norm() / se.norm(),
          std::abs(w - cb.energy()) / cb.energy()};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "benchmarks/results";
  const double ref16[2] = {0.3191625, -0.9579551}, ref64[2] = {0.3183263, -0.9549809};
  for (const int n : {16, 64}) {
    const double* ref = n == 16 ? ref16 : ref64;
    std::vector<row> h, pr;
    // At most 256 boundary nodes (a dense decomposition of Z, 1024 x 1024, takes seconds).
    const int kmax = n == 16 ? 16 : 4;
    for (int k = 1; k <= kmax; k *= 2) h.push_back(ngon(n, 1, k, ref[0], ref[1]));
    for (int k = 1; k <= kmax / 2; k *= 2) h.push_back(ngon(n, 2, k, ref[0], ref[1]));
    for (int order = 1; order <= (n == 16 ? 6 : 4); ++order) pr.push_back(ngon(n, order, 1, ref[0], ref[1]));
    if (n == 16) {
      for (const int order : {3, 4}) pr.push_back(ngon(n, order, 2, ref[0], ref[1]));
    }
    print("Diametrally loaded " + std::to_string(n) + "-gon, h-refinement", h,
          dir + "/sbfem_ngon" + std::to_string(n) + "_h.csv");
    print("Diametrally loaded " + std::to_string(n) + "-gon, p-refinement", pr,
          dir + "/sbfem_ngon" + std::to_string(n) + "_p.csv");
  }
  std::vector<row> bh, bp;
  for (const int order : {1, 2})
    for (const int k : {1, 2, 4, 8, 16}) bh.push_back(beam(order, k));
  for (const int order : {1, 2, 3, 4}) bp.push_back(beam(order, 1));
  print("Timoshenko cantilever, h-refinement", bh, dir + "/sbfem_cantilever_h.csv");
  print("Timoshenko cantilever, p-refinement (one element per edge)", bp, dir + "/sbfem_cantilever_p.csv");

  // Build time against boundary nodes (regular polygons, one linear element per edge).
  std::printf(
      "\nBuild time of one S-element (K, M, centre-stress map, K^+) against boundary nodes\n\n"
      "| nodes | eigen [ms] | schur [ms] | schur / eigen |\n|---|---|---|---|\n");
  std::ofstream out(dir + "/sbfem_build_time.csv");
  out << "nodes,eigen_ms,schur_ms\n";
  std::vector<double> ln, ls, lne, le;
  for (const int n : {4, 8, 16, 32, 64, 128, 256}) {
    const sbfdem::geometry::polygon p = regular(n, 0.3);
    const sb::material mat{1.0, 0.25, 1.0, sb::plane::stress};
    // The eigen route refuses regular polygons whose repeated eigenvalues make the eigenvector
    // basis singular (numerical_error); that is reported as NaN, and left out of the fit.
    double te = std::nan("");
    try {
      te = median_time([&] { sb::make_element(p, mat, sb::linear_edges{}, sb::eigen_decomposition{}); });
    } catch (const sbfdem::numerical_error&) {}
    const double tsch = median_time([&] { sb::make_element(p, mat, sb::linear_edges{}, sb::schur_decomposition{}); });
    std::printf("| %d | %.4f | %.4f | %.2f |\n", n, 1e3 * te, 1e3 * tsch, tsch / te);
    out << n << "," << 1e3 * te << "," << 1e3 * tsch << "\n";
    if (n >= 32) {
      ln.push_back(std::log(n));
      ls.push_back(std::log(tsch));
      if (std::isfinite(te)) {
        lne.push_back(std::log(n));
        le.push_back(std::log(te));
      }
    }
  }
  auto slope = [](const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() < 2) return std::nan("");
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / x.size(),
                 my = std::accumulate(y.begin(), y.end(), 0.0) / y.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      sxy += (x[i] - mx) * (y[i] - my);
      sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxy / sxx;
  };
  std::printf("\nFitted exponent (least squares on log-log, nodes 32..256): eigen %.2f, schur %.2f\n", slope(lne, le),
              slope(ln, ls));
  return 0;
}
