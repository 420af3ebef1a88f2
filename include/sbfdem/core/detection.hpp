#pragma once
// C++17 detection idiom (N4502), used to state policy requirements as readable traits.
#include <type_traits>

namespace sbfdem {
namespace detail {
template <class AlwaysVoid, template <class...> class Op, class... Args>
struct detector : std::false_type {};
template <template <class...> class Op, class... Args>
struct detector<std::void_t<Op<Args...>>, Op, Args...> : std::true_type {};
}  // namespace detail

// True when Op<Args...> is a valid type.
template <template <class...> class Op, class... Args>
inline constexpr bool is_detected_v = detail::detector<void, Op, Args...>::value;

}  // namespace sbfdem
