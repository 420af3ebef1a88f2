#pragma once
// The boundary mesh of an S-element (nodes counter-clockwise, relative to the scaling centre) and
// its coefficient matrices E0, E1, E2 and M0 by Gauss quadrature.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/sbfem/edge_divisions.hpp"
#include "sbfdem/sbfem/line_element.hpp"

namespace sbfdem::sbfem {

// Line elements along the polygon's edges. Element e has nodes node(e, 0..order); its end nodes
// are polygon vertices or points dividing an edge into equal parts; interior nodes sit at the
// Gauss-Lobatto points, so every element is straight and x(eta) is linear.
struct boundary_mesh {
  std::vector<vec2> nodes;        // relative to the scaling centre, counter-clockwise
  std::vector<int> element_edge;  // the polygon edge each element lies on
  line_shape shape;
  int node(int element, int j) const { return (element * shape.order() + j) % static_cast<int>(nodes.size()); }
  int element_count() const noexcept { return static_cast<int>(element_edge.size()); }
  int dof_count() const noexcept { return 2 * static_cast<int>(nodes.size()); }
};

struct coefficient_matrices {
  Eigen::MatrixXd e0, e1, e2, m0;
};

namespace detail {

inline std::string fmt_point(const vec2& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// Twice the largest vertex distance from the scaling centre: the length scale of the element.
inline double element_size(const geometry::polygon& poly, const vec2& centre) {
  double r = 0.0;
  for (const vec2& v : poly) r = std::max(r, (v - centre).norm());
  return 2.0 * r;
}

// Every edge must see the centre from its inner side, at a distance >= min_relative * size
// (Song 2018, ch. 2: the scaling requirement).
inline void check_scaling_centre(const geometry::polygon& poly, const vec2& centre, double min_relative,
                                 std::string_view label) {
  const double size = element_size(poly, centre);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const vec2 a = poly.vertex(i) - centre, b = poly.vertex(i + 1) - centre;
    const double height = cross<double>(a, b) / (b - a).norm();
    if (!(height > min_relative * size)) {
      std::ostringstream s;
      s.precision(6);
      s << label << ": the scaling centre " << fmt_point(centre) << " does not see edge " << i << " (vertex " << i
        << " " << fmt_point(poly.vertex(i)) << " to vertex " << (i + 1) % poly.size() << " "
        << fmt_point(poly.vertex(i + 1)) << "): its distance from the edge line is " << height / size
        << " of the element size, the minimum is " << min_relative;
      throw invalid_polygon(s.str());
    }
  }
}

}  // namespace detail

// Nodes counter-clockwise: for each polygon edge, the elements of `layout` between its breakpoints,
// with the interior nodes of each at its Gauss-Lobatto points.
inline boundary_mesh make_boundary_mesh(const geometry::polygon& poly, const vec2& centre, const edge_layout& layout) {
  boundary_mesh mesh{{}, {}, line_shape(layout.order)};
  const Eigen::VectorXd& eta = mesh.shape.nodes();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const vec2 a = poly.vertex(i) - centre, b = poly.vertex(i + 1) - centre;
    const std::vector<double>& t = layout.breaks[i];
    for (std::size_t s = 0; s + 1 < t.size(); ++s) {
      for (int j = 0; j < layout.order; ++j) {
        const double u = t[s] + 0.5 * (1.0 + eta(j)) * (t[s + 1] - t[s]);
        mesh.nodes.push_back(a + u * (b - a));
      }
      mesh.element_edge.push_back(static_cast<int>(i));
    }
  }
  return mesh;
}

// For each polygon edge, `per_edge` equal elements of order `order`.
inline boundary_mesh make_boundary_mesh(const geometry::polygon& poly, const vec2& centre, int order, int per_edge) {
  return make_boundary_mesh(
      poly, centre, edge_layout{order, std::vector<std::vector<double>>(poly.size(), uniform_breaks(per_edge))});
}

// Strain-displacement matrices of one element at eta: B1 = b1 N, B2 = b2 N_eta, with |J|
// (Song 2018, ch. 2; docs/method.md §1). `x` holds the element's node coordinates (2 x (p+1)).
struct element_b {
  Eigen::MatrixXd b1, b2, n;  // 3 x 2(p+1), 3 x 2(p+1), 2 x 2(p+1)
  double jacobian = 0.0;
};

