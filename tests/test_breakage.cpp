// Breakage vocabulary, criteria, strength statistics, split rules and fragment guards, tested on
// grain stubs with prescribed stress (no simulation, no S-element).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/fragments.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/breakage/variant.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace g = sbfdem::geometry;
using sbfdem::vec2;
using sbfdem::testing::grain_stub;
using sbfdem::testing::regular_polygon;
using stress = sbfdem::voigt3<double>;

namespace {
using sbfdem::pi;

const g::polygon unit_square() { return g::polygon({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}); }

// The Voigt stress with principal values s1, s2 and the s1 direction at angle t.
stress rotated(double s1, double s2, double t) {
  const double c = std::cos(t), s = std::sin(t);
  return stress(s1 * c * c + s2 * s * s, s1 * s * s + s2 * c * c, (s1 - s2) * s * c);
}

// Mohr–Coulomb checked plane by plane (independent of the principal-stress formula): the largest
// of (|tau| + sigma_n tan phi) / c over planes at 0.001° steps; also the plane where it occurs.
std::pair<double, double> mohr_coulomb_by_planes(const stress& s, double c, double phi) {
  double best = -1e300, at = 0;
  for (int k = 0; k < 180000; ++k) {
    const double t = k * pi / 180000, n0 = std::cos(t), n1 = std::sin(t);
    const vec2 tr(s[0] * n0 + s[2] * n1, s[2] * n0 + s[1] * n1);
    const double sn = tr.dot(vec2(n0, n1)), tau = tr.dot(vec2(-n1, n0));
    const double v = (std::abs(tau) + sn * std::tan(phi)) / c;
    if (v > best) best = v, at = t;
  }
  return {best, at};
}
}  // namespace

TEST_CASE("principal stresses recover a rotated diagonal stress to 1e-14") {
  const b::principal_stress<double> p = b::principal(rotated(2.0, -5.0, 0.3));
  CHECK(p.sigma1 == doctest::Approx(2.0).epsilon(1e-14));
  CHECK(p.sigma2 == doctest::Approx(-5.0).epsilon(1e-14));
  CHECK(p.theta == doctest::Approx(0.3).epsilon(1e-14));
  CHECK(p.compression_direction().dot(vec2(-std::sin(0.3), std::cos(0.3))) == doctest::Approx(1.0).epsilon(1e-15));
}

TEST_CASE("tensile criterion: value = sigma_1 / sigma_t, plane strain sigma_z can govern") {
  const b::tensile_at_centre<double> crit{4e6};
  const auto at = [&](double s1, std::optional<double> sz) {
    return crit.evaluate(grain_stub(unit_square(), rotated(s1, -3 * s1, 0.7), 0, sz));
  };
  CHECK_FALSE(at(0.999 * 4e6, std::nullopt).breaks);
  CHECK(at(1.001 * 4e6, std::nullopt).breaks);
  const b::decision<double> d = at(4e6, std::nullopt);
  CHECK(d.value == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(d.mode == b::failure_mode::tensile);
  CHECK(d.point.norm() < 1e-15);  // the scaling centre of the square
  CHECK(at(1e6, 5e6).value == doctest::Approx(1.25).epsilon(1e-14));
  CHECK_THROWS_AS(b::tensile_at_centre<double>{-1.0}.evaluate(grain_stub(unit_square(), stress(0, 0, 0))),
                  sbfdem::invalid_parameter);
}

TEST_CASE("Mohr–Coulomb: value 1 on the envelope checked plane by plane, and the Coulomb angle") {
  const double c = 2e6, phi = 30 * pi / 180;
  const b::mohr_coulomb<double> crit{c, phi, 1e9};
  // Uniaxial compression along y at the unconfined strength 2c sqrt(N) = 2c tan(45° + phi/2).
  const double ucs = 2 * c * std::tan(pi / 4 + phi / 2);
  const b::decision<double> d = crit.evaluate(grain_stub(unit_square(), stress(0, -ucs, 0)));
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(0, -1.001 * ucs, 0))).breaks);
  CHECK(d.value == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(d.mode == b::failure_mode::shear);
  CHECK(d.shear_angle == doctest::Approx(pi / 4 - phi / 2).epsilon(1e-15));
  // A general stress state: the principal formula against the plane-by-plane maximum.
  const stress s = rotated(0.5e6, -9e6, 1.1);
  const auto [by_planes, plane] = mohr_coulomb_by_planes(s, c, phi);
  CHECK(crit.evaluate(grain_stub(unit_square(), s)).value == doctest::Approx(by_planes).epsilon(1e-9));
  // The critical plane's normal makes 45° + phi/2 with the compression direction (1.1 + pi/2).
  const double normal_to_compression = std::abs(std::remainder(plane - (1.1 + pi / 2), pi));
  CHECK(normal_to_compression == doctest::Approx(pi / 4 + phi / 2).epsilon(1e-4));
}

