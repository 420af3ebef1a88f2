#pragma once
// A seeded, reproducible specimen of convex grains: a tessellation of a rectangle into convex
// cells, either Voronoi (Boost.Polygon) or Laguerre (power diagram, weights = squared seed-disc
// radii, which keeps a wide grading that plain Voronoi cells even out). The target grading is
// reached by the seed density (random sequential addition of discs sized from the grading) and by
// merging cells that are too small into their neighbours (removing their seed) and splitting cells
// that are too large (two seeds); then each cell is shrunk by half a gap so neighbours do not touch.
// A tessellation has no voids and, compressed, closes up again like a puzzle. For a loose
// specimen (initial_porosity) the grains are spread apart (centroids scaled away from the box
// origin, which keeps convex neighbours disjoint: each pair moves apart along the normal of a
// line separating them) over a box grown to the porosity asked for, and each is turned by a random
// angle (halved while it would overlap): consolidation then makes a disordered packing. Last, the
// grains (cell k holds grain k) are numbered along a Hilbert curve through their centroids, so that
// neighbours in space are neighbours in memory.
#include <Eigen/Geometry>
#include <boost/polygon/voronoi.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/grain_size.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/geometry/cleanup.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::experiments {

// How the box is cut into cells around the seeds.
enum class tessellation {
  laguerre,  // power diagram of the seed discs: cell sizes follow the disc sizes
  voronoi,   // plain Voronoi (Boost.Polygon): sizes even out towards the mean
};

// What to generate. The box is [0, width] x [0, height].
struct specimen_params {
  double width = 0.4;   // box width [m]
  double height = 0.8;  // box height [m]
  // Target grading by area (d_eq of the cells), linear in log10(d) between points [m, -].
  grading target{{0.010, 0.040}, {0.0, 1.0}};
  double gap = 0.0005;     // distance left between neighbouring grains [m]
  double seed_fill = 0.5;  // area fraction of the seed discs placed by sequential addition [-]
  std::uint64_t seed = 1;  // random seed: the same seed gives the same specimen, bitwise
  int max_passes = 40;     // merge/split passes to bring every cell within the grading
  // 0: the tessellation (porosity from the gap only). Otherwise the porosity [-] of the generated
  // specimen: the box grows by 1/s per side, the grains (shapes and grading unchanged) spread with
  // it and turn by a random angle within +-max_rotation_deg (halved while it would overlap).
  // From about 0.45 on, most grains have room for any orientation.
  double initial_porosity = 0;
  double max_rotation_deg = 180;
  experiments::tessellation tessellation = experiments::tessellation::laguerre;
};

template <class V>
void describe(V& v, specimen_params& p) {
  v.field("width", p.width, {"m", interval::open_closed(0, 1e3), "box width"});
  v.field("height", p.height, {"m", interval::open_closed(0, 1e3), "box height"});
  v.object("target", p.target);
  v.field("gap", p.gap,
          {"m", interval::closed_open(0, 1e3), "distance left between neighbouring grains, below d_min/4"});
  v.field("seed_fill", p.seed_fill,
          {"-", interval::open(0, 0.6), "area fraction of the seed discs placed by sequential addition"});
  v.field("seed", p.seed, {"", interval::any(), "random seed: the same seed gives the same specimen, bitwise"});
  v.field("max_passes", p.max_passes,
          {"", interval::closed(0, 1000), "merge/split passes to bring every cell within the grading"});
  v.field("initial_porosity", p.initial_porosity,
          {"-", interval::closed_open(0, 0.6),
           "porosity of the generated specimen (0: the tessellation, porosity from the gap)"});
  v.field("max_rotation_deg", p.max_rotation_deg,
          {"deg", interval::closed(0, 180), "grains turn by a random angle within +-this when spread"});
  v.choice(
      "tessellation", p.tessellation,
      choice_list<experiments::tessellation>{{"laguerre", tessellation::laguerre}, {"voronoi", tessellation::voronoi}},
      "laguerre: cell sizes follow the seed discs; voronoi: plain Voronoi cells");
}

// A generated specimen and what it measures.
struct specimen {
  std::vector<geometry::polygon> cells;   // the tessellation: tiles the box exactly
  std::vector<geometry::polygon> grains;  // the cells shrunk by gap/2 on every side
  double width = 0, height = 0;           // the box the grains fill: [0, width] x [0, height] [m]
  double box_area = 0;                    // width x height [m^2]
  double porosity = 0;                    // 1 - (grain area)/(box area) [-]
  grading cell_grading;                   // achieved grading of the cells at 9 log sieves
  std::size_t out_of_grading = 0;         // cells still outside [d_min, d_max] after the passes
  double grading_error = 0;               // max |achieved - target| passing at 9 log sieves [-]
};

