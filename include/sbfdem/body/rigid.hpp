#pragma once
// The body models of the host (Traits::body_model, simulation/traits.hpp): how a grain moves.
// body::rigid, the default, is today's rigid grain: an empty policy, and the host compiles every
// body-model hook out for it (no S-element built, no storage, nothing in the step). The deformable
// model, whose grains carry their S-element's deformation, is body/deformable.hpp.
#include <type_traits>

namespace sbfdem::body {

// Rigid grains: no deformation, nothing to do.
struct rigid {};

// Whether the body model M gives its grains a deformation (anything but body::rigid).
template <class M>
inline constexpr bool is_deformable_v = !std::is_same_v<M, rigid>;

}  // namespace sbfdem::body