TEST_CASE("Mohr–Coulomb tension cut-off: tensile mode at the cut-off") {
  const b::mohr_coulomb<double> crit{2e6, 0.5, 1e6};
  const b::decision<double> d = crit.evaluate(grain_stub(unit_square(), stress(1e6, 0, 0)));
  CHECK(d.mode == b::failure_mode::tensile);
  CHECK(d.value == doctest::Approx(1.0).epsilon(1e-14));
  CHECK_THROWS_WITH_AS((b::mohr_coulomb<double>{2e6, 2.0, 1e6}.evaluate(grain_stub(unit_square(), stress(0, 0, 0)))),
                       doctest::Contains("friction_angle"), sbfdem::invalid_parameter);
}

TEST_CASE("Hoek–Brown: unconfined compression sigma_ci, tension and a confined state on the envelope") {
  const double ci = 100e6, mb = 10, s = 1;
  const b::hoek_brown<double> crit{ci, mb, s, 0.5};
  const auto value = [&](const stress& st) { return crit.evaluate(grain_stub(unit_square(), st)).value; };
  CHECK(value(stress(0, -ci, 0)) == doctest::Approx(1.0).epsilon(1e-12));
  // Uniaxial tensile strength for a = 1/2: sigma_ci (sqrt(mb^2 + 4s) - mb) / 2 (Hoek 2002).
  const double st = ci * (std::sqrt(mb * mb + 4 * s) - mb) / 2;
  CHECK(value(stress(st, 0, 0)) == doctest::Approx(1.0).epsilon(1e-12));
  // Confined: sigma_3' = 10 MPa, sigma_1' = sigma_3' + ci sqrt(mb sigma_3'/ci + s); halved -> 0.5.
  const double s3 = 10e6, s1 = s3 + ci * std::sqrt(mb * s3 / ci + s);
  CHECK(value(rotated(-s3, -s1, 0.4)) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK_FALSE(crit.evaluate(grain_stub(unit_square(), rotated(-s3, -0.99 * s1, 0.4))).breaks);
  CHECK(value(stress(-5e6, -5e6, 0)) == 0.0);  // hydrostatic compression never fails
}

TEST_CASE("octahedral shear: pure shear tau gives tau_oct = tau sqrt(6)/3") {
  const b::octahedral_shear<double> crit{1e6};
  const double tau = 1e6 * 3 / std::sqrt(6.0);
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(0, 0, tau))).value == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(0, 0, 1.001 * tau))).breaks);
  // Equal biaxial compression: sigma_z = 0 (plane stress) gives sqrt(2) p / 3, sigma_z = p gives 0.
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(-3e6, -3e6, 0))).value ==
        doctest::Approx(std::sqrt(2.0)).epsilon(1e-14));
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(-3e6, -3e6, 0), 0, std::optional<double>(-3e6))).value < 1e-15);
}