namespace detail {
inline double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// The major principal axis of a symmetric 2x2 second-moment tensor, scaled by sqrt(lambda_max).
inline vec2 major_axis(const mat2& m) {
  const double h = 0.5 * (m(0, 0) - m(1, 1)), lmax = 0.5 * (m(0, 0) + m(1, 1)) + std::hypot(h, m(0, 1));
  const double t = 0.5 * std::atan2(m(0, 1), h);
  return std::sqrt(lmax) * vec2(std::cos(t), std::sin(t));
}

// Diameters drawn by number from an area grading linear in log10(d) per segment (number density
// ~ area density / d^2 ~ d^-3), until their disc areas cover `area`.
inline std::vector<double> draw_diameters(const grading& g, double area, std::mt19937_64& rng) {
  std::vector<double> w(g.sizes.size() - 1);
  for (std::size_t k = 0; k + 1 < g.sizes.size(); ++k) {
    const double a = g.sizes[k], b = g.sizes[k + 1];
    w[k] = (g.passing[k + 1] - g.passing[k]) / std::log(b / a) * (1 / (a * a) - 1 / (b * b));
  }
  std::vector<double> cum(w.size());
  std::partial_sum(w.begin(), w.end(), cum.begin());
  std::vector<double> d;
  double covered = 0;
  while (covered < area) {
    const double u = uniform01(rng) * cum.back();
    const std::size_t k =
        std::min<std::size_t>(std::size_t(std::upper_bound(cum.begin(), cum.end(), u) - cum.begin()), w.size() - 1);
    const double ia = 1 / (g.sizes[k] * g.sizes[k]), ib = 1 / (g.sizes[k + 1] * g.sizes[k + 1]);
    d.push_back(1 / std::sqrt(ia - uniform01(rng) * (ia - ib)));
    covered += 0.25 * sbfdem::pi * d.back() * d.back();
  }
  std::sort(d.begin(), d.end(), [](double x, double y) { return x > y; });
  return d;
}

// Random sequential addition of non-overlapping discs inside the box, largest first (a disc that
// finds no room in 100 tries shrinks by 20 %); `c` and `r` receive the centres and radii.
inline void place_seeds(const std::vector<double>& radii, double width, double height, std::mt19937_64& rng,
                        std::vector<vec2>& c, std::vector<double>& r) {
  const double cell = 2 * radii.front();
  const int nx = std::max(1, int(width / cell)), ny = std::max(1, int(height / cell));
  std::vector<std::vector<std::size_t>> grid(std::size_t(nx * ny));
  for (double rad : radii) {
    for (int attempt = 0; attempt < 400 && rad > 0; ++attempt) {
      if (attempt % 100 == 99) rad *= 0.8;
      const vec2 p(rad + uniform01(rng) * (width - 2 * rad), rad + uniform01(rng) * (height - 2 * rad));
      const int ix = std::min(nx - 1, int(p.x() / width * nx)), iy = std::min(ny - 1, int(p.y() / height * ny));
      bool free = true;
      for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1) && free; ++jy) {
        for (int jx = std::max(0, ix - 1); jx <= std::min(nx - 1, ix + 1) && free; ++jx) {
          for (std::size_t q : grid[std::size_t(jy * nx + jx)]) {
            if ((c[q] - p).norm() < r[q] + rad) {
              free = false;
              break;
            }
          }
        }
      }
      if (!free) continue;
      grid[std::size_t(iy * nx + ix)].push_back(c.size());
      c.push_back(p);
      r.push_back(rad);
      break;
    }
  }
}

}  // namespace detail

