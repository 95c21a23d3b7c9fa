#pragma once
/// \file baseline.hpp
/// The baseline the benchmark compares ccr with: what a user would write from the
/// paper with plain fixed-size Eigen. Paper chart (kappa, beta, theta), relative
/// angles, n = 3: the chain of eqs. (8)-(11) with Rz/Ry matrices (std::sin and std::cos
/// once per angle) and the 1/kappa positions of eq. (2); the Jacobian by the product rule
/// over the chain (O(n^2) matrix products); eq. (17) as qdot = q0dot + J^T y with
/// (J J^T + lambda^2 I) y = v - J q0dot solved by Eigen's LLT (no pseudoinverse or
/// projector is formed); RK4. Independent of ccr's code. Only for timing: ccr's tests,
/// not this file, define correctness.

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

  static Mat3 rz(double c, double s) {
    Mat3 R;
    R << c, -s, 0, s, c, 0, 0, 0, 1;
    return R;
  }
  static Mat3 drz(double c, double s) {
    Mat3 R;
    R << -s, -c, 0, c, -s, 0, 0, 0, 0;
    return R;
  }
  static Mat3 ry(double c, double s) {
    Mat3 R;
    R << c, 0, s, 0, 1, 0, -s, 0, c;
    return R;
  }
  static Mat3 dry(double c, double s) {
    Mat3 R;
    R << -s, 0, c, 0, 0, 0, -c, 0, -s;
    return R;
  }

  /// Tip position and its 3 x 9 Jacobian, eqs. (8)-(11) by the product rule.
  void tip_and_jacobian(const Q& q, Vec3& x, J& jac) const {
    // Per section: Rz(theta), Ry(beta), their derivatives and product, the arc tip of eq. (2)
    // and its derivatives.
    Mat3 Tz[3], Ty[3], dTz[3], dTy[3], T[3];
    Vec3 arc[3], arc_dk[3], arc_db[3];
    for (int i = 0; i < 3; ++i) {
      const double k = q[3 * i], b = q[3 * i + 1], t = q[3 * i + 2];
      const double cb = std::cos(b), sb = std::sin(b), ct = std::cos(t), st = std::sin(t);
      Tz[i] = rz(ct, st);
      dTz[i] = drz(ct, st);
      Ty[i] = ry(cb, sb);
      dTy[i] = dry(cb, sb);
      T[i] = Tz[i] * Ty[i];
      arc[i] = Vec3((1 - cb) / k, 0, sb / k);
      arc_dk[i] = -arc[i] / k;
      arc_db[i] = Vec3(sb / k, 0, cb / k);
    }
    Mat3 F[4];  // frame before section i: F[0] = I, F[i+1] = F[i] Rz(theta_i) Ry(beta_i)
    F[0].setIdentity();
    for (int i = 0; i < 3; ++i) F[i + 1] = F[i] * T[i];
    x.setZero();
    for (int i = 0; i < 3; ++i) x += F[i] * (Tz[i] * arc[i]);
    for (int j = 0; j < 3; ++j) {
      // Derivatives of the factors of section j, then of every term i > j.
      const Mat3 dT = F[j] * dTz[j];
      const Mat3 dB = F[j] * Tz[j] * dTy[j];
      Vec3 dk = F[j] * (Tz[j] * arc_dk[j]);
      Vec3 db = F[j] * (Tz[j] * arc_db[j]);
      Vec3 dt = dT * arc[j];
      Mat3 rest_t = dT * Ty[j];
      Mat3 rest_b = dB;
      for (int i = j + 1; i < 3; ++i) {
        const Vec3 term = Tz[i] * arc[i];
        dt += rest_t * term;
        db += rest_b * term;
        rest_t = rest_t * T[i];
        rest_b = rest_b * T[i];
      }
      jac.col(3 * j) = dk;
      jac.col(3 * j + 1) = db;
      jac.col(3 * j + 2) = dt;
    }
  }

  /// Eq. (17) by damped least squares, the null-space term without a projector.
  Q rate(double t, const Q& q) const {
    const Vec3 xd(0.6 + 0.2 * std::sin(t), 0.1 + 0.5 * std::cos(t), 0.4 - 0.1 * std::cos(t));
    const Vec3 vd(0.2 * std::cos(t), -0.5 * std::sin(t), 0.1 * std::sin(t));
    Vec3 x;
    J jac;
    tip_and_jacobian(q, x, jac);
    const Mat3 A = jac * jac.transpose() + lambda * lambda * Mat3::Identity();
    const Q q0dot = -rest_gain * (q - q_rest);
    const Vec3 y = A.llt().solve(vd + kp * (xd - x) - jac * q0dot);
    return q0dot + jac.transpose() * y;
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
