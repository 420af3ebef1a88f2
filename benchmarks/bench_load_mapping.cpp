// Load mapping of contact forces onto a grain's S-element: centre-stress error against cost
// (benchmarks/RESULTS.md, section "Load mapping (issue 11)"). Not a test; prints tables and writes
// <dir>/load_mapping.csv (default benchmarks/results).
//
// Cases: polygons (triangle, square of side 2, regular 5..16-gons of circumradius 1 with a vertex at
// 90 deg, four seeded Voronoi cells) loaded by a diametral pair of unit forces: one at a point of
// edge 0 (mid-edge, 0.3 of the edge, 5 % from vertex 0, at vertex 0), the other where the line
// through the centroid leaves the polygon, both pressing along that line (a self-equilibrated set,
// which for the square mid-edge and the hexagon / 16-gon vertex cases is docs/reference-values.md
// R2 / R1). Error: relative 2-norm of (sxx, syy, sxy) at the centroid against the reference.
//
// Reference: the S-element itself with element ends at both load points and a geometric patch of
// ends around them (point_refined_edges), refined in two levels, A (order 5, 2 patch layers) and
// B (order 7, 3 patch layers), corner-graded for <= 8 vertices; B is the reference, |A - B| / |B| is printed as its uncertainty,
// and B is compared against R1 / R2 where those apply.
//
// Options: fixed elements built once per grain (uniform order p, m elements per edge; corner-graded;
// the resolved layout of breakage::grain_discretisation at several tolerances, also with the
// Schur route forced) with the consistent load N_i(s) F of each force at its exact place along the
// edge; and the point-load rule (element ends at the load points, rebuilt for every check: its
// build time is its check time). Times: the fastest of 7 runs (the machine is shared).
//
// Usage: bench_load_mapping [DIR] [--only SUBSTRING] [--reference-cache FILE]: --only runs the
// options whose name contains SUBSTRING (CSV: DIR/load_mapping_selected.csv); the references are
// read from FILE when it holds them, else computed and written there.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/sbfem.hpp"
#include "sbfdem/testing/grain_stub.hpp"

namespace b = sbfdem::breakage;
namespace sb = sbfdem::sbfem;
using sbfdem::vec2;
using sbfdem::voigt3;

namespace {
using sbfdem::pi;
const sb::material mat{1.0, 0.25, 1.0, sb::plane::stress};

struct polygon_case {
  std::string name;
  sbfdem::geometry::polygon poly;
};

// The Voronoi cell of a seed at the origin among `neighbours` jittered neighbours on a ring.
sbfdem::geometry::polygon voronoi_cell(unsigned seed, int neighbours = 8) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  sbfdem::geometry::polygon cell({{-5, -5}, {5, -5}, {5, 5}, {-5, 5}});
  for (int i = 0; i < neighbours; ++i) {
    const double a = 2 * pi * i / neighbours + jitter(rng);
    const vec2 s = (1.0 + jitter(rng)) * vec2(std::cos(a), std::sin(a));
    cell = sbfdem::geometry::clip(cell, {0.5 * s, vec2(-s.y(), s.x())});  // the bisector, origin on its left
  }
  return cell;
}

std::vector<polygon_case> polygons() {
  std::vector<polygon_case> out;
  out.push_back({"triangle", sbfdem::testing::regular_polygon<double>(3, 1.0, pi / 2)});
  out.push_back({"square", sbfdem::geometry::polygon({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})});
  for (std::size_t n = 5; n <= 16; ++n) {
    out.push_back({std::to_string(n) + "-gon", sbfdem::testing::regular_polygon<double>(n, 1.0, pi / 2)});
  }
  for (unsigned s = 1; s <= 4; ++s) out.push_back({"voronoi-" + std::to_string(s), voronoi_cell(s)});
  for (unsigned s = 5; s <= 6; ++s) out.push_back({"voronoi-" + std::to_string(s), voronoi_cell(s, 14)});
  // Fragment-like shapes: a slender obtuse triangle (loaded on its long edge) and a hexagon cut off-centre.
  out.push_back({"slender-triangle", sbfdem::geometry::polygon({{0, 0}, {3, 0}, {0.5, 1}})});
  const sbfdem::geometry::polygon hex = sbfdem::testing::regular_polygon<double>(6, 1.0, pi / 2);
  out.push_back(
      {"hexagon-piece",
       sbfdem::geometry::split(hex, sbfdem::geometry::line<double>{{0.2, 0}, {std::cos(1.2), std::sin(1.2)}}).left});
  return out;
}

