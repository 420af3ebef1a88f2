#pragma once
// basic_simulation<Traits>: the DEM host. Rigid convex grains, walls, gravity; SI units per unit
// thickness. A step is a short pipeline, read top to bottom in step() as Box2D's b2World::Step,
// over parts that own their state:
//   integrate the first half: walls move, grains drift    wall_set.hpp, grain_integration.hpp
//   update the pairs (broad phase when needed)             pair_list.hpp
//   evaluate the contacts, one result per pair,            contact_pass.hpp: contact_evaluation.hpp,
//   and gather the results in a fixed order                contact_gather.hpp
//   accelerate, integrate the second half                  grain_integration.hpp
//   account the walls' work                                diagnostics.hpp
//   breakage hook (compiled out for no_breakage), observers.
// Deformable grains (Traits::body_model = body::deformable, body/deformable.hpp) add their
// deformation's half steps and loads to the integration stages; body::rigid compiles them out.
// The loops over grains and pairs run under the traits' threading policy (Traits::threads,
// parallel/serial_threads.hpp): each item writes only its own slot, and every sum is taken
// afterwards in list order, so the results are bitwise the same for any number of threads.
// The grains live in grain_store.hpp, the stable time step in time_step.hpp; energy, momenta and
// the state hash are diagnostics.hpp's; save_state()'s value and its checks are state.hpp's.
//
//   sbfdem::simulation sim(sbfdem::default_simulation_params());
//   auto id = sim.add_grain(polygon, 2650.0);
//   sim.add_half_plane({0, 0}, {1, 0});   // a floor, grains above it
//   for (int i = 0; i < 1000; ++i) sim.step();
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/contact_model.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/integrator.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/contact_pass.hpp"
#include "sbfdem/simulation/diagnostics.hpp"
#include "sbfdem/simulation/grain_integration.hpp"
#include "sbfdem/simulation/grain_store.hpp"
#include "sbfdem/simulation/observers.hpp"
#include "sbfdem/simulation/pair_list.hpp"
#include "sbfdem/simulation/params.hpp"
#include "sbfdem/simulation/state.hpp"
#include "sbfdem/simulation/time_step.hpp"
#include "sbfdem/simulation/traits.hpp"
#include "sbfdem/simulation/wall_set.hpp"

namespace sbfdem {

template <class Traits>
class basic_simulation {
 public:
  using traits_type = Traits;
  using scalar_type = typename Traits::scalar_type;
  using broad_phase_type = typename Traits::broad_phase;
  using contact_law_type = typename Traits::contact_law;
  using friction_type = typename Traits::friction;
  using damping_type = typename Traits::damping;
  using integrator_type = typename Traits::integrator;
  using breakage_model = typename Traits::breakage_model;
  using profiler_type = profiler_t<Traits>;
  using threads_type = threads_t<Traits>;
  using body_model_type = body_model_t<Traits>;  // body/rigid.hpp; compiled out for body::rigid
  static constexpr bool deformable = body::is_deformable_v<body_model_type>;
  using S = scalar_type;
  using vector_type = point2<S>;
  using polygon_type = geometry::convex_polygon<S>;
  using grain_type = dem::grain<S>;
  using wall_type = dem::wall<S>;
  using contact_type = dem::contact<S>;
  using params_type = simulation_params_for<Traits>;
  using contact_model_type = typename params_type::contact_model_type;
  using grain_id = dem::grain_id;
  using wall_id = dem::wall_id;

  static_assert(std::is_floating_point_v<S>, "Traits::scalar_type must be a floating-point type");
  static_assert(dem::is_broad_phase_v<broad_phase_type, S>,
                "Traits::broad_phase needs find_pairs(const std::vector<dem::aabb<S>>&, "
                "std::vector<dem::index_pair>&)");
  static_assert(dem::check_contact_model<contact_model_type, S>());
  static_assert(is_detected_v<dem::first_half_t, integrator_type, S> &&
                    is_detected_v<dem::second_half_t, integrator_type, S> &&
                    is_detected_v<dem::velocity_estimate_t, integrator_type, S>,
                "Traits::integrator needs first_half(grain&, dt), second_half(grain&, dt) and "
                "velocity_estimate(const grain&, dt)");

  explicit basic_simulation(const params_type& p = params_type{}, breakage_model b = breakage_model{},
                            body_model_type body = body_model_type{})
      : params_(p), breakage_(std::move(b)), body_(std::move(body)) {}

