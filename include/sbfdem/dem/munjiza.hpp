#pragma once
// Munjiza's potential contact (Munjiza 2004, ch. 2; Munjiza & Andrews 2000) adapted to S-element
// sectors: each grain carries the potential φ = 1 − ξ, ξ the radial coordinate of its scaled
// boundary sectors about the centroid (docs/method.md §1–2); for a convex polygon ξ is its gauge
// function, linear on each sector. The force on the contactor from one pass is
// F = −p ∫_{Γc ∩ target} φ_target n_c dΓ, integrated exactly along the edges; both passes (each
// grain as contactor and as target) are summed. Its potential energy is p ∫_overlap (φ_a + φ_b) dA.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "sbfdem/core/describe.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/contact_law.hpp"
#include "sbfdem/dem/narrow_phase.hpp"

namespace sbfdem::dem {

namespace detail {
// ξ(x) of a convex polygon about its centroid: max over edges k of
// cross(x − O, d_k) / cross(v_k − O, v_{k+1} − O) (the sector formula of docs/method.md §1).
template <class S>
S gauge(const polygon_view<S>& t, const point2<S>& x) {
  S xi = -std::numeric_limits<S>::infinity();
  const point2<S> r = x - t.centroid;
  for (std::size_t k = 0; k < t.size; ++k) {
    const point2<S> a = t.vertices[k] - t.centroid;
    const point2<S> b = t.vertices[k + 1 == t.size ? 0 : k + 1] - t.centroid;
    xi = std::max(xi, cross<S>(r, b - a) / cross<S>(a, b));
  }
  return xi;
}

// 1 / h_min: the largest slope of φ over the polygon's sectors.
template <class S>
S max_gauge_slope(const polygon_view<S>& t) {
  S slope(0);
  for (std::size_t k = 0; k < t.size; ++k) {
    const point2<S> a = t.vertices[k] - t.centroid;
    const point2<S> b = t.vertices[k + 1 == t.size ? 0 : k + 1] - t.centroid;
    slope = std::max(slope, (b - a).norm() / cross<S>(a, b));
  }
  return slope;
}

// 1 / h_k of the sector containing x (the slope of φ there).
template <class S>
S gauge_slope(const polygon_view<S>& t, const point2<S>& x) {
  S best = -std::numeric_limits<S>::infinity(), slope(0);
  const point2<S> r = x - t.centroid;
  for (std::size_t k = 0; k < t.size; ++k) {
    const point2<S> a = t.vertices[k] - t.centroid;
    const point2<S> b = t.vertices[k + 1 == t.size ? 0 : k + 1] - t.centroid;
    const S c = cross<S>(a, b), v = cross<S>(r, b - a) / c;
    if (v > best) best = v, slope = (b - a).norm() / c;
  }
  return slope;
}

// ∫ φ ds and ∫ φ x ds along p -> q for φ = 1 − ξ of polygon t, exact: φ is linear between the
// crossings of the sector rays.
template <class S>
void integrate_phi(const polygon_view<S>& t, const point2<S>& p, const point2<S>& q, S& i0, point2<S>& i1) {
  constexpr std::size_t max_breaks = 64;
  if (t.size > max_breaks)
    throw invalid_parameter("munjiza_potential: a polygon of " + std::to_string(t.size) +
                            " vertices exceeds the supported 64 (clean or coarsen the grain)");
  std::array<S, max_breaks + 2> ts{};
  std::size_t m = 0;
  ts[m++] = S(0);
  const point2<S> d = q - p, rp = p - t.centroid;
  for (std::size_t k = 0; k < t.size; ++k) {
    const point2<S> ray = t.vertices[k] - t.centroid;
    const S den = cross<S>(ray, d);
    if (den == 0) continue;
    const S s = -cross<S>(ray, rp) / den;
    if (s > 0 && s < 1 && ray.dot(rp + s * d) > 0) ts[m++] = s;
  }
  ts[m++] = S(1);
  std::sort(ts.begin(), ts.begin() + m);
  const S len = d.norm();
  i0 = 0;
  i1.setZero();
  point2<S> x0 = p;
  S f0 = S(1) - gauge(t, p);
  for (std::size_t j = 1; j < m; ++j) {
    const point2<S> x1 = p + ts[j] * d;
    const S f1 = S(1) - gauge(t, x1), l = (ts[j] - ts[j - 1]) * len;
    i0 += l * (f0 + f1) / S(2);
    i1 += (l / S(6)) * ((S(2) * f0 + f1) * x0 + (f0 + S(2) * f1) * x1);
    x0 = x1;
    f0 = f1;
  }
}

// ∫_O ξ dA over the overlap ring = (1/3) ∮ ξ (r·n) ds (ξ is homogeneous of degree one about O).
template <class S>
S integrate_xi_area(const polygon_view<S>& t, const point2<S>* ring, std::size_t n) {
  S sum(0);
  for (std::size_t i = 0; i < n; ++i) {
    const point2<S>& p = ring[i];
    const point2<S>& q = ring[i + 1 == n ? 0 : i + 1];
    S i0;
    point2<S> i1;
    integrate_phi(t, p, q, i0, i1);
    const S len = (q - p).norm();
    if (len > 0) sum += cross<S>(p - t.centroid, q - p) * (len - i0) / len;
  }
  return sum / S(3);
}

// Adds the force −p ∫ φ n ds of one pass over `pieces` (oriented CCW about their own body) to
// `f`, and its moment about `c` to `tq`; `phi` integrates the target's potential.
template <class S, class Phi>
void pass(const piece<S>* pieces, std::size_t count, S sign, S penalty, const point2<S>& c, Phi&& phi, point2<S>& f,
          S& tq) {
  for (std::size_t i = 0; i < count; ++i) {
    const point2<S> e = pieces[i].q - pieces[i].p;
    const S len = e.norm();
    if (!(len > 0)) continue;
    const point2<S> n(e.y() / len, -e.x() / len);  // outward normal of a CCW boundary
    S i0;
    point2<S> i1;
    phi(pieces[i].p, pieces[i].q, i0, i1);
    const point2<S> df = (-sign * penalty * i0) * n;
    f += df;
    tq += cross<S>(point2<S>(i1 - i0 * c), point2<S>((-sign * penalty) * n));
  }
}
}  // namespace detail

struct munjiza_potential {
  static constexpr const char* name = "munjiza";
  double penalty = 1e8;  // p [Pa]: F = -p ∫ φ n dΓ

