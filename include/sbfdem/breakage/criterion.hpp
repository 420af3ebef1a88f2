#pragma once
// What a breakage criterion must provide, as a C++17 detection trait:
//   decision<Scalar> evaluate(const loaded_grain<Scalar>& grain) const;
// and may provide, to be given sampled stresses (loaded_grain::samples):
//   std::vector<double> sample_levels() const;  // xi levels in (0, 1] of the sector mid-lines
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/core/detection.hpp"

namespace sbfdem::breakage {

namespace detail {
template <class C, class Scalar>
using evaluate_t = decltype(std::declval<const C&>().evaluate(std::declval<const loaded_grain<Scalar>&>()));
template <class C, class Scalar>
using evaluate_result_t = std::enable_if_t<std::is_convertible_v<evaluate_t<C, Scalar>, decision<Scalar>>>;
template <class C>
using sample_levels_t = decltype(std::declval<const C&>().sample_levels());
}  // namespace detail

template <class C, class Scalar = double>
inline constexpr bool is_breakage_criterion_v = is_detected_v<detail::evaluate_result_t, C, Scalar>;

// True when the criterion asks for sampled stresses.
template <class C>
inline constexpr bool wants_stress_samples_v = is_detected_v<detail::sample_levels_t, C>;

// Fails to compile, with a message naming the missing member, unless C is a criterion.
template <class C, class Scalar = double>
constexpr bool check_breakage_criterion() {
  static_assert(is_breakage_criterion_v<C, Scalar>,
                "a breakage criterion needs a const member "
                "`breakage::decision<Scalar> evaluate(const breakage::loaded_grain<Scalar>&) const`");
  return true;
}

}  // namespace sbfdem::breakage
