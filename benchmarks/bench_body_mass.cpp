// Consistent or lumped mass for a deformable grain's S-element (docs/method.md §5.3): for regular
// polygons (circumradius 1 m, E = 1e9 Pa, ν = 0.25, ρ = 2650 kg/m^3, plane strain) and meshes of
// order p with m elements per edge, the worst relative error of the first six non-rigid
// frequencies of (K, M) against the consistent mass of order 8 with 2 elements per edge, and the
// stable step 2 / omega_max, for the consistent mass and the HRZ and row-sum diagonals. A markdown
// table on stdout.
//   bench_body_mass [sides...]   (default: 6 4 3)
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "sbfdem/body/deformable_element.hpp"

namespace {

using namespace sbfdem;

geometry::polygon regular(int n) {
  std::vector<vec2> v;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 + 2 * pi * i / n;
    v.push_back(vec2(std::cos(t), std::sin(t)));
  }
  return geometry::polygon(v);
}

// The non-rigid frequencies of (K, M) with the mass the element's scheme uses, ascending.
Eigen::VectorXd frequencies(const body::deformable_element& d) {
  const Eigen::MatrixXd k = 0.5 * (d.element.stiffness() + d.element.stiffness().transpose());
  Eigen::MatrixXd m = d.scheme == body::mass_scheme::consistent ? Eigen::MatrixXd(d.element.mass())
                                                                : Eigen::MatrixXd(d.lumped.asDiagonal());
  m = 0.5 * (m + m.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> g(k, m, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd w = g.eigenvalues().cwiseMax(0).cwiseSqrt();
  return w.tail(w.size() - 3);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sides;
  for (int i = 1; i < argc; ++i) sides.push_back(std::atoi(argv[i]));
  if (sides.empty()) sides = {6, 4, 3};
  const sbfem::material mat{1e9, 0.25, 2650, sbfem::plane::strain};
  const int meshes[][2] = {{1, 1}, {2, 1}, {1, 2}, {3, 1}, {2, 2}, {4, 1}};
  std::printf("| sides | order x per edge | dofs | scheme | worst error (6 modes) | stable step [s] |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const int n : sides) {
    const geometry::polygon p = regular(n);
    const Eigen::VectorXd reference =
        frequencies(body::make_deformable_element(p, mat, {8, 2}, body::mass_scheme::consistent, "reference"));
    for (const auto& m : meshes) {
      for (const body::mass_scheme s :
           {body::mass_scheme::consistent, body::mass_scheme::hrz, body::mass_scheme::row_sum}) {
        std::printf("| %d | %d x %d | %d | %s | ", n, m[0], m[1], 2 * n * m[0] * m[1], body::to_string(s));
        try {
          const body::deformable_element d = body::make_deformable_element(p, mat, {m[0], m[1]}, s, "mesh");
          const Eigen::VectorXd w = frequencies(d);
          double worst = 0;
          for (Eigen::Index i = 0; i < std::min<Eigen::Index>(6, w.size()); ++i)
            worst = std::max(worst, std::abs(w(i) / reference(i) - 1));
          std::printf("%.3g | %.3g |\n", worst, d.critical_step);
        } catch (const std::exception&) {
          std::printf("negative lumped mass | - |\n");
        }
      }
    }
  }
}