TEST_CASE("Hoek–Brown shear angle: pi/4 - phi_i/2 from the envelope's slope at the failure state") {
  const double ci = 100e6, mb = 10, s = 1, a = 0.6;
  const b::hoek_brown<double> crit{ci, mb, s, a};
  const auto envelope = [&](double s3) { return s3 + ci * std::pow(mb * s3 / ci + s, a); };
  // The present stress is half the failure state sigma_3' = 10 MPa, sigma_1' = envelope(10 MPa).
  const double s3 = 10e6, h = 1e-4 * ci;
  const b::decision<double> d = crit.evaluate(grain_stub(unit_square(), rotated(-s3 / 2, -envelope(s3) / 2, 0.4)));
  CHECK(d.value == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(d.mode == b::failure_mode::shear);
  // Independent slope: central difference of the envelope at the failure state (error O(h^2),
  // measured 1.9e-8 relative in k, 8.6e-9 in the angle), then sin phi = (k - 1)/(k + 1).
  const double k = (envelope(s3 + h) - envelope(s3 - h)) / (2 * h);
  const double phi = std::asin((k - 1) / (k + 1));
  CHECK(d.shear_angle == doctest::Approx(pi / 4 - phi / 2).epsilon(2e-8));
  CHECK(crit.envelope_slope(s3, ci) == doctest::Approx(k).epsilon(4e-8));
  // Unconfined compression, a = 1/2: k = 1 + mb / (2 sqrt(s)) = 6, phi = asin(5/7) = 45.58°.
  const b::hoek_brown<double> intact{ci, mb, s, 0.5};
  const b::decision<double> ucs = intact.evaluate(grain_stub(unit_square(), stress(0, -ci, 0)));
  CHECK(ucs.shear_angle == doctest::Approx(pi / 4 - std::asin(5.0 / 7.0) / 2).epsilon(1e-12));
  // The angle follows the failure state, not the present one: a larger confinement, a flatter
  // envelope, a smaller friction angle, a steeper shear plane (a larger angle to sigma_1').
  const b::decision<double> confined = intact.evaluate(grain_stub(unit_square(), stress(-20e6, -200e6, 0)));
  CHECK(confined.shear_angle > ucs.shear_angle);
}

TEST_CASE("Hoek–Brown and octahedral shear: tensile mode when the minor principal stress is tensile at failure") {
  const b::hoek_brown<double> hb{100e6, 10, 1, 0.5};
  const b::octahedral_shear<double> oct{1e6};
  const auto hb_mode = [&](const stress& st, std::optional<double> sz = std::nullopt) {
    return hb.evaluate(grain_stub(unit_square(), st, 0, sz)).mode;
  };
  const auto oct_mode = [&](const stress& st, std::optional<double> sz = std::nullopt) {
    return oct.evaluate(grain_stub(unit_square(), st, 0, sz)).mode;
  };
  // Tension-dominated: the Brazilian centre state (sigma_1 = P, sigma_2 = -3P) and pure shear.
  CHECK(hb_mode(stress(1e6, -3e6, 0)) == b::failure_mode::tensile);
  CHECK(hb_mode(stress(2e6, 0, 0)) == b::failure_mode::tensile);
  CHECK(oct_mode(stress(0, 0, 1e6)) == b::failure_mode::tensile);
  CHECK(oct_mode(rotated(1e6, -3e6, 0.3)) == b::failure_mode::tensile);
  // Compression-dominated: unconfined (sigma_1 = 0 exactly) and confined compression.
  CHECK(hb_mode(stress(0, -100e6, 0)) == b::failure_mode::shear);
  CHECK(hb_mode(rotated(-10e6, -150e6, 0.4)) == b::failure_mode::shear);
  CHECK(oct_mode(stress(-1e6, -3e6, 0)) == b::failure_mode::shear);
  // Plane strain: sigma_z joins the principal stresses (here a tensile sigma_z decides).
  CHECK(hb_mode(stress(-1e6, -150e6, 0), 0.5e6) == b::failure_mode::tensile);
  CHECK(oct_mode(stress(-1e6, -3e6, 0), -1e6) == b::failure_mode::shear);
}

TEST_CASE("conjugate shear plane: the loading picks it, else a per-grain draw; equal frequency, reproducible") {
  const double a = 0.5, sig = 5e6;
  const b::mohr_coulomb<double> mc{1e6, 30 * pi / 180, 1e9};
  const b::decision<double> d = mc.evaluate(grain_stub(unit_square(), stress(0, -sig, 0)));  // c along y
  REQUIRE(d.breaks);
  const double x0 = a * std::tan(d.shear_angle);  // the top and bottom points of plane 0 (leaning left)
  for (std::size_t id = 0; id < 50; ++id) {
    b::loaded_grain<double> lean_left = grain_stub(unit_square(), stress(0, -sig, 0), id);
    lean_left.contacts = {{vec2(-x0, a), vec2(0, -1)}, {vec2(x0, -a), vec2(0, 1)}};
    b::loaded_grain<double> lean_right = lean_left;
    for (auto& c : lean_right.contacts) c.point.x() = -c.point.x();  // the mirror image
    CHECK(b::favoured_conjugate_plane(lean_left, d, id) == 0);
    CHECK(b::favoured_conjugate_plane(lean_right, d, id) == 1);
  }
  const auto cut = b::split_at_shear_angle{}.cut(grain_stub(unit_square(), stress(0, -sig, 0)), d);
  REQUIRE(cut);
  CHECK(std::abs(sbfdem::cross<double>(cut->direction, b::conjugate_shear_direction(d, 0))) +
            std::abs(sbfdem::cross<double>(cut->direction, b::conjugate_shear_direction(d, 1))) ==
        doctest::Approx(std::sin(2 * d.shear_angle)).epsilon(1e-14));  // one of the two
  // Symmetric loading (both planes pass the contacts alike): a draw per (seed, grain id).
  const auto choices = [&](std::uint64_t seed) {
    std::vector<int> c;
    for (std::size_t id = 0; id < 2000; ++id) {
      b::loaded_grain<double> gr = grain_stub(unit_square(), stress(0, -sig, 0), id);
      gr.contacts = {{vec2(0, a), vec2(0, -1)}, {vec2(0, -a), vec2(0, 1)}};
      c.push_back(b::favoured_conjugate_plane(gr, d, seed));
    }
    return c;
  };
  const std::vector<int> first = choices(7), again = choices(7), other = choices(8);
  CHECK(first == again);
  const auto zeros = std::count(first.begin(), first.end(), 0);
  // Binomial(2000, 1/2): sd 22.4; the bounds are +-3.4 sd (measured: 993 for seed 7).
  CHECK(zeros > 925);
  CHECK(zeros < 1075);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < first.size(); ++i) differ += first[i] != other[i];
  CHECK(differ > 925);  // another seed, another independent draw: about half differ (960)
  CHECK(differ < 1075);
}