// The Voronoi cells of distinct seeds inside [0, width] x [0, height], in seed order, each the box
// cut by the bisectors with its Voronoi neighbours (Boost.Polygon gives the neighbours; seeds are
// rounded to a grid of max(width, height) / 2^26 for its integer input, the cells use the rounded
// seeds, so they tile the box to round-off).
inline std::vector<geometry::polygon> voronoi_cells(std::vector<vec2>& seeds, double width, double height) {
  namespace bp = boost::polygon;
  const double h = std::max(width, height) / double(1 << 26);
  std::vector<bp::point_data<int>> pts;
  for (vec2& s : seeds) {
    pts.emplace_back(int(std::lround(s.x() / h)), int(std::lround(s.y() / h)));
    s = vec2(pts.back().x() * h, pts.back().y() * h);
  }
  bp::voronoi_diagram<double> vd;
  bp::construct_voronoi(pts.begin(), pts.end(), &vd);
  const geometry::polygon box =
      geometry::polygon::from_valid_ccw({vec2(0, 0), vec2(width, 0), vec2(width, height), vec2(0, height)});
  std::vector<geometry::polygon> cells(seeds.size(), box);
  for (const auto& cell : vd.cells()) {
    const std::size_t i = cell.source_index();
    const auto* e = cell.incident_edge();
    if (!e) continue;
    do {
      const vec2& sj = seeds[e->twin()->cell()->source_index()];
      cells[i] = geometry::clip(cells[i], {0.5 * (seeds[i] + sj), perp<double>(sj - seeds[i])});
      e = e->next();
    } while (e != cell.incident_edge() && !cells[i].empty());
  }
  return cells;
}

// The Laguerre (power) cells of seeds with weights w inside [0, width] x [0, height], in seed
// order: cell i is the box cut by the radical lines 2x.(s_j - s_i) = |s_j|^2 - |s_i|^2 - w_j + w_i
// (Aurenhammer 1987). Candidates come from a grid, nearest first, until no farther seed can cut:
// a seed at distance D cuts no point of a cell of radius R once D >= R + sqrt(R^2 - w_i + w_max).
inline std::vector<geometry::polygon> laguerre_cells(const std::vector<vec2>& seeds, const std::vector<double>& w,
                                                     double width, double height) {
  const double w_max = *std::max_element(w.begin(), w.end());
  const double cell = std::max(4 * std::sqrt(w_max), std::sqrt(width * height / double(seeds.size())));
  const int nx = std::max(1, int(width / cell)), ny = std::max(1, int(height / cell));
  std::vector<std::vector<std::size_t>> grid(std::size_t(nx * ny));
  const auto cell_of = [&](const vec2& p) {
    return vec2(std::clamp(p.x() / width * nx, 0.0, nx - 1.0), std::clamp(p.y() / height * ny, 0.0, ny - 1.0));
  };
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const vec2 c = cell_of(seeds[i]);
    grid[std::size_t(int(c.y()) * nx + int(c.x()))].push_back(i);
  }
  const geometry::polygon box =
      geometry::polygon::from_valid_ccw({vec2(0, 0), vec2(width, 0), vec2(width, height), vec2(0, height)});
  std::vector<geometry::polygon> cells(seeds.size(), box);
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    double done = 0, reach = 2 * cell;
    while (reach > done && !cells[i].empty()) {
      const vec2 lo = cell_of(seeds[i] - vec2(reach, reach)), hi = cell_of(seeds[i] + vec2(reach, reach));
      std::vector<std::pair<double, std::size_t>> cand;
      for (int jy = int(lo.y()); jy <= int(hi.y()); ++jy) {
        for (int jx = int(lo.x()); jx <= int(hi.x()); ++jx) {
          for (std::size_t j : grid[std::size_t(jy * nx + jx)]) {
            const double d = (seeds[j] - seeds[i]).norm();
            if (j != i && d > done && d <= reach) cand.emplace_back(d, j);
          }
        }
      }
      std::sort(cand.begin(), cand.end());
      for (const auto& [d, j] : cand) {
        const vec2 e = seeds[j] - seeds[i];
        const double t = 0.5 + (w[i] - w[j]) / (2 * d * d);
        cells[i] = geometry::clip(cells[i], {seeds[i] + t * e, perp<double>(e)});
        if (cells[i].empty()) break;
      }
      double r2 = 0;
      for (const vec2& v : cells[i]) r2 = std::max(r2, (v - seeds[i]).squaredNorm());
      done = reach;
      reach = std::sqrt(r2) + std::sqrt(std::max(0.0, r2 - w[i] + w_max));
    }
  }
  return cells;
}

// The convex polygon moved inwards by `distance` on every edge (empty when nothing is left);
// vertices closer than 1e-3 of its size are merged afterwards (geometry::cleaned).
inline geometry::polygon offset_inward(const geometry::polygon& p, double distance) {
  geometry::polygon q = p;
  for (std::size_t i = 0; i < p.size() && !q.empty(); ++i) {
    const vec2 e = p.vertex(i + 1) - p[i];
    q = geometry::clip(q, {p[i] + distance * perp<double>(e) / e.norm(), e});
  }
  return q.empty() ? q : geometry::cleaned(q, geometry::cleanup_tolerances<double>{1e-3, 1e-9});
}