struct load_pair {
  vec2 a, b, force;  // force at a, -force at b
};

// Where the ray from p through c leaves the polygon (p on the boundary, c inside).
vec2 exit_point(const sbfdem::geometry::polygon& poly, const vec2& p, const vec2& c) {
  const vec2 d = c - p;
  double best = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const vec2 a = poly.vertex(i), e = poly.vertex(i + 1) - a;
    const double den = sbfdem::cross<double>(d, e);
    if (std::abs(den) < 1e-14) continue;
    const double t = sbfdem::cross<double>(a - p, e) / den, s = sbfdem::cross<double>(a - p, d) / den;
    if (t > 1.0 + 1e-12 && s >= -1e-12 && s <= 1 + 1e-12) best = std::max(best, t);
  }
  return p + best * d;
}

const char* position_names[] = {"mid-edge", "0.3 of edge", "5 % from corner", "vertex"};
const double position_t[] = {0.5, 0.3, 0.05, 0.0};

load_pair loads_at(const sbfdem::geometry::polygon& poly, int position) {
  const vec2 a = poly.vertex(0) + position_t[position] * (poly.vertex(1) - poly.vertex(0));
  const vec2 c = sbfdem::geometry::centroid(poly), o = exit_point(poly, a, c);
  return {a, o, (o - a).normalized()};
}

// Centre stress of the loads through a built stress element, as the breakage model maps them.
voigt3<double> centre_stress(const b::stress_element& e, const load_pair& l, Eigen::VectorXd& f) {
  f.setZero(e.element.dof_count());
  const vec2 c = e.element.scaling_centre();
  b::add_point_load(e.element.mesh(), l.a - c, l.force, f, 0);
  b::add_point_load(e.element.mesh(), l.b - c, -l.force, f, 0);
  b::add_dalembert_load(e, 0.0, f);
  return b::stress_from_loads(e, f).centre;
}

template <class Disc, class Strategy = sb::automatic_decomposition>
b::stress_element build(const sbfdem::geometry::polygon& poly, const Disc& d, const Strategy& s = {}) {
  return b::make_stress_element(sb::make_element(poly, mat, d, s));
}

// The fastest of `reps` runs (the machine is shared: the minimum is the least disturbed).
template <class F>
double min_seconds(F&& f, int reps) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// Level A: order 5, 2 patch layers; level B: order 7, 3 patch layers; both graded toward the
// corners (one layer) for polygons of at most 8 vertices, whose corners are sharpest.
sb::point_refined_edges reference_disc(const sbfdem::geometry::polygon& poly, const load_pair& l, int level) {
  return {level == 0 ? 5 : 7, 1, {l.a, l.b}, level == 0 ? 2 : 3, 0.1, 0.3, 1e-9, poly.size() <= 8 ? 1 : 0, 0.2};
}

// One option: a name and how it builds the element for a load pair (fixed options ignore it).
struct option {
  std::string name;
  bool per_check;  // rebuilt for every check (depends on the load points)
  std::function<b::stress_element(const sbfdem::geometry::polygon&, const load_pair&)> make;
};

