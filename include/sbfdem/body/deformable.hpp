#pragma once
// body::deformable, the deformable body model of the host (Traits::body_model, docs/method.md §5):
// every grain keeps its rigid motion (the host's, unchanged) and carries the deformation of its
// S-element in its co-rotating body frame (deformable_element.hpp, deformation_dynamics.hpp). The
// host calls the hooks below in its step (simulation.hpp, compiled out for body::rigid):
//   prepare        before a step: the elements of new grains (built once per grain)
//   first_half     after the rigid first half: the deformation's, and the deformed world polygon
//                  (the contact polygon: the displaced vertex nodes)
//   accelerate     after the contact gather: the contact forces as consistent nodal loads
//                  (breakage::add_point_load, §1.8), the deformation's accelerations
//   second_half    after the rigid second half
// and critical_step() is each grain's stable step 2/omega_max, which the host's one time-step
// owner (time_step.hpp) takes into the minimum; load_from_field is what the breakage model's
// criteria read of a grain (its field's stress). The grains' states are kept by id; the loops run
// serially in storage order (deterministic, the same for any threading policy).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/body/deformable_element.hpp"
#include "sbfdem/body/deformation_dynamics.hpp"
#include "sbfdem/body/mass_lumping.hpp"
#include "sbfdem/body/rigid.hpp"
#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/grain_stress.hpp"
#include "sbfdem/breakage/model_loads.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/sbfem/material.hpp"
#include "sbfdem/sbfem/stress.hpp"
#include "sbfdem/simulation/diagnostics.hpp"
#include "sbfdem/simulation/grain_store.hpp"

namespace sbfdem::body {

// The deformable model's parameters. `material` gives E, nu and plane stress or strain (its density
// is ignored: each grain's density is its own); the damping and the mesh are the same for every
// grain.
struct deformable_params {
  sbfem::material material{1e9, 0.25, 1.0, sbfem::plane::strain};
  body_discretisation discretisation{};
  rayleigh_damping damping{};
  mass_scheme mass = mass_scheme::consistent;  // docs/method.md §5.3: the lumped ones are wrong here
};

// Throws invalid_parameter naming the field ("body.material.youngs_modulus", ...).
inline void validate(const deformable_params& p) {
  sbfem::validate(p.material, "body.material");
  validate(p.discretisation);
  validate(p.damping);
}

class deformable {
 public:
  // One grain's deformable body: its element (shared by copies of the model) and state.
  struct grain_body {
    std::shared_ptr<const deformable_element> element;
    deformation_state state;
  };

  explicit deformable(deformable_params p = {}) : params_(std::move(p)) { validate(params_); }
  const deformable_params& params() const noexcept { return params_; }

  // The body of grain `id`, or nullptr before its first step.
  const grain_body* find(dem::grain_id id) const noexcept {
    return id < bodies_.size() && bodies_[id] ? &*bodies_[id] : nullptr;
  }
  // Sets grain `id`'s deformation (body frame; its rigid content is projected out), e.g. to start
  // it in a mode. Throws invalid_parameter for a grain without a body or a wrong size.
  void set_deformation(dem::grain_id id, const Eigen::Ref<const Eigen::VectorXd>& displacement,
                       const Eigen::Ref<const Eigen::VectorXd>& velocity) {
    grain_body& b = body_of(id);
    if (displacement.size() != b.element->dof_count() || velocity.size() != b.element->dof_count())
      throw invalid_parameter("set_deformation (grain " + std::to_string(id) + "): expected " +
                              std::to_string(b.element->dof_count()) + " dofs");
    b.state.displacement = displacement;
    b.state.velocity = velocity;
    b.element->project(b.state.displacement);
    b.element->project(b.state.velocity);
    changed_ = true;
  }
  // The centre stress of grain `id` from its displacements, in its body frame (tension positive):
  // D eps_c u (docs/method.md §1.7).
  voigt3<double> centre_stress(dem::grain_id id) const {
    const grain_body& b = body_at(id);
    return b.element->element.elasticity() * (b.element->element.centre_strain_map() * b.state.displacement);
  }

