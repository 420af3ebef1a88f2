#pragma once
// One VTK frame of a running simulation: every grain as a polygon and the walls as line cells,
// with per-cell fields id, parent_id, principal_stress (sigma_1, sigma_2), criterion, velocity,
// broken (a fragment of a split) and wall (1 for wall cells). A deformable grain (body/deformable.hpp)
// is its deformed boundary, every boundary node displaced, and its stress is its field's.
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/experiments/lineage.hpp"
#include "sbfdem/io/vtk.hpp"

namespace sbfdem::experiments {

// Per-grain stress for output: principal stresses at the scaling centre (tension positive) [Pa]
// and the breakage criterion's value (>= 1 means it breaks) [-].
struct grain_stress_report {
  double sigma_1 = 0, sigma_2 = 0, criterion = 0;
};

namespace detail {
template <class Model, class Sim>
using try_load_t = decltype(std::declval<Model&>().try_load(std::declval<Sim&>(), dem::grain_id{}));
}  // namespace detail

// The stress and criterion value of grain `id` as the breakage model sees them (zero without a
// stress-based breakage model, and for a grain whose S-element cannot be built: nothing is
// computed then). A deformable grain without such a model reports its field's centre stress and
// no criterion.
template <class Simulation>
grain_stress_report stress_report(Simulation& sim, dem::grain_id id) {
  using model = typename Simulation::breakage_model;
  if constexpr (is_detected_v<detail::try_load_t, model, Simulation>) {
    const auto lg = sim.breakage().try_load(sim, id);
    if (!lg) return {};
    const auto p = breakage::principal(lg->centre_stress);
    return {p.sigma1, p.sigma2, double(sim.breakage().criterion().evaluate(*lg).value)};
  } else if constexpr (Simulation::deformable) {
    if (!sim.body().find(id)) return {};
    const auto p = breakage::principal(sim.body().world_centre_stress(sim.grain(id)));
    return {p.sigma1, p.sigma2, 0.0};
  } else {
    return {};
  }
}

namespace detail {
// The points of grain g's cell: its world polygon, or a deformable grain's deformed boundary.
template <class Simulation>
const std::vector<vec2>& cell_points(const Simulation& sim, const dem::grain<double>& g, std::vector<vec2>& scratch) {
  if constexpr (Simulation::deformable) {
    if (sim.body().find(g.id)) {
      sim.body().world_boundary(g, scratch);
      return scratch;
    }
  }
  return sim.world_vertices(g.id);
}
}  // namespace detail

// The frame: `wall_segments` are the walls as drawn (one per wall, in the host's order; more
// segments than walls are refused), `report`
// gives each grain's grain_stress_report.
template <class Simulation, class Report>
io::vtk_polydata make_frame(const Simulation& sim, const lineage& lin,
                            const std::vector<std::pair<vec2, vec2>>& wall_segments, Report report) {
  if (wall_segments.size() > sim.walls().size()) {
    throw invalid_parameter("make_frame: " + std::to_string(wall_segments.size()) + " wall segments for " +
                            std::to_string(sim.walls().size()) + " walls");
  }
  io::vtk_polydata d;
  const std::size_t nc = wall_segments.size() + sim.grains().size();
  io::vtk_cell_field id{"id", 1, true, {}}, parent{"parent_id", 1, true, {}}, ps{"principal_stress", 2, false, {}},
      crit{"criterion", 1, false, {}}, vel{"velocity", 3, false, {}}, broken{"broken", 1, true, {}},
      wall{"wall", 1, true, {}};
  for (io::vtk_cell_field* f : {&id, &parent, &ps, &crit, &vel, &broken, &wall}) f->values.reserve(nc * 3);
  for (std::size_t k = 0; k < wall_segments.size(); ++k) {
    const std::int64_t n = std::int64_t(d.points.size());
    d.points.push_back(wall_segments[k].first);
    d.points.push_back(wall_segments[k].second);
    d.lines.push_back({n, n + 1});
    const vec2 v = sim.walls()[k].velocity;
    id.values.push_back(double(sim.walls()[k].id));
    parent.values.push_back(-1);
    ps.values.insert(ps.values.end(), {0.0, 0.0});
    crit.values.push_back(0);
    vel.values.insert(vel.values.end(), {v.x(), v.y(), 0.0});
    broken.values.push_back(0);
    wall.values.push_back(1);
  }
  std::vector<vec2> boundary;
  for (const auto& g : sim.grains()) {
    d.polys.emplace_back();
    for (const vec2& p : detail::cell_points(sim, g, boundary)) {
      d.polys.back().push_back(std::int64_t(d.points.size()));
      d.points.push_back(p);
    }
    const grain_stress_report r = report(g.id);
    id.values.push_back(double(g.id));
    parent.values.push_back(double(lin.parent_of(g.id)));
    ps.values.insert(ps.values.end(), {r.sigma_1, r.sigma_2});
    crit.values.push_back(r.criterion);
    vel.values.insert(vel.values.end(), {double(g.velocity.x()), double(g.velocity.y()), 0.0});
    broken.values.push_back(lin.is_fragment(g.id) ? 1 : 0);
    wall.values.push_back(0);
  }
  d.cell_fields = {std::move(id),  std::move(parent), std::move(ps),  std::move(crit),
                   std::move(vel), std::move(broken), std::move(wall)};
  return d;
}

}  // namespace sbfdem::experiments
