#pragma once
// Convex clipping: a convex polygon clipped by a half-plane, split by a line, and intersected with
// another convex polygon. Our own clip (not Boost.Geometry's general overlay), robust for the
// nearly collinear input that repeated splitting produces.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::geometry {

// A directed straight line through `point` along `direction`; its left side is the positive side.
template <class Scalar = double>
struct line {
  point2<Scalar> point;
  point2<Scalar> direction;
};

namespace detail {
// Sutherland–Hodgman against one half-plane (Sutherland & Hodgman 1974): keeps the part of the
// convex ring `in` left of the line through `a` with direction `d`, writing at most `capacity`
// points to `out`. Returns the output count, or `capacity + 1` if the output would not fit (a
// ring that is not convex). Tagged (`in_tags`, `out_tags` not null), each vertex carries the tag
// of the ring edge that leaves it: an output vertex on a part of an input edge keeps that edge's
// tag, one whose edge runs along the line gets `line_tag`. The points are the same either way.
template <bool Tagged, class Scalar>
std::size_t clip_ring_left_impl(const point2<Scalar>* in, const std::uint32_t* in_tags, std::size_t n,
                                const point2<Scalar>& a, const point2<Scalar>& d, std::uint32_t line_tag,
                                point2<Scalar>* out, std::uint32_t* out_tags, std::size_t capacity) {
  std::size_t m = 0;
  if (n == 0) return 0;
  point2<Scalar> prev = in[n - 1];
  Scalar s_prev = cross<Scalar>(d, prev - a);
  bool retag_last = false;  // in[n - 1] lies on the line and its edge leaves the half-plane
  const auto emit = [&](const point2<Scalar>& x, std::uint32_t tag) {
    out[m] = x;
    if constexpr (Tagged) out_tags[m] = tag;
    ++m;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar>& cur = in[i];
    const Scalar s_cur = cross<Scalar>(d, cur - a);
    const std::uint32_t t_prev = Tagged ? in_tags[i == 0 ? n - 1 : i - 1] : 0, t_cur = Tagged ? in_tags[i] : 0;
    if (s_cur >= 0) {
      if (s_prev < 0) {
        if (m == capacity) return capacity + 1;
        emit(prev + (s_prev / (s_prev - s_cur)) * (cur - prev), t_prev);  // entering along prev -> cur
      }
      if (m == capacity) return capacity + 1;
      emit(cur, t_cur);
    } else if (s_prev > 0) {
      if (m == capacity) return capacity + 1;
      emit(prev + (s_prev / (s_prev - s_cur)) * (cur - prev), line_tag);  // leaving: along the line
    } else if (Tagged && s_prev == 0) {                                   // prev, kept, leaves along the line
      if (i == 0)
        retag_last = true;
      else if (m > 0)
        out_tags[m - 1] = line_tag;
    }
    prev = cur;
    s_prev = s_cur;
  }
  if constexpr (Tagged) {
    if (retag_last && m > 0) out_tags[m - 1] = line_tag;
  }
  return m;
}

template <class Scalar>
std::size_t clip_ring_left(const point2<Scalar>* in, std::size_t n, const point2<Scalar>& a, const point2<Scalar>& d,
                           point2<Scalar>* out, std::size_t capacity) {
  return clip_ring_left_impl<false>(in, nullptr, n, a, d, 0, out, nullptr, capacity);
}

// The same with tags (see clip_ring_left_impl).
template <class Scalar>
std::size_t clip_ring_left(const point2<Scalar>* in, const std::uint32_t* in_tags, std::size_t n,
                           const point2<Scalar>& a, const point2<Scalar>& d, std::uint32_t line_tag,
                           point2<Scalar>* out, std::uint32_t* out_tags, std::size_t capacity) {
  return clip_ring_left_impl<true>(in, in_tags, n, a, d, line_tag, out, out_tags, capacity);
}

// True when every point of the ring is on the left of (or on) the line: the clip changes nothing.
template <class Scalar>
bool all_left(const point2<Scalar>* in, std::size_t n, const point2<Scalar>& a, const point2<Scalar>& d) {
  for (std::size_t i = 0; i < n; ++i) {
    if (cross<Scalar>(d, in[i] - a) < 0) return false;
  }
  return true;
}

[[noreturn]] inline void throw_clip_overflow(std::size_t capacity) {
  throw numerical_error("convex intersection: the clipped ring outgrew its buffer of " + std::to_string(capacity) +
                        " points (an input polygon is not convex)");
}
}  // namespace detail

