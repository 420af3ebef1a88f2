#pragma once
// Breakage criteria (tension positive): Rankine tension, Mohr–Coulomb with a tension cut-off,
// Hoek–Brown and octahedral shear, judged on the stress at the scaling centre. They use the
// in-plane principal stresses; sigma_z joins them when given (plane strain). Each criterion's strengths are scaled by an
// optional Weibull size effect and per-grain random factor (strength.hpp).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/core/error.hpp"

namespace sbfdem::breakage {

namespace detail {
template <class Scalar>
void require_positive(Scalar v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw invalid_parameter(std::string(name) + " must be positive and finite, got " + std::to_string(v));
  }
}

// The mode of a criterion whose surface is reached by scaling the stress (Hoek–Brown, octahedral
// shear): tensile when the minor principal stress at failure, compression positive (sigma_3' =
// -t.max, tension positive), is tensile; otherwise shear. The failure state is the present stress
// times a positive factor, so its signs are the present ones (docs/method.md §3.2).
template <class Scalar>
failure_mode mode_at_failure(const principal_range<Scalar>& t) {
  return t.max > Scalar(0) ? failure_mode::tensile : failure_mode::shear;
}

// Angle between a Coulomb shear plane and the major compression direction: pi/4 - phi/2.
template <class Scalar>
Scalar coulomb_shear_angle(Scalar friction_angle) {
  return Scalar(0.7853981633974483) - friction_angle / Scalar(2);
}
}  // namespace detail

// Rankine: breaks when the largest principal stress reaches the tensile strength.
template <class Scalar = double>
struct tensile_at_centre {
  Scalar tensile_strength = 0;  // sigma_t at the reference size [Pa]
  weibull_strength<Scalar> weibull{};

  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    detail::require_positive(tensile_strength, "tensile_at_centre.tensile_strength");
    const principal_stress<Scalar> p = principal(g.centre_stress);
    const Scalar st = tensile_strength * weibull.factor(g.id, g.size);
    return decide_at_centre(g, p, principal_extremes(p, g.out_of_plane_stress).max / st, failure_mode::tensile);
  }
};

// Rankine on the sampled stress field: the largest principal stress over the centre and the sector
// mid-lines at `levels` (xi in (0, 1]); the decision is placed at the most stressed sample.
template <class Scalar = double>
struct tensile_sampled {
  Scalar tensile_strength = 0;  // sigma_t at the reference size [Pa]
  std::vector<double> levels{0.5};
  weibull_strength<Scalar> weibull{};

  std::vector<double> sample_levels() const { return levels; }
  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    detail::require_positive(tensile_strength, "tensile_sampled.tensile_strength");
    const Scalar st = tensile_strength * weibull.factor(g.id, g.size);
    decision<Scalar> d =
        decide_at_centre(g, principal(g.centre_stress), principal(g.centre_stress).sigma1 / st, failure_mode::tensile);
    for (const stress_sample<Scalar>& s : g.samples) {
      const principal_stress<Scalar> p = principal(s.stress);
      if (p.sigma1 / st > d.value) d = decide_at(s.point, p, p.sigma1 / st, failure_mode::tensile);
    }
    return d;
  }
};

// Mohr–Coulomb with a tension cut-off. Shear branch, compression positive:
// sigma_I = sigma_III N + 2c sqrt(N), N = (1 + sin phi)/(1 - sin phi) (Jaeger, Cook & Zimmerman
// 2007, eq. 4.5.10); value = (s_max N - s_min) / (2c sqrt(N)) with tension-positive s_max >= s_min.
template <class Scalar = double>
struct mohr_coulomb {
  Scalar cohesion = 0;        // c at the reference size [Pa]
  Scalar friction_angle = 0;  // phi [rad], 0 <= phi < pi/2
  Scalar tensile_cutoff = 0;  // tensile strength at the reference size [Pa]
  weibull_strength<Scalar> weibull{};

  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    detail::require_positive(cohesion, "mohr_coulomb.cohesion");
    detail::require_positive(tensile_cutoff, "mohr_coulomb.tensile_cutoff");
    if (!(friction_angle >= 0 && friction_angle < Scalar(1.5707963267948966))) {
      throw invalid_parameter("mohr_coulomb.friction_angle must be in [0, pi/2) rad, got " +
                              std::to_string(friction_angle));
    }
    const principal_stress<Scalar> p = principal(g.centre_stress);
    const principal_range<Scalar> s = principal_extremes(p, g.out_of_plane_stress);
    const Scalar f = weibull.factor(g.id, g.size);
    const Scalar n = (Scalar(1) + std::sin(friction_angle)) / (Scalar(1) - std::sin(friction_angle));
    const Scalar shear = (s.max * n - s.min) / (Scalar(2) * cohesion * f * std::sqrt(n));
    const Scalar tension = s.max / (tensile_cutoff * f);
    decision<Scalar> d = shear >= tension ? decide_at_centre(g, p, shear, failure_mode::shear)
                                          : decide_at_centre(g, p, tension, failure_mode::tensile);
    d.shear_angle = detail::coulomb_shear_angle(friction_angle);
    return d;
  }
};