  // ---- parameters, time, counters -------------------------------------------------------
  params_type& params() noexcept { return params_; }
  const params_type& params() const noexcept { return params_; }
  S time() const noexcept { return time_; }
  const simulation_stats& stats() const noexcept { return stats_; }
  breakage_model& breakage() noexcept { return breakage_; }
  const breakage_model& breakage() const noexcept { return breakage_; }
  observer_lists<basic_simulation, S>& observers() noexcept { return observers_; }
  profiler_type& profiler() noexcept { return profiler_; }
  // The threading policy (e.g. parallel::openmp_threads::threads, the thread count).
  threads_type& threads() noexcept { return threads_; }
  const threads_type& threads() const noexcept { return threads_; }
  // The body model (body::deformable: the grains' deformations, their centre stresses).
  body_model_type& body() noexcept { return body_; }
  const body_model_type& body() const noexcept { return body_; }

  // ---- grains ---------------------------------------------------------------------------
  // Adds a grain given in world coordinates; it is stored once in its body frame about the
  // centroid. density [kg/m^3], velocity [m/s], angular_velocity [rad/s]. Returns a stable id.
  grain_id add_grain(const polygon_type& world_shape, S density, int material_id = 0,
                     const vector_type& velocity = vector_type::Zero(), S angular_velocity = 0) {
    const std::string where = "add_grain (grain " + std::to_string(store_.next_id()) + ")";
    const grain_id id = store_.add(new_grain(world_shape, density, material_id, velocity, angular_velocity, where));
    structure_changed();
    ++stats_.grains_added;
    for (const auto& f : observers_.grain_added) f(*this, id);
    return id;
  }

  // Removes a grain; its id is never reused. Throws invalid_parameter for an unknown id.
  void remove_grain(grain_id id) {
    store_.remove(id);
    if constexpr (deformable) body_.remove(id);
    structure_changed();
    ++stats_.grains_removed;
    for (const auto& f : observers_.grain_removed) f(*this, id);
  }

  // Replaces a grain by children given in world coordinates (a split): each child moves with the
  // parent's rigid motion, v_i = v + ω × (c_i − c), ω_i = ω, so linear and angular momentum are
  // kept; each contact's history goes to the child containing the contact point. When the children
  // lower the stable limit below Δt, Δt is lowered to it (time_step.hpp) and
  // stats().time_step_reductions counts it. Observers see the removal, each addition, then
  // grain_replaced(parent, children).
  std::vector<grain_id> replace_grain(grain_id parent_id, const std::vector<polygon_type>& children) {
    const grain_type parent = grain(parent_id);
    if (children.empty())
      throw invalid_parameter("replace_grain (grain " + std::to_string(parent_id) +
                              "): no children given (use remove_grain to delete a grain)");
    std::vector<grain_id> ids;
    remove_grain(parent_id);
    for (const polygon_type& c : children) {
      const vector_type r = geometry::centroid(c) - parent.position;
      ids.push_back(add_grain(c, parent.density, parent.material_id,
                              parent.velocity + parent.angular_velocity * perp<S>(r), parent.angular_velocity));
    }
    pairs_.hand_over(parent_id, ids, store_);
    // A split may lower the stable limit: Δt follows it (a fixed Δt too), counted (time_step.hpp).
    prepare_bodies();
    if (time_step_.after_split(params_, store_.grains(), body_bound())) ++stats_.time_step_reductions;
    for (const auto& f : observers_.grain_replaced) f(*this, parent_id, ids);
    return ids;
  }

  bool contains(grain_id id) const noexcept { return store_.contains(id); }
  const grain_type& grain(grain_id id) const { return store_[store_.index(id)]; }
  // Every grain, in storage order (which changes when grains are removed; ids do not).
  const std::vector<grain_type>& grains() const noexcept { return store_.grains(); }
  std::size_t grain_count() const noexcept { return store_.size(); }
  // World-frame vertices (counter-clockwise) after the last step.
  const std::vector<vector_type>& world_vertices(grain_id id) const { return store_.world(store_.index(id)); }
  polygon_type world_polygon(grain_id id) const { return polygon_type::from_valid_ccw(world_vertices(id)); }
  void set_velocity(grain_id id, const vector_type& v, S angular_velocity) {
    grain_type& g = store_[store_.index(id)];
    if (!v.allFinite() || !std::isfinite(angular_velocity))
      throw invalid_parameter("set_velocity (grain " + std::to_string(id) + "): not finite");
    g.velocity = v;
    g.angular_velocity = angular_velocity;
  }
  // A body force [N/m] and torque [N] kept on the grain until changed.
  void set_external_force(grain_id id, const vector_type& f, S torque = 0) {
    grain_type& g = store_[store_.index(id)];
    g.external_force = f;
    g.external_torque = torque;
    forces_valid_ = false;
  }