// Refuses parameters that cannot make a specimen, naming the dotted field (`path` prefixes them).
inline void validate(const specimen_params& sp, const std::string& path = "specimen") {
  check_fields(sp, path);
  validate_grading(sp.target, path + ".target");
  const double d_min = sp.target.sizes.front(), d_max = sp.target.sizes.back();
  const auto need = [&](bool ok, const char* field, const char* what) {
    if (!ok) throw invalid_parameter(path + "." + field + ": " + what);
  };
  need(sp.target.passing.front() == 0 && sp.target.passing.back() == 1, "target",
       "passing must go from 0 at d_min to 1 at d_max");
  need(d_max >= 1.5 * d_min, "target", "d_max must be >= 1.5 d_min");
  need(d_max < std::min(sp.width, sp.height), "target", "d_max must be smaller than the box");
  need(sp.gap < 0.25 * d_min, "gap", "must be below d_min/4 [m]");
}

namespace detail {
// The polygon p turned by `angle` about its centroid.
inline geometry::polygon turned(const geometry::polygon& p, double angle) {
  const vec2 c = geometry::centroid(p);
  const mat2 r = rotation(angle);
  std::vector<vec2> v;
  v.reserve(p.size());
  for (const vec2& x : p) v.push_back(c + r * (x - c));
  return geometry::polygon::from_valid_ccw(std::move(v));
}

using box2 = Eigen::AlignedBox<double, 2>;

// Whether grain i of `grains` (bounding boxes in `boxes`) overlaps another or leaves `cell`.
inline bool overlaps_any(const std::vector<geometry::polygon>& grains, const std::vector<box2>& boxes, std::size_t i,
                         const box2& cell) {
  if (!cell.contains(boxes[i])) return true;
  for (std::size_t j = 0; j < grains.size(); ++j) {
    if (j == i || !boxes[j].intersects(boxes[i])) continue;
    if (geometry::overlap(grains[i], grains[j]).area > 0) return true;
  }
  return false;
}

// Spreads the grains over a box grown by 1/s (s^2 = (1 - target) / (1 - porosity now)) and turns
// each by a random angle, halved while it would overlap (after 6 tries it stays unturned).
inline void loosen(const specimen_params& sp, double grain_area, std::mt19937_64& rng, specimen& out) {
  const double porosity = 1 - grain_area / out.box_area;
  if (!(sp.initial_porosity > porosity)) return;  // the gap alone already leaves that much void
  const double grow = std::sqrt((1 - porosity) / (1 - sp.initial_porosity));
  out.width *= grow;
  out.height *= grow;
  out.box_area = out.width * out.height;
  const box2 cell(vec2::Zero(), vec2(out.width, out.height));
  std::vector<box2> boxes(out.grains.size());
  const auto bound = [&](std::size_t i) { boxes[i] = geometry::bounding_box(out.grains[i]); };
  for (std::size_t i = 0; i < out.grains.size(); ++i) {
    const vec2 shift = (grow - 1) * geometry::centroid(out.grains[i]);
    std::vector<vec2> v(out.grains[i].begin(), out.grains[i].end());
    for (vec2& x : v) x += shift;
    out.grains[i] = geometry::polygon::from_valid_ccw(std::move(v));
    bound(i);
  }
  const double max_turn = sp.max_rotation_deg * sbfdem::pi / 180;
  for (std::size_t i = 0; i < out.grains.size(); ++i) {
    const geometry::polygon straight = out.grains[i];
    double angle = (2 * uniform01(rng) - 1) * max_turn;
    for (int tries = 0; tries < 6 && angle != 0; ++tries, angle /= 2) {
      out.grains[i] = turned(straight, angle);
      bound(i);
      if (!overlaps_any(out.grains, boxes, i, cell)) break;
      out.grains[i] = straight;
      bound(i);
    }
  }
}

// The distance along the Hilbert curve of the cell (x, y) of an n x n grid, n a power of 2 (the
// iterative form of Warren, "Hacker's Delight" 2nd ed., ch. 16: the curve's quadrant at each
// level, then the sub-square turned into the curve's frame).
inline std::uint64_t hilbert_distance(std::uint32_t n, std::uint32_t x, std::uint32_t y) {
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) > 0 ? 1 : 0, ry = (y & s) > 0 ? 1 : 0;
    d += std::uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) x = n - 1 - x, y = n - 1 - y;
      std::swap(x, y);
    }
  }
  return d;
}

