#include <doctest/doctest.h>

#include <cmath>

#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/properties.hpp"

using sbfdem::vec2;
namespace g = sbfdem::geometry;

TEST_CASE("unit square: area, centroid, polar moment") {
  const g::polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, "unit square");
  CHECK(g::area(sq) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(g::centroid(sq).x() == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(g::polar_moment(sq) == doctest::Approx(1.0 / 6.0).epsilon(1e-15));
}

TEST_CASE("square [-1,1]^2 cut along y = 0 gives two rectangles of area 2") {
  const g::polygon sq({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  const auto r = g::split(sq, g::line<double>{vec2(0, 0), vec2(1, 0)});
  REQUIRE(r.status == g::split_status::split);
  CHECK(g::area(r.left) == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(g::centroid(r.left).y() == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(g::centroid(r.right).y() == doctest::Approx(-0.5).epsilon(1e-15));
}
