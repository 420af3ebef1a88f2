#pragma once
// Narrow phase: the overlap of two convex polygons (or of a polygon and a wall's solid region):
// its area and centroid (Sutherland–Hodgman ring, geometry/clip.hpp) and the parts of each body's
// boundary inside the other ("pieces"), from which the contact laws build the chord (contact line)
// and the boundary integrals of Munjiza's potential. The pieces are the edges of the ring itself:
// the clip tags each ring edge with the body edge it lies on, so nothing is clipped twice.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/geometry/clip.hpp"

namespace sbfdem::dem {

// A straight part p -> q of one body's boundary, oriented counter-clockwise about that body.
template <class Scalar>
struct piece {
  point2<Scalar> p, q;
};

// A convex polygon in the world frame, counter-clockwise, with its centroid and bounding box.
template <class Scalar>
struct polygon_view {
  const point2<Scalar>* vertices = nullptr;
  std::size_t size = 0;
  point2<Scalar> centroid = point2<Scalar>::Zero();
  aabb<Scalar> box{};
};

// The solid region of a wall: right of the directed line a -> b (grains live on its left, the side
// of `normal` = perp(direction)); a segment wall is also limited to the strip between a and b.
template <class Scalar>
struct wall_view {
  point2<Scalar> a, b;
  point2<Scalar> direction;  // unit, a -> b
  point2<Scalar> normal;     // unit, pointing out of the wall towards the grains
  bool bounded = false;      // false: an infinite half-plane through a and b
};

// The result of a narrow-phase test; pieces point into the caller's scratch buffers.
template <class Scalar>
struct overlap {
  Scalar area = 0;
  point2<Scalar> centroid = point2<Scalar>::Zero();
  const piece<Scalar>* a_pieces = nullptr;  // boundary of body a inside body b
  std::size_t a_count = 0;
  const piece<Scalar>* b_pieces = nullptr;  // boundary of body b inside body a
  std::size_t b_count = 0;
  const point2<Scalar>* ring = nullptr;  // the overlap polygon, counter-clockwise
  std::size_t ring_size = 0;
  // The contact chord: the sum of a's pieces (a's boundary inside b, end to end). Its length is the
  // contact length; the laws and the host read it from here (computed once per overlap).
  point2<Scalar> chord = point2<Scalar>::Zero();
};

// Reusable buffers so that the narrow phase does not allocate once warm.
template <class Scalar>
struct overlap_scratch {
  std::vector<point2<Scalar>> ring0, ring1;
  std::vector<std::uint32_t> tags0, tags1;  // per ring vertex: the body edge its ring edge lies on
  std::vector<piece<Scalar>> a, b;
  void reserve(std::size_t max_vertices) {
    const std::size_t n = 2 * max_vertices + 8;
    if (ring0.size() < n) {
      ring0.resize(n);
      ring1.resize(n);
      tags0.resize(n);
      tags1.resize(n);
      a.resize(n);
      b.resize(n);
    }
  }
};

namespace detail {
// The edges of the tagged ring r (n points) as pieces: those on an edge of body a (tag < a_edges)
// into a_out, the others (on body b's boundary) into b_out when b_out is not null; zero-length
// edges are dropped. Counts in a_count, b_count.
template <class Scalar>
void ring_pieces(const point2<Scalar>* r, const std::uint32_t* tags, std::size_t n, std::size_t a_edges,
                 piece<Scalar>* a_out, std::size_t& a_count, piece<Scalar>* b_out, std::size_t& b_count) {
  a_count = b_count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const point2<Scalar>& p = r[k];
    const point2<Scalar>& q = r[k + 1 == n ? 0 : k + 1];
    if (p == q) continue;
    if (tags[k] < a_edges)
      a_out[a_count++] = {p, q};
    else if (b_out)
      b_out[b_count++] = {p, q};
  }
}

// The sum of the pieces' vectors q - p, in order.
template <class Scalar>
point2<Scalar> chord_of(const piece<Scalar>* pieces, std::size_t count) {
  point2<Scalar> c = point2<Scalar>::Zero();
  for (std::size_t i = 0; i < count; ++i) c += pieces[i].q - pieces[i].p;
  return c;
}

// Area and centroid of a ring, relative to `origin` to limit cancellation.
template <class Scalar>
void ring_area_centroid(const point2<Scalar>* r, std::size_t n, const point2<Scalar>& origin, Scalar& area,
                        point2<Scalar>& centroid) {
  Scalar a2(0);
  point2<Scalar> s = point2<Scalar>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const point2<Scalar> u = r[i] - origin, w = r[i + 1 == n ? 0 : i + 1] - origin;
    const Scalar t = cross<Scalar>(u, w);
    a2 += t;
    s += t * (u + w);
  }
  area = a2 / Scalar(2);
  centroid = a2 > 0 ? point2<Scalar>(origin + s / (Scalar(3) * a2)) : origin;
}
}  // namespace detail

