#pragma once
// Breakage indices of a grading against the initial one: Hardin's relative breakage B_r, Einav's
// B (with a fractal ultimate grading) and Marsal's B_g. Areas under grading curves are taken on a
// log10(size) axis, exactly for curves that are linear in log10(size) between their points
// (docs/method.md §4.6).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/psd.hpp"

namespace sbfdem::experiments {

namespace detail {
// Integral of the grading curve over [a, b] against log10(d) (trapezoids, exact between points).
inline double log_integral(const grading& g, double a, double b) {
  if (!(b > a)) return 0.0;
  std::vector<double> x{a};
  for (double s : g.sizes) {
    if (s > a && s < b) x.push_back(s);
  }
  x.push_back(b);
  double sum = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    sum += 0.5 * (passing_at(g, x[i - 1]) + passing_at(g, x[i])) * std::log10(x[i] / x[i - 1]);
  }
  return sum;
}

inline double largest_size(const grading& a, const grading& b) { return std::max(a.sizes.back(), b.sizes.back()); }
}  // namespace detail

// Hardin (1985): breakage potential B_p = integral of b_p = log10(d/d_cut) over the initial grading,
// which equals the area between F = 1 and the initial curve for d >= d_cut on a log10 axis.
inline double hardin_potential(const grading& initial, double d_cut) {
  if (!(d_cut > 0)) throw invalid_parameter("hardin: d_cut must be > 0 [m]");
  const double top = initial.sizes.back();
  if (!(top > d_cut)) throw invalid_parameter("hardin: d_cut must be below the largest size");
  return std::log10(top / d_cut) - detail::log_integral(initial, d_cut, top);
}

// Hardin (1985): B_r = B_t / B_p, B_t the area between the current and initial curves above d_cut.
inline double hardin_br(const grading& initial, const grading& current, double d_cut) {
  const double bp = hardin_potential(initial, d_cut);
  const double top = detail::largest_size(initial, current);
  const double bt = detail::log_integral(current, d_cut, top) - detail::log_integral(initial, d_cut, top);
  return bt / bp;
}

// Parameters of Einav's ultimate grading F_u(d) = (d/d_M)^(2-D) on [d_m, d_M] (2D form of Einav
// 2007, J. Mech. Phys. Solids 55, with the 3D exponent 3-D replaced by 2-D; D is the fractal
// dimension in the plane).
struct einav_params {
  double d_min = 0;                // smallest size the grading can reach (comminution limit) [m]
  double d_max = 0;                // largest size [m]
  double fractal_dimension = 1.5;  // D in the plane, 1 < D < 2 [-]
};

// Einav (2007): B = B_t / B_p with B_p the area between the ultimate and the initial curves and
// B_t the area between the current and the initial curves, both on [d_m, d_M] on a log10 axis.
inline double einav_b(const grading& initial, const grading& current, const einav_params& e) {
  const double a = 2.0 - e.fractal_dimension;
  if (!(e.d_min > 0 && e.d_max > e.d_min)) throw invalid_parameter("einav: need 0 < d_min < d_max [m]");
  if (!(a > 0 && a < 1)) throw invalid_parameter("einav: fractal_dimension must be within (1, 2)");
  // Integral of (d/d_M)^a over [d_m, d_M] against log10(d), in closed form.
  const double ultimate = (1.0 - std::pow(e.d_min / e.d_max, a)) / (a * std::log(10.0));
  const double f0 = detail::log_integral(initial, e.d_min, e.d_max);
  const double bp = ultimate - f0;
  if (!(bp > 0)) throw invalid_parameter("einav: the initial grading is not coarser than the ultimate one");
  return (detail::log_integral(current, e.d_min, e.d_max) - f0) / bp;
}

// Marsal (1967): B_g = sum of the positive decreases of the fraction retained on each sieve, as a
// fraction (x100 for Marsal's percent). Sieves are the union of both tables' sizes; the pan (below
// the smallest sieve) counts as one more fraction.
inline double marsal_bg(const grading& initial, const grading& current) {
  std::vector<double> s = initial.sizes;
  s.insert(s.end(), current.sizes.begin(), current.sizes.end());
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  double bg = 0;
  for (std::size_t k = 0; k <= s.size(); ++k) {
    const double hi0 = k < s.size() ? passing_at(initial, s[k]) : 1.0;
    const double hi1 = k < s.size() ? passing_at(current, s[k]) : 1.0;
    const double lo0 = k > 0 ? passing_at(initial, s[k - 1]) : 0.0;
    const double lo1 = k > 0 ? passing_at(current, s[k - 1]) : 0.0;
    bg += std::max(0.0, (hi0 - lo0) - (hi1 - lo1));
  }
  return bg;
}

}  // namespace sbfdem::experiments
