#pragma once
// The time step of the host, its only owner (docs/method.md §2.6): the critical step 2 sqrt(m_eff / k)
// minimised over the grains, m_eff = min(m, I / r^2) and k = max(the contact law's stiffness bound,
// the friction's tangential stiffness) (Cundall & Strack 1979; O'Sullivan & Bray 2004), and the
// stable limit time_step_safety x that step. Two modes: a fixed Δt (the user's time_step, refused
// when above the limit) or the stable step (auto_time_step: Δt is the limit, recomputed whenever
// the grains change). A split that lowers the limit below a fixed Δt lowers Δt to the limit and is
// counted (time_step_reductions) instead of stopping the run. The critical step is cached until the
// grains or the contact model's parameters change. Deformable grains (body/deformable.hpp) add
// their S-elements' stable step 2/omega_max to the minimum (docs/method.md §5.4).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/described_values.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/dem/grain.hpp"

namespace sbfdem {

// The most a wall, a platen or a grain may travel in one time step, as a fraction of the size
// (equivalent diameter) of the smallest grain or piece it may meet. A contact builds its force over
// many steps; a body that moves a tenth of a fragment per step presses it in a few steps wholly
// into its solid, where the contact has no boundary left to act on (measured with the crushing
// test: 300 m/s, 12 % of a fragment per step, benchmarks/RESULTS.md "Fuzzing").
inline constexpr double max_travel_per_step = 0.01;

template <class S>
class time_step_guard {
 public:
  // 2 sqrt(m_eff / k) of one grain; a friction without a spring (k_t = 0) does not bound it.
  template <class ContactModel>
  static S critical_step(const dem::grain<S>& g, const ContactModel& c) {
    const S k = std::max(c.law.stiffness_bound(S(2) * g.radius, g.inradius), S(c.friction.stiffness()));
    const S m = std::min(g.mass, g.inertia / (g.radius * g.radius));
    return S(2) * std::sqrt(m / k);
  }

  // The smallest critical step over `grains` and the grain that sets it (infinite without grains).
  template <class ContactModel>
  std::pair<S, dem::grain_id> critical(const std::vector<dem::grain<S>>& grains, const ContactModel& c) const {
    if (valid_ && has_described_values(c, key_)) return critical_;
    std::pair<S, dem::grain_id> best{std::numeric_limits<S>::infinity(), 0};
    for (const dem::grain<S>& g : grains) {
      const S t = critical_step(g, c);
      if (std::isnan(t)) {  // kept, so that limit() refuses it naming the grain
        best = {t, g.id};
        break;
      }
      if (t < best.first) best = {t, g.id};
    }
    critical_ = best;
    key_ = described_values(c);
    valid_ = true;
    return best;
  }

  // Grains were added or removed.
  void invalidate() noexcept { valid_ = false; }

  // The critical step of the contacts and of the bodies: `body` is the deformable body model's
  // smallest stable step of the grains' S-elements and its grain (body/deformable.hpp; infinite for
  // rigid grains, so that the minimum is the contacts' one bit for bit).
  using body_bound = std::pair<S, dem::grain_id>;
  static constexpr body_bound no_body_bound{std::numeric_limits<S>::infinity(), 0};
  template <class ContactModel>
  std::pair<S, dem::grain_id> critical(const std::vector<dem::grain<S>>& grains, const ContactModel& c,
                                       const body_bound& body) const {
    const std::pair<S, dem::grain_id> contacts = critical(grains, c);
    return body.first < contacts.first ? body : contacts;
  }

  // time_step_safety x the critical step (infinite without grains). A limit that is NaN or zero (a
  // mass or stiffness that over- or underflowed) is refused naming the grain, never passed.
  template <class Params>
  S limit(const Params& p, const std::vector<dem::grain<S>>& grains, const body_bound& body = no_body_bound) const {
    check_safety(p);
    const auto [crit, who] = critical(grains, p.contact, body);
    const S lim = S(p.time_step_safety) * crit;
    if (!(lim > 0)) {
      throw numerical_error("the stable time step limit is " + num(lim) + " s (set by grain " + std::to_string(who) +
                            "): its mass or the contact stiffness is out of the representable range");
    }
    return lim;
  }

  // Before a step. The stable step (auto_time_step): Δt becomes the limit. A fixed Δt above the
  // limit is refused (numerical_error naming the limiting grain).
  template <class Params>
  void before_step(Params& p, const std::vector<dem::grain<S>>& grains, const body_bound& body = no_body_bound) const {
    const S lim = limit(p, grains, body);
    if (p.auto_time_step) {
      set(p, lim);
      return;
    }
    check_positive(p);
    if (!(p.time_step > lim)) return;
    const dem::grain_id who = critical(grains, p.contact, body).second;
    throw numerical_error("time step " + num(p.time_step) + " s exceeds the stable limit " + num(lim) +
                          " s (= " + num(p.time_step_safety) + " x critical step, set by grain " + std::to_string(who) +
                          "); lower time_step or set auto_time_step");
  }

  // After a split: Δt is lowered to the limit when above it, in both modes (a split must not stop a
  // run); in the stable-step mode Δt becomes the limit. Returns true when Δt was lowered.
  template <class Params>
  bool after_split(Params& p, const std::vector<dem::grain<S>>& grains, const body_bound& body = no_body_bound) const {
    const S lim = limit(p, grains, body);
    if (p.auto_time_step) return set(p, lim);
    if (!(p.time_step > lim)) return false;
    p.time_step = lim;
    return true;
  }

 private:
  template <class Params>
  static bool set(Params& p, S lim) {
    if (!std::isfinite(lim)) return false;  // no grains: nothing bounds Δt, keep it
    const bool lowered = !(p.time_step <= lim);
    p.time_step = lim;
    return lowered;
  }
  template <class Params>
  static void check_safety(const Params& p) {
    if (!(p.time_step_safety > 0) || !std::isfinite(p.time_step_safety))
      throw invalid_parameter("time_step_safety must be positive and finite, got " + num(p.time_step_safety));
  }
  template <class Params>
  static void check_positive(const Params& p) {
    if (!(p.time_step > 0) || !std::isfinite(p.time_step))
      throw invalid_parameter("time_step must be positive and finite, got " + num(p.time_step));
  }
  static std::string num(S x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
  }

  mutable bool valid_ = false;
  mutable std::pair<S, dem::grain_id> critical_{};
  mutable std::vector<double> key_;  // the contact model's numbers the minimum was computed for
};

}  // namespace sbfdem
