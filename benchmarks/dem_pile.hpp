#pragma once
// The pile shared by bench_dem and bench_box2d: N irregular hexagons on a honeycomb lattice in a
// box (floor and two side walls), under gravity. Cell circumradius R = 0.5 m (a size Box2D is
// tuned for); each vertex sits at R (1 + u), u uniform in [-0.015, 0.015] (fixed seed), so
// neighbours start in contact with overlaps up to 1.5 % of R, as in a dense, slightly compressed
// packing. Pointed tops and bottoms (the bottom row stands on vertices, no gap to
// fall through); columns ~ sqrt(N), so the pile is about as tall as wide.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "sbfdem/core/math.hpp"

namespace bench {

struct pile {
  std::vector<std::vector<sbfdem::vec2>> grains;  // world vertices, counter-clockwise
  double radius = 0.5;                            // cell circumradius R [m]
  double width = 0;       // inner width of the box [m]; walls at x = 0 and x = width, floor y = 0
  double density = 2650;  // [kg/m^3]
  double gravity = 9.81;  // [m/s^2]
};

// The pile's contact model (k L^2 = 1e9 N/m for a contact as long as R, tangential 1e9 N/m^2,
// mu = 0.5, local damping 0.7: a quasi-static pile) and gravity, for any simulation's params.
template <class Params>
void set_pile_contact(Params& p) {
  p.contact.law.area_stiffness = 4e9;
  p.contact.friction.tangential_stiffness = 1e9;
  p.contact.friction.friction_coefficient = 0.5;
  p.contact.damping.coefficient = 0.7;
  p.gravity = decltype(p.gravity)(0, -9.81);
}

inline pile make_pile(std::size_t n, std::uint64_t seed = 1) {
  pile p;
  const double r = p.radius, w = std::sqrt(3.0) * r;  // w: width across the flats
  const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(double(n))));
  p.width = w * double(columns) + w / 2;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.015, 0.015);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c = k % columns, row = k / columns;
    // Pointed at the top and bottom; odd rows shifted by half a cell.
    const sbfdem::vec2 centre(w / 2 + w * double(c) + (row % 2 ? w / 2 : 0.0), r + 1.5 * r * double(row));
    std::vector<sbfdem::vec2> v;
    for (int i = 0; i < 6; ++i) {
      const double a = (2 * i + 1) * sbfdem::pi / 6;
      v.push_back(centre + r * (1 + u(rng)) * sbfdem::vec2(std::cos(a), std::sin(a)));
    }
    p.grains.push_back(std::move(v));
  }
  return p;
}

}  // namespace bench
