// An oedometer test built from the public parts of sbfdem/experiments/: a rectangular cell is
// seated at a small isotropic stress (all four walls servo-controlled), then its side walls are
// held still while the platens close to each vertical stress in turn (servo). Reports, at the end
// of each stage, sigma_v, sigma_h, K0 = sigma_h / sigma_v and the axial strain, and the particle
// size distribution (by area) before and after, the lateral strain (exactly 0 when the side walls
// stay where they were) and the breakage counts.
// User code: 39 lines (every non-blank, non-comment line of this file; count them with
//   grep -v '^ *//' examples/oedometer.hpp | grep -cv '^ *$').
#pragma once
#include <vector>

#include "sbfdem/experiments/biaxial_params.hpp"
#include "sbfdem/experiments/rectangular_cell.hpp"
#include "sbfdem/experiments/run_report.hpp"
#include "sbfdem/experiments/traits.hpp"

namespace oedometer {
namespace ex = sbfdem::experiments;
using side = ex::cell_side;

struct params {
  ex::biaxial_params test;                                 // specimen, contact, density, time step
  ex::settle_params settle;                                // when a servo stage is done
  double seating_stress = 100e3;                           // [Pa]
  std::vector<double> vertical_stresses{0.5e6, 1e6, 2e6};  // [Pa]
};
// The two result records stay on one line each.
// clang-format off
struct stage { double sigma_v, sigma_h, k0, axial_strain; bool settled; };
struct result { std::vector<stage> stages; ex::grading psd_initial, psd_final; double lateral_strain; sbfdem::breakage::breakage_stats breakage; };
// clang-format on

template <class Traits>
result run(const params& p, typename Traits::breakage_model model = {}) {
  const ex::specimen sp = ex::generate_voronoi_specimen(p.test.specimen);
  ex::rectangular_cell<Traits> cell(ex::host_params<Traits>(p.test.contact), std::move(model), sp.grains,
                                    {sp.width, sp.height, p.test.density});
  ex::set_time_step(cell.sim(), p.test.time_step_fraction);
  const std::vector<double> sieves = ex::log_sieves(p.test.size_cut, p.test.specimen.target.sizes.back(), 20);
  result r{{}, ex::psd_by_area(cell.samples(), sieves), {}, 0.0, {}};
  cell.settle({side::bottom, side::right, side::top, side::left}, p.seating_stress, p.settle);
  cell.hold({side::left, side::right});
  cell.mark_reference();
  for (const double sigma_v : p.vertical_stresses) {
    const bool settled = cell.settle({side::top, side::bottom}, sigma_v, p.settle).settled;
    const ex::stress_state s = cell.stress();
    r.stages.push_back({s.sigma1, s.sigma3, s.sigma3 / s.sigma1, cell.axial_strain(), settled});
  }
  r.lateral_strain = cell.lateral_strain();
  r.psd_final = ex::psd_by_area(cell.samples(), sieves);
  r.breakage = ex::breakage_stats_of(cell.sim());
  return r;
}
}  // namespace oedometer
