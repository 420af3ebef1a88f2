#pragma once
// Run-time choice among policies known at compile time: criterion_variant<C...> is a breakage
// criterion and split_rule_variant<R...> a split rule, each holding one alternative in a
// std::variant and forwarding to it. A driver that reads its criterion and split rule from a file
// (`sbfdem run`) instantiates the simulation once instead of once per combination.
//
//   using any_criterion = criterion_variant<tensile_at_centre<>, mohr_coulomb<>>;
//   any_criterion c{mohr_coulomb<>{3e6, 0.5, 1.5e6}};
#include <optional>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/geometry/clip.hpp"

namespace sbfdem::breakage {

template <class... Criteria>
struct criterion_variant {
  static_assert(sizeof...(Criteria) > 0, "criterion_variant needs at least one criterion");
  static_assert((check_breakage_criterion<Criteria>() && ...));

  std::variant<Criteria...> held;

  template <class Scalar>
  decision<Scalar> evaluate(const loaded_grain<Scalar>& g) const {
    return std::visit([&](const auto& c) { return decision<Scalar>(c.evaluate(g)); }, held);
  }
  // The held criterion's sample levels, or none (then no sampled stress is computed).
  std::vector<double> sample_levels() const {
    return std::visit(
        [](const auto& c) {
          if constexpr (wants_stress_samples_v<std::decay_t<decltype(c)>>) {
            return std::vector<double>(c.sample_levels());
          } else {
            return std::vector<double>{};
          }
        },
        held);
  }
};

template <class... Rules>
struct split_rule_variant {
  static_assert(sizeof...(Rules) > 0, "split_rule_variant needs at least one split rule");
  static_assert((check_split_rule<Rules>() && ...));

  std::variant<Rules...> held;

  template <class Scalar>
  std::optional<geometry::line<Scalar>> cut(const loaded_grain<Scalar>& g, const decision<Scalar>& d) const {
    return std::visit([&](const auto& r) { return std::optional<geometry::line<Scalar>>(r.cut(g, d)); }, held);
  }
};

}  // namespace sbfdem::breakage
