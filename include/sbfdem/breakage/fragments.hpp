#pragma once
// Fragment creation: a grain cut by a straight line into two convex children whose areas sum to
// the parent's, refused (with the reason) when a guard would be violated.
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem::breakage {

template <class Scalar = double>
struct fragment_guards {
  Scalar min_size = 0;                     // comminution limit [m]: a grain with d_eq below it never splits
  Scalar min_area_fraction = 0.05;         // smallest child area over parent area [-]
  Scalar min_angle = 0.17453292519943295;  // smallest interior angle of a child [rad] (10°)
  Scalar min_edge_length = 0;              // shortest edge of a child [m]
  // Vertices closer to the cut than snap * (parent diameter) are taken to lie on it, so the cut
  // never leaves an edge shorter than that next to an old vertex [-].
  Scalar snap = Scalar(1e-6);

  void validate() const {
    check(min_size >= 0, "min_size", min_size);
    check(min_area_fraction >= 0 && min_area_fraction < Scalar(0.5), "min_area_fraction", min_area_fraction);
    check(min_angle >= 0 && min_angle < Scalar(1.0471975511965976), "min_angle", min_angle);
    check(min_edge_length >= 0, "min_edge_length", min_edge_length);
    check(snap >= 0 && snap < Scalar(0.1), "snap", snap);
  }

 private:
  // `ok` is written so that NaN fails it.
  static void check(bool ok, const char* name, Scalar v) {
    if (!ok || !std::isfinite(v)) {
      std::ostringstream s;
      s.precision(6);
      s << "fragment_guards." << name << " is out of range: " << v;
      throw invalid_parameter(s.str());
    }
  }
};

// Why a split was made or refused.
enum class fragment_status {
  split,                    // two children
  below_comminution_limit,  // the parent is smaller than min_size
  misses,                   // the line does not cross the interior
  sliver,                   // a child is below min_area_fraction of the parent
  sharp_angle,              // a child has an interior angle below min_angle
  short_edge,               // a child has an edge shorter than min_edge_length
};
inline constexpr std::size_t fragment_status_count = 6;

inline const char* name(fragment_status s) {
  static const char* const names[fragment_status_count] = {
      "split", "below_comminution_limit", "misses", "sliver", "sharp_angle", "short_edge"};
  const auto i = static_cast<std::size_t>(s);
  return i < fragment_status_count ? names[i] : "unknown";
}

template <class Scalar = double>
struct fragments {
  fragment_status status = fragment_status::misses;
  std::array<geometry::convex_polygon<Scalar>, 2> children;  // left, right of the directed cut
  explicit operator bool() const noexcept { return status == fragment_status::split; }
};

namespace detail {
// Smallest interior angle of a convex ring [rad]: pi minus the largest turn.
template <class Scalar>
Scalar min_interior_angle(const geometry::convex_polygon<Scalar>& p) {
  Scalar max_turn(0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const point2<Scalar> e1 = p.vertex(i + 1) - p[i], e2 = p.vertex(i + 2) - p.vertex(i + 1);
    max_turn = std::max(max_turn, std::atan2(cross<Scalar>(e1, e2), e1.dot(e2)));
  }
  return Scalar(sbfdem::pi) - max_turn;
}

template <class Scalar>
Scalar min_edge(const geometry::convex_polygon<Scalar>& p) {
  Scalar m = (p.vertex(1) - p[0]).norm();
  for (std::size_t i = 1; i < p.size(); ++i) m = std::min(m, (p.vertex(i + 1) - p[i]).norm());
  return m;
}
}  // namespace detail

// Splits `parent` along `cut` under `guards` (validated by the caller once, not per split).
template <class Scalar>
fragments<Scalar> make_fragments(const geometry::convex_polygon<Scalar>& parent, const geometry::line<Scalar>& cut,
                                 const fragment_guards<Scalar>& guards) {
  fragments<Scalar> f;
  if (geometry::equivalent_diameter(parent) < guards.min_size) {
    f.status = fragment_status::below_comminution_limit;
    return f;
  }
  geometry::split_result<Scalar> s = geometry::split(parent, cut, guards.min_area_fraction, guards.snap);
  if (s.status != geometry::split_status::split) {
    f.status = s.status == geometry::split_status::sliver ? fragment_status::sliver : fragment_status::misses;
    return f;
  }
  f.children = {std::move(s.left), std::move(s.right)};
  f.status = fragment_status::split;
  for (const geometry::convex_polygon<Scalar>& c : f.children) {
    if (detail::min_interior_angle(c) < guards.min_angle) f.status = fragment_status::sharp_angle;
    if (detail::min_edge(c) < guards.min_edge_length) f.status = fragment_status::short_edge;
  }
  return f;
}

}  // namespace sbfdem::breakage
