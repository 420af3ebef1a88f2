#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/crushing.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace ex = sbfdem::experiments;

namespace {
// About 100 grains of 10-40 mm, sheared fast to 6 % (a few seconds).
ex::biaxial_params small_test() {
  ex::biaxial_params p;
  p.specimen.width = 0.16;
  p.specimen.height = 0.16;
  p.specimen.seed = 3;
  p.specimen.initial_porosity = 0;       // dense, with slow servo walls, as this test was tuned
  p.consolidation.max_wall_speed = 0.05;
  p.strain_rate = 2.0;
  p.target_axial_strain = 0.06;
  p.output.record_strain = 0.002;
  return p;
}

ex::breakage_settings weak_grains() {
  ex::breakage_settings b;
  b.cohesion = 2e6;
  b.tensile_strength = 1e6;
  b.check_interval = 20;
  return b;
}

double peak_phi(const ex::biaxial_result& r) { return r.peak_friction_angle; }
}  // namespace

TEST_CASE("servo walls hold sigma3 within 1 % at the end of a small consolidation") {
  ex::biaxial_test<ex::biaxial_traits> t(small_test());
  t.consolidate();
  REQUIRE(t.result().consolidated);
  const ex::stress_state s = t.cell().stress();
  CHECK(std::abs(s.sigma1 - 500e3) <= 0.01 * 500e3);
  CHECK(std::abs(s.sigma3 - 500e3) <= 0.01 * 500e3);
  CHECK(t.result().consolidated_porosity < t.result().specimen_porosity);
}

TEST_CASE("small biaxial test with and without breakage") {
  const ex::biaxial_result rigid = ex::run_biaxial<ex::biaxial_traits>(small_test());
  const ex::biaxial_result broken = ex::run_biaxial<ex::breakable_biaxial_traits>(
      small_test(), ex::make_breakage_model(weak_grains(), small_test().size_cut));
  MESSAGE("grains " << rigid.initial_grains << "; peak phi rigid " << peak_phi(rigid) << ", breakable "
                    << peak_phi(broken) << "; events " << broken.breakage_events << ", B_r " << broken.hardin_br);
  REQUIRE(rigid.initial_grains >= 60);
  for (const ex::biaxial_result* r : {&rigid, &broken}) {
    // q rises from the isotropic state, and the peak lies above both the start and the end.
    CHECK(std::abs(r->records.front().q) < 0.05 * 500e3);
    CHECK(r->peak_q > 2 * 500e3);
    CHECK(r->peak_axial_strain > 0.0);
    CHECK(r->records.back().axial_strain >= 0.06);
    // The side walls keep sigma3 within 30 % while shearing this fast (2 /s; the servo lags the
    // dilation by up to 15.5 % here, under 2 % at the default 0.5 /s). The largest lag is one
    // record's spike and depends on the trajectory: 11.8 % and 15.5 % on two runs that differ only
    // in the round-off of the servo gain.
    for (const ex::biaxial_record& x : r->records) CHECK(std::abs(x.sigma3 - 500e3) < 0.30 * 500e3);
  }
  CHECK(rigid.breakage_events == 0);
  CHECK(rigid.hardin_br == 0.0);
  CHECK(broken.breakage_events > 0);
  CHECK(broken.final_grains == broken.initial_grains + broken.breakage_events);
  double br = 0, grains = 0;
  for (const ex::biaxial_record& x : broken.records) {
    CHECK(x.hardin_br >= br - 1e-12);  // B_r grows with strain
    CHECK(x.grains >= grains);         // the grain count only grows
    br = x.hardin_br;
    grains = x.grains;
  }
  CHECK(broken.hardin_br > 0.0);
  CHECK(broken.einav_b > 0.0);
  CHECK(peak_phi(broken) < peak_phi(rigid));
  CHECK(std::abs(broken.area_final - broken.area_initial) <= 1e-12 * broken.area_initial);
}

TEST_CASE("lineage: a split's children know their parent; a plain removal and addition is no split") {
  sbfdem::simulation sim;
  auto lin = std::make_shared<ex::lineage>();
  ex::attach(sim, lin);
  const auto a = sim.add_grain(sbfdem::testing::rectangle({0, 0}, 0.5, 0.5), 1000.0);
  const auto b = sim.add_grain(sbfdem::testing::rectangle({3, 0}, 0.5, 0.5), 1000.0);
  const auto halves = sbfdem::geometry::split(sim.world_polygon(a), sbfdem::geometry::line<double>{{0, 0}, {0, 1}});
  REQUIRE(halves.status == sbfdem::geometry::split_status::split);
  const auto kids = sim.replace_grain(a, {halves.left, halves.right});
  CHECK(lin->events == 1);
  CHECK(lin->parent_of(kids[0]) == std::int64_t(a));
  CHECK(lin->parent_of(kids[1]) == std::int64_t(a));
  CHECK_FALSE(lin->is_fragment(b));
  sim.remove_grain(b);  // not a split: the next grain added is no fragment of b
  const auto c = sim.add_grain(sbfdem::testing::rectangle({6, 0}, 0.5, 0.5), 1000.0);
  CHECK(lin->events == 1);
  CHECK_FALSE(lin->is_fragment(c));
}

TEST_CASE("bad biaxial parameters are refused with the field's name") {
  ex::biaxial_params p = small_test();
  p.strain_rate = 0;
  CHECK_THROWS_WITH_AS(ex::validate(p), "biaxial.strain_rate: must be in (0, 1000] [1/s], got 0", sbfdem::invalid_parameter);
  p = small_test();
  p.size_cut = 0.02;
  CHECK_THROWS_AS(ex::validate(p), sbfdem::invalid_parameter);
  ex::breakage_settings b;
  b.cohesion = -1;
  CHECK_THROWS_WITH_AS(ex::make_breakage_model(b, 0.002), "breakage.cohesion: must be in (0, 1e+12] [Pa], got -1",
                       sbfdem::invalid_parameter);
}

TEST_CASE("single-grain crushing: breaks, keeps area, and the load scales with the strength") {
  ex::crush_params c;
  c.target_displacement = 0.12;
  ex::breakage_settings b;
  b.random_strength = false;
  b.check_interval = 1;
  const ex::crush_result r1 =
      ex::run_crush<ex::breakable_biaxial_traits>(c, ex::make_breakage_model(b, c.size_cut));
  b.cohesion *= 2;
  b.tensile_strength *= 2;
  const ex::crush_result r2 =
      ex::run_crush<ex::breakable_biaxial_traits>(c, ex::make_breakage_model(b, c.size_cut));
  MESSAGE("breakage loads " << r1.breakage_load << " and " << r2.breakage_load << " N/m");
  REQUIRE(r1.breakage_events > 0);
  REQUIRE(r2.breakage_events > 0);
  CHECK(r1.fragments == r1.breakage_events + 1);
  CHECK(std::abs(r1.area_final - r1.area_initial) <= 1e-12 * r1.area_initial);
  CHECK(r1.fragment_psd.passing.back() == doctest::Approx(1.0).epsilon(1e-14));
  // Stress is linear in the load (quasi-static, rigid-body contacts): twice the strength, twice the load.
  CHECK(r2.breakage_load / r1.breakage_load == doctest::Approx(2.0).epsilon(0.05));
}
