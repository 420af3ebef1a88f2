// Tests of the geometry module: exact values, seeded random property tests, hard cases, and every
// invalid input with its message. Tolerances are stated at each check.
// Boost.Geometry's default rescaling of the general overlay to an integer grid costs ~1e-4 relative
// area on these inputs; without it, its overlay is a tight independent check of ours.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <doctest/doctest.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "sbfdem/geometry/boost_registration.hpp"
#include "sbfdem/geometry/cleanup.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/point_location.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/geometry/validate.hpp"

using sbfdem::vec2;
namespace g = sbfdem::geometry;
namespace bg = boost::geometry;
using ring_t = std::vector<vec2>;

namespace {
using sbfdem::pi;

g::polygon regular(std::size_t n, double r, vec2 c = vec2(0, 0), double phase = 0) {
  ring_t v;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = phase + 2 * pi * double(i) / double(n);
    v.push_back(c + r * vec2(std::cos(t), std::sin(t)));
  }
  return g::polygon(v, "regular");
}

// Convex hull by Andrew's monotone chain with strict turns (collinear points dropped).
ring_t hull(ring_t p) {
  std::sort(p.begin(), p.end(),
            [](const vec2& a, const vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  const std::size_t k = p.size();
  if (k < 3) return {};
  ring_t h(2 * k);
  std::size_t n = 0;
  const auto turn = [&](const vec2& q) { return sbfdem::cross<double>(h[n - 1] - h[n - 2], q - h[n - 1]); };
  for (std::size_t i = 0; i < k; ++i) {
    while (n >= 2 && turn(p[i]) <= 0) --n;
    h[n++] = p[i];
  }
  for (std::size_t i = k - 1, lo = n + 1; i-- > 0;) {
    while (n >= lo && turn(p[i]) <= 0) --n;
    h[n++] = p[i];
  }
  h.resize(n > 0 ? n - 1 : 0);
  return h;
}

// The hull of k random points in an affine image of the unit square: generic convex polygons of
// varied shape, size (1e-2 to 10) and position (offsets up to 10).
g::polygon random_convex(std::mt19937_64& rng, std::size_t k) {
  std::uniform_real_distribution<double> u(0, 1), ang(0, 2 * pi), logs(-2, 1), off(-10, 10);
  const double s = std::pow(10.0, logs(rng)), aspect = 0.2 + 4 * u(rng);
  const Eigen::Matrix2d m = s * sbfdem::rotation(ang(rng)) * Eigen::Vector2d(1, aspect).asDiagonal();
  const vec2 t(off(rng), off(rng));
  ring_t p(k);
  for (vec2& q : p) q = t + m * vec2(u(rng), u(rng));
  return g::polygon(hull(p), "random hull");
}

// Independent overlap area, O(n m): the hull of the vertices of each polygon inside the other and
// of all edge-edge crossings, by the shoelace formula.
double brute_overlap_area(const g::polygon& a, const g::polygon& b) {
  ring_t pts;
  for (const vec2& q : a)
    if (g::contains(b, q, 0.0)) pts.push_back(q);
  for (const vec2& q : b)
    if (g::contains(a, q, 0.0)) pts.push_back(q);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const vec2 r = a.vertex(i + 1) - a[i];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const vec2 s = b.vertex(j + 1) - b[j], w = b[j] - a[i];
      const double den = sbfdem::cross<double>(r, s);
      if (den == 0) continue;
      const double t = sbfdem::cross<double>(w, s) / den, u = sbfdem::cross<double>(w, r) / den;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) pts.push_back(a[i] + t * r);
    }
  }
  const ring_t h = hull(pts);
  double a2 = 0;
  for (std::size_t i = 1; i + 1 < h.size(); ++i) a2 += sbfdem::cross<double>(h[i] - h[0], h[i + 1] - h[0]);
  return a2 / 2;
}

// The largest absolute coordinate.
double magnitude(const g::polygon& p) {
  double m = 0;
  for (const vec2& q : p) m = std::max(m, q.cwiseAbs().maxCoeff());
  return m;
}

// A copy of p translated so that its centroid is at c.
g::polygon moved(const g::polygon& p, const vec2& c) {
  ring_t v;
  for (const vec2& q : p) v.push_back(q - g::centroid(p) + c);
  return g::polygon(v);
}

// A line through a random point of the polygon's bounding box, in a random direction.
g::line<double> random_line(std::mt19937_64& rng, const g::polygon& p) {
  std::uniform_real_distribution<double> u(0, 1), ang(0, 2 * pi);
  const Eigen::AlignedBox2d b = g::bounding_box(p);
  const vec2 q = b.min() + vec2(u(rng), u(rng)).cwiseProduct(b.sizes());
  const double t = ang(rng);
  return {q, vec2(std::cos(t), std::sin(t))};
}

template <class E>
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  FAIL("no exception of the expected type");
  return {};
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Independent overlap area: Boost.Geometry's general overlay on model::polygon (clockwise, closed).
double bg_overlap_area(const g::polygon& a, const g::polygon& b) {
  using bpt = bg::model::d2::point_xy<double>;
  using bpoly = bg::model::polygon<bpt>;
  const auto to_bg = [](const g::polygon& p) {
    bpoly q;
    for (std::size_t i = p.size(); i-- > 0;) q.outer().emplace_back(p[i].x(), p[i].y());
    q.outer().emplace_back(p[p.size() - 1].x(), p[p.size() - 1].y());
    return q;
  };
  std::vector<bpoly> out;
  bg::intersection(to_bg(a), to_bg(b), out);
  double s = 0;
  for (const bpoly& q : out) s += bg::area(q);
  return s;
}

