#pragma once
/// \file detail/small_dense.hpp
/// Unblocked factorisations of small dense matrices (up to a few dozen rows, the statics'
/// Newton matrix, the inverse statics' normal equations): an LU with partial pivoting, a
/// Cholesky that only says whether a symmetric matrix is positive definite, and a Cholesky
/// factor in place. Eigen's PartialPivLU and LLT block and dispatch
/// for large sizes, which at 18 x 18 costs about three times the arithmetic; these are the
/// textbook loops on the caller's fixed-capacity storage. Allocate nothing, throw nothing.

#include <cmath>
#include <utility>

#include <Eigen/Core>

namespace ccr {
namespace detail {

/// P A = L U of a square matrix (its type M, fixed capacity), solved for several right-hand sides.
template <typename M>
class SmallLU {
 public:
  using Scalar = typename M::Scalar;

  SmallLU() = default;
  explicit SmallLU(int n) : lu_(n, n), perm_(n) {}

  /// Factors A (n x n, n at most the capacity it was sized for). False when a pivot is zero
  /// or not finite (A singular to rounding); solve then gives non-finite values.
  template <typename A>
  bool compute(const Eigen::MatrixBase<A>& a) noexcept {
    lu_ = a;
    const int n = static_cast<int>(lu_.rows());
    Scalar* m = lu_.data();  // column-major, leading dimension n
    ok_ = true;
    for (int k = 0; k < n; ++k) {
      Scalar* ck = m + k * n;
      int pivot = k;
      Scalar best = std::abs(ck[k]);
      for (int r = k + 1; r < n; ++r)
        if (std::abs(ck[r]) > best) best = std::abs(ck[r]), pivot = r;
      perm_[k] = pivot;
      if (pivot != k)
        for (int c = 0; c < n; ++c) std::swap(m[c * n + k], m[c * n + pivot]);
      const Scalar d = ck[k];
      if (!(best > Scalar(0)) || !std::isfinite(d)) {
        ok_ = false;
        continue;
      }
      const Scalar inv = Scalar(1) / d;
      for (int r = k + 1; r < n; ++r) ck[r] *= inv;
      int c = k + 1;
      for (; c + 1 < n; c += 2) update(m + c * n, m + (c + 1) * n, ck, k + 1, n);
      if (c < n) {
        Scalar* col = m + c * n;
        const Scalar u = col[k];
        for (int r = k + 1; r < n; ++r) col[r] -= ck[r] * u;
      }
    }
    return ok_;
  }

  /// B := A^-1 B in place, column by column (B has n rows, column-major storage).
  template <typename B>
  void solve_in_place(Eigen::MatrixBase<B>& b) const noexcept {
    const int n = static_cast<int>(lu_.rows());
    const Scalar* m = lu_.data();
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      Scalar* x = &b.derived().coeffRef(0, j);
      for (int k = 0; k < n; ++k)
        if (perm_[k] != k) std::swap(x[k], x[perm_[k]]);
      for (int k = 0; k < n; ++k) {
        const Scalar v = x[k];
        const Scalar* ck = m + k * n;
        for (int r = k + 1; r < n; ++r) x[r] -= ck[r] * v;
      }
      for (int k = n - 1; k >= 0; --k) {
        const Scalar* ck = m + k * n;
        x[k] /= ck[k];
        const Scalar v = x[k];
        for (int r = 0; r < k; ++r) x[r] -= ck[r] * v;
      }
    }
  }

  bool ok() const noexcept { return ok_; }

 private:
  /// The trailing update of two columns a, b (distinct from the pivot column: no aliasing):
  /// a[r] -= p[r] a[k], b[r] -= p[r] b[k] for r in [from, to), k = from - 1.
  static void update(Scalar* __restrict a, Scalar* __restrict b, const Scalar* __restrict p, int from, int to) noexcept {
    const Scalar u = a[from - 1], v = b[from - 1];
    for (int r = from; r < to; ++r) {
      a[r] -= p[r] * u;
      b[r] -= p[r] * v;
    }
  }

  M lu_;
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, M::MaxRowsAtCompileTime, 1> perm_;
  bool ok_ = false;
};

/// The Cholesky factor L of the leading n x n block of a symmetric positive definite A,
/// in place (only the lower triangle is read and overwritten; no pivoting), for
/// cholesky_solve_in_place (detail/spd_solver.hpp). False when A is not positive definite.
template <typename M>
bool cholesky_factor_in_place(Eigen::MatrixBase<M>& a, int n) noexcept {
  using Scalar = typename M::Scalar;
  Scalar* m = a.derived().data();  // column-major
  const Eigen::Index ld = a.derived().outerStride();
  auto at = [m, ld](int r, int c) -> Scalar& { return m[c * ld + r]; };
  for (int k = 0; k < n; ++k) {
    Scalar d = at(k, k);
    for (int j = 0; j < k; ++j) d -= at(k, j) * at(k, j);
    if (!(d > Scalar(0))) return false;
    const Scalar l = std::sqrt(d);
    at(k, k) = l;
    for (int r = k + 1; r < n; ++r) {
      Scalar s = at(r, k);
      for (int j = 0; j < k; ++j) s -= at(r, j) * at(k, j);
      at(r, k) = s / l;
    }
  }
  return true;
}

/// True when the symmetric matrix (A + A^T) / 2 is positive definite (Cholesky without
/// pivoting on work, which it overwrites; A and work of the same size).
template <typename A, typename W>
bool symmetric_part_positive_definite(const Eigen::MatrixBase<A>& a, Eigen::MatrixBase<W>& work) noexcept {
  using Scalar = typename W::Scalar;
  const int n = static_cast<int>(a.rows());
  for (int c = 0; c < n; ++c)
    for (int r = c; r < n; ++r) work(r, c) = (a(r, c) + a(c, r)) / Scalar(2);
  return cholesky_factor_in_place(work, n);
}

}  // namespace detail
}  // namespace ccr
