#pragma once
// Normal contact laws. A law is a value type that owns its parameters; it turns an overlap into the
// force on body a, its torque about a's centroid, the stored elastic energy and a tangent stiffness
// (for damping, the servo and the time step). Each law has a describe() of its parameters
// (core/describe.hpp) and a `name` by which the scene runner offers it (dem/contact_laws.hpp).
#include <cmath>
#include <cstddef>
#include <utility>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/narrow_phase.hpp"

namespace sbfdem::dem {

template <class Scalar>
struct normal_response {
  point2<Scalar> force = point2<Scalar>::Zero();  // on body a [N/m]
  Scalar torque = 0;                              // on body a about its centroid [N]
  Scalar energy = 0;                              // elastic energy stored [J/m]
  Scalar stiffness = 0;                           // tangent normal stiffness [N/m^2]
  bool engulfed = false;                          // a fallback pushed out a body inside the other
};

// Requirements: grain_grain(overlap, polygon_view a, polygon_view b) and
// grain_wall(overlap, polygon_view, wall_view) -> normal_response, and
// stiffness_bound(diameter, inradius) -> an upper bound of the tangent stiffness of any contact of
// a grain of that size (for the critical time step). Optional: reads_b_pieces() -> false when the
// law reads only a's side of the overlap (its pieces and the chord), so that the narrow phase
// skips b's pieces; a law without it gets both.
template <class Law, class S>
using grain_grain_t = decltype(std::declval<const Law&>().grain_grain(
    std::declval<const overlap<S>&>(), std::declval<const polygon_view<S>&>(), std::declval<const polygon_view<S>&>()));
template <class Law, class S>
using grain_wall_t = decltype(std::declval<const Law&>().grain_wall(
    std::declval<const overlap<S>&>(), std::declval<const polygon_view<S>&>(), std::declval<const wall_view<S>&>()));
template <class Law, class S>
using stiffness_bound_t = decltype(std::declval<const Law&>().stiffness_bound(S(), S()));
template <class Law>
using reads_b_pieces_t = decltype(bool(std::declval<const Law&>().reads_b_pieces()));

// Whether `law` reads overlap::b_pieces (true unless it says otherwise).
template <class Law>
bool reads_b_pieces(const Law& law) {
  if constexpr (is_detected_v<reads_b_pieces_t, Law>) {
    return law.reads_b_pieces();
  } else {
    return true;
  }
}

// Overlap-area penalty in the energy-conserving form (Feng, Han & Owen, CMAME 2012): potential
// w(A) = k A^2 / 2; the force on a is w'(A) perp(l) with l the chord of a's boundary inside b (the
// contact line), acting on the line through the chord midpoint normal to it. A flat contact of
// length L behaves as a linear spring of stiffness k L^2 [N/m per m of overlap].
struct overlap_area_penalty {
  static constexpr const char* name = "area_penalty";
  double area_stiffness = 1e12;  // k [N/m^4]

  template <class S>
  normal_response<S> grain_grain(const overlap<S>& ov, const polygon_view<S>& a, const polygon_view<S>& b) const {
    if (engulfed(ov)) return push_out(ov, a.centroid, point2<S>(a.centroid - b.centroid));
    return respond(ov, a.centroid);
  }
  template <class S>
  normal_response<S> grain_wall(const overlap<S>& ov, const polygon_view<S>& g, const wall_view<S>&) const {
    return respond(ov, g.centroid);  // a grain wholly in a wall's solid feels nothing (§2.2)
  }
  // A contact chord never exceeds the grain's diameter: k d^2.
  template <class S>
  S stiffness_bound(S diameter, S) const {
    return S(area_stiffness) * diameter * diameter;
  }
  // The force, torque and energy come from a's pieces and the area alone.
  bool reads_b_pieces() const { return false; }

  // One grain wholly inside the other: a's boundary inside b is a closed loop or empty, so the
  // chord, and the area law's force, vanish (docs/method.md §2.2).
  template <class S>
  static bool engulfed(const overlap<S>& ov) {
    return ov.area > 0 && ov.chord.squaredNorm() <= S(1e-18) * ov.area;
  }

 private:
  // The fallback for an engulfed grain: the force k A L along `out` (b's centroid to a's) through
  // the overlap centroid, with L = 2 sqrt(A / π) the diameter of a disc of
  // the overlap's area (at most the engulfed body's size, so k L^2 stays under stiffness_bound);
  // the energy reported is the area law's k A^2 / 2. Not derived from a potential: it only has to
  // push the body out in finite time (docs/method.md §2.2).
  template <class S>
  normal_response<S> push_out(const overlap<S>& ov, const point2<S>& c, point2<S> out) const {
    if (!(out.squaredNorm() > 0)) out = point2<S>(1, 0);  // coincident centroids: any fixed direction
    const S k(area_stiffness);
    const S length = S(2) * std::sqrt(ov.area / S(sbfdem::pi));
    normal_response<S> r;
    r.force = (k * ov.area * length / out.norm()) * out;
    r.torque = cross<S>(point2<S>(ov.centroid - c), r.force);
    r.energy = k * ov.area * ov.area / S(2);
    r.stiffness = k * length * length;
    r.engulfed = true;
    return r;
  }

  template <class S>
  normal_response<S> respond(const overlap<S>& ov, const point2<S>& c) const {
    const point2<S>& chord = ov.chord;
    S tau(0);
    for (std::size_t i = 0; i < ov.a_count; ++i) {
      const point2<S> e = ov.a_pieces[i].q - ov.a_pieces[i].p;
      // ∫ (x - c)·dx along the piece: the torque of the distributed w' perp(dx) (Feng 2012).
      tau += ((ov.a_pieces[i].p + ov.a_pieces[i].q) / S(2) - c).dot(e);
    }
    const S k(area_stiffness);
    const S wp = k * ov.area;
    normal_response<S> r;
    r.force = wp * perp<S>(chord);
    r.torque = wp * tau;
    r.energy = k * ov.area * ov.area / S(2);
    r.stiffness = k * chord.squaredNorm();
    return r;
  }
};

template <class V>
void describe(V& v, overlap_area_penalty& p) {
  v.field("area_stiffness", p.area_stiffness,
          {"N/m^4", interval::positive(),
           "k of the potential k A^2 / 2: F_n = k A |l_c| for overlap area A and chord l_c"});
}

}  // namespace sbfdem::dem