  template <class S>
  normal_response<S> grain_grain(const overlap<S>& ov, const polygon_view<S>& a, const polygon_view<S>& b) const {
    const S pen(penalty);
    normal_response<S> r;
    const auto phi_of = [](const polygon_view<S>& t) {
      return [&t](const point2<S>& x0, const point2<S>& x1, S& i0, point2<S>& i1) {
        detail::integrate_phi(t, x0, x1, i0, i1);
      };
    };
    // Pass 1: a into b's potential. Pass 2: b into a's; its reaction acts on a.
    detail::pass(ov.a_pieces, ov.a_count, S(1), pen, a.centroid, phi_of(b), r.force, r.torque);
    detail::pass(ov.b_pieces, ov.b_count, S(-1), pen, a.centroid, phi_of(a), r.force, r.torque);
    const S xi_a = detail::integrate_xi_area(a, ov.ring, ov.ring_size);
    const S xi_b = detail::integrate_xi_area(b, ov.ring, ov.ring_size);
    r.energy = pen * (S(2) * ov.area - xi_a - xi_b);
    r.stiffness = pen * ov.chord.norm() * (detail::gauge_slope(a, ov.centroid) + detail::gauge_slope(b, ov.centroid));
    return r;
  }

  // The wall's potential is depth / h_min with h_min the grain's inradius about its centroid
  // (constant per grain, so the wall pass stays conservative): a grain on a wall feels about what
  // it would feel against its mirror image.
  template <class S>
  normal_response<S> grain_wall(const overlap<S>& ov, const polygon_view<S>& g, const wall_view<S>& w) const {
    const S pen(penalty);
    normal_response<S> r;
    const S slope = detail::max_gauge_slope(g);
    const auto phi_wall = [&](const point2<S>& x0, const point2<S>& x1, S& i0, point2<S>& i1) {
      const S f0 = slope * depth(w, x0), f1 = slope * depth(w, x1), l = (x1 - x0).norm();
      i0 = l * (f0 + f1) / S(2);
      i1 = (l / S(6)) * ((S(2) * f0 + f1) * x0 + (f0 + S(2) * f1) * x1);
    };
    const auto phi_grain = [&g](const point2<S>& x0, const point2<S>& x1, S& i0, point2<S>& i1) {
      detail::integrate_phi(g, x0, x1, i0, i1);
    };
    detail::pass(ov.a_pieces, ov.a_count, S(1), pen, g.centroid, phi_wall, r.force, r.torque);
    detail::pass(ov.b_pieces, ov.b_count, S(-1), pen, g.centroid, phi_grain, r.force, r.torque);
    const S xi_g = detail::integrate_xi_area(g, ov.ring, ov.ring_size);
    r.energy = pen * (ov.area * slope * depth(w, ov.centroid) + ov.area - xi_g);
    r.stiffness = S(2) * pen * ov.chord.norm() * slope;
    return r;
  }

  // A contact chord is at most the diameter d and φ's slope at most 1 / inradius: 2 p d / h.
  template <class S>
  S stiffness_bound(S diameter, S inradius) const {
    return S(2) * S(penalty) * diameter / inradius;
  }
};

template <class V>
void describe(V& v, munjiza_potential& p) {
  v.field("penalty", p.penalty,
          {"Pa", interval::positive(), "penalty p of the potential contact force F = -p ∫ φ n dΓ (Munjiza 2004)"});
}

}  // namespace sbfdem::dem
