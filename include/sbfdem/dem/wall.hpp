#pragma once
// Rigid walls: infinite half-planes or finite segments, grains on the left of the directed line
// a -> b. A wall moves with a prescribed velocity or is servo-controlled to hold a target normal
// stress (the lateral walls of a biaxial test).
#include <algorithm>
#include <cmath>

#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/narrow_phase.hpp"

namespace sbfdem::dem {

enum class wall_kind { half_plane, segment };
enum class wall_control { velocity, servo };

// Servo: the wall moves along its normal with v_n = G (σ_target − σ), |v_n| <= max_speed, where
// σ = N / stress_length is the normal force the grains exert per unit length (Itasca PFC servo).
template <class Scalar = double>
struct servo_params {
  Scalar target_stress = 0;  // [Pa] (compression positive)
  Scalar stress_length = 1;  // length over which the wall force acts [m]; set it every step
  Scalar gain = 0;           // G [m/(s Pa)]
  Scalar max_speed = 0;      // [m/s]; 0 means unlimited
};

template <class Scalar = double>
struct wall {
  using vector_type = point2<Scalar>;
  wall_id id = 0;
  wall_kind kind = wall_kind::half_plane;
  vector_type a = vector_type::Zero(), b = vector_type(1, 0);  // grains on the left of a -> b
  wall_control control = wall_control::velocity;
  vector_type velocity = vector_type::Zero();  // prescribed, or set by the servo [m/s]
  servo_params<Scalar> servo{};
  Scalar friction_coefficient = -1;         // Coulomb μ of this wall; negative: the contact friction's μ
  vector_type force = vector_type::Zero();  // total force the grains exert on the wall [N/m]
  Scalar normal_force = 0;                  // compressive normal force, −force·normal [N/m]
  int contacts = 0;                         // grains touching it after the last step

  vector_type direction() const { return (b - a).normalized(); }
  vector_type normal() const { return perp<Scalar>(direction()); }
  wall_view<Scalar> view() const { return {a, b, direction(), normal(), kind == wall_kind::segment}; }
  // Normal stress over the servo length [Pa].
  Scalar stress() const { return normal_force / servo.stress_length; }
};

// The velocity a servo wall takes for its current stress (Itasca PFC servo).
template <class Scalar>
point2<Scalar> servo_velocity(const wall<Scalar>& w) {
  Scalar v = w.servo.gain * (w.servo.target_stress - w.stress());
  if (w.servo.max_speed > 0) v = std::max(-w.servo.max_speed, std::min(w.servo.max_speed, v));
  return v * w.normal();
}

}  // namespace sbfdem::dem
