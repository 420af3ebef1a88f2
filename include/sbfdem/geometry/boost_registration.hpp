#pragma once
// Registers sbfdem's geometry with Boost.Geometry so that its algorithms apply (bg::area,
// bg::within, bg::is_valid, bg::centroid, bg::intersection, ...):
//   point2<Scalar> (Eigen::Matrix<Scalar, 2, 1>)  as a 2D Cartesian point;
//   convex_polygon<Scalar>                         as a read-only ring, COUNTER-CLOCKWISE and OPEN.
// Mind that Boost.Geometry's default model::polygon / model::ring is clockwise and closed: with
// this registration bg::area of a convex_polygon is positive. Including this header registers
// every Eigen::Matrix<Scalar, 2, 1> as a Boost.Geometry point, for the whole program.
#include <boost/geometry/core/access.hpp>
#include <boost/geometry/core/closure.hpp>
#include <boost/geometry/core/coordinate_dimension.hpp>
#include <boost/geometry/core/coordinate_system.hpp>
#include <boost/geometry/core/coordinate_type.hpp>
#include <boost/geometry/core/cs.hpp>
#include <boost/geometry/core/point_order.hpp>
#include <boost/geometry/core/tags.hpp>
#include <boost/mpl/int.hpp>
#include <cstddef>

#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"

namespace boost::geometry::traits {

template <class Scalar>
struct tag<sbfdem::point2<Scalar>> {
  using type = point_tag;
};
template <class Scalar>
struct coordinate_type<sbfdem::point2<Scalar>> {
  using type = Scalar;
};
template <class Scalar>
struct coordinate_system<sbfdem::point2<Scalar>> {
  using type = cs::cartesian;
};
template <class Scalar>
struct dimension<sbfdem::point2<Scalar>> : boost::mpl::int_<2> {};
template <class Scalar, std::size_t Dimension>
struct access<sbfdem::point2<Scalar>, Dimension> {
  static_assert(Dimension < 2, "sbfdem::point2 has two coordinates");
  static Scalar get(const sbfdem::point2<Scalar>& p) { return p(static_cast<Eigen::Index>(Dimension)); }
  static void set(sbfdem::point2<Scalar>& p, const Scalar& v) { p(static_cast<Eigen::Index>(Dimension)) = v; }
};

template <class Scalar>
struct tag<sbfdem::geometry::convex_polygon<Scalar>> {
  using type = ring_tag;
};
template <class Scalar>
struct point_order<sbfdem::geometry::convex_polygon<Scalar>> {
  static const order_selector value = counterclockwise;
};
template <class Scalar>
struct closure<sbfdem::geometry::convex_polygon<Scalar>> {
  static const closure_selector value = open;
};

}  // namespace boost::geometry::traits