  // ---- walls (wall_set.hpp) ------------------------------------------------------------
  // An infinite wall through a and b, solid on the right of a -> b (grains on the left).
  wall_id add_half_plane(const vector_type& a, const vector_type& b,
                         const vector_type& velocity = vector_type::Zero()) {
    return add_wall(a, b, dem::wall_kind::half_plane, velocity);
  }
  // A finite wall from a to b: the solid is the half-strip right of a -> b between a and b.
  wall_id add_segment(const vector_type& a, const vector_type& b, const vector_type& velocity = vector_type::Zero()) {
    return add_wall(a, b, dem::wall_kind::segment, velocity);
  }
  const std::vector<wall_type>& walls() const noexcept { return walls_.all(); }
  const wall_type& wall(wall_id id) const { return walls_[id]; }
  // Prescribed velocity [m/s] (switches a servo wall back to velocity control).
  void set_wall_velocity(wall_id id, const vector_type& v) { walls_.set_velocity(id, v); }
  // Moves a wall between steps (its work is not counted; prefer velocities for that).
  void set_wall_position(wall_id id, const vector_type& a, const vector_type& b) {
    walls_.set_position(id, a, b);
    forces_valid_ = false;
  }
  // Servo control towards a target normal stress (see dem::servo_params).
  void set_servo(wall_id id, const dem::servo_params<S>& s) { walls_.set_servo(id, s); }
  // Coulomb friction coefficient of one wall (0: frictionless platens); negative:
  // params().contact.friction's.
  void set_wall_friction(wall_id id, S mu) { walls_[id].friction_coefficient = mu; }
  // The length over which a servo wall's force acts [m] (e.g. the specimen's current width).
  void set_servo_length(wall_id id, S length) { walls_.set_servo_length(id, length); }

  // ---- contacts, energy, state ----------------------------------------------------------
  // Every active contact after the last step or update_forces() (grain–grain and grain–wall).
  const std::vector<contact_type>& contacts() const noexcept { return contacts_; }
  // Evaluates contacts, forces and accelerations at the current state without advancing time
  // (step() does it when needed; call it to read contacts() or energy() before the first step).
  void update_forces() { evaluate_forces(S(0)); }
  // Kinetic energy now; elastic energy as of the last force evaluation; work and dissipation
  // accumulated since the start.
  dem::energy_account<S> energy() const { return with_kinetic_energy(energy_, store_.grains()); }
  // The deformable grains' strain and deformation kinetic energy (zero for rigid grains).
  deformation_energy body_energy() const {
    if constexpr (deformable) return body_.energy();
    return {};
  }
  vector_type linear_momentum() const { return sbfdem::linear_momentum(store_.grains()); }
  // About the origin.
  S angular_momentum() const { return sbfdem::angular_momentum(store_.grains()); }
  // FNV-1a over the bits of every grain and wall state and the time (diagnostics.hpp).
  // With deformable grains, their displacements and velocities too.
  std::uint64_t state_hash() const {
    const std::uint64_t h = sbfdem::state_hash(time_, store_.grains(), walls_.all());
    if constexpr (deformable) return body_.hash(h, store_);
    return h;
  }

  // ---- time step (time_step.hpp: the host alone sets Δt) -----------------------------------
  // min over grains of 2 sqrt(m_eff / k) and, for deformable grains (built at their first step), of
  // their S-elements' 2 / omega_max; infinite when there are no grains.
  S critical_time_step() const { return time_step_.critical(store_.grains(), params_.contact, body_bound()).first; }
  // The critical step the grain `world_shape` of `density` would have if it were added (the same
  // formula), so that a caller can check a grain before adding it.
  S critical_time_step(const polygon_type& world_shape, S density) const {
    return time_step_guard<S>::critical_step(grain_at_rest(world_shape, density), params_.contact);
  }
  // The largest Δt the host accepts now: time_step_safety x critical_time_step().
  S time_step_limit() const { return time_step_.limit(params_, store_.grains(), body_bound()); }
  // The limit if the grains `shapes` of `density` were added (breakage asks it before a split).
  S time_step_limit_with(const std::vector<polygon_type>& shapes, S density) const {
    S limit = time_step_limit();
    for (const polygon_type& p : shapes)
      limit = std::min(limit, S(params_.time_step_safety) * critical_time_step(p, density));
    return limit;
  }
  // Sets Δt before a step: the limit when auto_time_step is set; else throws numerical_error naming
  // the limiting grain when the fixed Δt exceeds the limit.
  void check_time_step() {
    prepare_bodies();
    time_step_.before_step(params_, store_.grains(), body_bound());
  }

