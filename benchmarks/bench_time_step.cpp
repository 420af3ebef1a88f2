// The largest stable Δt / Δt_crit on dense packings (issue 11, docs/method.md §2.6), from which the
// default time_step_safety is chosen: hexagons, Voronoi cells, and Voronoi cells with fragments 10x
// smaller than their neighbours, each pressed into its box (grown by 0.5 %) under gravity, with no
// damping, Cundall's local damping (α = 0.7, the experiments' default) and a contact dashpot
// (restitution 0.5). For each, the ratio is bisected between a stable and an unstable one (the
// upper end doubled from 1 until unstable): stable means that the total energy (kinetic + elastic +
// work against gravity and walls + dissipated, constant for exact integration) stays within 10 %
// of its initial value over N steps (a Verlet instability grows exponentially, so the threshold
// hardly moves the result). Table on stdout and CSV.
//   bench_time_step [csv directory = benchmarks/results] [steps = 20000]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "sbfdem/sbfdem.hpp"
#include "sbfdem/testing/dense_packing.hpp"

namespace {

struct damped_traits : sbfdem::default_traits<> {
  using damping = sbfdem::dem::viscous_and_local_damping;
};
using params_type = sbfdem::simulation_params_for<damped_traits>;

struct damping_case {
  const char* name;
  double local, restitution;
};

params_type params_for(const damping_case& d) {
  params_type p;
  p.gravity = sbfdem::vec2(0, -9.81);
  p.contact.law.area_stiffness = 2.5e12;  // the experiments' contact (biaxial_params.hpp)
  p.contact.friction.tangential_stiffness = 5e8;
  p.contact.friction.friction_coefficient = 0.5;
  p.contact.damping.local.coefficient = d.local;
  p.contact.damping.viscous.restitution = d.restitution;
  return p;
}

bool stable(const sbfdem::testing::dense_packing& pk, const params_type& p, double ratio, std::size_t steps) {
  return !sbfdem::testing::stability_run<damped_traits>(pk, p, 2650, ratio, steps, 1.1).blew_up;
}

// The largest stable ratio to within 1 % (relative); NaN when even 0.01 is unstable or 64 stable.
double largest_stable_ratio(const sbfdem::testing::dense_packing& pk, const params_type& p, std::size_t steps) {
  double lo = 0.01, hi = 1;
  if (!stable(pk, p, lo, steps)) return std::nan("");
  while (stable(pk, p, hi, steps)) {
    lo = hi;
    hi *= 2;
    if (hi > 64) return std::nan("");
  }
  while (hi - lo > 0.01 * lo) {
    const double mid = (lo + hi) / 2;
    (stable(pk, p, mid, steps) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "benchmarks/results";
  const std::size_t steps = argc > 2 ? std::stoul(argv[2]) : 20000;
  namespace t = sbfdem::testing;
  const double squeeze = 0.005;
  struct packing_case {
    const char* name;
    t::dense_packing packing;
  };
  const std::vector<packing_case> packings = {
      {"hexagons 8x8", t::hexagon_packing(8, 8, 0.005, squeeze)},
      {"voronoi", t::voronoi_packing(0.1, 0.1, 0.01, 0.03, squeeze, 7)},
      {"voronoi + fragments/10", t::fragment_packing(0.1, 0.1, 0.01, 0.03, squeeze, 7)},
  };
  const std::vector<damping_case> dampings = {{"none", 0, 1}, {"local 0.7", 0.7, 1}, {"dashpot e=0.5", 0, 0.5}};
  std::ofstream csv(dir + "/time_step.csv");
  csv << "packing,grains,damping,steps,largest_stable_ratio\n";
  std::printf("Largest stable dt / dt_crit over %zu steps (bisection to 1 %%)\n\n", steps);
  std::printf("| packing | grains | damping | largest stable Δt/Δt_crit |\n|---|---:|---|---:|\n");
  double smallest = 1e300;
  for (const packing_case& pc : packings) {
    for (const damping_case& d : dampings) {
      const double r = largest_stable_ratio(pc.packing, params_for(d), steps);
      smallest = std::min(smallest, r);
      std::printf("| %s | %zu | %s | %.3f |\n", pc.name, pc.packing.grains.size(), d.name, r);
      std::fflush(stdout);
      csv << '"' << pc.name << "\"," << pc.packing.grains.size() << ',' << d.name << ',' << steps << ',' << r << '\n';
    }
  }
  std::printf("\nsmallest largest-stable ratio: %.3f; default time_step_safety: %.3f\n", smallest,
              sbfdem::default_time_step_safety);
  return 0;
}
