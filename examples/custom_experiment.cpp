// A custom experiment in a few lines: isotropic consolidation, then your own loading path (an
// oedometric compression: side walls held still, platens closing) with your own breakage
// criterion (a grain breaks when the mean compressive stress at its centre exceeds a limit).
// Usage: custom_experiment [STEPS]   (steps of the oedometric stage, default 20000)
#include <cstdio>
#include <cstdlib>

#include "sbfdem/experiments/biaxial.hpp"

namespace ex = sbfdem::experiments;
namespace bk = sbfdem::breakage;

// Breaks when -(sigma1 + sigma2)/2 at the scaling centre exceeds `limit` [Pa].
struct mean_stress_criterion {
  double limit = 3e6;
  bk::decision<double> evaluate(const bk::loaded_grain<double>& g) const {
    const bk::principal_stress<double> p = bk::principal(g.centre_stress);
    return bk::decide_at_centre(g, p, -0.5 * (p.sigma1 + p.sigma2) / limit, bk::failure_mode::tensile);
  }
};

struct traits : ex::biaxial_traits {
  using breakage_model = bk::stress_breakage<mean_stress_criterion, bk::split_along_major_compression>;
};

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 20000;
  ex::biaxial_params p;
  p.specimen.width = p.specimen.height = 0.15;
  p.consolidation.max_steps = std::size_t(steps);
  bk::model_params mp = bk::default_model_params();
  mp.check_interval = 10;
  mp.guards.min_size = p.size_cut;
  ex::biaxial_test<traits> test(p, traits::breakage_model({3e6}, {}, mp));
  test.consolidate();
  auto& cell = test.cell();
  cell.hold({ex::cell_side::left, ex::cell_side::right});
  cell.move_platens(0.2);  // [m/s] each
  cell.mark_reference();
  for (long i = 1; i <= steps; ++i) {
    cell.sim().step();
    if (i % (steps / 5 > 0 ? steps / 5 : 1) != 0) continue;
    const ex::stress_state s = cell.stress();
    std::printf("eps_a %.4f  sigma1 %.0f Pa  sigma3 %.0f Pa  K0 %.3f  grains %zu  breakages %llu\n",
                cell.axial_strain(), s.sigma1, s.sigma3, s.sigma1 > 0 ? s.sigma3 / s.sigma1 : 0.0,
                cell.sim().grain_count(), cell.sim().breakage().stats().events);
  }
  return cell.sim().grain_count() >= test.result().initial_grains ? 0 : 1;
}
