#pragma once
// What the breakage model's stress check reads of the host: the contact forces of its last force
// evaluation on each grain (contact_buckets, by grain id, the buckets reused between checks), and
// one grain's stress from them (load_grain): contacts -> running sums on its S-element (body frame)
// + d'Alembert load -> centre and average stress (grain_stress.hpp, docs/method.md §1), filled into
// the loaded_grain the criterion sees (world frame); nodal loads only for sampled stresses.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/material.hpp"
#include "sbfdem/sbfem/stress.hpp"

namespace sbfdem::breakage {

class contact_buckets {
 public:
  // Every contact's force on each grain it touches (grain–grain contacts on both), in contact order.
  void gather(const std::vector<dem::contact<double>>& contacts) {
    clear();
    const auto add = [&](const dem::body_ref& b, const vec2& p, const vec2& f) {
      if (b.kind != dem::body_kind::grain) return;
      if (loads_.size() <= b.id) loads_.resize(b.id + 1);
      if (loads_[b.id].empty()) touched_.push_back(b.id);
      loads_[b.id].push_back({p, f});
    };
    for (const dem::contact<double>& c : contacts) {
      const vec2 f = c.force();
      add(c.first, c.point, f);
      add(c.second, c.point, -f);
    }
  }
  // The loads of grain `id` (none for a grain without contacts).
  const std::vector<contact_load<double>>& of(dem::grain_id id) const {
    static const std::vector<contact_load<double>> none;
    return id < loads_.size() ? loads_[id] : none;
  }
  void clear() {
    for (const dem::grain_id id : touched_) loads_[id].clear();
    touched_.clear();
  }

 private:
  std::vector<std::vector<contact_load<double>>> loads_;  // by grain id, world frame
  std::vector<dem::grain_id> touched_;                    // the ids with loads
};

// One thread's scratch of a grain check: the nodal loads (only for stress samples) and the loaded
// grain.
struct check_scratch {
  Eigen::VectorXd loads;
  std::vector<vec2> world;  // a grain's world vertices, when the host does not keep them
  loaded_grain<double> grain;
};

// What the criterion reads of a grain whatever gave its stress (contact sums here, a deformable
// grain's field in body/deformable.hpp): the world shape, the scaling centre, the size, the
// body-frame stresses `sp` rotated by `r`, plane strain's out-of-plane stress, and the contacts.
inline void fill_loaded_grain(loaded_grain<double>& lg, const dem::grain<double>& g, const std::vector<vec2>& world,
                              const vec2& centre, const stress_pair& sp, const mat2& r, const sbfem::material& material,
                              const std::vector<contact_load<double>>& contacts) {
  lg.id = g.id;
  lg.shape.assign_valid_ccw(world);
  lg.centre = centre;
  lg.size = geometry::equivalent_diameter(g.body_shape);
  lg.centre_stress = rotate_stress(sp.centre, r);
  lg.average_stress = rotate_stress(sp.average, r);
  lg.out_of_plane_stress.reset();
  if (material.condition == sbfem::plane::strain) {
    lg.out_of_plane_stress = material.poisson_ratio * (sp.centre[0] + sp.centre[1]);
  }
  lg.contacts = contacts;
}

// Stresses on the sector mid-lines from the displacements u = K^+ f (sbfem::sampled_stresses), at
// the criterion's sample levels: the nodal loads of the contacts (body frame, about `centre`) and
// their d'Alembert load are assembled for that. No levels (a criterion_variant holding a centre
// criterion): no samples, no work.
template <class Criterion>
void add_stress_samples(const Criterion& criterion, const dem::grain<double>& g, const vec2& centre, const mat2& r,
                        const std::vector<contact_load<double>>& contacts, const stress_element& e, check_scratch& s) {
  s.grain.samples.clear();
  const std::vector<double> levels = criterion.sample_levels();
  if (levels.empty()) return;
  const mat2 rt = r.transpose();
  s.loads.setZero(e.element.dof_count());
  for (const contact_load<double>& c : contacts) {
    add_point_load(e.element.mesh(), vec2(rt * (c.point - centre)), vec2(rt * c.force), s.loads, g.id);
  }
  add_dalembert_load(e, g.angular_velocity, s.loads);
  const Eigen::VectorXd u = e.element.flexibility() * s.loads;
  for (const sbfem::stress_sample& x : sbfem::sampled_stresses(e.element, u, levels)) {
    s.grain.samples.push_back({vec2(g.position + r * x.point), rotate_stress(x.stress, r)});
  }
}

// Grain `g` (world vertices `world`) on its S-element `e` under `contacts`: centre and average
// stress from the running sums of the contacts (body frame; add_contact, O(contacts), no nodal
// load vector) and their d'Alembert load, filled into s.grain (world frame), with the stress
// samples when `criterion` declares them (criterion.hpp). `material` gives the out-of-plane
// stress in plane strain.
template <class Criterion>
const loaded_grain<double>& load_grain(const dem::grain<double>& g, const std::vector<vec2>& world,
                                       const std::vector<contact_load<double>>& contacts, const stress_element& e,
                                       const sbfem::material& material, const Criterion& criterion, check_scratch& s) {
  const mat2 r = rotation(g.angle), rt = r.transpose();
  const vec2 centre = g.position + r * e.element.scaling_centre();
  contact_sums sums;
  for (const contact_load<double>& c : contacts) {
    add_contact(e, vec2(rt * (c.point - centre)), vec2(rt * c.force), sums, g.id);
  }
  const stress_pair sp = stress_from_contacts(e, sums, g.angular_velocity);
  loaded_grain<double>& lg = s.grain;
  fill_loaded_grain(lg, g, world, centre, sp, r, material, contacts);
  if constexpr (wants_stress_samples_v<Criterion>) add_stress_samples(criterion, g, centre, r, contacts, e, s);
  return lg;
}

}  // namespace sbfdem::breakage