// Brute-force Feret widths, O(n^2): min over edges of the farthest vertex, max over vertex pairs.
g::feret_widths<double> feret_brute(const g::polygon& p) {
  g::feret_widths<double> w;
  w.min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const vec2 e = (p.vertex(i + 1) - p[i]).normalized();
    double h = 0;
    for (const vec2& q : p) {
      h = std::max(h, sbfdem::cross<double>(e, q - p[i]));
      w.max = std::max(w.max, (q - p[i]).norm());
    }
    w.min = std::min(w.min, h);
  }
  return w;
}
}  // namespace

TEST_CASE("unit square: exact area, centroid, moments, sizes and Feret widths") {
  const g::polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, "unit square");
  CHECK(g::area(sq) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(g::centroid(sq).x() == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(g::centroid(sq).y() == doctest::Approx(0.5).epsilon(1e-15));
  const Eigen::Matrix2d i = g::second_moment(sq);  // b h^3 / 12 about the centroid
  CHECK(i(0, 0) == doctest::Approx(1.0 / 12).epsilon(1e-15));
  CHECK(i(1, 1) == doctest::Approx(1.0 / 12).epsilon(1e-15));
  CHECK(std::abs(i(0, 1)) < 1e-16);
  CHECK(g::polar_moment(sq) == doctest::Approx(1.0 / 6.0).epsilon(1e-15));
  CHECK(g::mass(sq, 2650.0) == doctest::Approx(2650.0).epsilon(1e-15));
  CHECK(g::rotational_inertia(sq, 2650.0) == doctest::Approx(2650.0 / 6).epsilon(1e-15));
  const Eigen::AlignedBox2d b = g::bounding_box(sq);
  CHECK(b.min() == vec2(0, 0));
  CHECK(b.max() == vec2(1, 1));
  CHECK(g::bounding_radius(sq) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-15));
  CHECK(g::equivalent_diameter(sq) == doctest::Approx(std::sqrt(4 / pi)).epsilon(1e-15));
  const g::feret_widths<double> f = g::feret(sq);
  CHECK(f.min == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(f.max == doctest::Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(g::sieve_size(sq) == doctest::Approx(1.0).epsilon(1e-15));
}

TEST_CASE("regular hexagon of circumradius 1: area, centroid, polar moment, Feret widths") {
  const g::polygon h = regular(6, 1.0);
  CHECK(g::area(h) == doctest::Approx(3 * std::sqrt(3.0) / 2).epsilon(1e-15));
  CHECK(g::centroid(h).norm() < 1e-15);
  // Regular hexagon of side a: Ixx = Iyy = 5 sqrt(3) a^4 / 16, J = 5 sqrt(3) a^4 / 8.
  const Eigen::Matrix2d i = g::second_moment(h);
  CHECK(i(0, 0) == doctest::Approx(5 * std::sqrt(3.0) / 16).epsilon(1e-14));
  CHECK(i(1, 1) == doctest::Approx(5 * std::sqrt(3.0) / 16).epsilon(1e-14));
  CHECK(std::abs(i(0, 1)) < 1e-15);
  CHECK(g::polar_moment(h) == doctest::Approx(5 * std::sqrt(3.0) / 8).epsilon(1e-14));
  const g::feret_widths<double> f = g::feret(h);
  CHECK(f.min == doctest::Approx(std::sqrt(3.0)).epsilon(1e-15));  // flat to flat
  CHECK(f.max == doctest::Approx(2.0).epsilon(1e-15));             // vertex to vertex
  CHECK(g::bounding_radius(h) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(g::equivalent_diameter(h) == doctest::Approx(std::sqrt(6 * std::sqrt(3.0) / pi)).epsilon(1e-15));
}

TEST_CASE("square [-1,1]^2 cut along y = 0 gives two rectangles of area 2") {
  const g::polygon sq({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  const auto r = g::split(sq, g::line<double>{vec2(0, 0), vec2(1, 0)});
  REQUIRE(r.status == g::split_status::split);
  CHECK(g::area(r.left) == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(g::area(r.right) == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(g::centroid(r.left).x() == doctest::Approx(0.0).epsilon(1e-15));
  CHECK(g::centroid(r.left).y() == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(g::centroid(r.right).y() == doctest::Approx(-0.5).epsilon(1e-15));
  CHECK(r.left.size() == 4);
  CHECK(r.right.size() == 4);
}

TEST_CASE("hexagon of circumradius 1 cut along the x-axis (through two vertices) gives two trapezoids") {
  const g::polygon h = regular(6, 1.0);
  const auto r = g::split(h, g::line<double>{vec2(0, 0), vec2(1, 0)});
  REQUIRE(r);
  CHECK(r.left.size() == 4);
  CHECK(r.right.size() == 4);
  CHECK(g::area(r.left) == doctest::Approx(3 * std::sqrt(3.0) / 4).epsilon(1e-15));
  CHECK(g::area(r.right) == doctest::Approx(3 * std::sqrt(3.0) / 4).epsilon(1e-15));
  // Trapezoid with bases 2 and 1, height sqrt(3)/2: centroid at h (b + 2a) / (3 (a + b)) = 2
  // sqrt(3)/9.
  CHECK(g::centroid(r.left).y() == doctest::Approx(2 * std::sqrt(3.0) / 9).epsilon(1e-15));
  CHECK(g::centroid(r.right).y() == doctest::Approx(-2 * std::sqrt(3.0) / 9).epsilon(1e-15));
}

TEST_CASE("split: along an edge, outside, touching a vertex, diagonal, sliver") {
  const g::polygon sq({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  CHECK(g::split(sq, g::line<double>{vec2(0, -1), vec2(1, 0)}).status == g::split_status::misses);
  CHECK(g::split(sq, g::line<double>{vec2(0, 1), vec2(-1, 0)}).status == g::split_status::misses);
  CHECK(g::split(sq, g::line<double>{vec2(0, 3), vec2(1, 0)}).status == g::split_status::misses);
  CHECK(g::split(sq, g::line<double>{vec2(1, 1), vec2(1, -1)}).status == g::split_status::misses);
  const auto d = g::split(sq, g::line<double>{vec2(-1, -1), vec2(1, 1)});  // through two vertices
  REQUIRE(d);
  CHECK(d.left.size() == 3);
  CHECK(d.right.size() == 3);
  CHECK(g::area(d.left) == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(g::centroid(d.left).x() == doctest::Approx(-1.0 / 3).epsilon(1e-15));
  const auto v = g::split(sq, g::line<double>{vec2(-1, -1), vec2(2, 1)});  // a vertex and an edge
  REQUIRE(v);
  CHECK(g::area(v.right) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(g::area(v.left) == doctest::Approx(3.0).epsilon(1e-15));
  // A cut at y = 0.99 leaves 0.5 % of the area on the left: a sliver below 1 %, a split below 0.1
  // %.
  const g::line<double> near_edge{vec2(0, 0.99), vec2(1, 0)};
  const auto s = g::split(sq, near_edge, 0.01);
  CHECK(s.status == g::split_status::sliver);
  CHECK(!s);
  CHECK(g::area(s.left) == doctest::Approx(0.02).epsilon(1e-12));
  CHECK(g::split(sq, near_edge, 0.001).status == g::split_status::split);
}

TEST_CASE("clip by a half-plane") {
  const g::polygon sq({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
  const g::polygon top = g::clip(sq, g::line<double>{vec2(0, 0.5), vec2(1, 0)});
  CHECK(g::area(top) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(g::centroid(top).y() == doctest::Approx(0.75).epsilon(1e-15));
  CHECK(g::clip(sq, g::line<double>{vec2(0, 2), vec2(1, 0)}).empty());
  CHECK(g::clip(sq, g::line<double>{vec2(0, -2), vec2(1, 0)}).size() == 4);
  CHECK(g::clip(sq, g::line<double>{vec2(0, 1), vec2(1, 0)}).empty());  // only the edge remains
  // An empty result has zero area and widths, and no centroid (an error, not a NaN).
  const g::polygon none = g::clip(sq, g::line<double>{vec2(0, 2), vec2(1, 0)});
  CHECK(g::area(none) == 0.0);
  CHECK(g::feret(none).max == 0.0);
  CHECK(has(message_of<sbfdem::invalid_polygon>([&] { g::centroid(none); }), "fewer than 3 vertices"));
  const g::polygon flat = g::polygon::from_valid_ccw({{0, 0}, {1, 0}, {2, 0}});
  CHECK(has(message_of<sbfdem::invalid_polygon>([&] { g::centroid(flat); }), "zero area"));
}

TEST_CASE("convex intersection: overlapping squares, disjoint, nested, fixed buffer") {
  const g::polygon a({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  const g::polygon b({{1, 1}, {3, 1}, {3, 3}, {1, 3}});
  const g::overlap_result<double> o = g::overlap(a, b);
  CHECK(o.area == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(o.centroid.x() == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(o.centroid.y() == doctest::Approx(1.5).epsilon(1e-15));
  g::ring_buffer<double, 16> buf;
  const g::overlap_result<double> ob = g::overlap(a, b, buf);
  CHECK(ob.area == o.area);
  CHECK(buf.size == 4);
  CHECK(g::intersection_ring(a, g::polygon{}).empty());
  CHECK(g::intersection_ring(g::polygon{}, a).empty());
  const g::polygon far({{5, 5}, {6, 5}, {6, 6}});
  CHECK(g::overlap(a, far).empty());
  CHECK(g::intersection_ring(a, far).empty());
  const g::polygon inner({{0.5, 0.5}, {1, 0.5}, {1, 1}});
  CHECK(g::overlap(a, inner).area == doctest::Approx(0.125).epsilon(1e-15));
  CHECK(g::overlap(inner, a).area == doctest::Approx(0.125).epsilon(1e-15));
  g::ring_buffer<double, 6> small;
  CHECK(has(message_of<sbfdem::invalid_parameter>([&] { g::overlap(a, b, small); }), "capacity 6"));
}

TEST_CASE("point location and star convexity") {
  const g::polygon h = regular(6, 1.0);
  CHECK(g::locate(h, vec2(0, 0)) == g::point_location::inside);
  CHECK(g::locate(h, vec2(1, 0)) == g::point_location::boundary);
  CHECK(g::locate(h, vec2(0, std::sqrt(3.0) / 2)) == g::point_location::boundary);
  CHECK(g::locate(h, vec2(0, 0.9)) == g::point_location::outside);
  CHECK(g::contains(h, vec2(0.5, 0.5)));
  CHECK(!g::contains(h, vec2(1.01, 0)));
  // Inradius sqrt(3)/2: the centroid's clearance from every edge.
  CHECK(g::min_edge_clearance(h, vec2(0, 0)).distance == doctest::Approx(std::sqrt(3.0) / 2).epsilon(1e-15));
  CHECK(g::is_star_convex_about(h, g::centroid(h)));
  // Edge 1 runs from 60 to 120 degrees (the top edge); a point above it is not seen by it.
  const vec2 above(0, 1);
  CHECK(g::min_edge_clearance(h, above).edge == 1);
  CHECK(g::min_edge_clearance(h, above).distance == doctest::Approx(std::sqrt(3.0) / 2 - 1).epsilon(1e-15));
  CHECK(!g::is_star_convex_about(h, above));
  const std::string m = message_of<sbfdem::invalid_polygon>([&] { g::check_star_convex_about(h, above, "grain 4"); });
  CHECK(has(m, "grain 4"));
  CHECK(has(m, "edge 1 (vertex 1 to 2)"));
  // On the boundary: no positive margin.
  CHECK(!g::is_star_convex_about(h, vec2(1, 0)));
  CHECK_NOTHROW(g::check_star_convex_about(h, vec2(0.3, -0.2), "grain 4"));
}

TEST_CASE("Boost.Geometry sees a counter-clockwise open ring with positive area") {
  const g::polygon h = regular(6, 1.0, vec2(2, 3));
  CHECK(bg::area(h) > 0);
  CHECK(bg::area(h) == doctest::Approx(g::area(h)).epsilon(1e-14));
  CHECK(bg::is_valid(h));
  CHECK(bg::within(vec2(2.5, 3.1), h));
  CHECK(!bg::within(vec2(4, 3), h));
  vec2 c;
  bg::centroid(h, c);
  CHECK((c - g::centroid(h)).norm() < 1e-14);
  CHECK(bg::perimeter(h) == doctest::Approx(6.0).epsilon(1e-14));
  CHECK(bg::num_points(h) == 6);
  // The trap: Boost's default ring is clockwise and closed, so the same vertices give -A there.
  bg::model::ring<vec2> cw(h.begin(), h.end());
  cw.push_back(h[0]);
  CHECK(bg::area(cw) == doctest::Approx(-g::area(h)).epsilon(1e-14));
}

TEST_CASE("random convex polygons: split conservation, children, centroids, moments") {
  std::mt19937_64 rng(20261213);
  std::uniform_int_distribution<std::size_t> k(3, 60);
  int splits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const g::polygon p = random_convex(rng, k(rng));
    const double a = g::area(p), size = g::feret(p).max;
    const auto r = g::split(p, random_line(rng, p));
    if (r.status != g::split_status::split) continue;
    ++splits;
    const double al = g::area(r.left), ar = g::area(r.right);
    CHECK(rel(al + ar, a) < 1e-12);
    // Children are convex and counter-clockwise: validation accepts them without reversing.
    const g::polygon lv(r.left.vertices(), "left child"), rv(r.right.vertices(), "right child");
    CHECK(lv[0] == r.left[0]);
    CHECK(rv[0] == r.right[0]);
    const vec2 c = (al * g::centroid(r.left) + ar * g::centroid(r.right)) / (al + ar);
    CHECK((c - g::centroid(p)).norm() < 1e-12 * size);
    // Parallel-axis theorem: J = sum (J_i + A_i |c_i - c|^2).
    const double j = g::polar_moment(r.left) + al * (g::centroid(r.left) - c).squaredNorm() + g::polar_moment(r.right) +
                     ar * (g::centroid(r.right) - c).squaredNorm();
    CHECK(rel(j, g::polar_moment(p)) < 1e-11);
  }
  CHECK(splits > 1500);
}

TEST_CASE("random convex polygons: cuts through two vertices and along edges") {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::size_t> k(4, 50);
  for (int trial = 0; trial < 1000; ++trial) {
    const g::polygon p = random_convex(rng, k(rng));
    if (p.size() < 4) continue;  // a triangle has no diagonal
    const std::size_t n = p.size(), i = std::size_t(trial) % n, j = (i + 2 + std::size_t(trial) % (n - 3)) % n;
    const auto r = g::split(p, g::line<double>{p[i], p[j] - p[i]});  // a diagonal
    REQUIRE(r);
    CHECK(rel(g::area(r.left) + g::area(r.right), g::area(p)) < 1e-12);
    CHECK(r.left.size() + r.right.size() == n + 2);  // the two vertices go to both, nothing added
    CHECK_NOTHROW(g::polygon(r.left.vertices()));
    CHECK_NOTHROW(g::polygon(r.right.vertices()));
    CHECK(g::split(p, g::line<double>{p[i], p.vertex(i + 1) - p[i]}).status == g::split_status::misses);
    CHECK(g::split(p, g::line<double>{p[i], p[i] - p.vertex(i + 1)}).status == g::split_status::misses);
  }
}

TEST_CASE("random convex polygons: intersection with itself, a disjoint copy, symmetry, Boost") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> k(3, 40);
  g::ring_buffer<double> buf;
  int overlapping = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const g::polygon a = random_convex(rng, k(rng));
    const g::polygon b = moved(random_convex(rng, k(rng)), random_line(rng, a).point);
    CHECK(rel(g::overlap(a, a).area, g::area(a)) < 1e-12);
    const Eigen::AlignedBox2d box = g::bounding_box(a);
    ring_t shifted;
    for (const vec2& q : a) shifted.push_back(q + vec2(box.sizes().x() * 1.5, 0));
    CHECK(g::overlap(a, g::polygon(shifted)).area == 0.0);
    const g::overlap_result<double> ab = g::overlap(a, b), ba = g::overlap(b, a);
    const double scale = std::min(g::area(a), g::area(b));
    // Round-off of crossing points: eps * |coordinates| * (the smaller polygon's diameter).
    const double m = std::max(magnitude(a), magnitude(b));
    const double noise = 16 * std::numeric_limits<double>::epsilon() * m * std::min(g::feret(a).max, g::feret(b).max);
    CHECK(std::abs(ab.area - ba.area) <= 1e-12 * scale + noise);
    CHECK(std::abs(ab.area - brute_overlap_area(a, b)) <= 1e-10 * scale);
    CHECK(std::abs(brute_overlap_area(a, b) - bg_overlap_area(a, b)) <= 1e-10 * scale + noise);
    if (ab.area > 1e-6 * scale) {
      ++overlapping;
      CHECK((ab.centroid - ba.centroid).norm() <= 1e-9 * g::feret(a).max);
      CHECK(g::contains(a, ab.centroid, 1e-9));
      CHECK(g::contains(b, ab.centroid, 1e-9));
    }
    const g::overlap_result<double> fixed = g::overlap(a, b, buf);
    CHECK(fixed.area == ab.area);  // the same arithmetic, bit for bit
  }
  CHECK(overlapping > 100);
}

namespace {
// a's boundary inside b, summed edge by edge: each edge of a clipped to b by the parameters of its
// crossings with b's edge lines (Cyrus–Beck), independent of the ring.
vec2 chord_by_edges(const g::polygon& a, const g::polygon& b) {
  vec2 sum = vec2::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const vec2 p = a[i], d = a.vertex(i + 1) - p;
    double t0 = 0, t1 = 1;
    for (std::size_t j = 0; j < b.size() && t0 < t1; ++j) {
      const vec2 e = b.vertex(j + 1) - b[j];
      const double s0 = sbfdem::cross<double>(e, p - b[j]), ds = sbfdem::cross<double>(e, d);
      if (ds == 0) {
        if (s0 < 0) t1 = t0;
      } else if (ds > 0) {
        t0 = std::max(t0, -s0 / ds);
      } else {
        t1 = std::min(t1, -s0 / ds);
      }
    }
    if (t0 < t1) sum += (t1 - t0) * d;
  }
  return sum;
}
}  // namespace

TEST_CASE("tagged convex intersection: the same ring, each edge on the polygon edge its tag names") {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> k(3, 24);
  int overlapping = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const g::polygon a = random_convex(rng, k(rng));
    const g::polygon b = moved(random_convex(rng, k(rng)), random_line(rng, a).point);
    const std::size_t cap = a.size() + b.size();
    ring_t ring(cap), scratch(cap), plain(cap), plain_scratch(cap);
    std::vector<std::uint32_t> tags(cap), tag_scratch(cap);
    const std::size_t n = g::intersection_ring(a.vertices().data(), a.size(), b.vertices().data(), b.size(),
                                               ring.data(), scratch.data(), tags.data(), tag_scratch.data(), cap);
    REQUIRE(n == g::intersection_ring(a.vertices().data(), a.size(), b.vertices().data(), b.size(), plain.data(),
                                      plain_scratch.data(), cap));
    if (n == 0) continue;
    ++overlapping;
    CHECK(std::equal(ring.begin(), ring.begin() + n, plain.begin()));  // the tags change no point
    const double size = std::max(g::feret(a).max, g::feret(b).max), tol = 1e-9 * size;
    vec2 chord = vec2::Zero();
    bool on_edge = true;
    for (std::size_t i = 0; i < n; ++i) {
      const vec2 p = ring[i], q = ring[i + 1 == n ? 0 : i + 1];
      REQUIRE(tags[i] < a.size() + b.size());
      const g::polygon& owner = tags[i] < a.size() ? a : b;
      const std::size_t e = tags[i] < a.size() ? tags[i] : tags[i] - a.size();
      const vec2 u = owner[e], w = owner.vertex(e + 1), dir = (w - u).normalized();
      // Both ends on the edge (its line, between its ends), and the ring runs along it.
      for (const vec2& x : {p, q})
        on_edge = on_edge && std::abs(sbfdem::cross<double>(dir, x - u)) <= tol && (x - u).dot(dir) >= -tol &&
                  (x - w).dot(dir) <= tol;
      on_edge = on_edge && (q - p).dot(dir) >= -tol;
      if (tags[i] < a.size()) chord += q - p;
    }
    CHECK(on_edge);
    CHECK((chord - chord_by_edges(a, b)).norm() <= 1e-9 * size);
  }
  CHECK(overlapping > 100);
}

TEST_CASE("random convex polygons: Feret widths against brute force, Boost area, locate, cleanup") {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::size_t> k(3, 80);
  for (int trial = 0; trial < 2000; ++trial) {
    const g::polygon p = random_convex(rng, k(rng));
    const g::feret_widths<double> f = g::feret(p), b = feret_brute(p);
    CHECK(rel(f.min, b.min) < 1e-12);
    CHECK(rel(f.max, b.max) < 1e-12);
    CHECK(f.min <= f.max);
    CHECK(f.max <= 2 * g::bounding_radius(p) * (1 + 1e-12));
    // Boost's shoelace works on absolute coordinates: cancellation eps * (offset / size)^2 <=
    // 1e-10.
    CHECK(rel(bg::area(p), g::area(p)) < 1e-10);
    CHECK(g::locate(p, g::centroid(p)) == g::point_location::inside);
    CHECK(g::is_star_convex_about(p, g::centroid(p)));
    CHECK(g::locate(p, p[0]) == g::point_location::boundary);
    CHECK(g::cleaned(p).size() == p.size());
    // A point beyond edge i (outward from its midpoint) is outside, and edge i is the culprit.
    const std::size_t i = std::size_t(trial) % p.size();
    const vec2 e = p.vertex(i + 1) - p[i];
    const vec2 out = 0.5 * (p[i] + p.vertex(i + 1)) - 1e-3 * f.min * sbfdem::perp<double>(e.normalized());
    CHECK(g::locate(p, out) == g::point_location::outside);
  }
}

TEST_CASE("Feret widths of cones: one vertex antipodal to a long chain") {
  // Apex at the origin, an arc of radius 1 about (c, 0): the farthest vertex from the apex lies in
  // the middle of its antipodal chain, which the calipers must walk through.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 500; ++trial) {
    const double c = 0.3 + 3 * u(rng), half = 0.3 + 1.0 * u(rng), skew = 0.5 * (u(rng) - 0.5);
    ring_t v{{0, 0}};
    const std::size_t m = 3 + std::size_t(20 * u(rng));
    for (std::size_t i = 0; i < m; ++i) {
      const double t = skew - half + 2 * half * (double(i) + 0.5 * u(rng)) / double(m);
      v.push_back(vec2(c + std::cos(t), std::sin(t)));
    }
    const g::polygon p(hull(v), "cone");
    const g::feret_widths<double> f = g::feret(p), b = feret_brute(p);
    CHECK(rel(f.max, b.max) < 1e-14);
    CHECK(rel(f.min, b.min) < 1e-12);
  }
}

TEST_CASE("hard case: sliver of aspect ratio 1e4") {
  const Eigen::Matrix2d rot = sbfdem::rotation(0.3);
  ring_t v;
  for (const vec2& q : ring_t{{0, 0}, {1, 0}, {1, 1e-4}, {0, 1e-4}}) v.push_back(rot * q);
  const g::polygon s(v, "sliver");
  CHECK(g::area(s) == doctest::Approx(1e-4).epsilon(1e-12));
  CHECK(g::feret(s).min == doctest::Approx(1e-4).epsilon(1e-10));
  CHECK((g::feret(s).min_edge == 0 || g::feret(s).min_edge == 2));  // flush with a long side
  CHECK(g::feret(s).max == doctest::Approx(std::sqrt(1 + 1e-8)).epsilon(1e-14));
  const auto along = g::split(s, g::line<double>{rot * vec2(0, 5e-5), rot * vec2(1, 0)});
  REQUIRE(along);
  CHECK(rel(g::area(along.left) + g::area(along.right), g::area(s)) < 1e-12);
  CHECK(g::area(along.left) == doctest::Approx(5e-5).epsilon(1e-10));
  const auto across = g::split(s, g::line<double>{rot * vec2(0.25, 0), rot * vec2(0, 1)});
  REQUIRE(across);
  CHECK(g::area(across.left) == doctest::Approx(0.25e-4).epsilon(1e-10));
  CHECK(g::overlap(s, s).area == doctest::Approx(g::area(s)).epsilon(1e-12));
}

TEST_CASE("hard case: a vertex 1e-12 from an edge") {
  // Bottom edge midpoint moved 1e-12 outwards (convex) and inwards (reflex within the tolerance).
  for (const double dy : {-1e-12, 1e-12}) {
    const g::polygon p({{0, 0}, {0.5, dy}, {1, 0}, {1, 1}, {0, 1}}, "near-collinear");
    CHECK(g::area(p) == doctest::Approx(1 - dy / 2).epsilon(1e-15));
    const g::polygon c = g::cleaned(p);
    CHECK(c.size() == 4);
    CHECK(g::area(c) == doctest::Approx(1.0).epsilon(1e-15));
    CHECK(g::feret(p).min == doctest::Approx(1.0).epsilon(1e-11));
  }
  // A reflex dent of 1e-6 is a real non-convexity.
  CHECK(has(message_of<sbfdem::invalid_polygon>([] {
              g::polygon({{0, 0}, {0.5, 1e-6}, {1, 0}, {1, 1}, {0, 1}}, "dented");
            }),
            "dented: vertex 1 (0.5, 9.9999999999999995e-07) makes a reflex"));
  // A cut passing 1e-13 from a vertex snaps to it: no near-duplicate vertex, exact conservation.
  const g::polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const auto r = g::split(sq, g::line<double>{vec2(1 + 1e-13, 0), vec2(-1, 1)});
  REQUIRE(r);
  CHECK(r.left.size() == 3);
  CHECK(r.right.size() == 3);
  CHECK(rel(g::area(r.left) + g::area(r.right), 1.0) < 1e-15);
  // A cut 1e-11 from an edge snaps onto it (misses); without snapping it leaves a sliver child,
  // which the area fraction rejects.
  CHECK(g::split(sq, g::line<double>{vec2(0, 1e-11), vec2(1, 0)}).status == g::split_status::misses);
  const auto thin = g::split(sq, g::line<double>{vec2(0, 1e-11), vec2(1, 0)}, 1e-6, 0.0);
  CHECK(thin.status == g::split_status::sliver);
  CHECK(rel(g::area(thin.left) + g::area(thin.right), 1.0) < 1e-15);
}

TEST_CASE("hard case: coordinates offset by 1e6 with size 1e-3") {
  const vec2 o(1e6, 1e6);
  const double r = 1e-3;
  const g::polygon h = regular(6, r, o, 0.1);
  ring_t local;
  for (const vec2& q : h) local.push_back(q - o);  // exact (Sterbenz): the same rounded polygon
  const g::polygon l(local);
  CHECK(rel(g::area(h), g::area(l)) < 1e-12);
  CHECK(rel(g::area(h), 3 * std::sqrt(3.0) / 2 * r * r) < 1e-6);  // coordinates rounded to 1e-10
  CHECK((g::centroid(h) - o - g::centroid(l)).norm() < 1e-12 * r);
  CHECK(rel(g::polar_moment(h), g::polar_moment(l)) < 1e-9);
  CHECK(rel(g::feret(h).min, g::feret(l).min) < 1e-12);
  CHECK(rel(g::feret(h).max, 2 * r) < 1e-6);
  const auto s = g::split(h, g::line<double>{o, vec2(1, 0.3)});
  REQUIRE(s);
  // The two cut points are rounded to the 1e6 grid (half an ulp, 5.8e-11, off their edges): no
  // representation in these coordinates can do better than |dA| <= ulp(1e6) * (edge length).
  const double ulp = std::nextafter(1e6, 2e6) - 1e6;
  CHECK(std::abs(g::area(s.left) + g::area(s.right) - g::area(h)) <= ulp * r);
  CHECK(rel(g::area(s.left), g::area(h) / 2) < 1e-6);
  CHECK(rel(g::overlap(h, h).area, g::area(h)) < 1e-12);
  CHECK(g::locate(h, o) == g::point_location::inside);
  CHECK(g::cleaned(h).size() == 6);
  ring_t bad = {o, o + vec2(r, 0), o + vec2(r, 1e-13)};
  CHECK(has(message_of<sbfdem::invalid_polygon>([&] { g::polygon(bad, "offset"); }), "coincides"));
}

TEST_CASE("hard case: 1000-gon") {
  const std::size_t n = 1000;
  const g::polygon p = regular(n, 1.0);
  CHECK(rel(g::area(p), 0.5 * double(n) * std::sin(2 * pi / double(n))) < 1e-13);
  // J of a regular n-gon of circumradius R: n R^4 sin(2pi/n) (2 + cos(2pi/n)) / 12.
  CHECK(rel(g::polar_moment(p), double(n) * std::sin(2 * pi / double(n)) * (2 + std::cos(2 * pi / double(n))) / 12) <
        1e-13);
  CHECK(rel(g::feret(p).min, 2 * std::cos(pi / double(n))) < 1e-14);
  CHECK(rel(g::feret(p).max, 2.0) < 1e-15);
  CHECK(g::cleaned(p).size() == n);
  const auto s = g::split(p, g::line<double>{vec2(0, 0), vec2(std::cos(0.1234), std::sin(0.1234))});
  REQUIRE(s);
  CHECK(rel(g::area(s.left) + g::area(s.right), g::area(p)) < 1e-13);
  CHECK(rel(g::area(s.left), g::area(p) / 2) < 1e-5);  // a chord through the centre, n-gon symmetry
  const g::polygon q = regular(n, 1.0, vec2(0.5, 0), 0.001);
  CHECK(rel(g::overlap(p, q).area, bg_overlap_area(p, q)) < 1e-10);
  CHECK(g::intersection_ring(p, q).size() <= 2 * n);
}

TEST_CASE("cleanup merges near-coincident vertices and rejects what is too thin") {
  const g::polygon p = g::polygon::from_valid_ccw({{0, 0}, {1, 0}, {1 + 1e-11, 1e-11}, {1, 1}, {0, 1}});
  const g::polygon c = g::cleaned(p, {}, "fragment");
  CHECK(c.size() == 4);
  CHECK(c[1] == vec2(1, 0));
  CHECK(g::area(c) == doctest::Approx(1.0).epsilon(1e-10));
  const g::polygon needle = g::polygon::from_valid_ccw({{0, 0}, {1, 0}, {0.5, 1e-11}});
  CHECK(has(message_of<sbfdem::invalid_polygon>([&] { g::cleaned(needle, {}, "fragment of grain 3"); }),
            "fragment of grain 3: zero area"));
  CHECK(has(message_of<sbfdem::invalid_parameter>([&] { g::cleaned(p, {-1.0, 1e-9}, "f"); }), "cleanup tolerances"));
}

TEST_CASE("every invalid input throws invalid_polygon naming the polygon and the vertex") {
  using E = sbfdem::invalid_polygon;
  const auto msg = [](ring_t v) { return message_of<E>([&] { g::polygon(v, "grain 7"); }); };
  CHECK(msg({{0, 0}, {1, 0}}) == "grain 7: needs at least 3 vertices, got 2");
  CHECK(has(msg({{0, 0}, {1, std::nan("")}, {0, 1}}), "grain 7: vertex 1 (1, nan) is not finite"));
  CHECK(has(msg({{0, 0}, {std::numeric_limits<double>::infinity(), 0}, {0, 1}}), "vertex 1 (inf, 0) is not finite"));
  CHECK(has(msg({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "grain 7: vertex 2 (1, 0) coincides with vertex 1"));
  CHECK(has(msg({{0, 0}, {1, 0}, {1, 1e-12}, {0, 1}}), "vertex 2 (1, 9.9999999999999998e-13) coincides with vertex 1"));
  CHECK(has(msg({{0, 0}, {1, 0}, {0, 1}, {0, 0}}), "grain 7: vertex 0 (0, 0) coincides with vertex 3"));
  CHECK(has(msg({{0, 0}, {1, 1}, {2, 2}}), "grain 7: zero area"));
  // Bow tie: the lobes cancel (zero area), yet the vertices are not collinear: the crossing is named.
  CHECK(msg({{0, 0}, {1, 1}, {1, 0}, {0, 1}}) ==
        "grain 7: the boundary is self-intersecting: edge from vertex 0 to 1 crosses edge from vertex 2 to 3");
  // Bow tie with unequal lobes (clockwise overall): the crossing, not the reflex vertex it makes.
  CHECK(msg({{0, 0}, {2, 2}, {2, 0}, {0, 1}}) ==
        "grain 7: the boundary is self-intersecting: edge from vertex 0 to 1 crosses edge from vertex 2 to 3");
  // Scale first: a coordinate whose square overflows, or a polygon whose size underflows, is not
  // reported as coincident vertices.
  CHECK(has(msg({{0, 0}, {1e308, 0}, {0, 1}}),
            "grain 7: vertex 1 (1e+308, 0) is too far out: coordinates must lie within +-7.23701e+75"));
  CHECK(has(msg({{0, 0}, {0, 1}, {-1, -1e300}}), "grain 7: vertex 2 (-1, -1.0000000000000001e+300) is too far out"));
  CHECK(has(msg({{0, 0}, {1e-300, 0}, {0, 1e-300}}),
            "grain 7: the polygon is too small: its extent 1e-300 (largest coordinate difference) is below 1.95"));
  // A clockwise ring is numbered as given: the reflex vertex is input vertex 1.
  CHECK(has(msg({{0, 1}, {1, 0.5}, {2, 1}, {2, 0}, {0, 0}}),
            "grain 7: vertex 1 (1, 0.5) makes a reflex turn (counter-clockwise in a clockwise ring)"));
  // Pentagram: five left turns, but the boundary winds twice.
  ring_t star;
  for (int i = 0; i < 5; ++i) star.push_back(vec2(std::cos(4 * pi * i / 5), std::sin(4 * pi * i / 5)));
  CHECK(has(msg(star), "grain 7: the boundary is self-intersecting (it winds 2 times around)"));
  CHECK(has(msg({{0, 0}, {2, 0}, {1, 0}, {1, 1}}), "grain 7: vertex 1 (2, 0): the boundary folds back"));
  CHECK(has(msg({{0, 0}, {2, 0}, {1, 0.5}, {2, 1}, {0, 1}}), "grain 7: vertex 2 (1, 0.5) makes a reflex"));
  CHECK(has(message_of<sbfdem::invalid_parameter>([] {
              g::polygon({{0, 0}, {1, 0}, {0, 1}}, "grain 8", g::polygon_tolerances<double>{-1.0, 0.0});
            }),
            "grain 8: polygon tolerances"));
  const g::polygon sq({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  CHECK(has(message_of<sbfdem::invalid_parameter>([&] {
              g::split(sq, g::line<double>{vec2(0, 0), vec2(0, 0)});
            }),
            "non-zero finite direction"));
  CHECK(has(message_of<sbfdem::invalid_parameter>([&] {
              g::split(sq, g::line<double>{vec2(0, 0), vec2(1, 0)}, 0.5);
            }),
            "min_area_fraction must be in [0, 0.5)"));
  CHECK(has(message_of<sbfdem::invalid_parameter>([&] {
              g::split(sq, g::line<double>{vec2(0, 0), vec2(1, 0)}, 0.0, std::nan(""));
            }),
            "snap >= 0"));
}

TEST_CASE("the representable range: coordinates up to 7e75, extents down to 2e-76") {
  // The bounds: (2 max)^4 below the largest double, (min)^4 above the smallest normal one.
  CHECK(g::max_coordinate<double>() == doctest::Approx(7.237e75).epsilon(1e-3));
  CHECK(g::min_polygon_extent<double>() == doctest::Approx(1.954e-76).epsilon(1e-3));
  // Right triangles with legs s at both ends: area s^2/2 and polar moment about the centroid
  // s^4/18 (b h (b^2 + h^2) / 36 with b = h = s), to 1e-14 relative (shoelace rounding).
  for (const double s : {5e75, 1e-75}) {
    const g::polygon t({{0, 0}, {s, 0}, {0, s}}, "triangle");
    CHECK(g::area(t) == doctest::Approx(s * s / 2).epsilon(1e-14));
    CHECK(std::isfinite(g::polar_moment(t)));
    CHECK(g::polar_moment(t) / (s * s) / (s * s) == doctest::Approx(1.0 / 18).epsilon(1e-14));
  }
}

TEST_CASE("clockwise input is reversed, not rejected; tolerances scale with the polygon") {
  const g::polygon cw({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, "clockwise");
  CHECK(g::area(cw) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(cw[0] == vec2(1, 0));
  CHECK(cw[3] == vec2(0, 0));
  // The same shape at scales 1e-6 and 1e6 is valid; a near-duplicate at 1e-11 of the size is not.
  for (const double s : {1e-6, 1.0, 1e6}) {
    CHECK_NOTHROW(g::polygon({{0, 0}, {s, 0}, {s, s}, {0, s}}));
    CHECK_THROWS_AS(g::polygon({{0, 0}, {s, 0}, {s, s}, {s - 1e-11 * s, s}, {0, s}}), sbfdem::invalid_polygon);
    CHECK_NOTHROW(g::polygon({{0, 0}, {s, 0}, {s, s}, {s - 1e-8 * s, s}, {0, s}}));
  }
}
