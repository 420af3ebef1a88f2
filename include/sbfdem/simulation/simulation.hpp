#pragma once
// basic_simulation<Traits>: the DEM host. Rigid convex grains, walls, gravity; SI units per unit
// thickness. A step is a short pipeline, read top to bottom in step() as Box2D's b2World::Step,
// over parts that own their state:
//   integrate the first half: walls move, grains drift    wall_set.hpp, grain_store.hpp
//   update the pairs (broad phase when needed)             pair_list.hpp
//   evaluate the contacts, one result per pair,            contact_evaluation.hpp, dem/pair_contact.hpp
//   and gather the results in a fixed order                contact_gather.hpp
//   integrate the second half, account the walls' work     diagnostics.hpp
//   breakage hook (compiled out for no_breakage), observers.
// The loops over grains and pairs run under the traits' threading policy (Traits::threads,
// parallel/serial_threads.hpp): each item writes only its own slot, and every sum is taken
// afterwards in list order, so the results are bitwise the same for any number of threads.
// The stable time step belongs to time_step.hpp; energy, momenta and the state hash to
// diagnostics.hpp.
//
//   sbfdem::simulation sim(sbfdem::default_simulation_params());
//   auto id = sim.add_grain(polygon, 2650.0);
//   sim.add_half_plane({0, 0}, {1, 0});   // a floor, grains above it
//   for (int i = 0; i < 1000; ++i) sim.step();
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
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
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/dem/wall.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/simulation/contact_evaluation.hpp"
#include "sbfdem/simulation/contact_gather.hpp"
#include "sbfdem/simulation/diagnostics.hpp"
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

  explicit basic_simulation(const params_type& p = params_type{}, breakage_model b = breakage_model{})
      : params_(p), breakage_(std::move(b)) {}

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

  // ---- grains ---------------------------------------------------------------------------
  // Adds a grain given in world coordinates; it is stored once in its body frame about the
  // centroid. density [kg/m^3], velocity [m/s], angular_velocity [rad/s]. Returns a stable id.
  grain_id add_grain(const polygon_type& world_shape, S density, int material_id = 0,
                     const vector_type& velocity = vector_type::Zero(), S angular_velocity = 0) {
    const std::string where = "add_grain (grain " + std::to_string(store_.next_id()) + ")";
    if (!(density > 0) || !std::isfinite(density))
      throw invalid_parameter(where + ": density must be positive and finite, got " + num(density));
    if (world_shape.size() < 3) throw invalid_polygon(where + ": fewer than 3 vertices");
    if (!velocity.allFinite() || !std::isfinite(angular_velocity))
      throw invalid_parameter(where + ": velocity not finite");
    grain_type g = grain_at_rest(world_shape, density);
    g.velocity = velocity;
    g.angular_velocity = angular_velocity;
    g.material_id = material_id;
    if (!(g.mass > 0)) throw invalid_polygon(where + ": zero or negative area");
    const grain_id id = store_.add(std::move(g));
    structure_changed();
    ++stats_.grains_added;
    for (const auto& f : observers_.grain_added) f(*this, id);
    return id;
  }

  // Removes a grain; its id is never reused. Throws invalid_parameter for an unknown id.
  void remove_grain(grain_id id) {
    store_.remove(id);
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
    if (time_step_.after_split(params_, store_.grains())) ++stats_.time_step_reductions;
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
  vector_type linear_momentum() const { return sbfdem::linear_momentum(store_.grains()); }
  // About the origin.
  S angular_momentum() const { return sbfdem::angular_momentum(store_.grains()); }
  // FNV-1a over the bits of every grain and wall state and the time (diagnostics.hpp).
  std::uint64_t state_hash() const { return sbfdem::state_hash(time_, store_.grains(), walls_.all()); }

  // ---- time step (time_step.hpp: the host alone sets Δt) -----------------------------------
  // min over grains of 2 sqrt(m_eff / k); infinite when there are no grains.
  S critical_time_step() const { return time_step_.critical(store_.grains(), params_.contact).first; }
  // The critical step the grain `world_shape` of `density` would have if it were added (the same
  // formula), so that a caller can check a grain before adding it.
  S critical_time_step(const polygon_type& world_shape, S density) const {
    return time_step_guard<S>::critical_step(grain_at_rest(world_shape, density), params_.contact);
  }
  // The largest Δt the host accepts now: time_step_safety x critical_time_step().
  S time_step_limit() const { return time_step_.limit(params_, store_.grains()); }
  // The limit if the grains `shapes` of `density` were added (breakage asks it before a split).
  S time_step_limit_with(const std::vector<polygon_type>& shapes, S density) const {
    S limit = time_step_limit();
    for (const polygon_type& p : shapes)
      limit = std::min(limit, S(params_.time_step_safety) * critical_time_step(p, density));
    return limit;
  }
  // Sets Δt before a step: the limit when auto_time_step is set; else throws numerical_error naming
  // the limiting grain when the fixed Δt exceeds the limit.
  void check_time_step() { time_step_.before_step(params_, store_.grains()); }

  // ---- checkpoint (simulation/state.hpp; files: io/checkpoint.hpp) ------------------------
  using state_type = simulation_state<S, params_type, model_state_t<breakage_model>>;
  // Everything a resumed run needs to continue bit for bit.
  state_type save_state() const {
    state_type s{params_,       time_,        max_moved_,    forces_valid_, stats_, energy_,
                 store_.save(), walls_.all(), pairs_.save(), contacts_,     {}};
    if constexpr (has_model_state_v<breakage_model>) s.breakage = breakage_.save_state();
    return s;
  }
  // Replaces the whole state by `s`, all or nothing: every part is checked and built aside first
  // (invalid_parameter for an inconsistent state, this simulation unchanged). The breakage model
  // keeps its configuration (criterion, split rule, parameters) and takes the saved counters.
  void restore_state(state_type s) {
    grain_store<S> store;
    store.restore(std::move(s.grains));
    pair_list<S> pairs;
    pairs.restore(std::move(s.pairs), store.size());
    wall_set<S> walls;
    walls.restore(std::move(s.walls));
    // The model checks its state before it changes anything (and the parts above are aside).
    if constexpr (has_model_state_v<breakage_model>) breakage_.restore_state(std::move(s.breakage));
    params_ = std::move(s.params);
    store_ = std::move(store);
    pairs_ = std::move(pairs);
    walls_ = std::move(walls);
    contacts_ = std::move(s.contacts);
    stats_ = s.stats;
    energy_ = s.energy;
    time_ = s.time;
    max_moved_ = s.max_moved;
    forces_valid_ = s.forces_valid;
    time_step_.invalidate();  // the narrow-phase scratch is sized at each evaluation (prepare_scratch)
  }

  // ---- stepping -------------------------------------------------------------------------
  void step() {
    check_time_step();
    const S dt = params_.time_step;
    if (!forces_valid_) evaluate_forces(S(0));
    integrate_first_half(dt);
    update_pairs();
    evaluate_and_gather(dt);
    integrate_second_half(dt);
    add_wall_work(energy_, walls_.all(), walls_.forces_before(), dt);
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
  std::vector<dem::body_motion<S>> motions_;                          // by dense grain index, for this evaluation
  std::vector<dem::contact_result<S>> grain_results_, wall_results_;  // one per pair
  std::vector<contact_type> contacts_;
  std::vector<dem::overlap_scratch<S>> scratch_;  // one per thread
  std::vector<S> grain_terms_;                    // per-grain terms of this pass, summed in grain order afterwards
  // On one thread, grain pairs evaluated before their results are gathered: few enough that the
  // results stay in the L1 cache. Measured on the DEM pile (bench_dem step/1000, callgrind, D1
  // misses): 72.7e6 (8), 73.5e6 (16), 75.7e6 (32), 80.1e6 (64) and 89.4e6 (all at once); 16 has
  // the fewest instructions of the first three. On more threads every pair is evaluated first.
  static constexpr std::size_t evaluation_block = 16;
  // The blocks the threads share (parallel/serial_threads.hpp): pairs and grains.
  static constexpr std::size_t pair_block = 256, grain_block = 512;
  S time_ = 0;
  S max_moved_ = 0;  // the most any grain may have moved since the last pair rebuild
  bool forces_valid_ = false;

  static std::string num(S x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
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
    grain_motions(store_, integrator_, dt, motions_);
    update_pairs();
    evaluate_and_gather(dt);
  }

  // Walls move (a servo wall at the velocity of its current stress); grains take the first half
  // of the integrator's step, with the work of gravity and of the user forces over it, and their
  // motion for the force evaluation (in the same pass over the grains; the work terms are summed
  // in grain order afterwards).
  void integrate_first_half(S dt) {
    profiler_.begin(dem::stage::integration);
    walls_.advance(dt);
    const std::size_t n = store_.size();
    motions_.resize(n);
    grain_terms_.resize(3 * n);  // per grain: work of gravity, of the user forces, distance moved
    threads_.for_blocks(n, grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        grain_type& g = store_[i];
        const vector_type x0 = g.position;
        const S a0 = g.angle;
        integrator_.first_half(g, dt);
        if (!g.position.allFinite() || !std::isfinite(g.angle))
          throw numerical_error("grain " + std::to_string(g.id) + ": position became non-finite at t = " + num(time_));
        grain_terms_[3 * i] = g.mass * params_.gravity.dot(g.position - x0);
        grain_terms_[3 * i + 1] = g.external_force.dot(g.position - x0) + g.external_torque * (g.angle - a0);
        store_.update_world(i);
        grain_terms_[3 * i + 2] = store_.moved_since_reference(i);
        motions_[i] = motion_of(g, integrator_, dt);
      }
    });
    S work_g(0), work_x(0);
    for (std::size_t i = 0; i < n; ++i) {
      work_g += grain_terms_[3 * i];
      work_x += grain_terms_[3 * i + 1];
      max_moved_ = std::max(max_moved_, grain_terms_[3 * i + 2]);
    }
    energy_.work_gravity += work_g;
    energy_.work_external += work_x;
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

  // Every pair evaluated on its own (contact_evaluation.hpp), the results gathered in list order
  // (contact_gather.hpp): grain pairs (on one thread a block at a time), then the grains near each
  // wall; then the grains accelerate.
  void evaluate_and_gather(S dt) {
    std::vector<grain_type>& grains = store_.grains();
    const std::size_t thread_count = prepare_scratch();
    threads_.for_blocks(grains.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        grains[i].force = grains[i].mass * params_.gravity + grains[i].external_force;
        grains[i].torque = grains[i].external_torque;
      }
    });
    contacts_.clear();
    energy_.elastic_normal = energy_.elastic_tangential = 0;
    profiler_.begin(dem::stage::grain_contacts);
    auto& pairs = pairs_.grain_pairs();
    stats_.narrow_phase_tests += pairs.size();
    if (thread_count == 1) {
      grain_results_.resize(evaluation_block);
      for (std::size_t b = 0; b < pairs.size(); b += evaluation_block) {
        const std::size_t e = std::min(pairs.size(), b + evaluation_block);
        evaluate_grain_pairs(params_.contact, store_, motions_, pairs, b, e, scratch_[0], dt, grain_results_.data());
        gather_grain_pairs(pairs, b, e, grain_results_.data(), grains, energy_, contacts_);
      }
    } else {
      grain_results_.resize(pairs.size());
      threads_.for_blocks(pairs.size(), pair_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
        evaluate_grain_pairs(params_.contact, store_, motions_, pairs, begin, end, scratch_[thread], dt,
                             grain_results_.data() + begin);
      });
      gather_grain_pairs(pairs, 0, pairs.size(), grain_results_.data(), grains, energy_, contacts_);
    }
    profiler_.end(dem::stage::grain_contacts);
    profiler_.begin(dem::stage::wall_contacts);
    pairs_.find_wall_pairs(store_, walls_.all());
    wall_results_.resize(pairs_.wall_pairs().size());
    threads_.for_blocks(wall_results_.size(), pair_block, [&](std::size_t begin, std::size_t end, std::size_t thread) {
      evaluate_wall_pairs(params_.contact, store_, walls_.all(), motions_, pairs_, begin, end, scratch_[thread], dt,
                          wall_results_);
    });
    gather_wall_pairs(pairs_, wall_results_, grains, walls_.all(), energy_, contacts_);
    pairs_.keep_touching_walls();
    profiler_.end(dem::stage::wall_contacts);
    accelerate(dt);
    stats_.contacts = contacts_.size();
    stats_.engulfed_contacts = 0;
    for (const contact_type& c : contacts_) stats_.engulfed_contacts += c.engulfed ? 1 : 0;
    stats_.engulfed_pushes += stats_.engulfed_contacts;
    ++stats_.force_evaluations;
    forces_valid_ = true;
    if (!observers_.contact.empty())
      for (const contact_type& c : contacts_)
        for (const auto& f : observers_.contact) f(*this, c);
  }

  // One narrow-phase scratch per thread, each big enough for the largest pair; the thread count.
  std::size_t prepare_scratch() {
    const std::size_t thread_count = threads_.thread_count();
    if (scratch_.size() < thread_count) scratch_.resize(thread_count);
    for (dem::overlap_scratch<S>& s : scratch_) s.reserve(2 * store_.max_vertices());
    return thread_count;
  }

  // Each grain's body damping on its gathered force (with its dissipation, summed in grain order
  // afterwards), then its accelerations.
  void accelerate(S dt) {
    std::vector<grain_type>& grains = store_.grains();
    profiler_.begin(dem::stage::integration);
    grain_terms_.resize(grains.size());
    threads_.for_blocks(grains.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        grain_type& g = grains[i];
        const vector_type f0 = g.force, v = motions_[i].velocity_est;
        const S t0 = g.torque, w = motions_[i].omega_est;
        params_.contact.damping.body(g.force, g.torque, v, w);
        grain_terms_[i] = ((f0 - g.force).dot(v) + (t0 - g.torque) * w) * dt;
        g.acceleration = g.force / g.mass;
        g.angular_acceleration = g.torque / g.inertia;
      }
    });
    for (std::size_t i = 0; i < grains.size(); ++i) energy_.dissipated_damping += grain_terms_[i];
    profiler_.end(dem::stage::integration);
  }

  void integrate_second_half(S dt) {
    profiler_.begin(dem::stage::integration);
    std::vector<grain_type>& grains = store_.grains();
    threads_.for_blocks(grains.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) integrator_.second_half(grains[i], dt);
    });
    profiler_.end(dem::stage::integration);
  }
};

// The default simulation: cell grid, area penalty, Coulomb spring, no damping, velocity Verlet.
using simulation = basic_simulation<default_traits<>>;

}  // namespace sbfdem
