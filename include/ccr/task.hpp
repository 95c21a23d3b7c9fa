#pragma once
/// \file task.hpp
/// The tasks of the CLIK solver (position, direction, pose): the task Jacobian J, the task
/// error e and the Gram matrix J J^T at a computed forward kinematics, and the task's
/// smallest singular value. Allocates nothing.

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "ccr/kinematics.hpp"
#include "ccr/paths.hpp"
#include "ccr/solver_options.hpp"

namespace ccr {

/// Sizes of a task's rows and the buffers of one evaluation of it.
template <typename S, int N, Task T>
struct TaskData {
  static constexpr int kRows = task_rows(T);
  using Vector = Eigen::Matrix<S, kRows, 1>;
  using Matrix = Eigen::Matrix<S, kRows, kRows>;
  using Jacobian = Eigen::Matrix<S, kRows, Eigen::Dynamic, Eigen::ColMajor, kRows, times(3, N)>;

  explicit TaskData(const Model<S, N>& model)
      : J(Jacobian::Zero(kRows, model.dof())), J_x(3, model.dof()), J_w(3, model.dof()) {}

  /// J with M columns known at compile time (M = Dynamic: run-time count).
  template <int M>
  Eigen::Map<Eigen::Matrix<S, kRows, M>> jacobian() {
    return Eigen::Map<Eigen::Matrix<S, kRows, M>>(J.data(), kRows, J.cols());
  }
  template <int M>
  Eigen::Map<const Eigen::Matrix<S, kRows, M>> jacobian() const {
    return Eigen::Map<const Eigen::Matrix<S, kRows, M>>(J.data(), kRows, J.cols());
  }

  /// The lower triangle of J J^T, by column outer products.
  template <int M>
  Matrix gram_of_jacobian() const {
    const auto Jm = jacobian<M>();
    Matrix A = Matrix::Zero();
    for (int k = 0; k < Jm.cols(); ++k)
      for (int r = 0; r < kRows; ++r)
        for (int c = 0; c <= r; ++c) A(r, c) += Jm(r, k) * Jm(c, k);
    return A;
  }

  Jacobian J;                       ///< task Jacobian: tip position rows, then the orientation rows
  TipJacobian<S, N> J_x, J_w;       ///< tip position and angular-velocity Jacobians (orientation tasks)
  Vector error = Vector::Zero();    ///< task error: xd - x [m], then the orientation rows
  Matrix gram = Matrix::Zero();     ///< J J^T, lower triangle
};

/// Fills task.J, task.error and task.gram at kin (a valid forward kinematics, layout L)
/// for the desired point and, for the orientation tasks, the desired direction
/// (target.direction) or rotation (target.rotation). Direction: rows -[z]x J_w (z_dot =
/// w x z, rank 2), error z_d - z; pose: rows J_w, error (1/2) sum_k R e_k x R_d e_k. The
/// position task never reads target.
template <typename L, typename S, int N, Task T>
CCR_FLATTEN void evaluate_task(const Model<S, N>& model, const KinematicsData<S, N>& kin,
                               const PathPoint<S>& desired, const OrientationPoint<S>& target,
                               TaskData<S, N, T>& task) {
  constexpr int M = L::template joints<N>();
  if constexpr (T == Task::position) {
    auto J = task.template jacobian<M>();
    // J J^T accumulated while each column is in registers: diagonal (xx, yy, zz) and the
    // products with the column rotated, (xy, yz, zx).
    Vec4<S> diagonal = Vec4<S>::Zero(), off_diagonal = Vec4<S>::Zero();
    detail::tip_jacobians_in<L>(model, kin, J, static_cast<decltype(J)*>(nullptr), [&](const Vec4<S>& c) {
      diagonal += c.cwiseProduct(c);
      off_diagonal += c.cwiseProduct(Vec4<S>(c[1], c[2], c[0], c[3]));  // c[3] = 0: a lane permutation
    });
    auto& A = task.gram;  // lower triangle only
    A(0, 0) = diagonal[0];
    A(1, 0) = off_diagonal[0];
    A(2, 0) = off_diagonal[2];
    A(1, 1) = diagonal[1];
    A(2, 1) = off_diagonal[1];
    A(2, 2) = diagonal[2];
  } else {
    detail::tip_jacobians_in<L>(model, kin, task.J_x, &task.J_w);
    task.J.template topRows<3>() = task.J_x;
  }
  task.error.template head<3>() = desired.position - kin.op_tip;
  if constexpr (T == Task::direction) {
    const Vec3<S> z = kin.oR_tip.col(2);
    for (int c = 0; c < task.J.cols(); ++c) task.J.col(c).template tail<3>() = -z.cross(task.J_w.col(c));
    task.error.template tail<3>() = target.direction - z;
  } else if constexpr (T == Task::pose) {
    task.J.template bottomRows<3>() = task.J_w;
    const Mat3<S>& R = kin.oR_tip;
    const Mat3<S>& Rd = target.rotation;
    task.error.template tail<3>() =
        S(0.5) * (R.col(0).cross(Rd.col(0)) + R.col(1).cross(Rd.col(1)) + R.col(2).cross(Rd.col(2)));
  }
  if constexpr (T != Task::position) task.gram = task.template gram_of_jacobian<M>();
}

/// evaluate_task with the model's layout chosen at run time.
template <typename S, int N, Task T>
void evaluate_task(const Model<S, N>& model, const KinematicsData<S, N>& kin, const PathPoint<S>& desired,
                   const OrientationPoint<S>& target, TaskData<S, N, T>& task) {
  dispatch_layout(model, 0, [&](auto layout) {
    evaluate_task<decltype(layout)>(model, kin, desired, target, task);
    return 0;
  });
}

/// The task's own smallest singular value sigma_min of J, from A = J J^T (lower triangle,
/// undamped). The direction task's 6 rows have rank 5 by construction (z . z_dot = 0,
/// eigenvector (0, z)): its smallest eigenvalue is that structural zero, so the task's own
/// sigma_min is the second smallest.
template <Task T, typename S, int R>
S task_singular_value(const Eigen::Matrix<S, R, R>& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, R, R>> eig;
  eig.computeDirect(A, Eigen::EigenvaluesOnly);  // closed form for 3 x 3, iterative otherwise
  using std::sqrt;
  return sqrt(std::max(eig.eigenvalues()[T == Task::direction ? 1 : 0], S(0)));
}

/// True when the task's sigma_min (task_singular_value) is below threshold. For the position
/// task without an eigen-solve: sigma_min >= t exactly when A - t^2 I is positive
/// semidefinite, which for a 3 x 3 matrix is decided by its leading principal minors
/// (Sylvester's criterion; about 20 flops).
template <Task T, typename S, int R>
bool task_below(const Eigen::Matrix<S, R, R>& A, S threshold) {
  if constexpr (T == Task::position) {
    const S t2 = threshold * threshold;
    const S a = A(0, 0) - t2, b = A(1, 1) - t2, c = A(2, 2) - t2;
    const S d = A(1, 0), e = A(2, 0), f = A(2, 1);
    const S m2 = a * b - d * d;
    const S m3 = a * (b * c - f * f) - d * (d * c - f * e) + e * (d * f - b * e);
    return !(a > S(0) && m2 > S(0) && m3 > S(0));
  } else {
    return task_singular_value<T>(A) < threshold;
  }
}

}  // namespace ccr
