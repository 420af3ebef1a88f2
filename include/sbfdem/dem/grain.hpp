#pragma once
// Grain state: a rigid convex polygon stored once in its body frame (about its centroid).
#include <cstdint>

#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"

namespace sbfdem::dem {

// Stable identifier of a grain (never reused within one simulation).
using grain_id = std::uint32_t;
// Stable identifier of a wall.
using wall_id = std::uint32_t;

// What a contact involves: a grain or a wall.
enum class body_kind : std::uint8_t { grain, wall };

struct body_ref {
  body_kind kind = body_kind::grain;
  std::uint32_t id = 0;
  friend bool operator==(const body_ref& a, const body_ref& b) { return a.kind == b.kind && a.id == b.id; }
};

// One grain. All vectors are in the world frame unless said otherwise; units SI per unit thickness.
template <class Scalar = double>
struct grain {
  using vector_type = point2<Scalar>;
  grain_id id = 0;
  geometry::convex_polygon<Scalar> body_shape;  // vertices relative to the centroid, angle 0
  vector_type position = vector_type::Zero();   // centroid [m]
  Scalar angle = 0;                             // rotation of the body frame [rad], CCW
  vector_type velocity = vector_type::Zero();   // [m/s]
  Scalar angular_velocity = 0;                  // [rad/s], CCW
  Scalar density = 0;                           // [kg/m^3]
  Scalar mass = 0;                              // [kg/m]
  Scalar inertia = 0;                           // about the centroid [kg m^2/m]
  int material_id = 0;
  Scalar radius = 0;                                 // bounding radius about the centroid [m]
  Scalar inradius = 0;                               // smallest distance from the centroid to an edge line [m]
  vector_type force = vector_type::Zero();           // last total force [N/m]
  Scalar torque = 0;                                 // last total torque about the centroid [N]
  vector_type acceleration = vector_type::Zero();    // last linear acceleration [m/s^2]
  Scalar angular_acceleration = 0;                   // last angular acceleration [rad/s^2]
  vector_type external_force = vector_type::Zero();  // user body force, kept until changed [N/m]
  Scalar external_torque = 0;                        // user torque, kept until changed [N]
};

}  // namespace sbfdem::dem