  // The same in the world frame of grain `g` (its pose rotates it).
  template <class S>
  voigt3<double> world_centre_stress(const dem::grain<S>& g) const {
    return breakage::rotate_stress(centre_stress(g.id), g.angle);
  }
  // The deformed boundary of grain `g` in the world frame: every boundary node of its element,
  // c + Q (X_i + u_i), counter-clockwise (with more than one linear element per edge, more points
  // than the contact polygon, which is the displaced vertex nodes). Replaces `out`'s contents.
  template <class S>
  void world_boundary(const dem::grain<S>& g, std::vector<vec2>& out) const {
    const grain_body& b = body_at(g.id);
    const mat2 r = rotation(g.angle);
    const Eigen::VectorXd& x = b.element->positions;
    const Eigen::VectorXd& u = b.state.displacement;
    out.clear();
    for (Eigen::Index i = 0; i < x.size() / 2; ++i)
      out.push_back(vec2(g.position + r * vec2(x.segment<2>(2 * i) + u.segment<2>(2 * i))));
  }

  // What a breakage criterion sees of grain `g` (docs/method.md §5.5): s.grain filled as
  // breakage::load_grain does for a rigid grain, with the stress of the S-element's own field from
  // the current displacements (centre D eps_c u, average: the Love formula of K u, samples on the
  // sector mid-lines at the criterion's levels), rotated into the world frame, and `contacts`
  // (world frame) for the split rules. The shape is the reference (undeformed) polygon at the
  // grain's pose: the children of a split are pieces of it, so their masses add up exactly. The
  // breakage model calls it for a deformable host (stress_breakage::load_into).
  template <class Criterion>
  const breakage::loaded_grain<double>& load_from_field(const dem::grain<double>& g,
                                                        const std::vector<breakage::contact_load<double>>& contacts,
                                                        const Criterion& criterion, breakage::check_scratch& s) const {
    const grain_body* b = find(g.id);
    if (!b)
      throw invalid_parameter("grain " + std::to_string(g.id) + " has no deformable body (before its first step?)");
    const sbfem::s_element& e = b->element->element;
    const Eigen::VectorXd& u = b->state.displacement;
    const mat2 r = rotation(g.angle);
    s.world.clear();
    for (const vec2& x : g.body_shape.vertices()) s.world.push_back(g.position + r * x);
    breakage::stress_pair sp;
    sp.centre = e.elasticity() * (e.centre_strain_map() * u);
    s.loads.noalias() = e.stiffness() * u;
    sp.average = sbfem::love_stress(e, s.loads);
    breakage::loaded_grain<double>& lg = s.grain;
    // The scaling centre is the centroid, the body frame's origin.
    breakage::fill_loaded_grain(lg, g, s.world, g.position, sp, r, params_.material, contacts);
    lg.samples.clear();
    if constexpr (breakage::wants_stress_samples_v<Criterion>) {
      const std::vector<double> levels = criterion.sample_levels();
      if (!levels.empty())
        for (const sbfem::stress_sample& x : sbfem::sampled_stresses(e, u, levels))
          lg.samples.push_back({vec2(g.position + r * x.point), breakage::rotate_stress(x.stress, r)});
    }
    return lg;
  }

  sbfdem::deformation_energy energy() const {
    sbfdem::deformation_energy e;
    for (const std::optional<grain_body>& b : bodies_) {
      if (!b) continue;
      e.strain += b->element->strain_energy(b->state.displacement);
      e.kinetic += b->element->kinetic_energy(b->state.velocity);
    }
    return e;
  }

