// The oedometer test of oedometer.hpp on a small breakable specimen: prints sigma_v, sigma_h, K0
// and the axial strain of each stage, the breakage counts and the PSD before and after. Exits
// with 1 when a check fails: the side walls moved, a stage ended off its vertical stress by more
// than the servo tolerance, or K0 lies outside (0, 1).
// Usage: oedometer [SIZE]   (specimen width = height [m], default 0.1)
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "oedometer.hpp"

int main(int argc, char** argv) {
  oedometer::params p;
  p.test.specimen.width = p.test.specimen.height = argc > 1 ? std::atof(argv[1]) : 0.1;
  p.test.specimen.initial_porosity = 0.3;
  p.settle.max_speed = 1.0;
  const auto model =
      sbfdem::experiments::make_breakage_model(sbfdem::experiments::breakage_settings{}, p.test.size_cut);
  const oedometer::result r = oedometer::run<sbfdem::experiments::breakable_experiment_traits>(p, model);
  bool ok = r.lateral_strain == 0.0;
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    const oedometer::stage& s = r.stages[k];
    std::printf("sigma_v %9.0f Pa  sigma_h %9.0f Pa  K0 %.3f  eps_a %.4f\n", s.sigma_v, s.sigma_h, s.k0,
                s.axial_strain);
    ok = ok && std::abs(s.sigma_v - p.vertical_stresses[k]) <= p.settle.stress_tolerance * p.vertical_stresses[k] &&
         s.k0 > 0 && s.k0 < 1;
  }
  std::printf("lateral strain %g; %s\nsize [m]   passing before  after\n", r.lateral_strain,
              sbfdem::breakage::summary(r.breakage).c_str());
  for (std::size_t i = 0; i < r.psd_final.sizes.size(); ++i) {
    std::printf("%.5f   %.4f          %.4f\n", r.psd_final.sizes[i], r.psd_initial.passing[i], r.psd_final.passing[i]);
  }
  std::printf("%s\n", ok ? "checks passed" : "CHECK FAILED");
  return ok ? 0 : 1;
}
