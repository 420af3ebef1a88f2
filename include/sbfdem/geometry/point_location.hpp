#pragma once
// Where a point lies with respect to a convex polygon: point-in-polygon and the star-convexity
// test about a point (the scaling centre of an S-element must see every edge).
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/validate.hpp"

namespace sbfdem::geometry {

// The edge that sees a point worst: its index i (edge from vertex i to i+1) and the signed
// distance of the point from that edge's line (positive on the inner, left side).
template <class Scalar>
struct edge_clearance {
  std::size_t edge = 0;
  Scalar distance = -std::numeric_limits<Scalar>::infinity();
};

// The smallest signed distance of q from the edge lines of p, and its edge; for a convex polygon
// it is positive exactly when q is inside, and is the distance to the boundary then.
template <class Scalar>
edge_clearance<Scalar> min_edge_clearance(const convex_polygon<Scalar>& p, const point2<Scalar>& q) {
  edge_clearance<Scalar> c;
  c.distance = std::numeric_limits<Scalar>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const point2<Scalar> e = p.vertex(i + 1) - p[i];
    const Scalar len = e.norm();
    if (!(len > 0)) continue;
    const Scalar d = cross<Scalar>(e, q - p[i]) / len;
    if (d < c.distance) {
      c.distance = d;
      c.edge = i;
    }
  }
  return c;
}

enum class point_location { inside, boundary, outside };

// Locates q: on the boundary when within `rel_tol` * L of it (L the polygon size, validate.hpp).
template <class Scalar>
point_location locate(const convex_polygon<Scalar>& p, const point2<Scalar>& q, Scalar rel_tol = Scalar(1e-12)) {
  const Scalar tol = detail::scale_of(p.vertices().data(), p.size()).length(rel_tol);
  const Scalar d = min_edge_clearance(p, q).distance;
  if (d > tol) return point_location::inside;
  return d >= -tol ? point_location::boundary : point_location::outside;
}

// True when q is inside p or on its boundary (within rel_tol * L).
template <class Scalar>
bool contains(const convex_polygon<Scalar>& p, const point2<Scalar>& q, Scalar rel_tol = Scalar(1e-12)) {
  return locate(p, q, rel_tol) != point_location::outside;
}

// Star convexity about q: every edge sees q from its inner side with a clearance of more than
// `rel_margin` * L. min_edge_clearance names the worst edge; check_star_convex_about throws.
template <class Scalar>
bool is_star_convex_about(const convex_polygon<Scalar>& p, const point2<Scalar>& q, Scalar rel_margin = Scalar(1e-6)) {
  const Scalar margin = rel_margin * detail::scale_of(p.vertices().data(), p.size()).size;
  return min_edge_clearance(p, q).distance > margin;
}

// Throws invalid_polygon naming `label`, the point and the first edge that does not see q with a
// clearance above rel_margin * L (e.g. a scaling centre outside its S-element, or on an edge).
template <class Scalar>
void check_star_convex_about(const convex_polygon<Scalar>& p, const point2<Scalar>& q, std::string_view label,
                             Scalar rel_margin = Scalar(1e-6)) {
  const Scalar size = detail::scale_of(p.vertices().data(), p.size()).size;
  const edge_clearance<Scalar> c = min_edge_clearance(p, q);
  if (c.distance > rel_margin * size) return;
  std::ostringstream s;
  s.precision(17);
  s << label << ": the point (" << q.x() << ", " << q.y() << ") does not see edge " << c.edge << " (vertex " << c.edge
    << " to " << (c.edge + 1) % p.size() << "): its distance " << c.distance
    << " from the edge is not above the margin " << rel_margin * size << " (polygon not star-convex about the point)";
  throw invalid_polygon(s.str());
}

}  // namespace sbfdem::geometry
