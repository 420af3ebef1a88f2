#pragma once
// Split rules: from a grain and its breakage decision, the straight line along which it splits.
// A rule provides `std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>&,
// const decision<Scalar>&) const`; std::nullopt means "no admissible line: do not split".
#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>

#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/clip.hpp"

namespace sbfdem::breakage {

// Tensile splitting: the line through the evaluation point along the major compression direction
// (for a Brazilian disc, the loaded diameter; method.md §3).
struct split_along_major_compression {
  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>&,
                                            const decision<Scalar>& d) const {
    return geometry::line<Scalar>{d.point, d.stress.compression_direction()};
  }
};

// Shear splitting: the line through the evaluation point at the decision's shear angle (pi/4, or
// pi/4 - phi/2 for Mohr–Coulomb) counter-clockwise from the major compression direction.
struct split_at_shear_angle {
  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>&,
                                            const decision<Scalar>& d) const {
    return geometry::line<Scalar>{d.point, rotation(d.shear_angle) * d.stress.compression_direction()};
  }
};

// The rule the failure mode asks for: tensile -> major compression, shear -> shear angle.
struct split_by_failure_mode {
  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g,
                                            const decision<Scalar>& d) const {
    if (d.mode == failure_mode::shear) return split_at_shear_angle{}.cut(g, d);
    return split_along_major_compression{}.cut(g, d);
  }
};

// The chord through the two contact points with the largest forces; no line when the grain has
// fewer than two contacts or they are closer than `min_separation` times the grain size.
template <class Scalar = double>
struct split_through_loaded_contacts {
  Scalar min_separation = Scalar(1e-3);

  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g,
                                            const decision<Scalar>&) const {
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
using cut_result_t =
    std::enable_if_t<std::is_convertible_v<cut_t<R, Scalar>, std::optional<geometry::line<Scalar>>>>;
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
