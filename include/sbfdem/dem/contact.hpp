#pragma once
// A contact as reported after each step, and the energy account of the DEM.
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/grain.hpp"

namespace sbfdem::dem {

// One active contact. Forces act ON `first` at `point`; `second` receives the opposite. A
// grain–wall contact has the grain first.
template <class Scalar = double>
struct contact {
  using vector_type = point2<Scalar>;
  body_ref first, second;
  vector_type point = vector_type::Zero();             // world point on the line of action [m]
  vector_type normal = vector_type::Zero();            // unit, from first towards second
  vector_type normal_force = vector_type::Zero();      // on first, elastic + damping [N/m]
  vector_type tangential_force = vector_type::Zero();  // on first, friction [N/m]
  Scalar overlap = 0;                                  // overlap area [m^2]
  Scalar length = 0;      // contact length: the chord of first's boundary inside second [m]
  Scalar stiffness = 0;   // the law's tangent normal stiffness [N/m^2] (damping, servo, time step)
  bool engulfed = false;  // one body wholly inside the other: the law's fallback push (§2.2)
  vector_type force() const { return normal_force + tangential_force; }
};

// Energy bookkeeping [J/m]. With work and dissipation counted from the start, total() stays
// constant up to the integrator's error (the balance closes).
template <class Scalar = double>
struct energy_account {
  Scalar kinetic_translational = 0;
  Scalar kinetic_rotational = 0;
  Scalar elastic_normal = 0;      // stored by the contact law
  Scalar elastic_tangential = 0;  // stored in the friction springs
  Scalar work_gravity = 0;        // done on the grains since the start
  Scalar work_walls = 0;
  Scalar work_external = 0;        // by user body forces and torques
  Scalar dissipated_friction = 0;  // by Coulomb slip
  Scalar dissipated_damping = 0;   // by contact and local damping
  Scalar kinetic() const { return kinetic_translational + kinetic_rotational; }
  Scalar elastic() const { return elastic_normal + elastic_tangential; }
  Scalar total() const {
    return kinetic() + elastic() - work_gravity - work_walls - work_external + dissipated_friction + dissipated_damping;
  }
};

}  // namespace sbfdem::dem
