#pragma once
// Damping policies: none, contact viscous damping tuned to a restitution coefficient, Cundall's
// local non-viscous damping (for quasi-static loading), and both together. Each is a value type
// that owns its parameters (with a describe() of them).
#include <cmath>
#include <utility>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::dem {

// Requirements: contact_force(effective mass, normal stiffness, normal approach velocity) ->
// normal damping force magnitude (positive pushes the bodies apart), and body(force, torque,
// velocity, angular velocity) modifying the total force and torque of one grain.
template <class D, class S>
using contact_damping_t = decltype(std::declval<const D&>().contact_force(S(), S(), S()));
template <class D, class S>
using body_damping_t = decltype(std::declval<const D&>().body(std::declval<point2<S>&>(), std::declval<S&>(),
                                                              std::declval<const point2<S>&>(), S()));

struct no_damping {
  template <class S>
  S contact_force(S, S, S) const {
    return S(0);
  }
  template <class S>
  void body(point2<S>&, S&, const point2<S>&, S) const {}
};

template <class V>
void describe(V&, no_damping&) {}

// Normal dashpot c = 2 ζ sqrt(m* k) with ζ = -ln e / sqrt(π² + ln² e) (linear spring–dashpot,
// e.g. Thornton et al. 2013). The force is not clipped at zero, so e is met exactly for a linear
// spring; it acts only while the bodies overlap.
struct viscous_restitution {
  double restitution = 1;  // target restitution e in (0, 1]; 1: no damping [-]

  template <class S>
  S contact_force(S m_eff, S k, S approach_velocity) const {
    const S e(restitution);
    if (!(e < S(1))) return S(0);
    const S le = std::log(e);
    const S zeta = -le / std::sqrt(S(9.869604401089358) + le * le);
    return S(2) * zeta * std::sqrt(m_eff * k) * approach_velocity;
  }
  template <class S>
  void body(point2<S>&, S&, const point2<S>&, S) const {}
};

template <class V>
void describe(V& v, viscous_restitution& d) {
  v.field("restitution", d.restitution,
          {"-", interval::open_closed(0, 1), "target coefficient of restitution e of a normal impact"});
}

// Cundall's local damping: F_i <- F_i - α |F_i| sign(v_i), per component and for the torque
// (Cundall 1987; PFC / YADE "local damping").
struct local_damping {
  double coefficient = 0;  // α in [0, 1) [-]

  template <class S>
  S contact_force(S, S, S) const {
    return S(0);
  }
  template <class S>
  void body(point2<S>& f, S& t, const point2<S>& v, S w) const {
    const S a(coefficient);
    for (int i = 0; i < 2; ++i) f[i] -= a * std::abs(f[i]) * sign(v[i]);
    t -= a * std::abs(t) * sign(w);
  }

 private:
  template <class S>
  static S sign(S x) {
    return S((x > 0) - (x < 0));
  }
};

template <class V>
void describe(V& v, local_damping& d) {
  v.field("coefficient", d.coefficient,
          {"-", interval::closed_open(0, 1), "Cundall's local damping α: F <- F - α |F| sign(v)"});
}

// Both at once: the viscous contact dashpot (acting when restitution < 1) and local damping
// (acting when its coefficient > 0), so that a driver choosing its damping at run time
// instantiates one simulation. With restitution = 1 and coefficient = 0 it is exactly no_damping.
struct viscous_and_local_damping {
  viscous_restitution viscous{};
  local_damping local{};

  template <class S>
  S contact_force(S m_eff, S k, S approach_velocity) const {
    return viscous.contact_force(m_eff, k, approach_velocity);
  }
  template <class S>
  void body(point2<S>& f, S& t, const point2<S>& v, S w) const {
    if (local.coefficient > 0) local.body(f, t, v, w);
  }
};

template <class V>
void describe(V& v, viscous_and_local_damping& d) {
  describe(v, d.viscous);
  describe(v, d.local);
}

}  // namespace sbfdem::dem
