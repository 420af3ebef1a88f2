#pragma once
// Split rules: from a grain and its breakage decision, the straight line along which it splits.
// A rule provides `std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>&,
// const decision<Scalar>&) const`; std::nullopt means "no admissible line: do not split".
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/clip.hpp"

namespace sbfdem::breakage {

// Tensile splitting: the line through the evaluation point along the major compression direction
// (for a Brazilian disc, the loaded diameter; docs/method.md §3.3).
struct split_along_major_compression {
  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>&, const decision<Scalar>& d) const {
    return geometry::line<Scalar>{d.point, d.stress.compression_direction()};
  }
};

// The two conjugate shear planes make +angle and -angle with the major compression direction c;
// plane 0 is c turned counter-clockwise by the decision's shear angle, plane 1 clockwise.
template <class Scalar>
point2<Scalar> conjugate_shear_direction(const decision<Scalar>& d, int plane) {
  const Scalar angle = plane == 0 ? d.shear_angle : -d.shear_angle;
  return rotation(angle) * d.stress.compression_direction();
}

// The force-weighted distance sum |F_i| dist(x_i, line) of the grain's contact loads from the line
// through `p` along the unit vector `t` [N].
template <class Scalar>
Scalar loaded_distance(const loaded_grain<Scalar>& g, const point2<Scalar>& p, const point2<Scalar>& t) {
  Scalar m(0);
  for (const contact_load<Scalar>& c : g.contacts) m += c.force.norm() * std::abs(cross<Scalar>(t, c.point - p));
  return m;
}

// Which conjugate plane a shear split takes. The stress at the evaluation point is symmetric about
// c, so it stresses both planes alike; the loading decides: the plane that runs closer to the
// contact forces (the smaller loaded_distance), as a shear fracture runs between offset loads.
// When that does not decide (the two sums differ by less than 1e-9 of sum |F_i| times the grain
// size: a symmetric loading, or no contacts), a uniform draw of a generator seeded by (seed, grain
// id) does, as for the per-grain Weibull strength (strength.hpp): no chirality, deterministic
// (docs/method.md §3.3).
template <class Scalar>
int favoured_conjugate_plane(const loaded_grain<Scalar>& g, const decision<Scalar>& d, std::uint64_t seed) {
  const Scalar m0 = loaded_distance(g, d.point, conjugate_shear_direction(d, 0));
  const Scalar m1 = loaded_distance(g, d.point, conjugate_shear_direction(d, 1));
  Scalar total(0);
  for (const contact_load<Scalar>& c : g.contacts) total += c.force.norm();
  if (std::abs(m0 - m1) > Scalar(1e-9) * total * g.size) return m0 < m1 ? 0 : 1;
  constexpr std::uint64_t stream = 0x636f6e6a75676174ULL;  // "conjugat": not the strength draws
  return uniform_open01(detail::splitmix64(seed ^ stream), static_cast<std::uint64_t>(g.id)) < 0.5 ? 0 : 1;
}

// Shear splitting: the line through the evaluation point at the decision's shear angle (pi/4, or
// pi/4 - phi/2 for Mohr–Coulomb) from the major compression direction, on the conjugate plane that
// favoured_conjugate_plane picks; `seed` drives the per-grain draw when the stress does not decide.
struct split_at_shear_angle {
  std::uint64_t seed = 0;

  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g, const decision<Scalar>& d) const {
    return geometry::line<Scalar>{d.point, conjugate_shear_direction(d, favoured_conjugate_plane(g, d, seed))};
  }
};

// The rule the failure mode asks for: tensile -> major compression, shear -> shear angle.
struct split_by_failure_mode {
  std::uint64_t seed = 0;  // of split_at_shear_angle's per-grain draw

  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g, const decision<Scalar>& d) const {
    if (d.mode == failure_mode::shear) return split_at_shear_angle{seed}.cut(g, d);
    return split_along_major_compression{}.cut(g, d);
  }
};

// The chord through the two contact points with the largest forces; no line when the grain has
// fewer than two contacts or they are closer than `min_separation` times the grain size.
template <class Scalar = double>
struct split_through_loaded_contacts {
  Scalar min_separation = Scalar(1e-3);

  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g, const decision<Scalar>&) const {
    const std::size_t n = g.contacts.size();
    if (n < 2) return std::nullopt;
    std::size_t a = 0, b = 1;
    if (g.contacts[b].force.squaredNorm() > g.contacts[a].force.squaredNorm()) std::swap(a, b);
    for (std::size_t i = 2; i < n; ++i) {
      const Scalar f = g.contacts[i].force.squaredNorm();
      if (f > g.contacts[a].force.squaredNorm()) {
        b = a;
        a = i;
      } else if (f > g.contacts[b].force.squaredNorm()) {
        b = i;
      }
    }
    const point2<Scalar> d = g.contacts[b].point - g.contacts[a].point;
    if (!(d.norm() > min_separation * g.size)) return std::nullopt;
    return geometry::line<Scalar>{g.contacts[a].point, d};
  }
};

namespace detail {
template <class R, class Scalar>
using cut_t = decltype(std::declval<const R&>().cut(std::declval<const loaded_grain<Scalar>&>(),
                                                    std::declval<const decision<Scalar>&>()));
template <class R, class Scalar>
using cut_result_t = std::enable_if_t<std::is_convertible_v<cut_t<R, Scalar>, std::optional<geometry::line<Scalar>>>>;
}  // namespace detail

template <class R, class Scalar = double>
inline constexpr bool is_split_rule_v = is_detected_v<detail::cut_result_t, R, Scalar>;

// Fails to compile, with a message naming the missing member, unless R is a split rule.
template <class R, class Scalar = double>
constexpr bool check_split_rule() {
  static_assert(is_split_rule_v<R, Scalar>,
                "a split rule needs a const member `std::optional<geometry::line<Scalar>> "
                "cut(const breakage::loaded_grain<Scalar>&, const breakage::decision<Scalar>&) const`");
  return true;
}

}  // namespace sbfdem::breakage
