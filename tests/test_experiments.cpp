#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "sbfdem/experiments/breakage_indices.hpp"
#include "sbfdem/experiments/grain_size.hpp"
#include "sbfdem/experiments/granular_measures.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/recorder.hpp"
#include "sbfdem/experiments/run_report.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/validate.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace ex = sbfdem::experiments;
namespace g = sbfdem::geometry;
using sbfdem::vec2;

namespace {
using sbfdem::pi;

g::polygon rect(double w, double h, double x0 = 0) { return g::polygon({{x0, 0}, {x0 + w, 0}, {x0 + w, h}, {x0, h}}); }

// The message of the exception `f` throws (empty when it throws none).
template <class F>
std::string message_of(F f) {
  try {
    f();
  } catch (const sbfdem::error& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST_CASE("grain size: equivalent diameter and minimum Feret width") {
  CHECK(g::equivalent_diameter(rect(1, 1)) == doctest::Approx(std::sqrt(4 / pi)).epsilon(1e-14));
  CHECK(g::sieve_size(rect(2, 1)) == doctest::Approx(1.0).epsilon(1e-14));
  const g::polygon tri({{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}});
  CHECK(g::sieve_size(tri) == doctest::Approx(std::sqrt(3.0) / 2).epsilon(1e-14));
  std::vector<vec2> hex;
  for (int k = 0; k < 6; ++k) hex.emplace_back(std::cos(k * pi / 3), std::sin(k * pi / 3));
  CHECK(ex::grain_size(g::polygon(hex), ex::size_measure::sieve_size) ==
        doctest::Approx(std::sqrt(3.0)).epsilon(1e-14));
}

TEST_CASE("PSD by area of squares and a slab, by equivalent diameter and by sieve size") {
  // Squares of side 1, 2, 3 (areas 1, 4, 9) and a 4 x 1 slab (area 4): total 18.
  const std::vector<g::polygon> ps{rect(1, 1), rect(2, 2, 5), rect(3, 3, 10), rect(4, 1, 20)};
  const double k = std::sqrt(4 / pi);  // d_eq of a square / its side
  const ex::grading eq =
      ex::psd_by_area(ex::size_samples(ps), {1.01 * k, 2.01 * k, 2.01 * 1.0 * 2 / std::sqrt(pi) + 0.3, 3.01 * k});
  // d_eq of the slab is sqrt(16/pi) = 2.257 = 2k: it passes the second sieve (2.01k) too.
  CHECK(eq.passing[0] == doctest::Approx(1.0 / 18).epsilon(1e-15));
  CHECK(eq.passing[1] == doctest::Approx(9.0 / 18).epsilon(1e-15));
  CHECK(eq.passing[3] == doctest::Approx(1.0).epsilon(1e-15));
  const ex::grading sv = ex::psd_by_area(ex::size_samples(ps, ex::size_measure::sieve_size), {1.0, 2.0, 3.0});
  // By sieve size the slab (width 1) passes the smallest sieve with the unit square.
  CHECK(sv.passing[0] == doctest::Approx(5.0 / 18).epsilon(1e-15));
  CHECK(sv.passing[1] == doctest::Approx(9.0 / 18).epsilon(1e-15));
  CHECK(sv.passing[2] == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(ex::passing_at(sv, std::sqrt(2.0)) == doctest::Approx(7.0 / 18).epsilon(1e-14));
  CHECK(ex::size_at_passing(sv, 7.0 / 18) == doctest::Approx(std::sqrt(2.0)).epsilon(1e-14));
}

// Initial grading linear in log10(d) from 10 to 40 mm; after breakage from 5 to 40 mm.
const ex::grading initial{{0.010, 0.040}, {0.0, 1.0}};
const ex::grading crushed{{0.005, 0.040}, {0.0, 1.0}};

TEST_CASE("Hardin B_r of two log-linear gradings against the hand-computed areas") {
  // B_p = log10(10 mm / 1 mm) + (1/2) log10(4); B_t = (1 - log10 5 - (1/2) log10 8) + (1/2) log10 4.
  const double bp = 1 + 0.5 * std::log10(4.0);
  const double bt = 1 + 0.5 * std::log10(4.0) - std::log10(5.0) - 0.5 * std::log10(8.0);
  CHECK(ex::hardin_potential(initial, 0.001) == doctest::Approx(bp).epsilon(1e-13));
  CHECK(ex::hardin_br(initial, crushed, 0.001) == doctest::Approx(bt / bp).epsilon(1e-13));
  CHECK(bt / bp == doctest::Approx(0.5 * std::log10(2.0) / bp).epsilon(1e-13));
  CHECK(ex::hardin_br(initial, initial, 0.001) == 0.0);
}

TEST_CASE("Einav B with the 2D fractal ultimate grading against the closed form") {
  const ex::einav_params e{0.001, 0.040, 1.5};
  // Integral of (d/d_M)^0.5 over [d_m, d_M] on a log10 axis: (1 - (d_m/d_M)^0.5) / (0.5 ln 10).
  const double fu = (1 - std::sqrt(0.001 / 0.040)) / (0.5 * std::log(10.0));
  const double f0 = 0.5 * std::log10(4.0), f1 = 0.5 * std::log10(8.0);
  CHECK(ex::einav_b(initial, crushed, e) == doctest::Approx((f1 - f0) / (fu - f0)).epsilon(1e-13));
  CHECK(ex::einav_b(initial, initial, e) == 0.0);
  const ex::grading ultimate_like{ex::log_sieves(0.001, 0.040, 400), std::vector<double>(400)};
  ex::grading u = ultimate_like;
  for (std::size_t i = 0; i < u.sizes.size(); ++i) u.passing[i] = std::sqrt(u.sizes[i] / 0.040);
  CHECK(ex::einav_b(initial, u, e) == doctest::Approx(1.0).epsilon(1e-4));  // the ultimate grading
}

TEST_CASE("Marsal B_g from retained fractions, counted by hand") {
  const ex::grading a{{0.010, 0.020, 0.040}, {0.0, 0.5, 1.0}};
  const ex::grading b{{0.005, 0.010, 0.020, 0.040}, {0.0, 0.2, 0.6, 1.0}};
  // Retained 10-20 mm: 0.5 -> 0.4; 20-40 mm: 0.5 -> 0.4; 5-10 mm gains 0.2: B_g = 0.1 + 0.1.
  CHECK(ex::marsal_bg(a, b) == doctest::Approx(0.2).epsilon(1e-14));
  CHECK(ex::marsal_bg(a, a) == 0.0);
}

TEST_CASE("bad gradings and index parameters are refused with their name") {
  CHECK(message_of([] {
          ex::validate_grading({{0.02, 0.01}, {0, 1}}, "target");
        }).find("target point 1") != std::string::npos);
  CHECK(message_of([] { ex::hardin_br(initial, crushed, 0.0); }).find("d_cut") != std::string::npos);
  CHECK(message_of([] {
          ex::einav_b(initial, crushed, {0.001, 0.04, 2.5});
        }).find("fractal_dimension") != std::string::npos);
}

namespace {
ex::specimen_params small_specimen(std::uint64_t seed) {
  ex::specimen_params p;
  p.width = 0.2;
  p.height = 0.25;
  p.seed = seed;
  return p;
}
}  // namespace

TEST_CASE("specimen: tiles the box, convex CCW cells, within the grading, reproducible") {
  ex::specimen_params sp = small_specimen(7);
  for (ex::tessellation t : {ex::tessellation::laguerre, ex::tessellation::voronoi}) {
    sp.tessellation = t;
    const ex::specimen s = ex::generate_voronoi_specimen(sp);
    REQUIRE(s.cells.size() > 40);
    double sum = 0;
    for (std::size_t i = 0; i < s.cells.size(); ++i) {
      std::vector<vec2> v(s.cells[i].begin(), s.cells[i].end());
      CHECK(g::area(s.cells[i]) > 0);
      CHECK_NOTHROW(g::validate_convex_ring(v, "cell"));
      sum += g::area(s.cells[i]);
      const double d = g::equivalent_diameter(s.cells[i]);
      CHECK(d >= 0.010);
      CHECK(d <= 0.040);
    }
    CHECK(s.out_of_grading == 0);
    CHECK(std::abs(sum - 0.2 * 0.25) <= 1e-10 * 0.2 * 0.25);
    double grains = 0;
    for (const g::polygon& p : s.grains) grains += g::area(p);
    CHECK(s.grains.size() == s.cells.size());
    CHECK(s.porosity == doctest::Approx(1 - grains / s.box_area).epsilon(1e-14));
    CHECK(s.porosity > 0.0);
    const ex::specimen again = ex::generate_voronoi_specimen(sp);
    REQUIRE(again.grains.size() == s.grains.size());
    bool same = true;
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      same = same && s.grains[i].vertices() == again.grains[i].vertices();
    CHECK(same);
    sp.seed = 8;
    const ex::specimen other = ex::generate_voronoi_specimen(sp);
    sp.seed = 7;
    CHECK(other.grains[0].vertices() != s.grains[0].vertices());
  }
}

TEST_CASE("specimen: cells numbered along a Hilbert curve, so neighbours in space get nearby ids") {
  // The curve on a 16 x 16 grid visits every cell once, each step to an edge neighbour.
  constexpr std::uint32_t n = 16;
  std::vector<int> x_at(n * n, -1), y_at(n * n, -1);
  for (std::uint32_t x = 0; x < n; ++x)
    for (std::uint32_t y = 0; y < n; ++y) {
      const std::uint64_t d = ex::detail::hilbert_distance(n, x, y);
      REQUIRE(d < n * n);
      CHECK(x_at[d] == -1);
      x_at[d] = int(x), y_at[d] = int(y);
    }
  int jumps = 0;
  for (std::size_t d = 1; d < n * n; ++d)
    jumps += std::abs(x_at[d] - x_at[d - 1]) + std::abs(y_at[d] - y_at[d - 1]) != 1;
  CHECK(jumps == 0);
  // Consecutive grains of a specimen lie about a grain size apart (d = 10..40 mm), where the seed
  // order (largest first, anywhere in the box) puts them about 0.1 m apart, as two random points of
  // the box; measured 0.016 m.
  const ex::specimen s = ex::generate_voronoi_specimen(small_specimen(7));
  double sum = 0;
  for (std::size_t i = 1; i < s.grains.size(); ++i)
    sum += (g::centroid(s.grains[i]) - g::centroid(s.grains[i - 1])).norm();
  const double mean = sum / double(s.grains.size() - 1);
  CAPTURE(mean);
  CHECK(mean < 0.04);
}

TEST_CASE("loose specimen: the porosity asked for, the same grains spread and turned, none overlapping") {
  ex::specimen_params sp = small_specimen(5);
  const ex::specimen dense = ex::generate_voronoi_specimen(sp);
  sp.initial_porosity = 0.45;
  const ex::specimen s = ex::generate_voronoi_specimen(sp);
  CHECK(s.porosity == doctest::Approx(0.45).epsilon(1e-12));
  // The box grows by 1/s: (1 - 0.45) W' H' = (1 - n_dense) W H, with the same aspect ratio.
  CHECK(s.width * s.height * 0.55 == doctest::Approx(dense.box_area * (1 - dense.porosity)).epsilon(1e-12));
  CHECK(s.width / s.height == doctest::Approx(sp.width / sp.height).epsilon(1e-14));
  REQUIRE(s.grains.size() == dense.grains.size());
  std::size_t turned = 0;
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    CHECK(g::area(s.grains[i]) == doctest::Approx(g::area(dense.grains[i])).epsilon(1e-12));  // same grading
    const vec2 e0 = dense.grains[i][1] - dense.grains[i][0], e1 = s.grains[i][1] - s.grains[i][0];
    turned += std::abs(std::atan2(sbfdem::cross<double>(e0, e1), e0.dot(e1))) > 0.1;
    for (const vec2& v : s.grains[i]) {
      CHECK(v.x() >= 0);
      CHECK(v.y() >= 0);
      CHECK(v.x() <= s.width);
      CHECK(v.y() <= s.height);
    }
    for (std::size_t j = 0; j < i; ++j) CHECK(g::overlap(s.grains[i], s.grains[j]).area == 0.0);
  }
  CHECK(turned > s.grains.size() / 2);  // most turned by more than 0.1 rad (the rest had no room)
  const ex::specimen again = ex::generate_voronoi_specimen(sp);
  CHECK(again.grains.back().vertices() == s.grains.back().vertices());
  CHECK_THROWS_WITH_AS(ex::generate_voronoi_specimen([&] {
                         ex::specimen_params bad = sp;
                         bad.initial_porosity = 0.7;
                         return bad;
                       }()),
                       doctest::Contains("specimen.initial_porosity"), sbfdem::invalid_parameter);
}

TEST_CASE("Laguerre cells follow the target grading more closely than plain Voronoi cells") {
  ex::specimen_params sp = small_specimen(11);
  sp.width = sp.height = 0.4;
  const double lag = ex::generate_voronoi_specimen(sp).grading_error;
  sp.tessellation = ex::tessellation::voronoi;
  const double vor = ex::generate_voronoi_specimen(sp).grading_error;
  CHECK(lag < 0.25);
  CHECK(lag < 0.7 * vor);
}

TEST_CASE("Voronoi specimen: the gap shrinks every cell by gap/2 on each side") {
  ex::specimen_params p = small_specimen(3);
  p.gap = 0.002;
  const ex::specimen s = ex::generate_voronoi_specimen(p);
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    // Every grain vertex lies at least gap/2 (less the vertex-merge tolerance) inside its cell.
    const g::polygon& c = s.cells[i];
    for (const vec2& v : s.grains[i]) {
      for (std::size_t k = 0; k < c.size(); ++k) {
        const vec2 e = c.vertex(k + 1) - c[k];
        CHECK(sbfdem::cross<double>(e, v - c[k]) / e.norm() >= 0.001 * (1 - 1e-9) - 1e-3 * 0.05);
      }
    }
  }
}

TEST_CASE("bad specimen parameters are refused with the field's name") {
  ex::specimen_params p = small_specimen(1);
  p.gap = -1;
  CHECK(message_of([&] { ex::generate_voronoi_specimen(p); }).find("specimen.gap") != std::string::npos);
  p = small_specimen(1);
  p.target = {{0.01, 0.012}, {0, 1}};
  CHECK(message_of([&] { ex::generate_voronoi_specimen(p); }).find("specimen.target") != std::string::npos);
}

TEST_CASE("cell stresses, friction angle, strains, coordination and inertial number") {
  // Platens carry 3e5 N/m over a 1 m wide cell, side walls 2e5 N/m over a 2 m high cell.
  const ex::stress_state s = ex::cell_stress(3e5, 3e5, 2e5, 2e5, 1.0, 2.0);
  CHECK(s.sigma1 == doctest::Approx(3e5).epsilon(1e-15));
  CHECK(s.sigma3 == doctest::Approx(1e5).epsilon(1e-15));
  CHECK(s.q() == doctest::Approx(2e5).epsilon(1e-15));
  CHECK(s.p() == doctest::Approx(2e5).epsilon(1e-15));
  CHECK(s.friction_angle_deg() == doctest::Approx(30.0).epsilon(1e-13));  // sin = 2/4
  CHECK(ex::axial_strain(2.0, 1.9) == doctest::Approx(0.05).epsilon(1e-14));
  CHECK(ex::volumetric_strain(1.0, 2.0, 1.01, 1.9) == doctest::Approx(1 - 1.01 * 0.95).epsilon(1e-14));
  CHECK(ex::coordination_number(600, 300) == 4.0);
  // I = 0.1 /s x 0.02 m x sqrt(2650 / 1e5): 2e-3 x 0.16279
  CHECK(ex::inertial_number(0.1, 0.02, 2650, 1e5) == doctest::Approx(0.002 * std::sqrt(0.0265)).epsilon(1e-14));
  CHECK_THROWS_AS(ex::cell_stress(1, 1, 1, 1, 0.0, 1.0), sbfdem::numerical_error);
}

TEST_CASE("cadence: due at 0, step, 2 step, ... and on the last call") {
  ex::cadence c(0.1);
  CHECK(c.due(0.0));
  CHECK_FALSE(c.due(0.05));
  CHECK(c.due(0.1));
  CHECK_FALSE(c.due(0.15));
  CHECK(c.due(0.15, true));
  CHECK(c.due(0.31));  // the mark moves by one step per hit, not to the value
  CHECK_FALSE(c.due(0.35));
}

namespace {
std::size_t lines_of(const std::filesystem::path& p, const std::string& containing = "") {
  std::ifstream in(p);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) n += l.find(containing) != std::string::npos ? 1 : 0;
  return n;
}
}  // namespace

TEST_CASE("recorder: the series, frames with their .pvd and tables, in one directory; nothing without one") {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / "sbfdem_test_recorder";
  fs::remove_all(d);
  sbfdem::simulation sim;
  auto lin = std::make_shared<ex::lineage>();
  ex::attach(sim, lin);
  sim.add_grain(rect(0.1, 0.1), 1000.0);
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  ex::recorder out(d.string());
  out.open_series("series.csv", {"t", "x"});
  for (int k = 0; k < 3; ++k) out.row({double(k), 2.0 * k});
  out.frame(sim, *lin, {{vec2(0, 0), vec2(1, 0)}}, 0.0);
  out.frame(sim, *lin, {{vec2(0, 0), vec2(1, 0)}}, 0.5);
  out.table("table.csv", {"a"}, {{1.0}, {2.0}});
  CHECK(out.finish("run.pvd").empty());
  CHECK(out.frames() == 2);
  REQUIRE(out.files().size() == 3);
  CHECK(out.files()[0] == (d / "series.csv").string());
  CHECK(lines_of(d / "series.csv") == 4);
  CHECK(lines_of(d / "table.csv") == 3);
  CHECK(lines_of(d / "run.pvd", "<DataSet") == 2);
  CHECK(fs::exists(d / "frames" / "frame_0001.vtp"));
  CHECK(lines_of(d / "frames" / "frame_0000.vtp", "NumberOfPolys=\"1\"") == 1);
  CHECK_THROWS_AS(out.frame(sim, *lin, {{vec2(0, 0), vec2(1, 0)}, {vec2(1, 0), vec2(1, 1)}}, 1.0),
                  sbfdem::invalid_parameter);  // more segments than walls
  fs::remove_all(d);
  ex::recorder none("");
  none.open_series("series.csv", {"t"});
  none.row({1.0});
  none.frame(sim, *lin, {}, 0.0);
  CHECK(none.finish("run.pvd").empty());
  CHECK(none.files().empty());
  CHECK_FALSE(fs::exists(d));
}

namespace {
struct counted_model {
  sbfdem::breakage::breakage_stats counts;
  const sbfdem::breakage::breakage_stats& stats() const { return counts; }
};
struct counted_sim {
  using breakage_model = counted_model;
  counted_model model;
  const counted_model& breakage() const { return model; }
};
}  // namespace

TEST_CASE("run report: a refused split or a missing S-element makes a warning, none otherwise") {
  counted_sim sim;
  sim.model.counts.criterion_hits = 5;
  sim.model.counts.events = 5;
  ex::run_report quiet;
  CHECK(quiet.breakage_counts(sim).events == 5);
  CHECK(quiet.warnings().empty());
  sim.model.counts.criterion_hits = 7;
  sim.model.counts.no_cut = 2;
  ex::run_report refused;
  CHECK(refused.breakage_counts(sim).refusals() == 2);
  REQUIRE(refused.warnings().size() == 1);
  CHECK(refused.warnings()[0].find("WARNING: 2 splits the criterion asked for were refused") != std::string::npos);
  sim.model.counts.no_cut = 0;
  sim.model.counts.element_failures = 1;
  ex::run_report no_element;
  no_element.breakage_counts(sim);
  CHECK(no_element.warnings().size() == 1);
  // No breakage model: all zero, no warning.
  ex::run_report rigid;
  sbfdem::simulation plain;
  CHECK(rigid.breakage_counts(plain).criterion_hits == 0);
  CHECK(rigid.warnings().empty());
}
