#pragma once
/// \file detail/spd_solver.hpp
/// Cholesky factorisation of a small symmetric positive definite matrix, factored
/// once and solved several times (the damped J J^T + lambda^2 I of the solver).
/// 3 x 3 is written out (no loops, no pivoting: SPD needs none); other sizes use
/// Eigen's LLT. Allocates nothing.

#include <cmath>

#include <Eigen/Cholesky>

#include "ccr/detail/config.hpp"

namespace ccr {
namespace detail {

template <typename S, int R>
class SpdSolver {
 public:
  using Matrix = Eigen::Matrix<S, R, R>;
  using Vector = Eigen::Matrix<S, R, 1>;
  /// Factors A + shift I (A's lower triangle read). False if it is not (numerically)
  /// positive definite.
  bool compute(const Matrix& A, S shift) {
    Matrix shifted = A;
    shifted.diagonal().array() += shift;
    llt_.compute(shifted);
    return llt_.info() == Eigen::Success;
  }
  /// A^-1 b with the last factorisation.
  Vector solve(const Vector& b) const { return llt_.solve(b); }

 private:
  Eigen::LLT<Matrix> llt_;
};

template <typename S>
class SpdSolver<S, 3> {
 public:
  using Matrix = Eigen::Matrix<S, 3, 3>;
  using Vector = Eigen::Matrix<S, 3, 1>;
  CCR_ALWAYS_INLINE bool compute(const Matrix& A, S shift) {
    using std::sqrt;
    const S d0 = A(0, 0) + shift;
    if (!(d0 > S(0))) return false;
    l00_ = sqrt(d0);
    l10_ = A(1, 0) / l00_;
    l20_ = A(2, 0) / l00_;
    const S d1 = (A(1, 1) + shift) - l10_ * l10_;
    if (!(d1 > S(0))) return false;
    l11_ = sqrt(d1);
    l21_ = (A(2, 1) - l20_ * l10_) / l11_;
    const S d2 = (A(2, 2) + shift) - l20_ * l20_ - l21_ * l21_;
    if (!(d2 > S(0))) return false;
    l22_ = sqrt(d2);
    return true;
  }
  CCR_ALWAYS_INLINE Vector solve(const Vector& b) const {
    // L y = b, then L^T x = y.
    const S y0 = b[0] / l00_;
    const S y1 = (b[1] - l10_ * y0) / l11_;
    const S y2 = (b[2] - l20_ * y0 - l21_ * y1) / l22_;
    const S x2 = y2 / l22_;
    const S x1 = (y1 - l21_ * x2) / l11_;
    const S x0 = (y0 - l10_ * x1 - l20_ * x2) / l00_;
    return Vector(x0, x1, x2);
  }

 private:
  S l00_ = S(1), l10_ = S(0), l20_ = S(0), l11_ = S(1), l21_ = S(0), l22_ = S(1);
};

/// x <- (L L^T)^-1 x for the k x k lower triangle L of factor (a Cholesky factor built in
/// place, sizes known at run time only): the forward then the backward substitution.
template <typename Factor, typename Vector>
void cholesky_solve_in_place(const Factor& factor, int k, Vector& x) {
  for (int a = 0; a < k; ++a) {
    auto y = x[a];
    for (int c = 0; c < a; ++c) y -= factor(a, c) * x[c];
    x[a] = y / factor(a, a);
  }
  for (int a = k - 1; a >= 0; --a) {
    auto y = x[a];
    for (int c = a + 1; c < k; ++c) y -= factor(c, a) * x[c];
    x[a] = y / factor(a, a);
  }
}

}  // namespace detail
}  // namespace ccr