// The grains in the order of their centroids along a Hilbert curve over the box (a 2^16 grid),
// ties in the order given: neighbours in space get nearby ids, so the host's pair loop reads grain
// data that is close in memory (benchmarks/RESULTS.md, issue 13). Grain k is the offset of
// cells[k] (the cells without a grain come after them); the cells follow their grains.
inline void order_along_hilbert_curve(specimen& s) {
  constexpr std::uint32_t n = 1u << 16;
  const auto grid = [&](double v, double size) {
    return std::uint32_t(std::clamp(v / size * double(n), 0.0, double(n - 1)));
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> key(s.grains.size());
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    const vec2 c = geometry::centroid(s.grains[i]);
    key[i] = {hilbert_distance(n, grid(c.x(), s.width), grid(c.y(), s.height)), i};
  }
  std::sort(key.begin(), key.end());
  std::vector<geometry::polygon> grains, cells;
  for (const auto& k : key) {
    grains.push_back(std::move(s.grains[k.second]));
    cells.push_back(std::move(s.cells[k.second]));
  }
  for (std::size_t i = s.grains.size(); i < s.cells.size(); ++i) cells.push_back(std::move(s.cells[i]));
  s.grains.swap(grains);
  s.cells.swap(cells);
}
}  // namespace detail

// Generates a specimen (see the file comment). Throws invalid_parameter naming the bad field.
inline specimen generate_voronoi_specimen(const specimen_params& sp) {
  validate(sp);
  const double d_min = sp.target.sizes.front(), d_max = sp.target.sizes.back();
  std::mt19937_64 rng(sp.seed);
  std::vector<double> radii = detail::draw_diameters(sp.target, sp.width * sp.height, rng);
  for (double& r : radii) r *= 0.5 * std::sqrt(sp.seed_fill);
  std::vector<vec2> seeds;
  std::vector<double> r;
  detail::place_seeds(radii, sp.width, sp.height, rng, seeds, r);
  specimen out;
  for (int pass = 0;; ++pass) {
    std::vector<double> w(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) w[i] = r[i] * r[i];
    out.cells = sp.tessellation == tessellation::laguerre ? laguerre_cells(seeds, w, sp.width, sp.height)
                                                          : voronoi_cells(seeds, sp.width, sp.height);
    std::vector<vec2> next;
    std::vector<double> next_r;
    out.out_of_grading = 0;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const double d = out.cells[i].empty() ? 0.0 : geometry::equivalent_diameter(out.cells[i]);
      if (d >= d_min && d <= d_max) {
        next.push_back(seeds[i]);
        next_r.push_back(r[i]);
        continue;
      }
      ++out.out_of_grading;
      if (d < d_min) continue;  // merged into its neighbours
      // Too large: two seeds at the centroids of the halves across the cell's major axis.
      const double a = geometry::area(out.cells[i]);
      const vec2 axis = detail::major_axis(geometry::second_moment(out.cells[i])) * (0.866 / std::sqrt(a));
      for (double sgn : {1.0, -1.0}) {
        next.push_back(geometry::centroid(out.cells[i]) + sgn * axis);
        next_r.push_back(r[i] / std::sqrt(2.0));
      }
    }
    if (out.out_of_grading == 0 || pass == sp.max_passes) break;
    seeds.swap(next);
    r.swap(next_r);
  }
  out.width = sp.width;
  out.height = sp.height;
  out.box_area = sp.width * sp.height;
  std::vector<geometry::polygon> no_grain;  // cells whose offset is empty: after the others
  std::vector<geometry::polygon> with_grain;
  for (geometry::polygon& c : out.cells) {
    geometry::polygon g = offset_inward(c, 0.5 * sp.gap);
    if (g.empty()) {
      no_grain.push_back(std::move(c));
      continue;
    }
    out.grains.push_back(std::move(g));
    with_grain.push_back(std::move(c));
  }
  out.cells = std::move(with_grain);
  for (geometry::polygon& c : no_grain) out.cells.push_back(std::move(c));
  double grain_area = 0;
  for (const geometry::polygon& g : out.grains) grain_area += geometry::area(g);
  if (sp.initial_porosity > 0) detail::loosen(sp, grain_area, rng, out);
  detail::order_along_hilbert_curve(out);
  out.porosity = 1 - grain_area / out.box_area;
  out.cell_grading = psd_by_area(size_samples(out.cells), log_sieves(d_min, d_max, 9));
  for (std::size_t i = 0; i < out.cell_grading.sizes.size(); ++i) {
    const double target = passing_at(sp.target, out.cell_grading.sizes[i]);
    out.grading_error = std::max(out.grading_error, std::abs(out.cell_grading.passing[i] - target));
  }
  return out;
}

}  // namespace sbfdem::experiments
