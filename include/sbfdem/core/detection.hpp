#pragma once
// C++17 detection idiom (N4502), used to state policy requirements as readable traits.
#include <type_traits>

namespace sbfdem {
namespace detail {
template <class AlwaysVoid, template <class...> class Op, class... Args>
struct detector : std::false_type {};
template <template <class...> class Op, class... Args>
struct detector<std::void_t<Op<Args...>>, Op, Args...> : std::true_type {};

template <class Default, class AlwaysVoid, template <class...> class Op, class... Args>
struct detected_or {
  using type = Default;
};
template <class Default, template <class...> class Op, class... Args>
struct detected_or<Default, std::void_t<Op<Args...>>, Op, Args...> {
  using type = Op<Args...>;
};
}  // namespace detail

// True when Op<Args...> is a valid type.
template <template <class...> class Op, class... Args>
inline constexpr bool is_detected_v = detail::detector<void, Op, Args...>::value;

// Op<Args...> when it is a valid type, else Default (the optional members of a traits bundle).
template <class Default, template <class...> class Op, class... Args>
using detected_or_t = typename detail::detected_or<Default, void, Op, Args...>::type;

}  // namespace sbfdem
