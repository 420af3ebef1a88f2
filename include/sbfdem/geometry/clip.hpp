#pragma once
// Convex clipping: a convex polygon clipped by a half-plane, split by a line, and intersected with
// another convex polygon. Our own clip (not Boost.Geometry's general overlay), robust for the
// nearly collinear input that repeated splitting produces.
#include <cmath>
#include <cstddef>
#include <vector>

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
// Sutherland–Hodgman against one half-plane: keeps the part of the convex ring `in` left of the
// line through `a` with direction `d`. `out` must hold n + 1 points. Returns the output count.
template <class Scalar>
std::size_t clip_ring_left(const point2<Scalar>* in, std::size_t n, const point2<Scalar>& a,
                           const point2<Scalar>& d, point2<Scalar>* out) {
  std::size_t m = 0;
  if (n == 0) return 0;
  point2<Scalar> prev = in[n - 1];
  Scalar s_prev = cross<Scalar>(d, prev - a);
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar>& cur = in[i];
    const Scalar s_cur = cross<Scalar>(d, cur - a);
    if (s_cur >= 0) {
      if (s_prev < 0) out[m++] = prev + (s_prev / (s_prev - s_cur)) * (cur - prev);
      out[m++] = cur;
    } else if (s_prev > 0) {
      out[m++] = prev + (s_prev / (s_prev - s_cur)) * (cur - prev);
    }
    prev = cur;
    s_prev = s_cur;
  }
  return m;
}
}  // namespace detail

// Vertices of the intersection of two convex polygons (empty when they do not overlap).
template <class Scalar>
std::vector<point2<Scalar>> intersection_ring(const convex_polygon<Scalar>& a,
                                              const convex_polygon<Scalar>& b) {
  std::vector<point2<Scalar>> cur(a.begin(), a.end()), next(a.size() + b.size() + 1);
  cur.resize(a.size() + b.size() + 1);
  std::size_t n = a.size();
  for (std::size_t i = 0; i < b.size() && n > 0; ++i) {
    const point2<Scalar> d = b.vertex(i + 1) - b[i];
    n = detail::clip_ring_left(cur.data(), n, b[i], d, next.data());
    cur.swap(next);
  }
  cur.resize(n < 3 ? 0 : n);
  return cur;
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

// Splits a convex polygon by a line into two convex children whose areas sum to the parent's.
// Vertices within `snap` (relative to the polygon diameter) of the line are taken to lie on it.
// The cut points are computed once and shared by both children, so no area is lost or gained.
template <class Scalar>
split_result<Scalar> split(const convex_polygon<Scalar>& p, const line<Scalar>& cut,
                           Scalar min_area_fraction = Scalar(0), Scalar snap = Scalar(1e-12)) {
  const std::size_t n = p.size();
  const Scalar dnorm = cut.direction.norm();
  Scalar diam(0);
  for (std::size_t i = 0; i < n; ++i) diam = std::max(diam, (p[i] - p[0]).norm());
  std::vector<Scalar> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = cross<Scalar>(cut.direction, p[i] - cut.point) / dnorm;
    if (std::abs(s[i]) <= snap * diam) s[i] = 0;
  }
  std::vector<point2<Scalar>> left, right;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (s[i] >= 0) left.push_back(p[i]);
    if (s[i] <= 0) right.push_back(p[i]);
    if ((s[i] > 0 && s[j] < 0) || (s[i] < 0 && s[j] > 0)) {
      const point2<Scalar> x = p[i] + (s[i] / (s[i] - s[j])) * (p[j] - p[i]);
      left.push_back(x);
      right.push_back(x);
    }
  }
  split_result<Scalar> r;
  if (left.size() < 3 || right.size() < 3) return r;
  r.left = convex_polygon<Scalar>::from_valid_ccw(std::move(left));
  r.right = convex_polygon<Scalar>::from_valid_ccw(std::move(right));
  const Scalar a = area(p), al = area(r.left), ar = area(r.right);
  if (!(al > 0 && ar > 0)) return split_result<Scalar>{};
  if (std::min(al, ar) < min_area_fraction * a) {
    r.status = split_status::sliver;
    return r;
  }
  r.status = split_status::split;
  return r;
}

}  // namespace sbfdem::geometry
