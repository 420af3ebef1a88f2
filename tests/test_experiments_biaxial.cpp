#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "../examples/oedometer.hpp"
#include "sanitizer.hpp"
#include "sbfdem/experiments/biaxial.hpp"
#include "sbfdem/experiments/breakage_settings.hpp"
#include "sbfdem/experiments/crushing.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/rectangular_cell.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace ex = sbfdem::experiments;

namespace {
// About 100 grains of 10-40 mm, sheared fast to 6 % (a few seconds). Under the sanitizer
// (tests/sanitizer.hpp) an 0.11 m square of about half the grains: the same code paths at half the
// DEM work (the 0.16 m specimen took 170 s of the sanitizer job in this file).
ex::biaxial_params small_test() {
  ex::biaxial_params p;
  p.specimen.width = sbfdem_test::sanitized ? 0.11 : 0.16;
  p.specimen.height = p.specimen.width;
  p.specimen.seed = 3;
  p.specimen.initial_porosity = 0;  // dense, with slow servo walls, as this test was tuned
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
  // Under the sanitizers one linear element per edge: the same breakage paths at a fraction of the
  // S-element cost (tests/sanitizer.hpp); Release runs the default (resolved) elements.
  if (sbfdem_test::sanitized) b.discretisation = sbfdem::breakage::grain_discretisation::rule::uniform;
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

TEST_CASE("the side-wall servo holds sigma3 within 1 % on every recorded row of the shearing") {
  ex::biaxial_params p = small_test();
  p.strain_rate = 0.5;           // the default rate
  if (sbfdem_test::sanitized) {  // to 1.5 % with a row every 0.05 %: a quarter of the steps
    p.target_axial_strain = 0.015;
    p.output.record_strain = 0.0005;
  }
  const ex::biaxial_result r = ex::run_biaxial<ex::biaxial_traits>(p);
  REQUIRE(r.consolidated);
  REQUIRE(r.records.size() >= 25);
  double worst = 0;
  for (const ex::biaxial_record& x : r.records) {
    worst = std::max(worst, std::abs(x.sigma3 - p.confining_stress) / p.confining_stress);
  }
  MESSAGE("largest sigma3 error over " << r.records.size() << " rows: " << 100 * worst << " %");
  CHECK(worst <= 0.01);
}

TEST_CASE("small biaxial test with and without breakage") {
  // Under the sanitizers the breakable run only (the servo test above runs the rigid path), and so
  // none of the comparisons with the rigid run (tests/sanitizer.hpp).
  const ex::biaxial_result broken = ex::run_biaxial<ex::breakable_biaxial_traits>(
      small_test(), ex::make_breakage_model(weak_grains(), small_test().size_cut));
  const ex::biaxial_result rigid =
      sbfdem_test::sanitized ? ex::biaxial_result{} : ex::run_biaxial<ex::biaxial_traits>(small_test());
  MESSAGE("grains " << broken.initial_grains << "; peak phi rigid " << peak_phi(rigid) << ", breakable "
                    << peak_phi(broken) << " at " << 100 * rigid.peak_axial_strain << " and "
                    << 100 * broken.peak_axial_strain << " %; events " << broken.breakage_events << ", B_r "
                    << broken.hardin_br);
  REQUIRE(broken.initial_grains >= (sbfdem_test::sanitized ? 25 : 60));
  std::vector<const ex::biaxial_result*> runs{&broken};
  if (!sbfdem_test::sanitized) runs.push_back(&rigid);
  for (const ex::biaxial_result* r : runs) {
    // q rises from the isotropic state, and the peak lies above both the start and the end.
    CHECK(std::abs(r->records.front().q) < 0.05 * 500e3);
    CHECK(r->peak_q > 2 * 500e3);
    CHECK(r->peak_axial_strain > 0.0);
    CHECK(r->records.back().axial_strain >= 0.06);
    // The PI servo of the side walls keeps sigma3 within 1 % on every row, even at 2 /s.
    double worst = 0;
    for (const ex::biaxial_record& x : r->records) worst = std::max(worst, std::abs(x.sigma3 - 500e3) / 500e3);
    MESSAGE("largest sigma3 error " << 100 * worst << " %");
    CHECK(worst <= 0.01);
  }
  if (!sbfdem_test::sanitized) {
    CHECK(rigid.breakage_events == 0);
    CHECK(rigid.hardin_br == 0.0);
    CHECK(peak_phi(broken) < peak_phi(rigid));
  }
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
  CHECK_THROWS_WITH_AS(ex::validate(p), "biaxial.strain_rate: must be in (0, 1000] [1/s], got 0",
                       sbfdem::invalid_parameter);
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
  if (sbfdem_test::sanitized) b.discretisation = sbfdem::breakage::grain_discretisation::rule::uniform;
  const ex::crush_result r1 = ex::run_crush<ex::breakable_biaxial_traits>(c, ex::make_breakage_model(b, c.size_cut));
  b.cohesion *= 2;
  b.tensile_strength *= 2;
  const ex::crush_result r2 = ex::run_crush<ex::breakable_biaxial_traits>(c, ex::make_breakage_model(b, c.size_cut));
  MESSAGE("breakage loads " << r1.breakage_load << " and " << r2.breakage_load << " N/m");
  REQUIRE(r1.breakage_events > 0);
  REQUIRE(r2.breakage_events > 0);
  CHECK(r1.fragments == r1.breakage_events + 1);
  CHECK(std::abs(r1.area_final - r1.area_initial) <= 1e-12 * r1.area_initial);
  CHECK(r1.fragment_psd.passing.back() == doctest::Approx(1.0).epsilon(1e-14));
  // Stress is linear in the load (quasi-static, rigid-body contacts): twice the strength, twice the load.
  CHECK(r2.breakage_load / r1.breakage_load == doctest::Approx(2.0).epsilon(0.05));
}

TEST_CASE("single-grain crushing breaks at the load the criterion and the grain's centre-stress factor give") {
  using traits = ex::breakable_crush_traits;
  ex::crush_params c;
  c.target_displacement = 0.12;
  ex::breakage_settings b;
  b.random_strength = false;
  b.check_interval = 1;
  // Under the sanitizer one linear element per edge (its numbers are in the comment at the end).
  if (sbfdem_test::sanitized) b.discretisation = sbfdem::breakage::grain_discretisation::rule::uniform;
  // The centre-stress factor: the same grain at rest between two platens that overlap it by the
  // same small depth (so the two forces balance and no d'Alembert load enters).
  const sbfdem::geometry::polygon grain = ex::crush_grain(c);
  double h = 0;
  for (const sbfdem::vec2& q : grain) h = std::max(h, q.y());
  sbfdem::basic_simulation<traits> press(ex::host_params<traits>(c.contact), ex::make_breakage_model(b, c.size_cut));
  const auto id = press.add_grain(grain, c.density);
  const double depth = 1e-6 * h;
  const auto bottom = press.add_half_plane({0, depth}, {1, depth});
  const auto top = press.add_half_plane({1, h - depth}, {0, h - depth});
  press.update_forces();
  const double f = press.wall(top).normal_force;
  REQUIRE(f > 0);
  REQUIRE(press.wall(bottom).normal_force == doctest::Approx(f).epsilon(1e-9));
  const sbfdem::breakage::loaded_grain<double> lg = press.breakage().load(press, id);
  const sbfdem::breakage::principal_stress<double> ps = sbfdem::breakage::principal(lg.centre_stress);
  // Stress linear in the load, the Mohr-Coulomb value (tension cut-off and shear) homogeneous of
  // degree 1 in the stress: the grain breaks at F = f / value(f).
  const double value = press.breakage().criterion().evaluate(lg).value;
  const double predicted = f / value;
  MESSAGE("centre stress per unit force x height: sigma_1 "
          << ps.sigma1 * h / f << ", sigma_2 " << ps.sigma2 * h / f
          << " (Brazilian disc: +2/pi = 0.637 and -6/pi); predicted break load " << predicted << " N/m");
  ex::crush_test<traits> test(c, ex::make_breakage_model(b, c.size_cut));
  const ex::crush_result r = test.run();
  MESSAGE("measured break load " << r.breakage_load << " N/m, " << r.fragments << " fragments; "
                                 << sbfdem::breakage::summary(r.breakage_counts));
  REQUIRE(r.breakage_events > 0);
  // The check runs every step, so the load increment between checks is negligible; what remains is
  // the dynamics of the pressed grain (measured 46622 against 46563 N/m, +0.13 %, with the resolved
  // S-element of issue 11; 63904 against 63923 N/m, -0.03 %, with one linear element per edge).
  CHECK(r.breakage_load == doctest::Approx(predicted).epsilon(3e-3));
  // Fragments: each split adds one piece, the areas add up to the parent's.
  CHECK(r.fragments == r.breakage_counts.events + 1);
  CHECK(r.breakage_counts.events == r.breakage_events);
  CHECK(r.breakage_counts.criterion_hits == r.breakage_counts.events + r.breakage_counts.refusals());
  double area = 0;
  for (const ex::size_sample& s : r.fragment_sizes) area += s.area;
  CHECK(std::abs(area - sbfdem::geometry::area(grain)) <= 1e-12 * sbfdem::geometry::area(grain));
  CHECK(r.area_initial == sbfdem::geometry::area(grain));
}

TEST_CASE("rectangular cell: held walls stay put, closing walls move inwards, strains from the reference size") {
  ex::biaxial_params p = small_test();
  const ex::specimen sp = ex::generate_voronoi_specimen(p.specimen);
  using side = ex::cell_side;
  ex::rectangular_cell<ex::biaxial_traits> cell(ex::host_params<ex::biaxial_traits>(p.contact), {}, sp.grains,
                                                {sp.width, sp.height, p.density});
  ex::set_time_step(cell.sim(), 0.2);
  CHECK(cell.width() == sp.width);
  CHECK(cell.height() == sp.height);
  cell.hold({side::left, side::right});
  cell.close(side::top, 0.1);
  cell.close(side::bottom, 0.05);
  const double dt = cell.sim().params().time_step;
  cell.sim().run(100);
  CHECK(cell.wall(side::left).a.x() == 0.0);
  CHECK(cell.wall(side::right).a.x() == sp.width);
  CHECK(cell.lateral_strain() == 0.0);
  CHECK(cell.height() == doctest::Approx(sp.height - 100 * dt * 0.15).epsilon(1e-12));
  CHECK(cell.axial_strain() == doctest::Approx(100 * dt * 0.15 / sp.height).epsilon(1e-9));
  CHECK(cell.volumetric_strain() == doctest::Approx(cell.axial_strain()).epsilon(1e-12));
  // Platens servo-controlled to 200 kPa, side walls still held: sigma1 is the platen force over
  // the width, here summed independently from the contacts on the platens.
  const ex::settle_result settled = cell.settle({side::top, side::bottom}, 200e3, ex::settle_params{});
  REQUIRE(settled.settled);
  CHECK(cell.wall(side::left).a.x() == 0.0);
  CHECK(cell.wall(side::right).a.x() == sp.width);
  double platen_force = 0;
  for (const auto& c : cell.sim().contacts()) {
    for (side s : {side::top, side::bottom}) {
      if (c.second.kind == sbfdem::dem::body_kind::wall && c.second.id == cell.wall(s).id) {
        platen_force += c.force().dot(cell.wall(s).normal());
      }
    }
  }
  const ex::stress_state s = cell.stress();
  CHECK(s.sigma1 == doctest::Approx(0.5 * platen_force / cell.width()).epsilon(1e-9));
  CHECK(std::abs(s.sigma1 - 200e3) <= 0.01 * 200e3);
  CHECK(s.sigma3 > 0.0);
  CHECK_THROWS_AS(cell.servo({side::top}, 0.0, 1.0), sbfdem::invalid_parameter);
  ex::settle_params never;
  never.check_every = 0;
  CHECK_THROWS_AS(cell.settle({side::top}, 1e5, never), sbfdem::invalid_parameter);
  CHECK_THROWS_AS(cell.servo({side::top}, std::nan(""), 1.0), sbfdem::invalid_parameter);
  CHECK_THROWS_AS(ex::rectangular_cell<ex::biaxial_traits>(ex::host_params<ex::biaxial_traits>(p.contact), {},
                                                           sp.grains, {0.0, sp.height, p.density}),
                  sbfdem::invalid_parameter);
}

TEST_CASE(
    "oedometer example: fixed side walls, sigma_v at each target, K0 within Jaky's range, the PSD ends at 100 %") {
  oedometer::params p;
  p.test.specimen.width = p.test.specimen.height = 0.1;
  p.test.specimen.initial_porosity = 0.3;
  p.settle.max_speed = 1.0;
  const oedometer::result r = oedometer::run<ex::biaxial_traits>(p);
  REQUIRE(r.stages.size() == 3);
  CHECK(r.lateral_strain == 0.0);
  double eps = 0;
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    const oedometer::stage& s = r.stages[k];
    MESSAGE("sigma_v " << s.sigma_v << " Pa, sigma_h " << s.sigma_h << " Pa, K0 " << s.k0 << ", eps_a "
                       << s.axial_strain);
    CHECK(std::abs(s.sigma_v - p.vertical_stresses[k]) <= p.settle.stress_tolerance * p.vertical_stresses[k]);
    // Jaky's K0 = 1 - sin phi' (docs/method.md §4.7) for phi' between the inter-particle friction
    // angle atan(0.5) = 26.6 deg and 60 deg (above the peak of these angular grains, 55 deg in the
    // biaxial test above): 0.134 < K0 < 0.553. Measured 0.50, 0.34, 0.26.
    CHECK(s.k0 > 1 - std::sin(60 * sbfdem::pi / 180));
    CHECK(s.k0 < 1 - std::sin(std::atan(p.test.contact.friction.friction_coefficient)));
    CHECK(s.axial_strain > eps);  // the platens close further at every stage
    eps = s.axial_strain;
  }
  CHECK(r.psd_final.passing.back() == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(r.breakage.events == 0);  // rigid grains
}
