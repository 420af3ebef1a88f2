#pragma once
// The grains' side of a step as the host runs it, each pass over the grains under the threading
// policy (parallel/serial_threads.hpp): the first half of the integrator's step (with the work of
// gravity and of the user forces, and each grain's motion for the force evaluation), the
// accelerations after the gather (contact_pass.hpp, which starts the forces from gravity; with the
// body damping and its dissipation) and the second half of the step. grain_integration owns the
// grains' motions of the evaluation and the per-grain terms of a pass: each grain writes only its
// own slots and the terms are summed in grain order afterwards, so the results are bitwise the
// same for any number of threads.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/pair_contact.hpp"
#include "sbfdem/simulation/contact_evaluation.hpp"
#include "sbfdem/simulation/grain_store.hpp"

namespace sbfdem {

template <class S>
class grain_integration {
 public:
  using grain_type = dem::grain<S>;
  using vector_type = point2<S>;

  // By dense grain index: each grain's motion at the force evaluation (contact_evaluation.hpp).
  const std::vector<dem::body_motion<S>>& motions() const noexcept { return motions_; }

  // The motions of a force evaluation without a step (the grains where they are).
  template <class Integrator>
  void motions_now(const grain_store<S>& store, const Integrator& integrator, S dt) {
    grain_motions(store, integrator, dt, motions_);
  }

  // Every grain takes the first half of the integrator's step, with the work of gravity and of the
  // user forces over it added to `energy`, and `max_moved` raised to how far it may have moved since
  // the pair list's reference; its motion for the force evaluation is kept. Throws numerical_error
  // for a grain whose position became non-finite (`time`: the time at the start of the step).
  template <class Integrator, class Threads>
  void first_half(grain_store<S>& store, const Integrator& integrator, const Threads& threads,
                  const vector_type& gravity, S dt, S time, dem::energy_account<S>& energy, S& max_moved) {
    const std::size_t n = store.size();
    motions_.resize(n);
    terms_.resize(3 * n);  // per grain: work of gravity, of the user forces, distance moved
    threads.for_blocks(n, grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        grain_type& g = store[i];
        const vector_type x0 = g.position;
        const S a0 = g.angle;
        integrator.first_half(g, dt);
        if (!g.position.allFinite() || !std::isfinite(g.angle))
          throw numerical_error("grain " + std::to_string(g.id) + ": position became non-finite at t = " + num(time));
        terms_[3 * i] = g.mass * gravity.dot(g.position - x0);
        terms_[3 * i + 1] = g.external_force.dot(g.position - x0) + g.external_torque * (g.angle - a0);
        store.update_world(i);
        terms_[3 * i + 2] = store.moved_since_reference(i);
        motions_[i] = motion_of(g, integrator, dt);
      }
    });
    S work_g(0), work_x(0);
    for (std::size_t i = 0; i < n; ++i) {
      work_g += terms_[3 * i];
      work_x += terms_[3 * i + 1];
      max_moved = std::max(max_moved, terms_[3 * i + 2]);
    }
    energy.work_gravity += work_g;
    energy.work_external += work_x;
  }

  // Each grain's body damping on its gathered force (its dissipation over dt added to `energy`),
  // then its accelerations; and with `then_second_half` (not null) the second half of its step in
  // the same pass (the same per-grain operations as second_half(), one pass over the grains less).
  template <class Damping, class Threads, class Integrator>
  void accelerate(std::vector<grain_type>& grains, const Threads& threads, const Damping& damping, S dt,
                  dem::energy_account<S>& energy, const Integrator* then_second_half) {
    terms_.resize(grains.size());
    threads.for_blocks(grains.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        grain_type& g = grains[i];
        const vector_type f0 = g.force, v = motions_[i].velocity_est;
        const S t0 = g.torque, w = motions_[i].omega_est;
        damping.body(g.force, g.torque, v, w);
        terms_[i] = ((f0 - g.force).dot(v) + (t0 - g.torque) * w) * dt;
        g.acceleration = g.force / g.mass;
        g.angular_acceleration = g.torque / g.inertia;
        if (then_second_half) then_second_half->second_half(g, dt);
      }
    });
    for (std::size_t i = 0; i < grains.size(); ++i) energy.dissipated_damping += terms_[i];
  }

  // Every grain takes the second half of the integrator's step.
  template <class Integrator, class Threads>
  void second_half(std::vector<grain_type>& grains, const Integrator& integrator, const Threads& threads, S dt) const {
    threads.for_blocks(grains.size(), grain_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) integrator.second_half(grains[i], dt);
    });
  }

 private:
  // The grains per block the threads share (parallel/serial_threads.hpp).
  static constexpr std::size_t grain_block = 512;

  static std::string num(S x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
  }

  std::vector<dem::body_motion<S>> motions_;  // by dense grain index, for this evaluation
  std::vector<S> terms_;                      // per-grain terms of this pass, summed in grain order afterwards
};

}  // namespace sbfdem
