#pragma once
// The time step guard of the host: the critical step 2 sqrt(m_eff / k) minimised over the grains,
// m_eff = min(m, I / r^2) and k = max(the contact law's stiffness bound, the friction's tangential
// stiffness) (Cundall & Strack 1979; O'Sullivan & Bray 2004); the check that Δt stays below
// time_step_safety x that step, lowering Δt instead when auto_time_step is set. The minimum is
// cached until the grains or the contact model's parameters change.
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
      if (std::isnan(t)) {  // kept, so that check() refuses it naming the grain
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

  // Refuses a Δt above time_step_safety x the critical step (numerical_error naming the grain), or
  // lowers it there when auto_time_step is set; returns true when it lowered Δt.
  template <class Params>
  bool check(Params& p, const std::vector<dem::grain<S>>& grains) const {
    if (!(p.time_step > 0) || !std::isfinite(p.time_step))
      throw invalid_parameter("time_step must be positive and finite, got " + num(p.time_step));
    if (!(p.time_step_safety > 0) || !std::isfinite(p.time_step_safety))
      throw invalid_parameter("time_step_safety must be positive and finite, got " + num(p.time_step_safety));
    const auto [crit, who] = critical(grains, p.contact);
    const S limit = p.time_step_safety * crit;
    // Written so that a NaN limit (a mass or stiffness that over- or underflowed) refuses.
    if (p.time_step <= limit) return false;
    if (!(limit > 0)) {
      throw numerical_error("the stable time step limit is " + num(limit) + " s (set by grain " + std::to_string(who) +
                            "): its mass or the contact stiffness is out of the representable range");
    }
    if (p.auto_time_step) {
      p.time_step = limit;
      return true;
    }
    throw numerical_error("time step " + num(p.time_step) + " s exceeds the stable limit " + num(limit) +
                          " s (= " + num(p.time_step_safety) + " x critical step, set by grain " +
                          std::to_string(who) + "); lower time_step or set auto_time_step");
  }

 private:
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
