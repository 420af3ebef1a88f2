// Cost of a grain's S-element with the breakage model's default (resolved) layout, by phase
// (benchmarks/RESULTS.md, section "Load mapping (issue 11)", "Cost of the resolved S-element").
// Not a test; prints a table and writes <dir>/grain_element.csv (default benchmarks/results).
//
// Shapes: the regular hexagon, Voronoi cells with 5..9 sides (seeded), and fragment-like pieces (a
// hexagon cut off-centre, a slender obtuse triangle, a Voronoi cell cut near its centroid), all
// with the material of the biaxial test. Phases of sbfem::make_element (the detail:: kernels
// called in the same order): coefficient matrices E0..M0, Z (build_z), the deflation of the six
// known modes (deflate_known_modes: Q' Z Q), the decomposition of the remaining block (RealSchur,
// EigenSolver, and the invariant subspace of each route), the whole build (automatic route, Schur
// and Sylvester forced, and the automatic strategy before the Sylvester route: eigen, then Schur
// on the same Schur form when eigen is refused) and the breakage model's stress element (make_grain_stress_element: no
// mass matrix). Times are thread CPU times, the fastest of
// `reps` runs (the machine is shared: the minimum is the least disturbed); the load average is
// printed before and after.
//
// Usage: bench_grain_element [DIR] [--reps N]
#include <time.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/sbfem.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace sb = sbfdem::sbfem;
using sbfdem::vec2;
using sbfdem::geometry::polygon;

namespace {
using sbfdem::pi;
const sb::material mat{50e9, 0.25, 2650, sb::plane::strain};

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The fastest of `reps` runs of f, in CPU seconds.
template <class F>
double min_cpu(F&& f, int reps) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const double t0 = cpu_seconds();
    f();
    best = std::min(best, cpu_seconds() - t0);
  }
  return best;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b1, c;
  in >> a >> b1 >> c;
  return a + " " + b1 + " " + c;
}

// The Voronoi cell of a seed at the origin among `neighbours` jittered neighbours on a ring.
polygon voronoi_cell(unsigned seed, int neighbours) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  polygon cell({{-5, -5}, {5, -5}, {5, 5}, {-5, 5}});
  for (int i = 0; i < neighbours; ++i) {
    const double a = 2 * pi * i / neighbours + jitter(rng);
    const vec2 s = (1.0 + jitter(rng)) * vec2(std::cos(a), std::sin(a));
    cell = sbfdem::geometry::clip(cell, {0.5 * s, vec2(-s.y(), s.x())});
  }
  return cell;
}

// The first seeded cell with exactly `sides` sides.
polygon voronoi_with_sides(std::size_t sides) {
  for (unsigned seed = 1;; ++seed) {
    const polygon p = voronoi_cell(seed, static_cast<int>(sides) + 1);
    if (p.size() == sides) return p;
  }
}

struct shape_case {
  std::string name;
  polygon poly;
};