// Overlaps below this fraction of the smaller body's bounding-box area are round-off (two
// fragments sharing a cut edge) and count as no contact.
template <class Scalar>
inline constexpr Scalar negligible_overlap = Scalar(1e-12);

template <class Scalar>
Scalar box_area(const aabb<Scalar>& b) {
  return (b.hi.x() - b.lo.x()) * (b.hi.y() - b.lo.y());
}

// Overlap of two convex polygons. Returns false when they do not overlap with positive area.
// Without `b_pieces` the parts of b's boundary inside a are not computed (b_count = 0).
template <class Scalar>
bool overlap_polygons(const polygon_view<Scalar>& a, const polygon_view<Scalar>& b, overlap_scratch<Scalar>& s,
                      overlap<Scalar>& out, bool b_pieces = true) {
  if (!overlaps(a.box, b.box)) return false;
  const std::size_t n = geometry::intersection_ring(a.vertices, a.size, b.vertices, b.size, s.ring0.data(),
                                                    s.ring1.data(), s.tags0.data(), s.tags1.data(), s.ring0.size());
  if (n < 3) return false;
  detail::ring_area_centroid(s.ring0.data(), n, a.centroid, out.area, out.centroid);
  if (!(out.area > negligible_overlap<Scalar> * std::min(box_area(a.box), box_area(b.box)))) return false;
  out.ring = s.ring0.data();
  out.ring_size = n;
  detail::ring_pieces(s.ring0.data(), s.tags0.data(), n, a.size, s.a.data(), out.a_count,
                      b_pieces ? s.b.data() : nullptr, out.b_count);
  out.a_pieces = s.a.data();
  out.b_pieces = s.b.data();
  out.chord = detail::chord_of(out.a_pieces, out.a_count);
  return true;
}

// Signed depth of point x into the wall's solid (positive inside the wall).
template <class Scalar>
Scalar depth(const wall_view<Scalar>& w, const point2<Scalar>& x) {
  return -w.normal.dot(x - w.a);
}

// Overlap of a grain (body a) with a wall's solid region (body b). b_pieces are the parts of the
// solid's boundary (the face, and the end caps of a segment wall) inside the grain; without
// `b_pieces` they are not computed (b_count = 0).
template <class Scalar>
bool overlap_wall(const polygon_view<Scalar>& g, const wall_view<Scalar>& w, overlap_scratch<Scalar>& s,
                  overlap<Scalar>& out, bool b_pieces = true) {
  // The solid as half-planes (point, direction), keeping their left sides: the face (b -> a) and,
  // for a segment, the end caps, each oriented counter-clockwise about the solid.
  const point2<Scalar> d = w.direction, n = w.normal;
  const point2<Scalar> hp[3][2] = {{w.a, -d}, {w.a, -n}, {w.b, n}};
  const std::size_t m = w.bounded ? 3 : 1;
  std::copy(g.vertices, g.vertices + g.size, s.ring0.begin());
  for (std::size_t i = 0; i < g.size; ++i) s.tags0[i] = static_cast<std::uint32_t>(i);
  std::size_t k = g.size;
  for (std::size_t i = 0; i < m && k > 0; ++i) {
    k = geometry::detail::clip_ring_left(s.ring0.data(), s.tags0.data(), k, hp[i][0], hp[i][1],
                                         static_cast<std::uint32_t>(g.size + i), s.ring1.data(), s.tags1.data(),
                                         s.ring1.size());
    if (k > s.ring1.size()) geometry::detail::throw_clip_overflow(s.ring1.size());
    s.ring0.swap(s.ring1);
    s.tags0.swap(s.tags1);
  }
  if (k < 3) return false;
  detail::ring_area_centroid(s.ring0.data(), k, g.centroid, out.area, out.centroid);
  if (!(out.area > negligible_overlap<Scalar> * box_area(g.box))) return false;
  out.ring = s.ring0.data();
  out.ring_size = k;
  detail::ring_pieces(s.ring0.data(), s.tags0.data(), k, g.size, s.a.data(), out.a_count,
                      b_pieces ? s.b.data() : nullptr, out.b_count);
  out.a_pieces = s.a.data();
  out.b_pieces = s.b.data();
  out.chord = detail::chord_of(out.a_pieces, out.a_count);
  return true;
}

}  // namespace sbfdem::dem
