#pragma once
// Kernels of the decomposition strategies (decomposition.hpp): the invariant subspace of the
// eigenvalues with positive real part, by eigenvectors or by an ordered real Schur form, and the
// Lyapunov solve of the mass equation. Used only by impl/element.ipp.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "sbfdem/core/config.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/sbfem/decomposition.hpp"

namespace sbfdem::sbfem {

namespace detail {

// Threshold separating the wanted eigenvalues (Re >= 1 for a closed convex S-element) from the
// unwanted ones (Re <= 0) after the exact lambda = 0, 1 modes are deflated.
inline constexpr double wanted_threshold = 0.5;

// A basis y (m x r) of an invariant subspace of a, with a y = y t, t quasi-upper-triangular
// (diagonal blocks of the listed sizes, 1 or 2).
struct invariant_subspace {
  Eigen::MatrixXd basis, t;
  std::vector<int> blocks;
};

SBFDEM_KERNEL void check_wanted_count(int found, int expected, const char* route) {
  if (found != expected) {
    throw numerical_error(std::string("S-element (") + route + " route): found " + std::to_string(found) +
                          " eigenvalues with Re > 1/2, expected " + std::to_string(expected) +
                          " (Z has lost its +/- pairing)");
  }
}

// Small blocks (at most 2 x 2) and their Kronecker systems, without heap allocation.
using small_block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;

// Solves a11 x - x a22 = c for blocks of size 1 or 2 (Kronecker form, at most 4 unknowns).
template <class A11, class A22, class C>
small_block small_sylvester(const A11& a11, const A22& a22, const C& c) {
  const Eigen::Index p = a11.rows(), q = a22.rows();
  if (p == 1 && q == 1) return small_block::Constant(1, 1, c(0, 0) / (a11(0, 0) - a22(0, 0)));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4> k =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>::Zero(p * q, p * q);
  for (Eigen::Index j = 0; j < q; ++j) {
    k.block(j * p, j * p, p, p) += a11;
    for (Eigen::Index l = 0; l < q; ++l) k.block(j * p, l * p, p, p).diagonal().array() -= a22(l, j);
  }
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> v(p * q);
  for (Eigen::Index j = 0; j < q; ++j) v.segment(j * p, p) = c.col(j);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> x = k.fullPivLu().solve(v);
  small_block out(p, q);
  for (Eigen::Index j = 0; j < q; ++j) out.col(j) = x.segment(j * p, p);
  return out;
}

// Swaps the adjacent diagonal blocks of sizes p, q at offset `off` of the quasi-triangular t,
// updating the Schur vectors u (Bai & Demmel 1993: Sylvester solve, then QR of [-X; I]).
// The s x s rotation (s <= 4) is applied to rows by plain loops over the s contiguous entries of
// each column, and to columns as s contiguous axpy sweeps into `work` (at least m x 4, allocated
// once by the caller): no heap allocation and no strided row access per swap, which dominate here.
SBFDEM_KERNEL void swap_blocks(Eigen::MatrixXd& t, Eigen::MatrixXd& u, Eigen::Index off, int p, int q,
                               Eigen::MatrixXd& work) {
  using block4 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  const Eigen::Index m = t.rows(), s = p + q;
  const small_block x =
      small_sylvester(t.block(off, off, p, p), t.block(off + p, off + p, q, q), t.block(off, off + p, p, q));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 2> g(s, q);
  g.topRows(p) = -x;
  g.bottomRows(q).setIdentity();
  const block4 qs =
      Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 2>>(g).householderQ();
  for (Eigen::Index j = off; j < m; ++j) {
    double* col = &t(off, j);  // rows off .. off + s - 1 of column j are contiguous
    double c[4];
    for (Eigen::Index k = 0; k < s; ++k) {
      c[k] = 0.0;
      for (Eigen::Index i = 0; i < s; ++i) c[k] += qs(i, k) * col[i];
    }
    std::copy(c, c + s, col);
  }
  const auto rotate_columns = [&](Eigen::MatrixXd& a, Eigen::Index rows) {
    for (Eigen::Index k = 0; k < s; ++k) {
      work.col(k).head(rows) = qs(0, k) * a.col(off).head(rows);
      for (Eigen::Index i = 1; i < s; ++i) work.col(k).head(rows) += qs(i, k) * a.col(off + i).head(rows);
    }
    a.block(0, off, rows, s) = work.topLeftCorner(rows, s);
  };
  rotate_columns(t, off + s);
  rotate_columns(u, u.rows());
  t.block(off + q, off, p, q).setZero();
}

// The real Schur form a = u t u' (Eigen::RealSchur) with the sizes (1 or 2) of t's diagonal
// blocks: computed once and shared by both routes (the automatic strategy falls back from the
// eigenvectors to the ordered Schur form without a second decomposition).
struct schur_form {
  Eigen::MatrixXd t, u;
  std::vector<int> sizes;
};

SBFDEM_KERNEL schur_form real_schur(const Eigen::MatrixXd& a) {
  const Eigen::RealSchur<Eigen::MatrixXd> rs(a, true);
  if (rs.info() != Eigen::Success) throw numerical_error("S-element: RealSchur did not converge");
  schur_form f{rs.matrixT(), rs.matrixU(), {}};
  const Eigen::Index m = f.t.rows();
  for (Eigen::Index k = 0; k < m;) {
    const int size = (k + 1 < m && f.t(k + 1, k) != 0.0) ? 2 : 1;
    f.sizes.push_back(size);
    k += size;
  }
  return f;
}

SBFDEM_KERNEL double block_real_part(const Eigen::MatrixXd& t, Eigen::Index off, int size) {
  return size == 1 ? t(off, off) : 0.5 * (t(off, off) + t(off + 1, off + 1));
}

// Solves (t_bb - mu I) y = rhs for a diagonal block b (size 1 or 2) of t at `off` and a complex mu,
// perturbing a (near-)singular pivot to `small` as LAPACK dtrevc does.
SBFDEM_KERNEL void solve_shifted_block(const Eigen::MatrixXd& t, Eigen::Index off, int size, std::complex<double> mu,
                                       double small, std::complex<double>* y) {
  const auto guard = [small](std::complex<double> d) { return std::abs(d) < small ? std::complex<double>(small) : d; };
  if (size == 1) {
    y[0] /= guard(t(off, off) - mu);
    return;
  }
  const std::complex<double> a = t(off, off) - mu, b = t(off, off + 1), c = t(off + 1, off),
                             d = t(off + 1, off + 1) - mu;
  const std::complex<double> det = guard(a * d - b * c), y0 = y[0];
  y[0] = (d * y0 - b * y[1]) / det;
  y[1] = (a * y[1] - c * y0) / det;
}

// The eigen route's guard: t x = x t_x must hold for the computed basis x (Schur coordinates, unit
// column blocks) to rounding. Back substitution loses it for a repeated complex pair (regular
// polygons of higher order, e.g. a 7-gon with order 4: relative residual 1e-2 and a stiffness
// 44 % off, at a condition number of only 195), so a residual above 1e-10 is refused
// (numerical_error), and the automatic strategy takes the ordered Schur form instead.
SBFDEM_KERNEL void check_invariance(const Eigen::MatrixXd& t, const Eigen::MatrixXd& x, const Eigen::MatrixXd& tx,
                                    const char* route) {
  if (x.cols() == 0) return;
  const double residual = (t * x - x * tx).norm() / (t.norm() * x.norm());
  if (!(residual <= 1e-10)) {
    char what[48];
    std::snprintf(what, sizeof what, "relative residual %.2e", residual);
    throw numerical_error(std::string("S-element (") + route +
                          " route): the computed vectors do not span an invariant subspace (" + what +
                          "; repeated complex eigenvalues?)");
  }
}

// The same check on one probe vector w, (t x - x c) w = t (x w) - x (c w), in O(m r) instead of the
// two products of check_invariance (O(m^2 r), as much as the Sylvester route's back substitution):
// every block equation is solved directly, so what can go wrong is amplification, which a generic
// w sees as well as the whole residual does.
SBFDEM_KERNEL void check_invariance_probe(const Eigen::MatrixXd& t, const Eigen::MatrixXd& x,
                                          const Eigen::MatrixXd& c) {
  if (x.cols() == 0) return;
  Eigen::VectorXd w(x.cols());
  for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = 1.0 + 0.5 * std::sin(static_cast<double>(i));
  const Eigen::VectorXd xw = x * w;
  const double residual = (t * xw - x * (c * w)).norm() / (t.norm() * x.norm() * w.norm());
  if (!(residual <= 1e-10)) {
    char what[48];
    std::snprintf(what, sizeof what, "relative residual %.2e", residual);
    throw numerical_error(std::string("S-element (sylvester route): the computed vectors do not span an invariant "
                                      "subspace (") +
                          what + ")");
  }
}

// Eigenvectors of the wanted eigenvalues (Re > 1/2) from the Schur form, by back substitution in t
// (as LAPACK dtrevc, with its pivot perturbation and overflow scaling) for those only, mapped by
// u: a real basis [Re v, Im v] for a complex pair, with the block [[a, b], [-b, a]] for
// lambda = a + ib. Nearly repeated eigenvalues give a nearly singular basis, which the element
// measures (conditioning) and the automatic strategy answers with the ordered Schur form.
SBFDEM_KERNEL invariant_subspace positive_subspace(const schur_form& f, int r, eigen_decomposition) {
  const Eigen::MatrixXd& t = f.t;
  const Eigen::Index m = t.rows();
  const double small =
      std::max(std::numeric_limits<double>::epsilon() * t.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  std::vector<Eigen::Index> offs;
  int found = 0;
  Eigen::Index o = 0;
  for (const int size : f.sizes) {
    offs.push_back(o);
    found += block_real_part(t, o, size) > wanted_threshold ? size : 0;
    o += size;
  }
  check_wanted_count(found, r, "eigen");
  invariant_subspace s{Eigen::MatrixXd(m, r), Eigen::MatrixXd::Zero(r, r), {}};
  Eigen::MatrixXd xs = Eigen::MatrixXd::Zero(m, r);  // the basis in Schur coordinates
  Eigen::VectorXcd x(m);
  Eigen::VectorXd xr(m), xi(m);
  int c = 0;
  for (std::size_t b = 0; b < f.sizes.size(); ++b) {
    const Eigen::Index k = offs[b], size = f.sizes[b];
    if (!(block_real_part(t, k, size) > wanted_threshold)) continue;
    std::complex<double> mu = t(k, k);
    Eigen::Index len = k + 1;
    x.head(len).setZero();
    x(k) = 1.0;
    if (size == 2) {  // (t_kk - mu) x_k + t_k,k+1 x_k+1 = 0 for mu = a + ib, b > 0
      const double a = 0.5 * (t(k, k) + t(k + 1, k + 1)), h = 0.5 * (t(k, k) - t(k + 1, k + 1));
      mu = std::complex<double>(a, std::sqrt(std::max(0.0, -(h * h + t(k, k + 1) * t(k + 1, k)))));
      len = k + 2;
      x(k) = t(k, k + 1);
      x(k + 1) = mu - t(k, k);
    }
    for (std::size_t bb = b; bb-- > 0;) {  // the blocks above, bottom-up
      const Eigen::Index ob = offs[bb], z = f.sizes[bb], tail = len - ob - z;
      xr.head(tail) = x.segment(ob + z, tail).real();
      xi.head(tail) = x.segment(ob + z, tail).imag();
      Eigen::Vector2d rr = Eigen::Vector2d::Zero(), ri = Eigen::Vector2d::Zero();
      rr.head(z) = -t.block(ob, ob + z, z, tail) * xr.head(tail);
      ri.head(z) = -t.block(ob, ob + z, z, tail) * xi.head(tail);
      std::complex<double> y[2] = {{rr(0), ri(0)}, {rr(1), ri(1)}};
      solve_shifted_block(t, ob, static_cast<int>(z), mu, small, y);
      x(ob) = y[0];
      if (z == 2) x(ob + 1) = y[1];
      const double big = std::max(std::abs(y[0]), std::abs(y[1]));
      if (big > 1e100) x.head(len) /= big;  // overflow control
    }
    xr.head(len) = x.head(len).real();
    xi.head(len) = x.head(len).imag();
    xs.col(c).head(len) = xr.head(len);
    s.t(c, c) = mu.real();
    if (size == 2) {
      xs.col(c + 1).head(len) = xi.head(len);
      s.t(c + 1, c + 1) = mu.real();
      s.t(c, c + 1) = mu.imag();
      s.t(c + 1, c) = -mu.imag();
    }
    xs.middleCols(c, size) /= xs.middleCols(c, size).norm();
    s.blocks.push_back(static_cast<int>(size));
    c += static_cast<int>(size);
  }
  check_invariance(t, xs, s.t, "eigen");
  s.basis.noalias() = f.u * xs;
  return s;
}

// The same from the matrix (Eigen::RealSchur first).
SBFDEM_KERNEL invariant_subspace positive_subspace(const Eigen::MatrixXd& a, int r, eigen_decomposition e) {
  return positive_subspace(real_schur(a), r, e);
}

// The Schur form reordered so the wanted eigenvalues lead; the basis is the leading r Schur
// vectors (Song CMAME 2004; the ordering as LAPACK dtrsen).
SBFDEM_KERNEL invariant_subspace positive_subspace(schur_form f, int r, schur_decomposition) {
  Eigen::MatrixXd& t = f.t;
  Eigen::MatrixXd& u = f.u;
  std::vector<int>& sizes = f.sizes;
  const Eigen::Index m = t.rows();
  // Bubble each wanted block up past the unwanted ones before it.
  std::vector<char> wanted;
  Eigen::Index off = 0;
  for (const int size : sizes) {
    wanted.push_back(block_real_part(t, off, size) > wanted_threshold);
    off += size;
  }
  std::size_t lead = 0;
  Eigen::Index lead_off = 0;
  Eigen::MatrixXd work(m, 4);
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    if (!wanted[b]) continue;
    Eigen::Index pos = lead_off;
    for (std::size_t k = lead; k < b; ++k) pos += sizes[k];
    for (std::size_t k = b; k > lead; --k) {
      pos -= sizes[k - 1];
      swap_blocks(t, u, pos, sizes[k - 1], sizes[k], work);
      std::swap(sizes[k - 1], sizes[k]);
      std::swap(wanted[k - 1], wanted[k]);
    }
    lead_off += sizes[lead];
    ++lead;
  }
  check_wanted_count(static_cast<int>(lead_off), r, "schur");
  invariant_subspace s{u.leftCols(r), t.topLeftCorner(r, r), {}};
  s.blocks.assign(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(lead));
  return s;
}

// The same from the matrix (Eigen::RealSchur first).
SBFDEM_KERNEL invariant_subspace positive_subspace(const Eigen::MatrixXd& a, int r, schur_decomposition s) {
  return positive_subspace(real_schur(a), r, s);
}

// The wanted subspace of the unordered Schur form as a graph over the wanted coordinates: x (m x r,
// Schur coordinates) with t x = x c, x = I on the rows of the wanted blocks and 0 below each
// column's own block, c (r x r) upper quasi-triangular with t's wanted diagonal blocks. Column
// block j of x by back substitution over the blocks k above j (docs/method.md §1.5):
//   unwanted k: t_kk x_kj - x_kj t_jj = -t_kj x_jj - sum_{l > k, l unwanted} t_kl x_lj
//               + sum_{l > k, l wanted, l != j} x_kl c_lj   (Sylvester, t_kk and t_jj separated);
//   wanted k:   c_kj = (t x_j)_k.
// Only wanted-unwanted pairs are ever divided (Re > 1/2 against Re < 1/2), never two wanted ones,
// so a repeated wanted eigenvalue (regular polygons) does not break it, unlike eigenvectors. The
// right-hand sides are accumulated column-wise (contiguous axpy sweeps).
SBFDEM_KERNEL invariant_subspace positive_subspace(const schur_form& f, int r, sylvester_decomposition) {
  const Eigen::MatrixXd& t = f.t;
  const Eigen::Index m = t.rows();
  const std::size_t nb = f.sizes.size();
  std::vector<Eigen::Index> offs(nb), cols(nb, -1);
  std::vector<char> wanted(nb);
  Eigen::Index o = 0, c = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    offs[b] = o;
    wanted[b] = block_real_part(t, o, f.sizes[b]) > wanted_threshold;
    if (wanted[b]) {
      cols[b] = c;
      c += f.sizes[b];
    }
    o += f.sizes[b];
  }
  check_wanted_count(static_cast<int>(c), r, "sylvester");
  invariant_subspace s{Eigen::MatrixXd(m, r), Eigen::MatrixXd::Zero(r, r), {}};
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(m, r);  // Schur coordinates
  Eigen::MatrixXd acc(m, 2);                        // right-hand sides of the rows above
  for (std::size_t j = 0; j < nb; ++j) {
    if (!wanted[j]) continue;
    const Eigen::Index oj = offs[j], sj = f.sizes[j], cj = cols[j];
    x.block(oj, cj, sj, sj).setIdentity();
    s.t.block(cj, cj, sj, sj) = t.block(oj, oj, sj, sj);
    acc.topLeftCorner(oj, sj) = -t.block(0, oj, oj, sj);
    for (std::size_t k = j; k-- > 0;) {
      const Eigen::Index ok = offs[k], sk = f.sizes[k];
      if (wanted[k]) {  // c_kj, then the term x_ik c_kj of every row i above
        const Eigen::Index ck = cols[k];
        s.t.block(ck, cj, sk, sj) = -acc.block(ok, 0, sk, sj);
        for (Eigen::Index q = 0; q < sj; ++q)
          for (Eigen::Index p = 0; p < sk; ++p) acc.col(q).head(ok) += s.t(ck + p, cj + q) * x.col(ck + p).head(ok);
      } else {  // x_kj, then the term -t_ik x_kj of every row i above
        const small_block xk =
            small_sylvester(t.block(ok, ok, sk, sk), t.block(oj, oj, sj, sj), acc.block(ok, 0, sk, sj));
        x.block(ok, cj, sk, sj) = xk;
        for (Eigen::Index q = 0; q < sj; ++q)
          for (Eigen::Index p = 0; p < sk; ++p) acc.col(q).head(ok) -= xk(p, q) * t.col(ok + p).head(ok);
      }
    }
    s.blocks.push_back(static_cast<int>(sj));
  }
  check_invariance_probe(t, x, s.t);
  s.basis.noalias() = f.u * x;
  return s;
}

// The same from the matrix (Eigen::RealSchur first).
SBFDEM_KERNEL invariant_subspace positive_subspace(const Eigen::MatrixXd& a, int r, sylvester_decomposition s) {
  return positive_subspace(real_schur(a), r, s);
}

// Solves a' x + x a = b for quasi-upper-triangular a with the given diagonal blocks
// (Bartels-Stewart; the mass equation of Song 2018, ch. 3, in a non-modal basis). With b of
// c < n columns (c at a block boundary), the c leading columns of x: column block j needs only the
// columns before it.
SBFDEM_KERNEL Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const std::vector<int>& blocks,
                                             const Eigen::MatrixXd& b) {
  const Eigen::Index n = a.rows(), c = b.cols();
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, c);
  std::vector<Eigen::Index> offs;
  Eigen::Index o = 0;
  for (const int s : blocks) {
    offs.push_back(o);
    o += s;
  }
  for (std::size_t j = 0; j < blocks.size() && offs[j] < c; ++j) {
    const Eigen::Index oj = offs[j], sj = blocks[j];
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const Eigen::Index oi = offs[i], si = blocks[i];
      small_block rhs = b.block(oi, oj, si, sj);
      rhs.noalias() -= a.block(0, oi, oi, si).transpose() * x.block(0, oj, oi, sj);
      rhs.noalias() -= x.block(oi, 0, si, oj) * a.block(0, oj, oj, sj);
      // a_ii' x + x a_jj = rhs  <=>  a_ii' x - x (-a_jj) = rhs
      x.block(oi, oj, si, sj) = small_sylvester(a.block(oi, oi, si, si).transpose(), -a.block(oj, oj, sj, sj), rhs);
    }
  }
  return x;
}

}  // namespace detail

}  // namespace sbfdem::sbfem