std::vector<shape_case> shapes() {
  std::vector<shape_case> out;
  const polygon hex = sbfdem::testing::regular_polygon<double>(6, 1.0, pi / 2);
  out.push_back({"hexagon", hex});
  for (std::size_t k = 5; k <= 9; ++k)
    out.push_back({"voronoi " + std::to_string(k) + " sides", voronoi_with_sides(k)});
  out.push_back(
      {"hexagon piece", sbfdem::geometry::split(hex, sbfdem::geometry::line<double>{{0.2, 0}, {0.36, 0.93}}).left});
  out.push_back({"slender triangle", polygon({{0, 0}, {3, 0}, {0.5, 1}})});
  const polygon v7 = voronoi_with_sides(7);
  const vec2 c = sbfdem::geometry::centroid(v7);
  out.push_back({"voronoi 7 piece",
                 sbfdem::geometry::split(v7, sbfdem::geometry::line<double>{c + vec2(0.05, 0), {0.6, 0.8}}).left});
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "benchmarks/results";
  int reps = 9;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--reps" && a + 1 < argc)
      reps = std::max(1, std::atoi(argv[++a]));
    else
      dir = arg;
  }
  std::printf("load average before: %s\n", load_average().c_str());
  const std::string csv_path = dir + "/grain_element.csv";
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (csv) {
    std::fprintf(
        csv,
        "shape,sides,order,nodes,dof,route,coefficients_ms,z_ms,deflation_ms,hessenberg_ms,real_schur_ms,"
        "eigen_solver_ms,subspace_eigen_ms,subspace_schur_ms,subspace_sylvester_ms,build_auto_ms,build_schur_ms,"
        "build_sylvester_ms,build_eigen_then_schur_ms,eigen_refused,stress_element_ms\n");
  }
  std::printf(
      "\n| shape | sides | order | nodes | DOF | route | E0..M0 | Z | deflation | Hessenberg + Q | RealSchur | "
      "EigenSolver | "
      "subspace eigen | subspace Schur | subspace Sylvester | make_element | Schur forced | Sylvester forced | "
      "automatic before (eigen, then Schur) | stress element |\n"
      "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const shape_case& s : shapes()) {
    const b::grain_discretisation disc{};
    const sb::edge_layout layout = b::grain_layout(s.poly, disc);
    const vec2 centre = sbfdem::geometry::centroid(s.poly);
    const sb::boundary_mesh mesh = sb::make_boundary_mesh(s.poly, centre, layout);
    const Eigen::Matrix3d d = sb::elasticity_matrix(mat);
    sb::coefficient_matrices c;
    const double t_coeff = min_cpu([&] { c = sb::coefficients(mesh, d, mat.density); }, reps);
    sb::detail::z_matrix zm;
    const double t_z = min_cpu([&] { zm = sb::detail::build_z(c); }, reps);
    const Eigen::Matrix<double, Eigen::Dynamic, 6> e = sb::detail::known_modes(mesh, zm);
    sb::detail::deflated_z dz;
    const double t_defl = min_cpu([&] { dz = sb::detail::deflate_known_modes(zm, e); }, reps);
    const Eigen::MatrixXd block = dz.block();
    const int wanted = static_cast<int>(mesh.dof_count()) - 6;
    const double t_hess = min_cpu(
        [&] {
          const Eigen::HessenbergDecomposition<Eigen::MatrixXd> h(block);
          const Eigen::MatrixXd q = h.matrixQ();
        },
        reps);
    const double t_schur = min_cpu([&] { const Eigen::RealSchur<Eigen::MatrixXd> rs(block, true); }, reps);
    const double t_eig = min_cpu([&] { const Eigen::EigenSolver<Eigen::MatrixXd> es(block, true); }, reps);
    // NaN where the eigen route is refused (its invariance check: regular polygons).
    double t_sub_eig = std::nan("");
    try {
      t_sub_eig = min_cpu([&] { (void)sb::detail::positive_subspace(block, wanted, sb::eigen_decomposition{}); }, reps);
    } catch (const sbfdem::numerical_error&) {}
    const double t_sub_schur =
        min_cpu([&] { (void)sb::detail::positive_subspace(block, wanted, sb::schur_decomposition{}); }, reps);
    const double t_sub_sylv =
        min_cpu([&] { (void)sb::detail::positive_subspace(block, wanted, sb::sylvester_decomposition{}); }, reps);
    sb::strategy route = sb::strategy::eigen;
    const sb::fixed_layout fixed{layout};
    const double t_auto = min_cpu([&] { route = sb::make_element(s.poly, mat, fixed).strategy_used(); }, reps);
    const double t_forced =
        min_cpu([&] { (void)sb::make_element(s.poly, mat, fixed, sb::schur_decomposition{}); }, reps);
    const double t_sylv =
        min_cpu([&] { (void)sb::make_element(s.poly, mat, fixed, sb::sylvester_decomposition{}); }, reps);
    // The automatic strategy before the Sylvester route: eigen, then, when eigen is refused (its
    // invariance check) or ill-conditioned, the ordered Schur route on the same Schur form. Timed as
    // the eigen build, or the Schur build plus the refused eigen attempt on a precomputed Schur form.
    bool eigen_refused = false;
    double t_old_auto = 0.0;
    try {
      const sb::s_element el = sb::make_element(s.poly, mat, fixed, sb::eigen_decomposition{});
      eigen_refused = el.conditioning() > sb::automatic_decomposition{}.max_condition;
    } catch (const sbfdem::numerical_error&) {
      eigen_refused = true;
    }
    if (eigen_refused) {
      const sb::detail::schur_form form = sb::detail::real_schur(block);
      const double t_attempt = min_cpu(
          [&] {
            try {
              (void)sb::detail::positive_subspace(form, wanted, sb::eigen_decomposition{});
            } catch (const sbfdem::numerical_error&) {}
          },
          reps);
      t_old_auto = t_forced + t_attempt;
    } else {
      t_old_auto = min_cpu([&] { (void)sb::make_element(s.poly, mat, fixed, sb::eigen_decomposition{}); }, reps);
    }
    const double t_stress = min_cpu([&] { (void)b::make_grain_stress_element(s.poly, mat, disc); }, reps);
    const int nodes = mesh.dof_count() / 2;
    std::printf(
        "| %s | %zu | %d | %d | %d | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f "
        "| %.3f | %.3f%s | %.3f |\n",
        s.name.c_str(), s.poly.size(), layout.order, nodes, 2 * nodes, sb::to_string(route), 1e3 * t_coeff, 1e3 * t_z,
        1e3 * t_defl, 1e3 * t_hess, 1e3 * t_schur, 1e3 * t_eig, 1e3 * t_sub_eig, 1e3 * t_sub_schur, 1e3 * t_sub_sylv,
        1e3 * t_auto, 1e3 * t_forced, 1e3 * t_sylv, 1e3 * t_old_auto, eigen_refused ? " (eigen refused)" : "",
        1e3 * t_stress);
    std::fflush(stdout);
    if (csv) {
      std::fprintf(csv, "%s,%zu,%d,%d,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.4f\n",
                   s.name.c_str(), s.poly.size(), layout.order, nodes, 2 * nodes, sb::to_string(route), 1e3 * t_coeff,
                   1e3 * t_z, 1e3 * t_defl, 1e3 * t_hess, 1e3 * t_schur, 1e3 * t_eig, 1e3 * t_sub_eig,
                   1e3 * t_sub_schur, 1e3 * t_sub_sylv, 1e3 * t_auto, 1e3 * t_forced, 1e3 * t_sylv, 1e3 * t_old_auto,
                   eigen_refused ? 1 : 0, 1e3 * t_stress);
    }
  }
  if (csv) std::fclose(csv);
  std::printf("\nload average after: %s\nCSV: %s\n", load_average().c_str(), csv_path.c_str());
  return 0;
}