namespace detail {
template <bool Tagged, class Scalar>
std::size_t intersection_ring_impl(const point2<Scalar>* a, std::size_t na, const point2<Scalar>* b, std::size_t nb,
                                   point2<Scalar>* out, point2<Scalar>* scratch, std::uint32_t* out_tags,
                                   std::uint32_t* scratch_tags, std::size_t capacity) {
  if (capacity < na + nb) {
    throw invalid_parameter("intersection_ring: buffer capacity " + std::to_string(capacity) +
                            " is below na + nb = " + std::to_string(na + nb));
  }
  if (na < 3 || nb < 3) return 0;
  const point2<Scalar>* cur = a;
  std::size_t n = na;
  point2<Scalar>* bufs[2] = {out, scratch};
  std::uint32_t* tag_bufs[2] = {out_tags, scratch_tags};
  const std::uint32_t* cur_tags = nullptr;
  if constexpr (Tagged) {
    for (std::size_t i = 0; i < na; ++i) scratch_tags[i] = static_cast<std::uint32_t>(i);
    cur_tags = scratch_tags;
  }
  int next = 1;  // written alternately, so that the last write can be moved into `out`
  for (std::size_t i = 0; i < nb && n > 0; ++i) {
    const point2<Scalar>& p = b[i];
    const point2<Scalar> d = b[i + 1 == nb ? 0 : i + 1] - p;
    if (all_left(cur, n, p, d)) continue;
    if constexpr (Tagged) {
      // The tags' buffer must differ from the input's: the a-tags start in scratch_tags.
      const int t = cur_tags == tag_bufs[next] ? 1 - next : next;
      n = clip_ring_left_impl<true>(cur, cur_tags, n, p, d, static_cast<std::uint32_t>(na + i), bufs[next], tag_bufs[t],
                                    capacity);
      cur_tags = tag_bufs[t];
    } else {
      n = clip_ring_left_impl<false>(cur, nullptr, n, p, d, 0, bufs[next], nullptr, capacity);
    }
    if (n > capacity) throw_clip_overflow(capacity);
    cur = bufs[next];
    next = 1 - next;
  }
  if (n < 3) return 0;
  if (cur != out) std::copy(cur, cur + n, out);
  if constexpr (Tagged) {
    if (cur_tags != out_tags) std::copy(cur_tags, cur_tags + n, out_tags);
  }
  return n;
}
}  // namespace detail

// Intersection of the convex rings a (na points) and b (nb points), both counter-clockwise, by
// clipping a successively against every edge of b. Allocation-free: `out` and `scratch` are
// caller buffers of at least `capacity` >= na + nb points, overlapping neither input. Returns the
// number of vertices written to `out` (0 when the polygons do not overlap or one has fewer than 3
// vertices, otherwise at least 3).
template <class Scalar>
std::size_t intersection_ring(const point2<Scalar>* a, std::size_t na, const point2<Scalar>* b, std::size_t nb,
                              point2<Scalar>* out, point2<Scalar>* scratch, std::size_t capacity) {
  return detail::intersection_ring_impl<false>(a, na, b, nb, out, scratch, nullptr, nullptr, capacity);
}

// The same, with the origin of every edge of the ring: out_tags[k] is i when the edge from out[k]
// to the next vertex is a part of a's edge i (a[i] -> a[i + 1]), na + j when it is a part of b's
// edge j. So a's boundary inside b (the contact chord of the narrow phase) is read off the ring
// without clipping a's edges again. `out_tags` and `scratch_tags` hold `capacity` tags each.
template <class Scalar>
std::size_t intersection_ring(const point2<Scalar>* a, std::size_t na, const point2<Scalar>* b, std::size_t nb,
                              point2<Scalar>* out, point2<Scalar>* scratch, std::uint32_t* out_tags,
                              std::uint32_t* scratch_tags, std::size_t capacity) {
  return detail::intersection_ring_impl<true>(a, na, b, nb, out, scratch, out_tags, scratch_tags, capacity);
}

