#pragma once
// The grain store of the host: every grain's state (dem::grain, the public record), its world-frame
// vertices and bounding box, and its pose at the last pair-list rebuild (the Verlet reference), in
// dense arrays kept in step by this type alone. Ids are stable and never reused; a removal moves
// the last grain into the freed slot, so dense indices change, ids do not. Each per-grain update
// (update_world, moved_since_reference) touches only its own grain's entries. What the hot loops
// read is kept apart from the grain records (~200 bytes each): the narrow phase's polygon views and
// the bounding circles of the grain–wall search, each in a dense array of its own.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/dem/broad_phase.hpp"
#include "sbfdem/dem/grain.hpp"
#include "sbfdem/dem/narrow_phase.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"

namespace sbfdem {

// A grain at rest of `world_shape`: stored about its centroid, with its mass, inertia and radii.
template <class S>
dem::grain<S> grain_at_rest(const geometry::convex_polygon<S>& world_shape, S density) {
  dem::grain<S> g;
  g.position = geometry::centroid(world_shape);
  std::vector<point2<S>> body;
  body.reserve(world_shape.size());
  for (const point2<S>& v : world_shape) body.push_back(v - g.position);
  g.body_shape = geometry::convex_polygon<S>::from_valid_ccw(std::move(body));
  g.density = density;
  g.mass = geometry::mass(g.body_shape, density);
  g.inertia = geometry::rotational_inertia(g.body_shape, density);
  const auto& v = g.body_shape.vertices();
  g.radius = 0;
  g.inradius = std::numeric_limits<S>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const point2<S> e = g.body_shape.vertex(i + 1) - v[i];
    g.radius = std::max(g.radius, v[i].norm());
    g.inradius = std::min(g.inradius, cross<S>(v[i], e) / e.norm());
  }
  return g;
}

// A grain a user adds, checked first (`where` names it in the message): invalid_parameter for a
// density that is not positive and finite or a velocity that is not finite, invalid_polygon for
// fewer than 3 vertices or no area. At rest of its shape, then given its motion and material.
template <class S>
dem::grain<S> new_grain(const geometry::convex_polygon<S>& world_shape, S density, int material_id,
                        const point2<S>& velocity, S angular_velocity, const std::string& where) {
  if (!(density > 0) || !std::isfinite(density)) {
    std::ostringstream s;
    s.precision(6);
    s << where << ": density must be positive and finite, got " << density;
    throw invalid_parameter(s.str());
  }
  if (world_shape.size() < 3) throw invalid_polygon(where + ": fewer than 3 vertices");
  if (!velocity.allFinite() || !std::isfinite(angular_velocity))
    throw invalid_parameter(where + ": velocity not finite");
  dem::grain<S> g = grain_at_rest(world_shape, density);
  g.velocity = velocity;
  g.angular_velocity = angular_velocity;
  g.material_id = material_id;
  if (!(g.mass > 0)) throw invalid_polygon(where + ": zero or negative area");
  return g;
}

template <class S>
class grain_store {
 public:
  using grain_type = dem::grain<S>;
  using vector_type = point2<S>;
  using grain_id = dem::grain_id;
  // A grain's bounding circle: its centroid and bounding radius.
  struct circle {
    vector_type centre = vector_type::Zero();
    S radius = 0;
  };

  // What a checkpoint keeps (io/checkpoint.hpp): the grains in storage order, their Verlet
  // references, the next id and the most vertices seen; the rest is derived from these.
  struct state {
    std::vector<grain_type> grains;
    std::vector<vector_type> reference_positions;
    std::vector<S> reference_angles;
    grain_id next_id = 0;
    std::size_t max_vertices = 0;
  };
  state save() const { return {grains_, ref_pos_, ref_angle_, next_id_, max_vertices_}; }
  // Replaces the whole store by `s` (world vertices and boxes recomputed, bit for bit those of the
  // saved store); throws invalid_parameter, leaving the store unchanged, when `s` is inconsistent.
  void restore(state s) {
    const auto refuse = [](const std::string& why) { throw invalid_parameter("grain store state: " + why); };
    if (s.reference_positions.size() != s.grains.size() || s.reference_angles.size() != s.grains.size())
      refuse("reference poses do not match the grains");
    std::vector<std::uint32_t> index_of(s.next_id, npos);
    for (std::size_t i = 0; i < s.grains.size(); ++i) {
      const grain_type& g = s.grains[i];
      if (g.id >= s.next_id || index_of[g.id] != npos)
        refuse("grain id " + std::to_string(g.id) + " repeated or not below the next id " + std::to_string(s.next_id));
      if (g.body_shape.size() < 3 || g.body_shape.size() > s.max_vertices)
        refuse("grain " + std::to_string(g.id) + " has " + std::to_string(g.body_shape.size()) + " vertices");
      index_of[g.id] = static_cast<std::uint32_t>(i);
    }
    grains_ = std::move(s.grains);
    ref_pos_ = std::move(s.reference_positions);
    ref_angle_ = std::move(s.reference_angles);
    index_of_ = std::move(index_of);
    next_id_ = s.next_id;
    max_vertices_ = s.max_vertices;
    world_.assign(grains_.size(), {});
    views_.assign(grains_.size(), {});
    circles_.assign(grains_.size(), {});
    for (std::size_t i = 0; i < grains_.size(); ++i) {
      world_[i].resize(grains_[i].body_shape.size());
      update_world(i);
    }
  }

