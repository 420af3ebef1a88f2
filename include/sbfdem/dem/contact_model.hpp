#pragma once
// The contact model of a simulation: the normal law, the friction and the damping, each a value
// type that owns its parameters. A simulation holds one in its parameters
// (`sim.params().contact.law.area_stiffness`); describe() names its fields contact.law.*,
// contact.friction.*, contact.damping.*.
#include "sbfdem/core/detection.hpp"
#include "sbfdem/dem/contact_law.hpp"
#include "sbfdem/dem/damping.hpp"
#include "sbfdem/dem/friction.hpp"

namespace sbfdem::dem {

template <class Law = overlap_area_penalty, class Friction = coulomb_spring, class Damping = no_damping>
struct contact_model {
  using law_type = Law;
  using friction_type = Friction;
  using damping_type = Damping;
  Law law{};
  Friction friction{};
  Damping damping{};
};

template <class V, class L, class F, class D>
void describe(V& v, contact_model<L, F, D>& m) {
  v.object("law", m.law);
  v.object("friction", m.friction);
  v.object("damping", m.damping);
}

// Every requirement of a contact model on Scalar S, each with its own message.
template <class Model, class S>
constexpr bool check_contact_model() {
  using L = typename Model::law_type;
  using F = typename Model::friction_type;
  using D = typename Model::damping_type;
  static_assert(is_detected_v<grain_grain_t, L, S>,
                "the contact law needs grain_grain(overlap, polygon_view, polygon_view) -> normal_response");
  static_assert(is_detected_v<grain_wall_t, L, S>,
                "the contact law needs grain_wall(overlap, polygon_view, wall_view) -> normal_response");
  static_assert(is_detected_v<stiffness_bound_t, L, S>, "the contact law needs stiffness_bound(diameter, inradius)");
  static_assert(is_detected_v<friction_apply_t, F, S>,
                "the friction needs apply(spring&, normal, displacement, normal force) -> tangential_response");
  static_assert(is_detected_v<friction_stiffness_t, F>,
                "the friction needs stiffness() -> its tangential stiffness (0 without a spring)");
  static_assert(is_detected_v<contact_damping_t, D, S>,
                "the damping needs contact_force(m_eff, stiffness, approach velocity)");
  static_assert(is_detected_v<body_damping_t, D, S>,
                "the damping needs body(force&, torque&, velocity, angular velocity)");
  return true;
}

}  // namespace sbfdem::dem
