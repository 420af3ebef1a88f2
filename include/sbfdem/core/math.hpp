#pragma once
// Small fixed-size math shared by every module: 2-vectors, the 2D cross product, Voigt stress.
#include <Eigen/Core>
#include <cmath>

namespace sbfdem {

template <class Scalar>
using point2 = Eigen::Matrix<Scalar, 2, 1>;
using vec2 = Eigen::Matrix<double, 2, 1>;
using mat2 = Eigen::Matrix<double, 2, 2>;

// Voigt vectors in 2D, ordered (xx, yy, xy); strain uses engineering shear gamma_xy.
template <class Scalar>
using voigt3 = Eigen::Matrix<Scalar, 3, 1>;

// z-component of the 3D cross product of two in-plane vectors.
template <class Scalar>
constexpr Scalar cross(const point2<Scalar>& a, const point2<Scalar>& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The vector rotated by +90 degrees (counter-clockwise).
template <class Scalar>
point2<Scalar> perp(const point2<Scalar>& a) {
  return point2<Scalar>(-a.y(), a.x());
}

// pi to double precision (one definition for every module).
inline constexpr double pi = 3.14159265358979323846;

// Rotation matrix of angle theta (radians, counter-clockwise).
template <class Scalar>
Eigen::Matrix<Scalar, 2, 2> rotation(Scalar theta) {
  const Scalar c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix<Scalar, 2, 2> r;
  r << c, -s, s, c;
  return r;
}

}  // namespace sbfdem