  // ---- checkpoint (simulation/state.hpp, io/checkpoint_codec.hpp section "body") ------------
  // One grain's deformation as a checkpoint keeps it (body frame).
  struct saved_grain {
    dem::grain_id id = 0;
    std::vector<double> displacement, velocity, acceleration;
  };
  // Every built grain's deformation, by ascending id, and the energy released so far. The elements
  // are not kept: restore_state rebuilds them from the grains' shapes (a pure function: the same bits).
  struct state_type {
    std::vector<saved_grain> grains;
    double released_strain = 0, released_kinetic = 0;
  };
  state_type save_state() const {
    state_type s;
    for (std::size_t id = 0; id < bodies_.size(); ++id) {
      if (!bodies_[id]) continue;
      const deformation_state& d = bodies_[id]->state;
      const auto list = [](const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); };
      s.grains.push_back(
          {static_cast<dem::grain_id>(id), list(d.displacement), list(d.velocity), list(d.acceleration)});
    }
    s.released_strain = released_.strain;
    s.released_kinetic = released_.kinetic;
    return s;
  }
  // Replaces every grain's deformation by `s`'s, the elements rebuilt for the grains of `store`
  // (the host's restored store); all or nothing: throws invalid_parameter, this model unchanged, for
  // a grain not in the store, given twice, or whose sizes do not match its element.
  template <class S>
  void restore_state(const state_type& s, const grain_store<S>& store) {
    std::vector<std::optional<grain_body>> bodies;
    for (const saved_grain& x : s.grains) {
      const std::string who = "body state: grain " + std::to_string(x.id);
      if (!store.contains(x.id)) throw invalid_parameter(who + " is not in the grain store");
      if (bodies.size() <= x.id) bodies.resize(std::size_t(x.id) + 1);
      if (bodies[x.id]) throw invalid_parameter(who + " given twice");
      bodies[x.id] = build_body(store[store.index(x.id)]);
      deformation_state& d = bodies[x.id]->state;
      const std::size_t n = static_cast<std::size_t>(d.displacement.size());
      if (x.displacement.size() != n || x.velocity.size() != n || x.acceleration.size() != n)
        throw invalid_parameter(who + ": " + std::to_string(x.displacement.size()) + " dofs saved, its element has " +
                                std::to_string(n));
      const auto from = [n](const std::vector<double>& v) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(n)));
      };
      d.displacement = from(x.displacement);
      d.velocity = from(x.velocity);
      d.acceleration = from(x.acceleration);
      if (!d.displacement.allFinite() || !d.velocity.allFinite() || !d.acceleration.allFinite())
        throw invalid_parameter(who + ": a deformation that is not finite");
    }
    bodies_ = std::move(bodies);
    released_ = {s.released_strain, s.released_kinetic};
    loads_.clear();
    changed_ = true;
  }

  // ---- the host's hooks (simulation.hpp) ----------------------------------------------------
  // Builds the element of every grain of `store` without one; true when any was built.
  template <class S>
  bool prepare(const grain_store<S>& store) {
    bool built = false;
    for (std::size_t i = 0; i < store.size(); ++i) {
      const dem::grain<S>& g = store[i];
      if (find(g.id)) continue;
      if (bodies_.size() <= g.id) bodies_.resize(std::size_t(g.id) + 1);
      bodies_[g.id] = build_body(g);
      built = true;
    }
    if (built) changed_ = true;
    return built;
  }
  // The smallest stable step of the grains' elements with the model's damping
  // (damped_critical_step) and the grain that sets it (infinite without).
  std::pair<double, dem::grain_id> critical_step() const {
    if (!changed_) return critical_;
    critical_ = {std::numeric_limits<double>::infinity(), 0};
    for (std::size_t id = 0; id < bodies_.size(); ++id) {
      if (!bodies_[id]) continue;
      const double step = damped_critical_step(bodies_[id]->element->critical_step, params_.damping);
      if (step < critical_.first) critical_ = {step, static_cast<dem::grain_id>(id)};
    }
    changed_ = false;
    return critical_;
  }
  // A grain was removed: its body goes, its deformation energy is counted as released (a split's
  // children start undeformed, docs/method.md §5.5).
  void remove(dem::grain_id id) {
    if (id < bodies_.size() && bodies_[id]) {
      released_.strain += bodies_[id]->element->strain_energy(bodies_[id]->state.displacement);
      released_.kinetic += bodies_[id]->element->kinetic_energy(bodies_[id]->state.velocity);
      bodies_[id].reset();
    }
    changed_ = true;
  }
  // The deformation energy of the grains removed so far (splits and removals): with energy() and
  // the host's account, the conserved total.
  const sbfdem::deformation_energy& released_energy() const noexcept { return released_; }

  // The deformation's first half, then each grain's world polygon from its displaced vertex nodes;
  // `max_moved` is raised by the largest vertex displacement (the pair list's skin, approximate:
  // the displacement at the last rebuild is not subtracted).
  template <class S>
  void first_half(grain_store<S>& store, S dt, S& max_moved) {
    for (std::size_t i = 0; i < store.size(); ++i) {
      grain_body& b = body_of(store[i].id);
      body::first_half(b.state, dt);
      if (!b.state.displacement.allFinite())
        throw numerical_error("grain " + std::to_string(store[i].id) + ": its deformation became non-finite");
      const std::vector<int>& corners = b.element->corner_nodes;
      const Eigen::VectorXd& u = b.state.displacement;
      S extent = 0;
      for (const int k : corners) extent = std::max(extent, S(u.segment<2>(2 * k).norm()));
      store.update_world(
          i, [&](std::size_t v) { return point2<S>(u.segment<2>(2 * corners[v])); }, extent);
      max_moved = std::max(max_moved, store.moved_since_reference(i) + extent);
    }
  }

  // The contacts' forces as nodal loads on each grain they touch (body frame), then every grain's
  // deformation accelerations; the Rayleigh damping's dissipation is added to `energy`.
  template <class S>
  void accelerate(const grain_store<S>& store, const std::vector<dem::contact<S>>& contacts, S dt,
                  dem::energy_account<S>& energy) {
    if (loads_.size() < bodies_.size()) loads_.resize(bodies_.size());
    for (std::size_t i = 0; i < store.size(); ++i)
      loads_[store[i].id].setZero(body_at(store[i].id).element->dof_count());
    for (const dem::contact<S>& c : contacts) {
      const point2<S> f = c.force();
      add_load(store, c.first, c.point, f);
      add_load(store, c.second, c.point, point2<S>(-f));
    }
    for (std::size_t i = 0; i < store.size(); ++i) {
      const dem::grain<S>& g = store[i];
      grain_body& b = body_of(g.id);
      energy.dissipated_damping +=
          body::accelerate(*b.element, b.state, loads_[g.id], g.angular_velocity, params_.damping, dt, work_);
    }
  }
  // The deformation's second half.
  template <class S>
  void second_half(const grain_store<S>& store, S dt) {
    for (std::size_t i = 0; i < store.size(); ++i) body::second_half(body_of(store[i].id).state, dt);
  }

  // FNV-1a of `h` continued over every grain's displacements and velocities in storage order.
  template <class S>
  std::uint64_t hash(std::uint64_t h, const grain_store<S>& store) const {
    const auto mix = [&h](double x) {
      unsigned char bytes[sizeof(x)];
      std::memcpy(bytes, &x, sizeof(x));
      for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    };
    for (std::size_t i = 0; i < store.size(); ++i) {
      const grain_body* b = find(store[i].id);
      if (!b) continue;
      for (Eigen::Index k = 0; k < b->state.displacement.size(); ++k)
        mix(b->state.displacement(k)), mix(b->state.velocity(k));
    }
    return h;
  }

 private:
  const grain_body& body_at(dem::grain_id id) const {
    if (id >= bodies_.size() || !bodies_[id])
      throw invalid_parameter("grain " + std::to_string(id) + " has no deformable body (before its first step?)");
    return *bodies_[id];
  }
  grain_body& body_of(dem::grain_id id) { return const_cast<grain_body&>(std::as_const(*this).body_at(id)); }
  // Grain g's element (of the model's material with the grain's density), undeformed and at rest.
  template <class S>
  grain_body build_body(const dem::grain<S>& g) const {
    sbfem::material m = params_.material;
    m.density = g.density;
    const std::string label = "grain " + std::to_string(g.id);
    auto e = std::make_shared<const deformable_element>(
        make_deformable_element(g.body_shape, m, params_.discretisation, params_.mass, label));
    return grain_body{e, deformation_state::at_rest(e->dof_count())};
  }
  template <class S>
  void add_load(const grain_store<S>& store, const dem::body_ref& who, const point2<S>& point, const point2<S>& force) {
    if (who.kind != dem::body_kind::grain) return;
    const dem::grain<S>& g = store[store.index(who.id)];
    const grain_body& b = body_at(g.id);
    const mat2 rt = rotation(g.angle).transpose();
    breakage::add_point_load(b.element->element.mesh(), vec2(rt * (point - g.position)), vec2(rt * force), loads_[g.id],
                             g.id);
  }

  deformable_params params_;
  std::vector<std::optional<grain_body>> bodies_;  // by grain id
  std::vector<Eigen::VectorXd> loads_;             // by grain id: the nodal loads of this evaluation
  deformation_scratch work_;
  sbfdem::deformation_energy released_;
  mutable std::pair<double, dem::grain_id> critical_{std::numeric_limits<double>::infinity(), 0};
  mutable bool changed_ = true;
};

}  // namespace sbfdem::body
