#pragma once
/// \file baseline.hpp
/// The baseline the benchmark compares ccr with: what a user would write from the
/// paper with plain fixed-size Eigen. Paper chart (kappa, beta, theta), relative
/// angles, n = 3: the chain of eqs. (8)-(11) with Rz/Ry matrices and the 1/kappa
/// positions of eq. (2); the Jacobian by the product rule over the chain (O(n^2));
/// the pseudoinverse J^T (J J^T + lambda^2 I)^-1 and an explicit 9 x 9 null-space
/// projector; RK4. Only for timing: ccr's tests, not this file, define correctness.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

namespace ccr_bench {

struct PlainClik {
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;
  using Q = Eigen::Matrix<double, 9, 1>;
  using J = Eigen::Matrix<double, 3, 9>;

  double lambda = 1e-3;
  double kp = 10.0;
  Q q_rest = Q::Zero();
  double rest_gain = 0.0;

  static Mat3 rz(double a) {
    Mat3 R;
    R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return R;
  }
  static Mat3 drz(double a) {
    Mat3 R;
    R << -std::sin(a), -std::cos(a), 0, std::cos(a), -std::sin(a), 0, 0, 0, 0;
    return R;
  }
  static Mat3 ry(double a) {
    Mat3 R;
    R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return R;
  }
  static Mat3 dry(double a) {
    Mat3 R;
    R << -std::sin(a), 0, std::cos(a), 0, 0, 0, -std::cos(a), 0, -std::sin(a);
    return R;
  }
  /// Eq. (2): tip of a section in its frame, and its derivatives by kappa and beta.
  static Vec3 arc(double k, double b) { return Vec3((1 - std::cos(b)) / k, 0, std::sin(b) / k); }
  static Vec3 arc_dk(double k, double b) { return -arc(k, b) / k; }
  static Vec3 arc_db(double k, double b) { return Vec3(std::sin(b) / k, 0, std::cos(b) / k); }

  /// Tip position and its 3 x 9 Jacobian, eqs. (8)-(11) by the product rule.
  void tip_and_jacobian(const Q& q, Vec3& x, J& jac) const {
    Mat3 F[4];  // frame before section i: F[0] = I, F[i+1] = F[i] Rz(theta_i) Ry(beta_i)
    F[0].setIdentity();
    for (int i = 0; i < 3; ++i) F[i + 1] = F[i] * rz(q[3 * i + 2]) * ry(q[3 * i + 1]);
    x.setZero();
    for (int i = 0; i < 3; ++i) x += F[i] * rz(q[3 * i + 2]) * arc(q[3 * i], q[3 * i + 1]);
    for (int j = 0; j < 3; ++j) {
      const double k = q[3 * j], b = q[3 * j + 1], t = q[3 * j + 2];
      // Derivatives of the factors of section j, then of every term i >= j.
      const Mat3 dT = F[j] * drz(t);
      const Mat3 dB = F[j] * rz(t) * dry(b);
      Vec3 dk = F[j] * rz(t) * arc_dk(k, b);
      Vec3 db = F[j] * rz(t) * arc_db(k, b);
      Vec3 dt = dT * arc(k, b);
      for (int i = j + 1; i < 3; ++i) {
        Mat3 rest_t = dT * ry(b);
        Mat3 rest_b = dB;
        for (int l = j + 1; l < i; ++l) {
          rest_t = rest_t * rz(q[3 * l + 2]) * ry(q[3 * l + 1]);
          rest_b = rest_b * rz(q[3 * l + 2]) * ry(q[3 * l + 1]);
        }
        const Vec3 term = rz(q[3 * i + 2]) * arc(q[3 * i], q[3 * i + 1]);
        dt += rest_t * term;
        db += rest_b * term;
      }
      jac.col(3 * j) = dk;
      jac.col(3 * j + 1) = db;
      jac.col(3 * j + 2) = dt;
    }
  }

  /// Eq. (17) with an explicit pseudoinverse and projector.
  Q rate(double t, const Q& q) const {
    const Vec3 xd(0.6 + 0.2 * std::sin(t), 0.1 + 0.5 * std::cos(t), 0.4 - 0.1 * std::cos(t));
    const Vec3 vd(0.2 * std::cos(t), -0.5 * std::sin(t), 0.1 * std::sin(t));
    Vec3 x;
    J jac;
    tip_and_jacobian(q, x, jac);
    const Eigen::Matrix<double, 9, 3> pinv =
        jac.transpose() * (jac * jac.transpose() + lambda * lambda * Mat3::Identity()).inverse();
    const Eigen::Matrix<double, 9, 9> null = Eigen::Matrix<double, 9, 9>::Identity() - pinv * jac;
    return pinv * (vd + kp * (xd - x)) + null * (-rest_gain * (q - q_rest));
  }

  /// One RK4 step.
  void step(double t, double h, Q& q) const {
    const Q k1 = rate(t, q);
    const Q k2 = rate(t + h / 2, q + h / 2 * k1);
    const Q k3 = rate(t + h / 2, q + h / 2 * k2);
    const Q k4 = rate(t + h, q + h * k3);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

}  // namespace ccr_bench