  // The id the next added grain gets.
  grain_id next_id() const noexcept { return next_id_; }

  // Stores `g` (body frame and pose set) under the next id, which it returns.
  grain_id add(grain_type g) {
    const grain_id id = next_id_++;
    g.id = id;
    if (index_of_.size() <= id) index_of_.resize(std::size_t(id) + 1, npos);
    index_of_[id] = static_cast<std::uint32_t>(grains_.size());
    ref_pos_.push_back(g.position);
    ref_angle_.push_back(0);
    max_vertices_ = std::max(max_vertices_, g.body_shape.size());
    world_.emplace_back(g.body_shape.size());
    views_.emplace_back();
    circles_.emplace_back();
    grains_.push_back(std::move(g));
    update_world(grains_.size() - 1);
    return id;
  }

  // Removes a grain; the last one moves into its slot. Throws invalid_parameter for an unknown id.
  void remove(grain_id id) {
    const std::uint32_t i = index(id);
    const std::uint32_t last = static_cast<std::uint32_t>(grains_.size() - 1);
    if (i != last) {
      grains_[i] = std::move(grains_[last]);
      world_[i].swap(world_[last]);
      views_[i] = views_[last];
      circles_[i] = circles_[last];
      ref_pos_[i] = ref_pos_[last];
      ref_angle_[i] = ref_angle_[last];
      index_of_[grains_[i].id] = i;
    }
    grains_.pop_back();
    world_.pop_back();
    views_.pop_back();
    circles_.pop_back();
    ref_pos_.pop_back();
    ref_angle_.pop_back();
    index_of_[id] = npos;
  }

  bool contains(grain_id id) const noexcept { return id < index_of_.size() && index_of_[id] != npos; }
  // The dense index of a grain; throws invalid_parameter for an unknown id.
  std::uint32_t index(grain_id id) const {
    if (!contains(id)) throw invalid_parameter("grain " + std::to_string(id) + " does not exist");
    return index_of_[id];
  }
  std::size_t size() const noexcept { return grains_.size(); }
  // The most vertices of any grain added so far.
  std::size_t max_vertices() const noexcept { return max_vertices_; }

  const std::vector<grain_type>& grains() const noexcept { return grains_; }
  std::vector<grain_type>& grains() noexcept { return grains_; }
  const grain_type& operator[](std::size_t i) const { return grains_[i]; }
  grain_type& operator[](std::size_t i) { return grains_[i]; }
  const std::vector<vector_type>& world(std::size_t i) const { return world_[i]; }
  const dem::aabb<S>& box(std::size_t i) const { return views_[i].box; }
  // The offset of a rigid grain's vertices: none (update_world computes them without a sum).
  struct rigid_shape {};

  // The world polygon of grain i as the narrow phase reads it (vertices, centroid, box).
  const dem::polygon_view<S>& view(std::size_t i) const { return views_[i]; }
  // The bounding circles in one dense array (the grain–wall search reads only these).
  const std::vector<circle>& circles() const noexcept { return circles_; }

  // World vertices and bounding box of grain i from its body shape and pose.
  void update_world(std::size_t i) { update_world(i, rigid_shape{}, S(0)); }

  // The same for a deformable grain (body/deformable.hpp): vertex k displaced by offset(k) in the
  // body frame, the bounding circle widened by `extent` (the largest offset).
  template <class Offset>
  void update_world(std::size_t i, const Offset& offset, S extent) {
    const grain_type& g = grains_[i];
    const Eigen::Matrix<S, 2, 2> r = rotation<S>(g.angle);
    const auto& body = g.body_shape.vertices();
    std::vector<vector_type>& w = world_[i];
    vector_type lo = vector_type::Constant(std::numeric_limits<S>::infinity()), hi = -lo;
    for (std::size_t k = 0; k < body.size(); ++k) {
      if constexpr (std::is_same_v<Offset, rigid_shape>)
        w[k] = g.position + r * body[k];
      else
        w[k] = g.position + r * vector_type(body[k] + offset(k));
      lo = lo.cwiseMin(w[k]);
      hi = hi.cwiseMax(w[k]);
    }
    views_[i] = {w.data(), w.size(), g.position, {lo, hi}};
    circles_[i] = {g.position, g.radius + extent};
  }

  // How far grain i may have moved since the reference: |x - x_ref| + |θ - θ_ref| r.
  S moved_since_reference(std::size_t i) const {
    const grain_type& g = grains_[i];
    return (g.position - ref_pos_[i]).norm() + std::abs(g.angle - ref_angle_[i]) * g.radius;
  }
  // Every grain's current pose becomes its reference.
  void set_reference() {
    for (std::size_t i = 0; i < grains_.size(); ++i) {
      ref_pos_[i] = grains_[i].position;
      ref_angle_[i] = grains_[i].angle;
    }
  }

 private:
  static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

  std::vector<grain_type> grains_;
  std::vector<std::vector<vector_type>> world_;
  std::vector<dem::polygon_view<S>> views_;  // into world_, with the grain's position and box
  std::vector<circle> circles_;
  std::vector<vector_type> ref_pos_;
  std::vector<S> ref_angle_;
  std::vector<std::uint32_t> index_of_;  // by id; npos for a removed id
  std::size_t max_vertices_ = 0;
  grain_id next_id_ = 0;
};

}  // namespace sbfdem