// Generalised Hoek–Brown (Hoek, Carranza-Torres & Corkum 2002, eq. 1), compression positive:
// sigma_1' = sigma_3' + sigma_ci (m_b sigma_3'/sigma_ci + s)^a. The value is 1/lambda, lambda the
// factor that brings the present stress onto the envelope (found by bisection): the failure state
// is lambda times the present stress. Mode: tensile when sigma_3' < 0 there (mode_at_failure).
// Shear angle pi/4 - phi_i/2 with the instantaneous friction angle of the envelope's tangent at
// the failure state, sin phi_i = (k - 1)/(k + 1), k = d sigma_1'/d sigma_3' (Balmer 1952; Hoek &
// Brown 1997).
template <class Scalar = double>
struct hoek_brown {
  Scalar sigma_ci = 0;  // uniaxial compressive strength of the intact material [Pa]
  Scalar m_b = 0;       // Hoek–Brown constant m_b [-]
  Scalar s = 1;         // Hoek–Brown constant s [-], 0 < s <= 1
  Scalar a = 0.5;       // Hoek–Brown exponent a [-], 0 < a < 1
  weibull_strength<Scalar> weibull{};

  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    detail::require_positive(sigma_ci, "hoek_brown.sigma_ci");
    detail::require_positive(m_b, "hoek_brown.m_b");
    detail::require_positive(s, "hoek_brown.s");
    if (!(a > 0 && a < 1)) {
      throw invalid_parameter("hoek_brown.a must be in (0, 1), got " + std::to_string(a));
    }
    const principal_stress<Scalar> p = principal(g.centre_stress);
    const principal_range<Scalar> t = principal_extremes(p, g.out_of_plane_stress);
    const Scalar ci = sigma_ci * weibull.factor(g.id, g.size);
    const Scalar major = -t.min, minor = -t.max;  // compression positive
    const auto fails = [&](Scalar lambda) {
      const Scalar inner = m_b * lambda * minor / ci + s;
      return inner <= 0 || lambda * (major - minor) >= ci * std::pow(inner, a);
    };
    const Scalar lambda = failure_load_factor(fails);
    decision<Scalar> d = decide_at_centre(g, p, Scalar(1) / lambda, detail::mode_at_failure(t));
    const Scalar minor_at_failure = (std::isfinite(lambda) ? lambda : Scalar(1)) * minor;
    d.shear_angle = detail::coulomb_shear_angle(friction_angle_at(minor_at_failure, ci));
    return d;
  }

  // k = d sigma_1'/d sigma_3' = 1 + a m_b (m_b sigma_3'/sigma_ci + s)^(a-1) of the envelope at
  // sigma_3' (compression positive) for the strength `ci`; infinite at the tensile end.
  Scalar envelope_slope(Scalar minor, Scalar ci) const {
    const Scalar inner = m_b * minor / ci + s;
    if (!(inner > 0)) return std::numeric_limits<Scalar>::infinity();
    return Scalar(1) + a * m_b * std::pow(inner, a - Scalar(1));
  }
  // The instantaneous Mohr–Coulomb friction angle there: sin phi_i = (k - 1)/(k + 1) [rad].
  Scalar friction_angle_at(Scalar minor, Scalar ci) const {
    const Scalar k = envelope_slope(minor, ci);
    if (!std::isfinite(k)) return Scalar(1.5707963267948966);
    return std::asin((k - Scalar(1)) / (k + Scalar(1)));
  }

 private:
  // The smallest lambda > 0 with fails(lambda) (fails is monotone); infinity when none below 1e12.
  template <class Fails>
  static Scalar failure_load_factor(const Fails& fails) {
    Scalar lo(0), hi(1);
    while (!fails(hi)) {
      lo = hi;
      hi *= 2;
      if (hi > Scalar(1e12)) return std::numeric_limits<Scalar>::infinity();
    }
    for (int i = 0; i < 200 && hi - lo > Scalar(1e-14) * hi; ++i) {
      const Scalar mid = (lo + hi) / 2;
      (fails(mid) ? hi : lo) = mid;
    }
    return hi;
  }
};

// Octahedral shear: tau_oct = sqrt((s1-s2)^2 + (s2-s3)^2 + (s3-s1)^2)/3 reaches tau_f (Nadai 1950);
// s3 = sigma_z, which is 0 in plane stress. tau_oct scales with the stress, so the failure state is
// the present stress times 1/value; mode tensile when its largest principal stress is (mode_at_failure).
template <class Scalar = double>
struct octahedral_shear {
  Scalar shear_strength = 0;  // tau_f at the reference size [Pa]
  weibull_strength<Scalar> weibull{};

  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    detail::require_positive(shear_strength, "octahedral_shear.shear_strength");
    const principal_stress<Scalar> p = principal(g.centre_stress);
    const Scalar s1 = p.sigma1, s2 = p.sigma2, s3 = g.out_of_plane_stress.value_or(Scalar(0));
    const Scalar tau = std::sqrt((s1 - s2) * (s1 - s2) + (s2 - s3) * (s2 - s3) + (s3 - s1) * (s3 - s1)) / Scalar(3);
    const Scalar tf = shear_strength * weibull.factor(g.id, g.size);
    return decide_at_centre(g, p, tau / tf, detail::mode_at_failure(principal_extremes(p, g.out_of_plane_stress)));
  }
};

}  // namespace sbfdem::breakage
