#pragma once
// A convex polygon: vertices stored counter-clockwise as an open ring (the first vertex is not
// repeated). Constructing one from user input validates it and corrects the orientation.
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/validate.hpp"

namespace sbfdem::geometry {

template <class Scalar = double>
class convex_polygon {
 public:
  using scalar_type = Scalar;
  using point_type = point2<Scalar>;
  using container_type = std::vector<point_type>;
  using const_iterator = typename container_type::const_iterator;
  using iterator = const_iterator;  // read-only, like std::set: the ring stays valid
  using value_type = point_type;

  convex_polygon() = default;

  // Validates `vertices` (see validate.hpp) and stores them counter-clockwise; `label` names the
  // polygon in error messages ("grain 12", "fragment of grain 3", ...).
  explicit convex_polygon(container_type vertices, std::string_view label = "polygon",
                          const polygon_tolerances<Scalar>& tol = {})
      : vertices_(std::move(vertices)) {
    validate_convex_ring(vertices_, label, tol);
  }

  // For vertices already known to be a valid counter-clockwise convex ring (results of our own
  // clipping): no checks.
  static convex_polygon from_valid_ccw(container_type vertices) {
    convex_polygon p;
    p.vertices_ = std::move(vertices);
    return p;
  }

  // Replaces the vertices by a ring already known to be valid and counter-clockwise, reusing the
  // storage (no allocation when the capacity suffices): for per-step copies in hot loops.
  void assign_valid_ccw(const container_type& vertices) { vertices_.assign(vertices.begin(), vertices.end()); }

  const container_type& vertices() const noexcept { return vertices_; }
  std::size_t size() const noexcept { return vertices_.size(); }
  bool empty() const noexcept { return vertices_.empty(); }
  const point_type& operator[](std::size_t i) const { return vertices_[i]; }
  // Vertex i modulo size(), so that edges (i, i+1) close the ring.
  const point_type& vertex(std::size_t i) const { return vertices_[i % vertices_.size()]; }
  const_iterator begin() const noexcept { return vertices_.begin(); }
  const_iterator end() const noexcept { return vertices_.end(); }

 private:
  container_type vertices_;
};

using polygon = convex_polygon<double>;

}  // namespace sbfdem::geometry
