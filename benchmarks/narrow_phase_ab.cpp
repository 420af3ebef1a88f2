// A/B of the narrow phase alone (not built by CMake: it is compiled twice, against two versions of
// the headers): overlap_polygons on every candidate pair of the N = 1e4 pile of dem_pile.hpp at
// its initial positions (neighbours overlap by up to 1.5 % of R), a's side only (what the area
// penalty reads); best CPU time of 15 passes, ns per candidate pair, and the sum of the chords
// (equal to 6 digits when both versions find the same contacts). Commands: benchmarks/RESULTS.md.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <vector>
#include "dem_pile.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
namespace dem = sbfdem::dem;
using sbfdem::vec2;
static double cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
int main() {
  const bench::pile p = bench::make_pile(10000);
  std::vector<dem::polygon_view<double>> views;
  std::vector<dem::aabb<double>> boxes;
  for (const auto& g : p.grains) {
    vec2 lo = g[0], hi = g[0], c = vec2::Zero();
    for (const vec2& x : g) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x), c += x / 6.0;
    views.push_back({g.data(), g.size(), c, {lo, hi}});
    boxes.push_back({lo, hi});
  }
  std::vector<dem::index_pair> pairs;
  dem::cell_grid().find_pairs(boxes, pairs);
  dem::overlap_scratch<double> s;
  s.reserve(16);
  double best = 1e30, chord = 0;
  std::size_t touching = 0;
  for (int rep = 0; rep < 15; ++rep) {
    const double t0 = cpu();
    touching = 0;
    for (const auto& q : pairs) {
      dem::overlap<double> ov;
      if (dem::overlap_polygons(views[q.first], views[q.second], s, ov, false)) {
        ++touching;
        chord += ov.chord.norm();
      }
    }
    best = std::min(best, cpu() - t0);
  }
  std::printf("pairs %zu touching %zu: best %.1f ns per pair (chord sum %.6g)\n", pairs.size(), touching,
              1e9 * best / pairs.size(), chord / 15);
}
