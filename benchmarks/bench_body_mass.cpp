// Consistent or lumped mass for a deformable grain's S-element (docs/method.md §5.3): for regular
// polygons (circumradius 1 m, E = 1e9 Pa, ν = 0.25, ρ = 2650 kg/m^3, plane strain) and meshes of
// order p with m elements per edge, the worst relative error of the first six non-rigid
// frequencies of (K, M) against the consistent mass of order 8 with 2 elements per edge, the error
// of the first one, and the stable step 2 / omega_max, for the consistent mass and the HRZ and
// row-sum diagonals. A markdown table on stdout. For the consistent mass also the centre stress
// of a pair of opposite unit loads at the middles of two opposite edges (a Brazilian-like load; the
// quasi-static solve K u = f on the same mesh, f self-equilibrated), relative to the reference
// mesh's: what a breakage criterion reads of a grain loaded mid-face (docs/method.md §5.3).
//   bench_body_mass [sides...]   (default: 6 4 3)
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "sbfdem/body/deformable_element.hpp"
#include "sbfdem/breakage/grain_stress.hpp"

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

// The centre stress along d, the direction to the middle of the edge nearest to +y, under unit
// loads pressing that middle and the opposite end of the diameter (the opposite edge's middle, or
// the opposite vertex for odd sides) together, both placed by the rays from the centre (a
// Brazilian-like load). K u = f is solved with the rigid modes pinned, (K + R R' |K|) u = f: f is
// self-equilibrated, so R' u = 0 and K u = f exactly.
double centre_stress(const body::deformable_element& d, const geometry::polygon& p) {
  std::size_t top = 0;
  const auto mid = [&](std::size_t i) { return vec2(0.5 * (p.vertex(i) + p.vertex(i + 1))); };
  for (std::size_t i = 0; i < p.size(); ++i)
    if (mid(i).y() > mid(top).y()) top = i;
  const vec2 dir = mid(top).normalized();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(d.dof_count());
  breakage::add_point_load(d.element.mesh(), vec2(0.5 * dir), vec2(-dir), f, 0);
  breakage::add_point_load(d.element.mesh(), vec2(-0.5 * dir), dir, f, 0);
  const Eigen::MatrixXd k = d.element.stiffness() + d.rigid * d.rigid.transpose() * d.element.stiffness().norm();
  const Eigen::VectorXd u = k.ldlt().solve(f);
  const Eigen::Vector3d sigma = d.element.elasticity() * (d.element.centre_strain_map() * u);
  return dir.x() * dir.x() * sigma(0) + dir.y() * dir.y() * sigma(1) + 2 * dir.x() * dir.y() * sigma(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sides;
  for (int i = 1; i < argc; ++i) sides.push_back(std::atoi(argv[i]));
  if (sides.empty()) sides = {6, 4, 3};
  const sbfem::material mat{1e9, 0.25, 2650, sbfem::plane::strain};
  const int meshes[][2] = {{1, 1}, {2, 1}, {1, 2}, {3, 1}, {2, 2}, {4, 1}};
  std::printf(
      "| sides | order x per edge | dofs | scheme | worst error (6 modes) | first mode | stable step [s] | centre "
      "stress, mid-edge loads |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const int n : sides) {
    const geometry::polygon p = regular(n);
    const body::deformable_element fine =
        body::make_deformable_element(p, mat, {8, 2}, body::mass_scheme::consistent, "reference");
    const Eigen::VectorXd reference = frequencies(fine);
    const double reference_stress = centre_stress(fine, p);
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
          std::printf("%.3g | %.3g | %.3g | ", worst, w(0) / reference(0) - 1, d.critical_step);
          if (s == body::mass_scheme::consistent)
            std::printf("%.3g |\n", centre_stress(d, p) / reference_stress - 1);
          else
            std::printf("- |\n");
        } catch (const std::exception&) {
          std::printf("negative lumped mass | - | - | - |\n");
        }
      }
    }
  }
}
