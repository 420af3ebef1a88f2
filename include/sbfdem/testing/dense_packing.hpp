#pragma once
// Dense packings for the time-step stability measurement (benchmarks/bench_time_step.cpp) and its
// test (tests/test_simulation.cpp), docs/method.md §2.6: hexagons on a honeycomb, Voronoi cells,
// and Voronoi cells with one cell cut into fragments 10x smaller than their neighbours. Each grain
// is the tile grown by `squeeze` about its centroid, so every grain starts pressed against all its
// neighbours and the box (four half-planes around [0, width] x [0, height]), and the packing holds
// elastic energy; stability_run() runs it at Δt = ratio x the host's critical step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/simulation.hpp"

namespace sbfdem::testing {

struct dense_packing {
  std::vector<geometry::convex_polygon<double>> grains;
  double width = 0, height = 0;  // the box [m]
};

// `p` grown by the factor 1 + squeeze about its centroid.
inline geometry::convex_polygon<double> grown(const geometry::convex_polygon<double>& p, double squeeze) {
  const vec2 c = geometry::centroid(p);
  std::vector<vec2> v;
  for (const vec2& q : p) v.push_back(c + (1 + squeeze) * (q - c));
  return geometry::convex_polygon<double>::from_valid_ccw(std::move(v));
}

// cols x rows pointy-top hexagons of circumradius r on a honeycomb (odd rows shifted by half a
// cell), neighbours sharing faces; the box is the lattice's extent.
inline dense_packing hexagon_packing(std::size_t cols, std::size_t rows, double r, double squeeze) {
  dense_packing out;
  const double w = std::sqrt(3.0) * r;  // across the flats
  out.width = w * double(cols) + w / 2;
  out.height = 2 * r + 1.5 * r * double(rows - 1);
  for (std::size_t row = 0; row < rows; ++row) {
    for (std::size_t c = 0; c < cols; ++c) {
      const vec2 centre(w / 2 + w * double(c) + (row % 2 ? w / 2 : 0.0), r + 1.5 * r * double(row));
      std::vector<vec2> v;
      for (int i = 0; i < 6; ++i) {
        const double a = (2 * i + 1) * sbfdem::pi / 6;
        v.push_back(centre + r * (1 + squeeze) * vec2(std::cos(a), std::sin(a)));
      }
      out.grains.push_back(geometry::convex_polygon<double>::from_valid_ccw(std::move(v)));
    }
  }
  return out;
}

// The Voronoi tessellation of a width x height box with cells of d_eq in [d_min, d_max]
// (experiments/voronoi_specimen.hpp, no gap), each cell grown by squeeze.
inline dense_packing voronoi_packing(double width, double height, double d_min, double d_max, double squeeze,
                                     std::uint64_t seed) {
  experiments::specimen_params sp;
  sp.width = width;
  sp.height = height;
  sp.target = {{d_min, d_max}, {0.0, 1.0}};
  sp.gap = 0;
  sp.seed = seed;
  const experiments::specimen s = experiments::generate_voronoi_specimen(sp);
  dense_packing out;
  out.width = s.width;
  out.height = s.height;
  for (const geometry::convex_polygon<double>& c : s.cells)
    if (!c.empty()) out.grains.push_back(grown(c, squeeze));
  return out;
}

// The pieces of `p` on a square grid of spacing h (pieces smaller than a quarter of a grid square
// are left out: the fragments of a crushed grain, not its dust).
inline std::vector<geometry::convex_polygon<double>> grid_fragments(const geometry::convex_polygon<double>& p,
                                                                    double h) {
  vec2 lo = p[0], hi = p[0];
  for (const vec2& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  std::vector<geometry::convex_polygon<double>> out;
  for (double x = lo.x(); x < hi.x(); x += h) {
    for (double y = lo.y(); y < hi.y(); y += h) {
      std::vector<vec2> sq = {{x, y}, {x + h, y}, {x + h, y + h}, {x, y + h}};
      const std::vector<vec2> ring =
          geometry::intersection_ring(p, geometry::convex_polygon<double>::from_valid_ccw(std::move(sq)));
      if (ring.size() < 3) continue;
      geometry::convex_polygon<double> piece = geometry::convex_polygon<double>::from_valid_ccw(ring);
      if (geometry::area(piece) > h * h / 4) out.push_back(std::move(piece));
    }
  }
  return out;
}

// voronoi_packing with its smallest cell cut into fragments of about 1/10 of the mean equivalent
// diameter of the cells (each fragment grown by squeeze, like the cells).
inline dense_packing fragment_packing(double width, double height, double d_min, double d_max, double squeeze,
                                      std::uint64_t seed) {
  dense_packing cells = voronoi_packing(width, height, d_min, d_max, 0, seed);
  std::size_t k = 0;
  double d_mean = 0;
  for (std::size_t i = 0; i < cells.grains.size(); ++i) {
    d_mean += geometry::equivalent_diameter(cells.grains[i]) / double(cells.grains.size());
    if (geometry::area(cells.grains[i]) < geometry::area(cells.grains[k])) k = i;
  }
  const geometry::convex_polygon<double> crushed = cells.grains[k];
  cells.grains.erase(cells.grains.begin() + std::ptrdiff_t(k));
  for (const auto& f : grid_fragments(crushed, d_mean / 10)) cells.grains.push_back(f);
  for (auto& g : cells.grains) g = grown(g, squeeze);
  return cells;
}

// What one run at a given Δt / Δt_crit did: the largest total energy (kinetic + elastic + the work
// done against gravity, walls and dissipation: constant for a stable undamped run) over its initial
// value, the kinetic energy over the first and the last tenth of the run, and whether it blew up
// (energy beyond `blow_up` x the initial, or a non-finite state).
struct stability_result {
  double initial_energy = 0;  // the elastic energy the packing starts with [J/m]
  double max_energy_ratio = 0;
  double kinetic_first = 0, kinetic_last = 0;  // the largest kinetic energy in the first and last tenth [J/m]
  bool blew_up = false;
};

// Runs `packing` in its box for `steps` steps of Δt = ratio x critical_time_step() with `p` (its
// time_step and auto_time_step are set here); stops early once it has blown up.
template <class Traits>
stability_result stability_run(const dense_packing& packing, simulation_params_for<Traits> p, double density,
                               double ratio, std::size_t steps, double blow_up = 10) {
  p.time_step_safety = ratio;
  p.auto_time_step = true;
  basic_simulation<Traits> sim(p);
  for (const auto& g : packing.grains) sim.add_grain(g, density);
  const double w = packing.width, h = packing.height;
  sim.add_half_plane(vec2(0, 0), vec2(1, 0));
  sim.add_half_plane(vec2(w, 0), vec2(w, 1));
  sim.add_half_plane(vec2(1, h), vec2(0, h));
  sim.add_half_plane(vec2(0, 1), vec2(0, 0));
  sim.update_forces();
  stability_result r;
  const double e0 = sim.energy().total();
  r.initial_energy = e0;
  const std::size_t tenth = std::max<std::size_t>(1, steps / 10);
  try {
    for (std::size_t i = 0; i < steps; ++i) {
      sim.step();
      const dem::energy_account<double> e = sim.energy();
      const double ratio_now = e.total() / e0;
      if (!std::isfinite(ratio_now)) r.blew_up = true;
      r.max_energy_ratio = std::max(r.max_energy_ratio, ratio_now);
      if (i < tenth) r.kinetic_first = std::max(r.kinetic_first, e.kinetic());
      if (i >= steps - tenth) r.kinetic_last = std::max(r.kinetic_last, e.kinetic());
      if (r.blew_up || r.max_energy_ratio > blow_up) {
        r.blew_up = true;
        break;
      }
    }
  } catch (const error&) {  // a grain that left the box or became non-finite
    r.blew_up = true;
  }
  return r;
}

}  // namespace sbfdem::testing