std::vector<option> options() {
  std::vector<option> out;
  const auto uniform = [&](int p, int m) {
    out.push_back({"uniform p=" + std::to_string(p) + " m=" + std::to_string(m), false,
                   [p, m](const sbfdem::geometry::polygon& poly, const load_pair&) {
                     return build(poly, sb::runtime_edges{p, m});
                   }});
  };
  for (int p = 1; p <= 4; ++p) uniform(p, 1);
  uniform(1, 2);
  uniform(1, 4);
  uniform(2, 2);
  for (int p = 2; p <= 4; ++p) {
    out.push_back({"corner-graded p=" + std::to_string(p) + " L=1 r=0.2", false,
                   [p](const sbfdem::geometry::polygon& poly, const load_pair&) {
                     return build(poly, sb::corner_graded_edges{p, 1, 0.2});
                   }});
  }
  const auto resolved = [&](double tol, bool schur) {
    b::grain_discretisation d;
    d.resolved.tolerance = tol;
    char name[64];
    std::snprintf(name, sizeof name, "resolved tol=%.0e%s", tol, schur ? " schur" : "");
    out.push_back({name, false, [d, schur](const sbfdem::geometry::polygon& poly, const load_pair&) {
                     const sb::fixed_layout layout{b::grain_layout(poly, d)};
                     return schur ? build(poly, layout, sb::schur_decomposition{}) : build(poly, layout);
                   }});
  };
  for (const double tol : {1e-3, 2e-3, 4e-3, 8e-3}) resolved(tol, false);
  resolved(2e-3, true);
  for (int p = 1; p <= 2; ++p) {
    for (int layers : {0, 2}) {
      if (p == 2 && layers == 2) continue;  // 37 ms per check on the hexagon, error 10 %: measured once
      out.push_back({"point nodes p=" + std::to_string(p) + " patch=" + std::to_string(layers), true,
                     [p, layers](const sbfdem::geometry::polygon& poly, const load_pair& l) {
                       return build(poly, sb::point_refined_edges{p, 1, {l.a, l.b}, layers, 0.1, 0.3, 1e-9});
                     }});
    }
  }
  return out;
}

double rel(const voigt3<double>& a, const voigt3<double>& ref) { return (a - ref).norm() / ref.norm(); }

}  // namespace

namespace {

// The references (level B) of every case and their uncertainty |A - B| / |B|, computed, or read
// from `cache` when it holds them (written there after computing).
std::vector<std::array<voigt3<double>, 4>> references(const std::vector<polygon_case>& polys, const std::string& cache,
                                                      double& worst_ref) {
  std::vector<std::array<voigt3<double>, 4>> ref(polys.size());
  std::vector<std::array<double, 4>> unc(polys.size());
  bool cached = false;
  if (std::FILE* in = cache.empty() ? nullptr : std::fopen(cache.c_str(), "r")) {
    cached = true;
    for (std::size_t i = 0; i < polys.size() && cached; ++i) {
      for (std::size_t k = 0; k < 4 && cached; ++k) {
        cached = std::fscanf(in, "%lf %lf %lf %lf", &ref[i][k][0], &ref[i][k][1], &ref[i][k][2], &unc[i][k]) == 4;
      }
    }
    std::fclose(in);
  }
  Eigen::VectorXd f;
  for (std::size_t i = 0; i < polys.size() && !cached; ++i) {
    for (int k = 0; k < 4; ++k) {
      const load_pair l = loads_at(polys[i].poly, k);
      const voigt3<double> sa = centre_stress(build(polys[i].poly, reference_disc(polys[i].poly, l, 0)), l, f);
      ref[i][static_cast<std::size_t>(k)] =
          centre_stress(build(polys[i].poly, reference_disc(polys[i].poly, l, 1)), l, f);
      unc[i][static_cast<std::size_t>(k)] = rel(sa, ref[i][static_cast<std::size_t>(k)]);
    }
  }
  if (!cached && !cache.empty()) {
    if (std::FILE* out = std::fopen(cache.c_str(), "w")) {
      for (std::size_t i = 0; i < polys.size(); ++i) {
        for (std::size_t k = 0; k < 4; ++k) {
          std::fprintf(out, "%.17g %.17g %.17g %.17g\n", ref[i][k][0], ref[i][k][1], ref[i][k][2], unc[i][k]);
        }
      }
      std::fclose(out);
    }
  }
  std::printf("reference: point nodes + patch, order 5 (A) and 7 (B); B is used%s\n", cached ? " (cached)" : "");
  std::printf("| polygon | position | sxx | syy | sxy | |A-B|/|B| |\n|---|---|---|---|---|---|\n");
  worst_ref = 0;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      worst_ref = std::max(worst_ref, unc[i][k]);
      std::printf("| %s | %s | %.7f | %.7f | %.2e | %.1e |\n", polys[i].name.c_str(), position_names[k], ref[i][k][0],
                  ref[i][k][1], ref[i][k][2], unc[i][k]);
    }
  }
  return ref;
}

}  // namespace