TEST_CASE("Weibull size effect: sigma_f(d) = sigma_f0 (d/d0)^(-2/m)") {
  const b::weibull_strength<double> w{1e-3, 4.0};
  CHECK(w.factor(7, 2e-3) == doctest::Approx(std::pow(2.0, -0.5)).epsilon(1e-15));
  CHECK(w.factor(7, 1e-3) == doctest::Approx(1.0).epsilon(1e-15));
  const b::tensile_at_centre<double> crit{1e6, w};
  // A unit square has d = 2/sqrt(pi); at d/d0 = 1128.4 the strength drops by (d/d0)^(-1/2).
  const double d = 2 / std::sqrt(pi);
  CHECK(crit.evaluate(grain_stub(unit_square(), stress(1e6, 0, 0))).value ==
        doctest::Approx(std::sqrt(d / 1e-3)).epsilon(1e-13));
  CHECK_THROWS_AS((b::weibull_strength<double>{1e-3, 0.0}.factor(0, 1.0)), sbfdem::invalid_parameter);
}

TEST_CASE("random Weibull strength: reproducible per grain id and Weibull-distributed") {
  const double m = 5;
  const b::weibull_strength<double> w{0, m, true, 42};
  CHECK(w.factor(17, 1.0) == w.factor(17, 1.0));  // a pure function of (seed, id)
  CHECK(w.factor(17, 1.0) != b::weibull_strength<double>{0, m, true, 43}.factor(17, 1.0));
  // Survival P(F > x) = exp(-x^m): the fraction above three quantiles, 20000 grains, within 4 sigma.
  const int n = 20000;
  std::vector<double> f(n);
  for (int i = 0; i < n; ++i) f[i] = w.factor(static_cast<std::size_t>(i), 1.0);
  for (const double p : {0.1, 0.5, 0.9}) {
    const double x = std::pow(-std::log(p), 1 / m);
    const double above = static_cast<double>(std::count_if(f.begin(), f.end(), [&](double v) { return v > x; })) / n;
    CHECK(std::abs(above - p) < 4 * std::sqrt(p * (1 - p) / n));
  }
}

