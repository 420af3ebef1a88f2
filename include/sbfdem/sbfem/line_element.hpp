#pragma once
// Boundary line elements of an S-element: Lagrange shape functions on Gauss-Lobatto nodes, Gauss
// quadrature, and the discretisation policies (elements per polygon edge, element order).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"

namespace sbfdem::sbfem {

inline constexpr int max_element_order = 10;

// Order-`Order` line elements (Order + 1 Gauss-Lobatto nodes), `elements_per_edge` per polygon edge.
template <int Order>
struct lagrange_edges {
  static_assert(Order >= 1 && Order <= max_element_order, "lagrange_edges: order must be 1..10");
  int elements_per_edge = 1;
  int order() const noexcept { return Order; }
};

// 2-node line elements (h-refinement through elements_per_edge).
using linear_edges = lagrange_edges<1>;

// The element order chosen at run time (the JSON driver, convergence studies).
struct runtime_edges {
  int element_order = 1;
  int elements_per_edge = 1;
  int order() const noexcept { return element_order; }
};

// Requirement of a discretisation policy: members order() and elements_per_edge.
template <class D>
using discretisation_order_t = decltype(std::declval<const D&>().order());
template <class D>
using discretisation_count_t = decltype(std::declval<const D&>().elements_per_edge);
template <class D>
inline constexpr bool is_discretisation_v =
    is_detected_v<discretisation_order_t, D>&& is_detected_v<discretisation_count_t, D>;

namespace detail {

// Legendre polynomial P_n(x) and its derivative (three-term recurrence).
inline void legendre(int n, double x, double& p, double& dp) {
  double p0 = 1.0, p1 = x;
  if (n == 0) {
    p = 1.0;
    dp = 0.0;
    return;
  }
  for (int k = 2; k <= n; ++k) {
    const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = pk;
  }
  p = p1;
  dp = n * (x * p1 - p0) / (x * x - 1.0);
}

// Gauss-Legendre points and weights, n points, ascending (Newton on P_n).
inline void gauss_legendre(int n, Eigen::VectorXd& x, Eigen::VectorXd& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double t = -std::cos(pi * (i + 0.75) / (n + 0.5)), p = 0.0, dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      legendre(n, t, p, dp);
      const double dt = p / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    legendre(n, t, p, dp);
    x(i) = t;
    w(i) = 2.0 / ((1.0 - t * t) * dp * dp);
  }
}

// Gauss-Lobatto nodes of an order-p element: -1, the roots of P_p', +1 (ascending).
inline Eigen::VectorXd gauss_lobatto_nodes(int p) {
  Eigen::VectorXd x(p + 1);
  x(0) = -1.0;
  x(p) = 1.0;
  for (int i = 1; i < p; ++i) {
    double t = -std::cos(pi * i / p);
    for (int it = 0; it < 100; ++it) {
      // f = P_p'(t); f' = P_p''(t) = (2t P_p' - p(p+1) P_p) / (1 - t^2) (Legendre's equation).
      double pp = 0.0, dpp = 0.0;
      legendre(p, t, pp, dpp);
      const double d2 = (2.0 * t * dpp - p * (p + 1.0) * pp) / (1.0 - t * t);
      const double dt = dpp / d2;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    x(i) = t;
  }
  return x;
}

}  // namespace detail

// Lagrange shape functions on the Gauss-Lobatto nodes of an order-p element.
class line_shape {
 public:
  explicit line_shape(int order = 1) : nodes_(detail::gauss_lobatto_nodes(order)), weights_(nodes_.size()) {
    for (Eigen::Index i = 0; i < nodes_.size(); ++i) {
      double w = 1.0;
      for (Eigen::Index j = 0; j < nodes_.size(); ++j) {
        if (j != i) w /= nodes_(i) - nodes_(j);
      }
      weights_(i) = w;
    }
  }
  int order() const noexcept { return static_cast<int>(nodes_.size()) - 1; }
  const Eigen::VectorXd& nodes() const noexcept { return nodes_; }

  // N_i(eta), i = 0..p (Lagrange interpolation through the nodes).
  Eigen::VectorXd values(double eta) const {
    const int n = static_cast<int>(nodes_.size());
    Eigen::VectorXd v = Eigen::VectorXd::Ones(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (j != i) v(i) *= (eta - nodes_(j)) / (nodes_(i) - nodes_(j));
      }
    }
    return v;
  }

  // The same into out[0..p], without a heap allocation: N_i = w_i prod_{j != i} (eta - x_j) with the
  // weights w_i = 1 / prod_{j != i} (x_i - x_j) precomputed (for per-contact load mapping).
  void values(double eta, double* out) const {
    const Eigen::Index n = nodes_.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      double v = weights_(i);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j != i) v *= eta - nodes_(j);
      }
      out[i] = v;
    }
  }

  // dN_i/deta (product rule on the Lagrange products).
  Eigen::VectorXd derivatives(double eta) const {
    const int n = static_cast<int>(nodes_.size());
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        if (k == i) continue;
        double term = 1.0 / (nodes_(i) - nodes_(k));
        for (int j = 0; j < n; ++j) {
          if (j != i && j != k) term *= (eta - nodes_(j)) / (nodes_(i) - nodes_(j));
        }
        d(i) += term;
      }
    }
    return d;
  }

 private:
  Eigen::VectorXd nodes_, weights_;
};

// Throws invalid_parameter unless 1 <= order <= max_element_order and elements_per_edge >= 1.
template <class Discretisation>
void validate_discretisation(const Discretisation& d) {
  static_assert(is_discretisation_v<Discretisation>,
                "an S-element discretisation needs members order() and elements_per_edge");
  if (d.order() < 1 || d.order() > max_element_order) {
    throw invalid_parameter("element order = " + std::to_string(d.order()) + " is invalid (must be 1.." +
                            std::to_string(max_element_order) + ")");
  }
  if (d.elements_per_edge < 1 || d.elements_per_edge > 4096) {
    throw invalid_parameter("elements_per_edge = " + std::to_string(d.elements_per_edge) +
                            " is invalid (must be 1..4096)");
  }
}

}  // namespace sbfdem::sbfem