  // ---- checkpoint (simulation/state.hpp; files: io/checkpoint.hpp) ------------------------
  using state_type = simulation_state<S, params_type, model_state_t<breakage_model>, model_state_t<body_model_type>>;
  // Everything a resumed run needs to continue bit for bit.
  state_type save_state() const {
    state_type s{params_,       time_,        max_moved_,    forces_valid_, stats_, energy_,
                 store_.save(), walls_.all(), pairs_.save(), contacts_,     {},     {}};
    if constexpr (has_model_state_v<breakage_model>) s.breakage = breakage_.save_state();
    if constexpr (deformable) s.body = body_.save_state();
    return s;
  }
  // Replaces the whole state by `s`, all or nothing: every part is checked and built aside first
  // (invalid_parameter for an inconsistent state, this simulation unchanged). The breakage model
  // keeps its configuration (criterion, split rule, parameters) and takes the saved counters; the
  // body model keeps its parameters and takes the saved deformations.
  void restore_state(state_type s) {
    simulation_parts<S> parts = restore_parts(s);
    body_model_type body = body_;  // the configuration kept, the deformations restored aside
    if constexpr (deformable) body.restore_state(s.body, parts.grains);
    // The model checks its state before it changes anything (and the parts above are aside).
    if constexpr (has_model_state_v<breakage_model>) breakage_.restore_state(std::move(s.breakage));
    params_ = std::move(s.params);
    body_ = std::move(body);
    store_ = std::move(parts.grains);
    pairs_ = std::move(parts.pairs);
    walls_ = std::move(parts.walls);
    contacts_ = std::move(s.contacts);
    stats_ = s.stats;
    energy_ = s.energy;
    time_ = s.time;
    max_moved_ = s.max_moved;
    forces_valid_ = s.forces_valid;
    time_step_.invalidate();  // the narrow-phase scratch is sized at each evaluation (contact_pass)
  }

  // ---- stepping -------------------------------------------------------------------------
  void step() {
    check_time_step();
    const S dt = params_.time_step;
    if (!forces_valid_) evaluate_forces(S(0));  // the first step, or after a change between steps
    integrate_first_half(dt);                   // walls move, grains drift
    update_pairs();                             // the broad phase, when one may have left its skin
    evaluate_contacts(dt);                      // one result per pair, gathered in list order
    // body damping, accelerations; contact observers. With nothing to run between the two (rigid
    // grains, no contact observer), the second half of the step in the same pass over the grains.
    const bool one_pass = !deformable && observers_.contact.empty();
    accelerate(dt, one_pass);
    if (!one_pass) integrate_second_half(dt);
    add_wall_work(energy_, walls_.all(), walls_.forces_before(), dt);  // account the walls' work
    time_ += dt;
    ++stats_.steps;
    if constexpr (!std::is_same_v<breakage_model, no_breakage>) breakage_.after_step(*this);
    for (const auto& f : observers_.step) f(*this);
  }
  void run(std::size_t steps) {
    for (std::size_t i = 0; i < steps; ++i) step();
  }

 private:
  params_type params_;
  breakage_model breakage_;
  body_model_type body_;
  broad_phase_type broad_phase_{};
  integrator_type integrator_{};
  profiler_type profiler_{};
  threads_type threads_{};
  observer_lists<basic_simulation, S> observers_{};
  simulation_stats stats_{};
  dem::energy_account<S> energy_{};  // work and dissipation so far; elastic energy of the last evaluation
  grain_store<S> store_;
  pair_list<S> pairs_;
  time_step_guard<S> time_step_;
  wall_set<S> walls_;
  grain_integration<S> integration_;  // the grains' motions and per-grain terms of a pass
  contact_pass<S> contact_pass_;      // per-thread scratch, per-pair results
  std::vector<contact_type> contacts_;
  S time_ = 0;
  S max_moved_ = 0;  // the most any grain may have moved since the last pair rebuild
  bool forces_valid_ = false;