TEST_CASE("split rules: major compression, shear angle, two most loaded contacts") {
  const g::polygon disc = regular_polygon<double>(32, 1.0, pi / 2);
  b::loaded_grain<double> grain = grain_stub(disc, rotated(1.0, -3.0, 0.2));
  const b::decision<double> d = b::tensile_at_centre<double>{0.5}.evaluate(grain);
  const auto along = b::split_along_major_compression{}.cut(grain, d);
  REQUIRE(along);
  CHECK(std::abs(sbfdem::cross<double>(along->direction, vec2(-std::sin(0.2), std::cos(0.2)))) < 1e-15);
  CHECK(along->point.norm() < 1e-15);
  const auto shear = b::split_at_shear_angle{}.cut(grain, d);
  REQUIRE(shear);
  // 45° either way from the compression direction (0.2 + pi/2); no contacts: the draw decides.
  const double turn = std::remainder(std::atan2(shear->direction.y(), shear->direction.x()) - (0.2 + pi / 2), pi);
  CHECK(std::abs(turn) == doctest::Approx(pi / 4).epsilon(1e-14));
  CHECK_FALSE(b::split_through_loaded_contacts<double>{}.cut(grain, d));  // no contacts
  grain.contacts = {{vec2(0, 1), vec2(0, -5)}, {vec2(1, 0), vec2(-1, 0)}, {vec2(0, -1), vec2(0, 5)}};
  const auto chord = b::split_through_loaded_contacts<double>{}.cut(grain, d);
  REQUIRE(chord);
  CHECK(std::abs(chord->point.x()) < 1e-15);
  CHECK(std::abs(chord->direction.x()) < 1e-15);
  static_assert(b::is_split_rule_v<b::split_by_failure_mode>);
  static_assert(!b::is_split_rule_v<int>);
}

TEST_CASE("fragments: areas sum to the parent's, guards refuse what they should") {
  const g::polygon disc = regular_polygon<double>(32, 1.0, pi / 2);
  const b::fragment_guards<double> guards{};
  const b::fragments<double> f = b::make_fragments(disc, g::line<double>{vec2(0, 0), vec2(0, 1)}, guards);
  REQUIRE(f.status == b::fragment_status::split);
  CHECK(g::area(f.children[0]) + g::area(f.children[1]) == doctest::Approx(g::area(disc)).epsilon(1e-15));
  CHECK(g::area(f.children[0]) == doctest::Approx(g::area(f.children[1])).epsilon(1e-14));
  CHECK(f.children[0].size() == 17);  // the cut runs through the top and bottom vertices
  b::fragment_guards<double> comminution = guards;
  comminution.min_size = 2.1;  // d_eq of the 32-gon is about 1.99
  CHECK(b::make_fragments(disc, g::line<double>{vec2(0, 0), vec2(0, 1)}, comminution).status ==
        b::fragment_status::below_comminution_limit);
  CHECK(b::make_fragments(disc, g::line<double>{vec2(0.99, 0), vec2(0, 1)}, guards).status ==
        b::fragment_status::sliver);
  CHECK(b::make_fragments(disc, g::line<double>{vec2(2, 0), vec2(0, 1)}, guards).status == b::fragment_status::misses);
  // A cut a hair (1e-9) off a square's corner snaps onto it: no edge of length 1e-9 appears.
  const g::polygon sq = unit_square();
  const b::fragments<double> diag = b::make_fragments(sq, g::line<double>{vec2(-0.5, -0.5 + 1e-9), vec2(1, 1)}, guards);
  REQUIRE(diag.status == b::fragment_status::split);
  CHECK(diag.children[0].size() == 3);
  CHECK(diag.children[1].size() == 3);
  b::fragment_guards<double> sharp = guards;
  sharp.min_angle = 50 * pi / 180;  // the diagonal cut makes 45° corners
  CHECK(b::make_fragments(sq, g::line<double>{vec2(0, 0), vec2(1, 1)}, sharp).status ==
        b::fragment_status::sharp_angle);
  b::fragment_guards<double> edge = guards;
  edge.min_edge_length = 0.6;
  CHECK(b::make_fragments(sq, g::line<double>{vec2(0, 0), vec2(0, 1)}, edge).status == b::fragment_status::short_edge);
  edge.min_area_fraction = 0.7;
  CHECK_THROWS_WITH_AS(edge.validate(), doctest::Contains("min_area_fraction"), sbfdem::invalid_parameter);
}

