#pragma once
// What a breakage criterion sees of a deformable grain (docs/method.md §5.5): the stress of its
// S-element's own field at this instant, recovered from its current boundary displacements u
// (§1.7) instead of a quasi-static solve of its contact forces (§1.8). Centre: D eps_c u; average:
// the Love formula of the nodal forces K u; samples on the sector mid-lines at the criterion's
// levels (sbfem::sampled_stresses). All in the body frame, rotated into the world frame for the
// loaded_grain the criteria read, so every criterion works unchanged. The shape handed to the
// split rules is the grain's reference (undeformed) polygon at its current pose: the children are
// pieces of it, so their masses add up to the parent's exactly.
#include <Eigen/Core>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/body/deformable.hpp"
#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model_loads.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::body {

namespace detail {
template <class Sim>
using body_member_t = decltype(std::declval<const Sim&>().body());
template <class Sim, bool = is_detected_v<body_member_t, Sim>>
struct deformable_host : std::false_type {};
template <class Sim>
struct deformable_host<Sim, true> : std::is_same<std::decay_t<body_member_t<Sim>>, deformable> {};
}  // namespace detail

// Whether the host Sim's grains are deformable (its body() is a body::deformable).
template <class Sim>
inline constexpr bool is_deformable_host_v = detail::deformable_host<Sim>::value;

// Grain `g` of the deformable model `model` under `contacts` (world frame, kept for the split
// rules), filled into s.grain as breakage::load_grain does for a rigid grain, with the field's
// stresses. A template so that only the translation units that use it compile the kernels.
template <class Criterion>
const breakage::loaded_grain<double>& load_from_field(const deformable& model, const dem::grain<double>& g,
                                                      const std::vector<breakage::contact_load<double>>& contacts,
                                                      const Criterion& criterion, breakage::check_scratch& s) {
  const deformable::grain_body* b = model.find(g.id);
  if (!b) throw invalid_parameter("grain " + std::to_string(g.id) + " has no deformable body (before its first step?)");
  const sbfem::s_element& e = b->element->element;
  const Eigen::VectorXd& u = b->state.displacement;
  const mat2 r = rotation(g.angle);
  breakage::loaded_grain<double>& lg = s.grain;
  std::vector<vec2> world;
  world.reserve(g.body_shape.size());
  for (const vec2& x : g.body_shape.vertices()) world.push_back(g.position + r * x);
  lg.id = g.id;
  lg.shape.assign_valid_ccw(world);
  lg.centre = g.position;  // the scaling centre is the centroid, the body frame's origin
  lg.size = geometry::equivalent_diameter(g.body_shape);
  const voigt3<double> centre = e.elasticity() * (e.centre_strain_map() * u);
  s.loads.noalias() = e.stiffness() * u;
  lg.centre_stress = breakage::rotate_stress(centre, r);
  lg.average_stress = breakage::rotate_stress(sbfem::love_stress(e, s.loads), r);
  lg.out_of_plane_stress.reset();
  const sbfem::material& m = model.params().material;
  if (m.condition == sbfem::plane::strain) lg.out_of_plane_stress = m.poisson_ratio * (centre[0] + centre[1]);
  lg.contacts = contacts;
  lg.samples.clear();
  if constexpr (breakage::wants_stress_samples_v<Criterion>) {
    const std::vector<double> levels = criterion.sample_levels();
    if (!levels.empty())
      for (const sbfem::stress_sample& x : sbfem::sampled_stresses(e, u, levels))
        lg.samples.push_back({vec2(g.position + r * x.point), breakage::rotate_stress(x.stress, r)});
  }
  return lg;
}

}  // namespace sbfdem::body
