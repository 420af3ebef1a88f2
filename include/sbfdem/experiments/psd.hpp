#pragma once
// Particle size distribution (PSD) by area (mass per unit thickness for one density): the fraction
// of the total grain area in grains no larger than each sieve size.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/experiments/grain_size.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::experiments {

// One grain as a grading sees it: its size [m] and its area [m^2].
struct size_sample {
  double size = 0;
  double area = 0;
};

// A grading curve: cumulative passing fraction by area (0..1) at ascending sizes [m]. Between
// points it is linear in log10(size); beyond the ends it keeps the end values.
struct grading {
  std::vector<double> sizes;
  std::vector<double> passing;
};

template <class V>
void describe(V& v, grading& g) {
  v.field("sizes", g.sizes, {"m", interval::positive(), "sizes of the grading points, ascending", 2, 64});
  v.field("passing", g.passing,
          {"-", interval::closed(0, 1), "area fraction passing at each size, from 0 to 1", 2, 64});
}

// Checks a grading (ascending positive sizes, non-decreasing passing within [0, 1]); `label` names
// it in the message.
inline void validate_grading(const grading& g, const std::string& label) {
  if (g.sizes.size() != g.passing.size() || g.sizes.size() < 2) {
    throw invalid_parameter(label + ": needs at least 2 (size, passing) points of equal count");
  }
  for (std::size_t i = 0; i < g.sizes.size(); ++i) {
    const std::string at = label + " point " + std::to_string(i);
    if (!(g.sizes[i] > 0)) throw invalid_parameter(at + ": size must be > 0");
    if (!(g.passing[i] >= 0 && g.passing[i] <= 1)) {
      throw invalid_parameter(at + ": passing must be within [0, 1]");
    }
    if (i > 0 && !(g.sizes[i] > g.sizes[i - 1])) {
      throw invalid_parameter(at + ": sizes must increase strictly");
    }
    if (i > 0 && g.passing[i] < g.passing[i - 1]) {
      throw invalid_parameter(at + ": passing must not decrease");
    }
  }
}

// The sizes and areas of a set of grains.
template <class Polygons>
std::vector<size_sample> size_samples(const Polygons& grains, size_measure m = size_measure::equivalent_diameter) {
  std::vector<size_sample> s;
  for (const auto& p : grains) s.push_back({grain_size(p, m), geometry::area(p)});
  return s;
}

// n sieve sizes in geometric progression from d_min to d_max [m].
inline std::vector<double> log_sieves(double d_min, double d_max, std::size_t n) {
  if (!(d_min > 0 && d_max > d_min) || n < 2) {
    throw invalid_parameter("log_sieves: need 0 < d_min < d_max and n >= 2");
  }
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = d_min * std::pow(d_max / d_min, double(i) / double(n - 1));
  }
  s.back() = d_max;
  return s;
}

// PSD by area at the given ascending sieve sizes: passing(d) = sum of areas of grains with size
// <= d over the total area (a sieve analysis of the sample set).
inline grading psd_by_area(const std::vector<size_sample>& samples, const std::vector<double>& sieves) {
  if (samples.empty()) throw invalid_parameter("psd_by_area: no grains");
  double total = 0;
  for (const size_sample& s : samples) total += s.area;
  std::vector<size_sample> sorted = samples;
  std::sort(sorted.begin(), sorted.end(), [](const size_sample& a, const size_sample& b) { return a.size < b.size; });
  grading g{sieves, std::vector<double>(sieves.size(), 0.0)};
  std::size_t k = 0;
  double below = 0;
  for (std::size_t i = 0; i < sieves.size(); ++i) {
    while (k < sorted.size() && sorted[k].size <= sieves[i]) below += sorted[k++].area;
    g.passing[i] = below / total;
  }
  return g;
}

// The passing fraction at size d, interpolated linearly in log10(d) (constant beyond the ends).
inline double passing_at(const grading& g, double d) {
  if (d <= g.sizes.front()) return g.passing.front();
  if (d >= g.sizes.back()) return g.passing.back();
  const std::size_t i = std::size_t(std::upper_bound(g.sizes.begin(), g.sizes.end(), d) - g.sizes.begin());
  const double t = std::log(d / g.sizes[i - 1]) / std::log(g.sizes[i] / g.sizes[i - 1]);
  return g.passing[i - 1] + t * (g.passing[i] - g.passing[i - 1]);
}

// The size below which a fraction f of the area passes (d_50 for f = 0.5), log-linear inverse.
inline double size_at_passing(const grading& g, double f) {
  for (std::size_t i = 1; i < g.sizes.size(); ++i) {
    if (g.passing[i] >= f && g.passing[i] > g.passing[i - 1]) {
      const double t = std::clamp((f - g.passing[i - 1]) / (g.passing[i] - g.passing[i - 1]), 0.0, 1.0);
      return g.sizes[i - 1] * std::pow(g.sizes[i] / g.sizes[i - 1], t);
    }
  }
  return g.passing.front() >= f ? g.sizes.front() : g.sizes.back();
}

}  // namespace sbfdem::experiments