// A new criterion in 15 lines: maximum shear stress (Tresca) at the centre.
struct tresca {
  double shear_strength;  // [Pa]
  b::decision<double> evaluate(const b::loaded_grain<double>& grain) const {
    const b::principal_stress<double> p = b::principal(grain.centre_stress);
    return b::decide_at_centre(grain, p, (p.sigma1 - p.sigma2) / 2 / shear_strength, b::failure_mode::shear);
  }
};
struct not_a_criterion {
  double evaluate(const b::loaded_grain<double>&) const { return 0; }
};

// ... and its test in 15 more.
TEST_CASE("a custom criterion (Tresca) in a few lines, tested on a grain stub") {
  static_assert(b::is_breakage_criterion_v<tresca>);
  static_assert(!b::is_breakage_criterion_v<not_a_criterion>);
  static_assert(b::check_breakage_criterion<b::mohr_coulomb<double>>());
  const tresca crit{3e6};
  const auto grain = grain_stub(unit_square(), rotated(1e6, -5e6, 0.25));  // tau_max = 3 MPa
  const b::decision<double> d = crit.evaluate(grain);
  CHECK(d.value == doctest::Approx(1.0).epsilon(1e-14));
  const auto cut = b::split_at_shear_angle{}.cut(grain, d);  // 45° to the principal axes
  REQUIRE(cut);
  CHECK(std::abs(cut->direction.dot(d.stress.major_direction())) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-14));
}

TEST_CASE("sampled tensile criterion: the most stressed sample decides, and where") {
  static_assert(b::wants_stress_samples_v<b::tensile_sampled<double>>);
  static_assert(!b::wants_stress_samples_v<b::tensile_at_centre<double>>);
  auto grain = grain_stub(unit_square(), stress(1e6, 0, 0));
  grain.samples = {{vec2(0.2, 0.1), stress(0, 3e6, 0)}, {vec2(-0.3, 0), rotated(2e6, -1e6, 0.4)}};
  const b::decision<double> d = b::tensile_sampled<double>{2e6}.evaluate(grain);
  CHECK(d.value == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(d.point == vec2(0.2, 0.1));
  CHECK(d.stress.theta == doctest::Approx(pi / 2).epsilon(1e-15));  // sigma_1 along y there
  grain.samples.clear();                                            // without samples it is the centre criterion
  CHECK(b::tensile_sampled<double>{2e6}.evaluate(grain).value == doctest::Approx(0.5).epsilon(1e-15));
}

TEST_CASE("criterion_variant and split_rule_variant decide and cut exactly as the policy they hold") {
  using any = b::criterion_variant<b::tensile_at_centre<>, b::tensile_sampled<>, b::mohr_coulomb<>>;
  using any_rule = b::split_rule_variant<b::split_along_major_compression, b::split_at_shear_angle>;
  static_assert(b::is_breakage_criterion_v<any> && b::is_split_rule_v<any_rule>);
  const b::mohr_coulomb<> mc{2e6, 0.5, 1e6};
  const auto grain = grain_stub(unit_square(), rotated(-1e6, -9e6, 0.3));
  const b::decision<double> direct = mc.evaluate(grain), held = any{mc}.evaluate(grain);
  CHECK(held.value == direct.value);  // bitwise: the variant only forwards
  CHECK(held.mode == direct.mode);
  CHECK(held.shear_angle == direct.shear_angle);
  // Sample levels come from the held criterion; a centre criterion asks for none.
  CHECK(any{b::tensile_sampled<>{1e6, {0.25, 0.75}}}.sample_levels() == std::vector<double>{0.25, 0.75});
  CHECK(any{b::tensile_at_centre<>{1e6}}.sample_levels().empty());
  const auto line = any_rule{b::split_at_shear_angle{}}.cut(grain, direct);
  const auto expected = b::split_at_shear_angle{}.cut(grain, direct);
  REQUIRE(line);
  CHECK((line->direction - expected->direction).norm() == 0.0);
  CHECK((line->point - expected->point).norm() == 0.0);
}