inline element_b b_matrices(const line_shape& shape, const Eigen::Matrix2Xd& x, double eta) {
  const Eigen::VectorXd nv = shape.values(eta), dn = shape.derivatives(eta);
  const int k = static_cast<int>(nv.size());
  const vec2 p = x * nv, pe = x * dn;
  const double jac = p.x() * pe.y() - p.y() * pe.x();
  element_b r{Eigen::MatrixXd::Zero(3, 2 * k), Eigen::MatrixXd::Zero(3, 2 * k), Eigen::MatrixXd::Zero(2, 2 * k), jac};
  for (int j = 0; j < k; ++j) {
    // b1 N_j and b2 N_j,eta (docs/method.md §1)
    r.b1(0, 2 * j) = pe.y() * nv(j) / jac;
    r.b1(1, 2 * j + 1) = -pe.x() * nv(j) / jac;
    r.b1(2, 2 * j) = -pe.x() * nv(j) / jac;
    r.b1(2, 2 * j + 1) = pe.y() * nv(j) / jac;
    r.b2(0, 2 * j) = -p.y() * dn(j) / jac;
    r.b2(1, 2 * j + 1) = p.x() * dn(j) / jac;
    r.b2(2, 2 * j) = p.x() * dn(j) / jac;
    r.b2(2, 2 * j + 1) = -p.y() * dn(j) / jac;
    r.n(0, 2 * j) = nv(j);
    r.n(1, 2 * j + 1) = nv(j);
  }
  return r;
}

// Node coordinates of element e (2 x (p+1)).
inline Eigen::Matrix2Xd element_coordinates(const boundary_mesh& mesh, int e) {
  const int k = mesh.shape.order() + 1;
  Eigen::Matrix2Xd x(2, k);
  for (int j = 0; j < k; ++j) x.col(j) = mesh.nodes[static_cast<std::size_t>(mesh.node(e, j))];
  return x;
}

// E0 = ∫B1'DB1|J|, E1 = ∫B2'DB1|J|, E2 = ∫B2'DB2|J|, M0 = ∫N'ρN|J| (Song 2018, ch. 2-3;
// docs/method.md §1); order+1 Gauss points integrate straight elements exactly.
inline coefficient_matrices coefficients(const boundary_mesh& mesh, const Eigen::Matrix3d& d, double density) {
  const int n = mesh.dof_count(), k = mesh.shape.order() + 1;
  coefficient_matrices c{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n),
                         Eigen::MatrixXd::Zero(n, n)};
  Eigen::VectorXd gx, gw;
  detail::gauss_legendre(k, gx, gw);
  for (int e = 0; e < mesh.element_count(); ++e) {
    const Eigen::Matrix2Xd x = element_coordinates(mesh, e);
    Eigen::MatrixXd e0 = Eigen::MatrixXd::Zero(2 * k, 2 * k), e1 = e0, e2 = e0, m0 = e0;
    for (int g = 0; g < k; ++g) {
      const element_b b = b_matrices(mesh.shape, x, gx(g));
      const double w = gw(g) * b.jacobian;
      const Eigen::MatrixXd db1 = d * b.b1, db2 = d * b.b2;
      e0 += w * b.b1.transpose() * db1;
      e1 += w * b.b2.transpose() * db1;
      e2 += w * b.b2.transpose() * db2;
      m0 += (w * density) * b.n.transpose() * b.n;
    }
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j < k; ++j) {
        const int gi = 2 * mesh.node(e, i), gj = 2 * mesh.node(e, j);
        c.e0.block<2, 2>(gi, gj) += e0.block<2, 2>(2 * i, 2 * j);
        c.e1.block<2, 2>(gi, gj) += e1.block<2, 2>(2 * i, 2 * j);
        c.e2.block<2, 2>(gi, gj) += e2.block<2, 2>(2 * i, 2 * j);
        c.m0.block<2, 2>(gi, gj) += m0.block<2, 2>(2 * i, 2 * j);
      }
    }
  }
  return c;
}

}  // namespace sbfdem::sbfem
