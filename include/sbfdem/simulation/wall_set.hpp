#pragma once
// The walls of the host: rigid half-planes or segments (dem/wall.hpp) with stable ids, their
// control (prescribed velocity or servo) and their motion over a step.
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/wall.hpp"

namespace sbfdem {

template <class S>
class wall_set {
 public:
  using wall_type = dem::wall<S>;
  using vector_type = point2<S>;
  using wall_id = dem::wall_id;

  wall_id add(const vector_type& a, const vector_type& b, dem::wall_kind kind, const vector_type& velocity) {
    const auto id = static_cast<wall_id>(walls_.size());
    check_points(a, b, "add_wall (wall " + std::to_string(id) + ")");
    wall_type w;
    w.id = id;
    w.kind = kind;
    w.a = a;
    w.b = b;
    w.velocity = velocity;
    walls_.push_back(w);
    return id;
  }
  // Replaces every wall by `walls` (a checkpoint, io/checkpoint.hpp); throws invalid_parameter,
  // leaving the set unchanged, unless wall k has id k and finite, distinct end points.
  void restore(std::vector<wall_type> walls) {
    for (std::size_t k = 0; k < walls.size(); ++k) {
      if (walls[k].id != k)
        throw invalid_parameter("wall state: wall " + std::to_string(k) + " has id " + std::to_string(walls[k].id));
      check_points(walls[k].a, walls[k].b, "wall state (wall " + std::to_string(k) + ")");
    }
    walls_ = std::move(walls);
    force_before_.clear();
  }
  std::vector<wall_type>& all() noexcept { return walls_; }
  const std::vector<wall_type>& all() const noexcept { return walls_; }
  // Throws invalid_parameter for an unknown id.
  wall_type& operator[](wall_id id) { return walls_[index(id)]; }
  const wall_type& operator[](wall_id id) const { return walls_[index(id)]; }

  void set_velocity(wall_id id, const vector_type& v) {
    wall_type& w = (*this)[id];
    w.control = dem::wall_control::velocity;
    w.velocity = v;
  }
  void set_position(wall_id id, const vector_type& a, const vector_type& b) {
    check_points(a, b, "set_wall_position (wall " + std::to_string(id) + ")");
    wall_type& w = (*this)[id];
    w.a = a;
    w.b = b;
  }
  void set_servo(wall_id id, const dem::servo_params<S>& s) {
    if (!(s.stress_length > 0) || !(s.gain >= 0) || !(s.max_speed >= 0))
      throw invalid_parameter("set_servo (wall " + std::to_string(id) +
                              "): stress_length must be > 0, gain and max_speed >= 0");
    wall_type& w = (*this)[id];
    w.control = dem::wall_control::servo;
    w.servo = s;
  }
  void set_servo_length(wall_id id, S length) {
    if (!(length > 0)) {
      std::ostringstream s;
      s.precision(6);
      s << "set_servo_length (wall " << id << "): length must be positive, got " << length;
      throw invalid_parameter(s.str());
    }
    (*this)[id].servo.stress_length = length;
  }

  // Every wall moves over dt, a servo wall at the velocity of its current stress; the forces
  // before the move are kept for the work of the step (forces_before()).
  void advance(S dt) {
    force_before_.clear();
    for (wall_type& w : walls_) {
      if (w.control == dem::wall_control::servo) w.velocity = dem::servo_velocity(w);
      w.a += dt * w.velocity;
      w.b += dt * w.velocity;
      force_before_.push_back(w.force);
    }
  }
  const std::vector<vector_type>& forces_before() const noexcept { return force_before_; }

 private:
  std::size_t index(wall_id id) const {
    if (id >= walls_.size()) throw invalid_parameter("wall " + std::to_string(id) + " does not exist");
    return id;
  }
  static void check_points(const vector_type& a, const vector_type& b, const std::string& where) {
    if (!a.allFinite() || !b.allFinite() || !((b - a).norm() > 0))
      throw invalid_parameter(where + ": the two points must be finite and distinct");
  }

  std::vector<wall_type> walls_;
  std::vector<vector_type> force_before_;
};

}  // namespace sbfdem