// A fixed-capacity ring buffer for the allocation-free intersection (the contact hot loop):
// after intersection_ring(a, b, buf) or overlap(a, b, buf), the first `size` points of `ring` are
// the overlap polygon (counter-clockwise).
template <class Scalar, std::size_t Capacity = 128>
struct ring_buffer {
  std::array<point2<Scalar>, Capacity> ring;
  std::array<point2<Scalar>, Capacity> scratch;
  std::size_t size = 0;
  const point2<Scalar>* begin() const noexcept { return ring.data(); }
  const point2<Scalar>* end() const noexcept { return ring.data() + size; }
};

// Vertices of the intersection of two convex polygons (empty when they do not overlap).
template <class Scalar>
std::vector<point2<Scalar>> intersection_ring(const convex_polygon<Scalar>& a, const convex_polygon<Scalar>& b) {
  const std::size_t cap = a.size() + b.size();
  std::vector<point2<Scalar>> out(cap), scratch(cap);
  out.resize(
      intersection_ring(a.vertices().data(), a.size(), b.vertices().data(), b.size(), out.data(), scratch.data(), cap));
  return out;
}

// The same, into a caller-provided buffer (no allocation); returns the number of vertices, also
// stored in buf.size.
template <class Scalar, std::size_t Capacity>
std::size_t intersection_ring(const convex_polygon<Scalar>& a, const convex_polygon<Scalar>& b,
                              ring_buffer<Scalar, Capacity>& buf) {
  buf.size = intersection_ring(a.vertices().data(), a.size(), b.vertices().data(), b.size(), buf.ring.data(),
                               buf.scratch.data(), Capacity);
  return buf.size;
}

// Area and centroid of the overlap of two convex polygons.
template <class Scalar>
struct overlap_result {
  Scalar area = Scalar(0);
  point2<Scalar> centroid = point2<Scalar>::Zero();
  bool empty() const noexcept { return !(area > 0); }
};

namespace detail {
// Area and centroid of a ring by the fan from its first vertex (shoelace; Bourke 1988).
template <class Scalar>
overlap_result<Scalar> ring_area_centroid(const point2<Scalar>* v, std::size_t n) {
  overlap_result<Scalar> r;
  if (n < 3) return r;
  point2<Scalar> s = point2<Scalar>::Zero();
  Scalar a2(0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const point2<Scalar> e1 = v[i] - v[0], e2 = v[i + 1] - v[0];
    const Scalar t = cross<Scalar>(e1, e2);
    a2 += t;
    s += t * (e1 + e2);
  }
  if (!(a2 > 0)) return r;
  r.area = a2 / Scalar(2);
  r.centroid = v[0] + s / (Scalar(3) * a2);
  return r;
}
}  // namespace detail

// Overlap of two convex polygons; the overlap ring is left in `buf` (allocation-free).
template <class Scalar, std::size_t Capacity>
overlap_result<Scalar> overlap(const convex_polygon<Scalar>& a, const convex_polygon<Scalar>& b,
                               ring_buffer<Scalar, Capacity>& buf) {
  intersection_ring(a, b, buf);
  return detail::ring_area_centroid(buf.ring.data(), buf.size);
}

// Overlap of two convex polygons (area and centroid only).
template <class Scalar>
overlap_result<Scalar> overlap(const convex_polygon<Scalar>& a, const convex_polygon<Scalar>& b) {
  const std::vector<point2<Scalar>> r = intersection_ring(a, b);
  return detail::ring_area_centroid(r.data(), r.size());
}

// The part of `p` on the left of (or on) the directed line `half_plane`; empty if none.
template <class Scalar>
convex_polygon<Scalar> clip(const convex_polygon<Scalar>& p, const line<Scalar>& half_plane) {
  std::vector<point2<Scalar>> out(p.size() + 1);
  const std::size_t n = detail::clip_ring_left(p.vertices().data(), p.size(), half_plane.point, half_plane.direction,
                                               out.data(), out.size());
  if (n > out.size()) detail::throw_clip_overflow(out.size());
  if (n < 3 || !(detail::twice_signed_area(out.data(), n) > 0)) return {};
  out.resize(n);
  return convex_polygon<Scalar>::from_valid_ccw(std::move(out));
}