  // The deformable grains' elements, built for new grains (a rigid scene: nothing).
  void prepare_bodies() {
    if constexpr (deformable)
      if (body_.prepare(store_)) time_step_.invalidate();
  }
  typename time_step_guard<S>::body_bound body_bound() const {
    if constexpr (deformable) return body_.critical_step();
    return time_step_guard<S>::no_body_bound;
  }

  void structure_changed() {
    pairs_.invalidate();
    time_step_.invalidate();
    forces_valid_ = false;
  }
  wall_id add_wall(const vector_type& a, const vector_type& b, dem::wall_kind kind, const vector_type& velocity) {
    forces_valid_ = false;
    return walls_.add(a, b, kind, velocity);
  }

  // The force evaluation alone (update_forces, or before the first step).
  void evaluate_forces(S dt) {
    prepare_bodies();
    integration_.motions_now(store_, integrator_, dt);
    update_pairs();
    evaluate_contacts(dt);
    accelerate(dt);
  }

  // Walls move (a servo wall at the velocity of its current stress); grains take the first half
  // of the integrator's step, with the work of gravity and of the user forces over it, and their
  // motion for the force evaluation.
  void integrate_first_half(S dt) {
    profiler_.begin(dem::stage::integration);
    walls_.advance(dt);
    integration_.first_half(store_, integrator_, threads_, params_.gravity, dt, time_, energy_, max_moved_);
    if constexpr (deformable) body_.first_half(store_, dt, max_moved_);  // the deformed world polygons
    profiler_.end(dem::stage::integration);
  }

  // A new candidate list when a grain or a wall may have left its skin or grains changed.
  void update_pairs() {
    if (!pairs_.stale(max_moved_, walls_.all())) return;
    profiler_.begin(dem::stage::broad_phase);
    pairs_.rebuild(store_, broad_phase_, params_.skin, walls_.all());
    max_moved_ = 0;
    ++stats_.broad_phase_rebuilds;
    stats_.candidate_pairs = pairs_.grain_pairs().size();
    profiler_.end(dem::stage::broad_phase);
  }

  // Gravity and the user forces, then every pair evaluated on its own and the results gathered in
  // list order (contact_pass.hpp): grain pairs, then the grains near each wall.
  void evaluate_contacts(S dt) {
    contact_pass_.prepare(threads_, store_);
    energy_.elastic_normal = energy_.elastic_tangential = 0;
    profiler_.begin(dem::stage::grain_contacts);
    stats_.narrow_phase_tests += pairs_.grain_pairs().size();
    contact_pass_.grain_pairs(params_.contact, threads_, store_, integration_.motions(), pairs_, params_.gravity, dt,
                              energy_, contacts_);
    profiler_.end(dem::stage::grain_contacts);
    profiler_.begin(dem::stage::wall_contacts);
    contact_pass_.wall_pairs(params_.contact, threads_, store_, walls_.all(), integration_.motions(), pairs_, dt,
                             energy_, contacts_);
    profiler_.end(dem::stage::wall_contacts);
    stats_.contacts = contacts_.size();
    stats_.engulfed_contacts = contact_pass_.engulfed_contacts();
    stats_.engulfed_pushes += stats_.engulfed_contacts;
  }

  // Each grain's body damping and accelerations (grain_integration.hpp), and the second half of
  // its step when `then_second_half`: the force evaluation is complete, and the contact observers
  // see every contact.
  void accelerate(S dt, bool then_second_half = false) {
    profiler_.begin(dem::stage::integration);
    integration_.accelerate(store_.grains(), threads_, params_.contact.damping, dt, energy_,
                            then_second_half ? &integrator_ : nullptr);
    if constexpr (deformable) body_.accelerate(store_, contacts_, dt, energy_);  // the contacts as nodal loads
    profiler_.end(dem::stage::integration);
    ++stats_.force_evaluations;
    forces_valid_ = true;
    if (!observers_.contact.empty())
      for (const contact_type& c : contacts_)
        for (const auto& f : observers_.contact) f(*this, c);
  }

  void integrate_second_half(S dt) {
    profiler_.begin(dem::stage::integration);
    integration_.second_half(store_.grains(), integrator_, threads_, dt);
    if constexpr (deformable) body_.second_half(store_, dt);
    profiler_.end(dem::stage::integration);
  }
};

// The default simulation: cell grid, area penalty, Coulomb spring, no damping, velocity Verlet.
using simulation = basic_simulation<default_traits<>>;

}  // namespace sbfdem