// Usage: bench_load_mapping [DIR] [--only SUBSTRING] [--reference-cache FILE]
int main(int argc, char** argv) {
  std::string dir = "benchmarks/results", only, cache;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--only" && a + 1 < argc)
      only = argv[++a];
    else if (arg == "--reference-cache" && a + 1 < argc)
      cache = argv[++a];
    else
      dir = arg;
  }
  const std::vector<polygon_case> polys = polygons();
  std::vector<option> opts;
  for (option& o : options()) {
    if (only.empty() || o.name.find(only) != std::string::npos) opts.push_back(std::move(o));
  }
  Eigen::VectorXd f;
  double worst_ref = 0;
  const std::vector<std::array<voigt3<double>, 4>> ref = references(polys, cache, worst_ref);
  const voigt3<double> r2_square(0.3151628, -0.9625046, 0), r2_hex(0.3282614, -1.0052688, 0),
      r1_16(0.3191625, -0.9579551, 0);
  const std::size_t square = 1, hexagon = 3, sixteen = 13;
  std::printf(
      "\nworst |A-B|/|B| = %.1e; reference B against docs/reference-values.md: R2 square mid-edge %.1e, "
      "R2 hexagon vertex %.1e, R1 16-gon vertex %.1e\n",
      worst_ref, rel(ref[square][0], r2_square), rel(ref[hexagon][3], r2_hex), rel(ref[sixteen][3], r1_16));

  const std::string csv_path = dir + (only.empty() ? "/load_mapping.csv" : "/load_mapping_selected.csv");
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "option,polygon,dof,build_us,check_us,err_mid,err_0.3,err_corner5,err_vertex\n");
  std::printf(
      "\n| option | hexagon DOF | hexagon build [us] | hexagon check [us] | worst mid-edge | worst 0.3 | "
      "worst 5 %% from corner | worst vertex | worst of all (polygon) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const option& o : opts) {
    std::array<double, 4> worst{};
    double worst_all = 0, hex_build = 0, hex_check = 0;
    int hex_dof = 0;
    std::string worst_poly;
    for (std::size_t i = 0; i < polys.size(); ++i) {
      const sbfdem::geometry::polygon& poly = polys[i].poly;
      std::array<double, 4> err{};
      for (int k = 0; k < 4; ++k) {
        const load_pair l = loads_at(poly, k);
        err[static_cast<std::size_t>(k)] =
            rel(centre_stress(o.make(poly, l), l, f), ref[i][static_cast<std::size_t>(k)]);
        worst[static_cast<std::size_t>(k)] =
            std::max(worst[static_cast<std::size_t>(k)], err[static_cast<std::size_t>(k)]);
        if (err[static_cast<std::size_t>(k)] > worst_all) {
          worst_all = err[static_cast<std::size_t>(k)];
          worst_poly = polys[i].name + ", " + position_names[k];
        }
      }
      const load_pair l = loads_at(poly, 1);
      const b::stress_element e = o.make(poly, l);
      const double build_s = min_seconds(
          [&] {
            const b::stress_element x = o.make(poly, l);
            (void)x;
          },
          7);
      voigt3<double> sink = voigt3<double>::Zero();
      const int evals = 2000;
      double check_s = min_seconds(
                           [&] {
                             for (int r = 0; r < evals; ++r) sink += centre_stress(e, l, f);
                           },
                           7) /
                       evals;
      if (o.per_check) check_s += build_s;
      if (!sink.allFinite()) std::printf("non-finite stress\n");
      if (polys[i].name == "6-gon") {
        hex_dof = e.element.dof_count();
        hex_build = build_s;
        hex_check = check_s;
      }
      if (csv) {
        std::fprintf(csv, "%s,%s,%d,%.3f,%.4f,%.3e,%.3e,%.3e,%.3e\n", o.name.c_str(), polys[i].name.c_str(),
                     e.element.dof_count(), 1e6 * build_s, 1e6 * check_s, err[0], err[1], err[2], err[3]);
      }
    }
    std::printf("| %s | %d | %.0f | %.3f | %.1e | %.1e | %.1e | %.1e | %.1e (%s) |\n", o.name.c_str(), hex_dof,
                1e6 * hex_build, 1e6 * hex_check, worst[0], worst[1], worst[2], worst[3], worst_all,
                worst_poly.c_str());
    std::fflush(stdout);
  }
  if (csv) std::fclose(csv);
  std::printf("\nCSV: %s\n", csv_path.c_str());
  return 0;
}