// The outcome of splitting a polygon by a line.
enum class split_status {
  split,   // two children
  misses,  // the line does not cross the interior (outside, touching a vertex, or along an edge)
  sliver,  // a child would be smaller than the requested fraction of the parent's area
};

template <class Scalar>
struct split_result {
  split_status status = split_status::misses;
  convex_polygon<Scalar> left;   // the child on the left of the directed line
  convex_polygon<Scalar> right;  // the child on the right
  explicit operator bool() const noexcept { return status == split_status::split; }
};

namespace detail {
// Signed distance of q from the line, with |s| <= snap taken as 0 (on the line).
template <class Scalar>
Scalar side(const line<Scalar>& cut, Scalar inv_norm, Scalar snap, const point2<Scalar>& q) {
  const Scalar s = cross<Scalar>(cut.direction, q - cut.point) * inv_norm;
  return std::abs(s) <= snap ? Scalar(0) : s;
}
}  // namespace detail

// Splits a convex polygon by a line into two convex children whose areas sum to the parent's.
// Vertices within `snap` * L of the line (L the largest vertex distance from vertex 0) are taken
// to lie on it and go to both children. The children are convex (their vertices lie on the
// parent's boundary, in order); with snap >= 4e-10 no cut point lies within the validation
// tolerance (1e-10 of the size) of a vertex, so they pass validation (near the origin; far from
// it the rounding term of validate.hpp dominates). The cut points are computed once and shared
// by both children, so no area is lost or gained beyond round-off: relative 1e-15 in local
// coordinates, ulp(X) * edge length at coordinates X far from the origin (each cut point is
// rounded to the coordinate grid; keep grains in a local frame if that matters). A sliver result
// still carries both children; with min_area_fraction = 0 a child may be too thin to validate.
template <class Scalar>
split_result<Scalar> split(const convex_polygon<Scalar>& p, const line<Scalar>& cut,
                           Scalar min_area_fraction = Scalar(0), Scalar snap = Scalar(1e-9)) {
  const std::size_t n = p.size();
  const Scalar dnorm = cut.direction.norm();
  if (!(dnorm > 0) || !std::isfinite(dnorm) || !cut.point.allFinite()) {
    throw invalid_parameter("split: the cut line needs a finite point and a non-zero finite direction");
  }
  if (!(min_area_fraction >= 0 && min_area_fraction < Scalar(0.5)) || !(snap >= 0)) {
    throw invalid_parameter("split: min_area_fraction must be in [0, 0.5) and snap >= 0, got " +
                            std::to_string(min_area_fraction) + " and " + std::to_string(snap));
  }
  split_result<Scalar> r;
  if (n < 3) return r;
  Scalar diam2(0);
  for (std::size_t i = 1; i < n; ++i) diam2 = std::max(diam2, (p[i] - p[0]).squaredNorm());
  const Scalar inv = Scalar(1) / dnorm, tol = snap * std::sqrt(diam2);
  std::vector<point2<Scalar>> left, right;
  left.reserve(n + 2);
  right.reserve(n + 2);
  Scalar s_prev = detail::side(cut, inv, tol, p[n - 1]);
  for (std::size_t i = 0; i < n; ++i) {
    const Scalar s = detail::side(cut, inv, tol, p[i]);
    if ((s_prev > 0 && s < 0) || (s_prev < 0 && s > 0)) {
      // From the edge's first vertex: the same point whichever way the line is directed.
      const point2<Scalar>& a = p.vertex(i + n - 1);
      const point2<Scalar> x = a + (s_prev / (s_prev - s)) * (p[i] - a);
      left.push_back(x);
      right.push_back(x);
    }
    if (s >= 0) left.push_back(p[i]);
    if (s <= 0) right.push_back(p[i]);
    s_prev = s;
  }
  if (left.size() < 3 || right.size() < 3) return r;
  const Scalar al = detail::twice_signed_area(left.data(), left.size());
  const Scalar ar = detail::twice_signed_area(right.data(), right.size());
  if (!(al > 0 && ar > 0)) return r;
  r.left = convex_polygon<Scalar>::from_valid_ccw(std::move(left));
  r.right = convex_polygon<Scalar>::from_valid_ccw(std::move(right));
  r.status = std::min(al, ar) < min_area_fraction * (al + ar) ? split_status::sliver : split_status::split;
  return r;
}

}  // namespace sbfdem::geometry
