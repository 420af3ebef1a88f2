#pragma once
// One contact pair evaluated on its own: a pure function of the two bodies (their world polygons
// or wall, their motion), the pair's own history and the contact model, giving one result per
// pair (the public contact record, the torque on each body, the energy terms). Nothing else is
// read or written, so pairs can be evaluated in any order, or at once; the host sums the results
// in a fixed order afterwards (simulation/contact_gather.hpp).
#include <cmath>

#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact.hpp"
#include "sbfdem/dem/contact_law.hpp"
#include "sbfdem/dem/friction.hpp"
#include "sbfdem/dem/narrow_phase.hpp"

namespace sbfdem::dem {

// A body's motion at the force evaluation: its centre, velocity, the integrator's velocity
// estimate at the time of the forces (for damping), and mass (0 for a wall: it is not moved by
// contacts).
template <class S>
struct body_motion {
  point2<S> centre = point2<S>::Zero(), velocity = point2<S>::Zero(), velocity_est = point2<S>::Zero();
  S omega = 0, omega_est = 0, mass = 0;
};

// What a pair carries from step to step.
template <class S>
struct contact_history {
  point2<S> spring = point2<S>::Zero();  // the friction spring (displacement of first against second)
  point2<S> point = point2<S>::Zero();   // the contact point of the last step
  bool touching = false;
};

// One pair's contribution to the step. The force on `first` is record.force() (on `second` its
// opposite); the torques are about each body's centre.
template <class S>
struct contact_result {
  bool touching = false;
  contact<S> record;
  S torque_first = 0, torque_second = 0;              // [N]
  S elastic_normal = 0, elastic_tangential = 0;       // stored now [J/m]
  S dissipated_friction = 0, dissipated_damping = 0;  // during this step [J/m]
};

// The forces of one overlap between body a (a grain) and body b (grain or wall), from the law's
// normal response, into `out` (every field but record.first and record.second): the contact point
// on the line of action, the damping (with the effective mass and the law's stiffness) and the
// friction spring of `history`, which it updates.
template <class S, class Friction, class Damping>
void resolve(const overlap<S>& ov, const normal_response<S>& r, const body_motion<S>& a, const body_motion<S>& b,
             const Friction& friction, const Damping& damping, contact_history<S>& history, S dt,
             contact_result<S>& out) {
  contact<S>& c = out.record;
  const S f2 = r.force.squaredNorm();
  if (f2 > 0) {
    c.normal = -r.force / std::sqrt(f2);
    // The point of the line of action nearest the overlap centroid.
    c.point = a.centre - (r.torque / f2) * perp<S>(r.force) + ((ov.centroid - a.centre).dot(r.force) / f2) * r.force;
  } else {
    const point2<S> d = b.centre - a.centre;
    c.normal = d.norm() > 0 ? point2<S>(d.normalized()) : point2<S>(1, 0);
    c.point = ov.centroid;
  }
  const point2<S> ra = c.point - a.centre, rb = c.point - b.centre;
  const point2<S> v_rel = a.velocity + a.omega * perp<S>(ra) - b.velocity - b.omega * perp<S>(rb);
  const point2<S> v_est = a.velocity_est + a.omega_est * perp<S>(ra) - b.velocity_est - b.omega_est * perp<S>(rb);
  const S m_eff = b.mass > 0 ? a.mass * b.mass / (a.mass + b.mass) : a.mass;
  const S approach = v_est.dot(c.normal);
  const S fd = damping.contact_force(m_eff, r.stiffness, approach);
  const S fn = std::sqrt(f2);
  const tangential_response<S> t = friction.apply(history.spring, c.normal, point2<S>(v_rel * dt), fn);
  c.normal_force = r.force - fd * c.normal;
  c.tangential_force = t.force;
  c.overlap = ov.area;
  c.length = ov.chord.norm();
  c.stiffness = r.stiffness;
  c.engulfed = r.engulfed;
  const point2<S> f = c.force();
  out.touching = true;
  out.torque_first = cross<S>(ra, f);
  out.torque_second = -cross<S>(rb, f);
  out.elastic_normal = r.energy;
  out.elastic_tangential = t.energy;
  out.dissipated_friction = t.dissipated;
  out.dissipated_damping = fd * approach * dt;
  history.touching = true;
  history.point = c.point;
}

// Grain a against grain b, into `out`; false (and the history cleared) when they do not overlap,
// and then only out.touching is written.
template <class S, class Model>
bool evaluate_grain_pair(const Model& model, const polygon_view<S>& a, const polygon_view<S>& b,
                         const body_motion<S>& ma, const body_motion<S>& mb, contact_history<S>& history,
                         overlap_scratch<S>& scratch, S dt, contact_result<S>& out) {
  overlap<S> ov;
  if (!overlap_polygons(a, b, scratch, ov, reads_b_pieces(model.law))) {
    history.touching = false;
    history.spring.setZero();
    out.touching = false;
    return false;
  }
  const normal_response<S> r = model.law.grain_grain(ov, a, b);
  resolve(ov, r, ma, mb, model.friction, model.damping, history, dt, out);
  return true;
}

// A grain against a wall's solid with the wall's friction (the model's, or one with the wall's
// own coefficient), into `out`; false when they do not overlap (a wall pair's history lives only
// while it touches), and then only out.touching is written.
template <class S, class Model, class Friction>
bool evaluate_grain_wall(const Model& model, const Friction& friction, const polygon_view<S>& g, const wall_view<S>& w,
                         const body_motion<S>& mg, const body_motion<S>& mw, contact_history<S>& history,
                         overlap_scratch<S>& scratch, S dt, contact_result<S>& out) {
  overlap<S> ov;
  if (!overlap_wall(g, w, scratch, ov, reads_b_pieces(model.law))) {
    out.touching = false;
    return false;
  }
  const normal_response<S> r = model.law.grain_wall(ov, g, w);
  resolve(ov, r, mg, mw, friction, model.damping, history, dt, out);
  return true;
}

}  // namespace sbfdem::dem
