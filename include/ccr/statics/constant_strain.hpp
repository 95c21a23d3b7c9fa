#pragma once
/// \file statics/constant_strain.hpp
/// One section of constant strain (the statics' order 0): the curvature and twist
/// u = (u_x, u_y, u_z) [1/m] and the axial strain eps, all in the section's body frame
/// (the disks' frame: z along the backbone, x towards the disks' angle 0). The frame at arc
/// length sigma of the section, in the section's base frame, is the exponential of the
/// constant twist (v, u), v = (0, 0, 1 + eps), over sigma:
///   R = exp(sigma [u]x) = I + sigma c1 [u]x + sigma^2 c2 [u]x^2,
///   p = (sigma I + sigma^2 c2 [u]x + sigma^3 c3 [u]x^2) v,
/// with the Stumpff functions c_k = c_k(z), z = sigma^2 |u|^2 (c1 = sin(t)/t, c2 = (1 -
/// cos t)/t^2, c3 = (t - sin t)/t^3, t = sqrt(z)), entire in z: exact at and near straight.
/// The statics reads frame_derivatives: the pose, its twists per strain and the derivative
/// of their work on a fixed wrench, all in closed form from the Stumpff functions (the Newton
/// matrix needs first and second derivatives), and frame_pose, the pose alone. section_pose
/// carries the same pose through a second-order jet (exact derivatives by forward-mode
/// differentiation): the independent reference the tests hold the closed form to.

#include <cmath>

#include "ccr/detail/jet.hpp"
#include "ccr/types.hpp"

namespace ccr {
namespace statics {

/// Strains of a section: u_x, u_y, u_z [1/m], eps [-], in this order.
inline constexpr int kStrains = 4;

using detail::Jet2;

/// c_k(z) and its first and second derivatives by z, k = 1, 2, 3.
template <typename S>
struct Stumpff {
  S c[3], d1[3], d2[3];
};

namespace detail {
inline constexpr int kStumpffTerms = 12;
/// (-1)^j / (2 j + k)! for k = 1, 2, 3 (row k - 1) and j = 0..11: the Stumpff series' coefficients.
struct StumpffSeries {
  double coef[3][kStumpffTerms] = {};
  constexpr StumpffSeries() {
    for (int k = 1; k <= 3; ++k)
      for (int j = 0; j < kStumpffTerms; ++j) {
        double f = 1;
        for (int m = 2; m <= 2 * j + k; ++m) f *= m;
        coef[k - 1][j] = (j % 2 == 0 ? 1.0 : -1.0) / f;
      }
  }
};
inline constexpr StumpffSeries kStumpffSeries{};
}  // namespace detail

/// The Stumpff functions c_1..c_3 of z >= 0 with two derivatives: the series below z = 1
/// (12 terms by Horner's rule: the first left out is below 1 / 25!, far below rounding),
/// the closed forms and their recurrences
/// c_k' = (c_{k-1} - k c_k) / (2 z), c_k'' = (c_{k-1}' - (k + 2) c_k') / (2 z) above.
template <typename S>
Stumpff<S> stumpff(S z) noexcept {
  Stumpff<S> out{};
  if (z < S(1)) {
    for (int k = 1; k <= 3; ++k) {
      S c = S(0), d1 = S(0), d2 = S(0);
      for (int j = detail::kStumpffTerms - 1; j >= 0; --j) {
        const S coef = S(detail::kStumpffSeries.coef[k - 1][j]);
        c = c * z + coef;
        if (j >= 1) d1 = d1 * z + S(j) * coef;
        if (j >= 2) d2 = d2 * z + S(j * (j - 1)) * coef;
      }
      out.c[k - 1] = c;
      out.d1[k - 1] = d1;
      out.d2[k - 1] = d2;
    }
    return out;
  }
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t = sqrt(z);
  const S c0 = cos(t);
  const S c1 = sin(t) / t;
  const S c2 = (S(1) - c0) / z;
  const S c3 = (S(1) - c1) / z;
  const S d0 = -c1 / S(2);
  const S d1 = (c0 - c1) / (S(2) * z);
  const S d2 = (c1 - S(2) * c2) / (S(2) * z);
  const S d3 = (c2 - S(3) * c3) / (S(2) * z);
  out.c[0] = c1;
  out.c[1] = c2;
  out.c[2] = c3;
  out.d1[0] = d1;
  out.d1[1] = d2;
  out.d1[2] = d3;
  out.d2[0] = (d0 - S(3) * d1) / (S(2) * z);
  out.d2[1] = (d1 - S(4) * d2) / (S(2) * z);
  out.d2[2] = (d2 - S(5) * d3) / (S(2) * z);
  return out;
}

/// A section's frame at arc length sigma in its base frame, as jets in its first D strains
/// (D = 4: u and eps; D = 3: u, for an inextensible section, eps then held at x[3]).
template <typename S, int D = kStrains>
struct PoseJet {
  Jet2<S, D> R[3][3];
  Jet2<S, D> p[3];
};

/// The frame at sigma [m] of a section of strains x = (u_x, u_y, u_z, eps) (see the file
/// comment), differentiated by the first D of them.
template <typename S, int D = kStrains>
PoseJet<S, D> section_pose(const S* x, S sigma) noexcept {
  static_assert(D == 3 || D == 4, "a section has 3 or 4 strains");
  using J = Jet2<S, D>;
  const J ux = J::variable(x[0], 0), uy = J::variable(x[1], 1), uz = J::variable(x[2], 2);
  const J vz = D == 4 ? J::variable(S(1) + x[3], D - 1) : J::constant(S(1) + x[3]);
  const J uxx = ux * ux, uyy = uy * uy, uzz = uz * uz;
  const J t = uxx + uyy + uzz;
  const S s2 = sigma * sigma;
  const Stumpff<S> f = stumpff(s2 * t.v);
  const J C1 = compose(t, f.c[0], s2 * f.d1[0], s2 * s2 * f.d2[0]);
  const J C2 = compose(t, f.c[1], s2 * f.d1[1], s2 * s2 * f.d2[1]);
  const J C3 = compose(t, f.c[2], s2 * f.d1[2], s2 * s2 * f.d2[2]);
  const J a = sigma * C1, b = s2 * C2;
  // [u]x^2 = u u^T - t I
  const J uxy = ux * uy, uxz = ux * uz, uyz = uy * uz;
  PoseJet<S, D> P;
  P.R[0][0] = J::constant(S(1)) - b * (uyy + uzz);
  P.R[1][1] = J::constant(S(1)) - b * (uxx + uzz);
  P.R[2][2] = J::constant(S(1)) - b * (uxx + uyy);
  const J bxy = b * uxy, bxz = b * uxz, byz = b * uyz;
  const J az = a * uz, ay = a * uy, ax = a * ux;
  P.R[0][1] = bxy - az;
  P.R[1][0] = bxy + az;
  P.R[0][2] = bxz + ay;
  P.R[2][0] = bxz - ay;
  P.R[1][2] = byz - ax;
  P.R[2][1] = byz + ax;
  // p = vz (sigma e3 + sigma^2 c2 (u_y, -u_x, 0) + sigma^3 c3 (u_x u_z, u_y u_z, -(u_x^2 + u_y^2)))
  const J c = (s2 * sigma) * C3;
  P.p[0] = vz * (b * uy + c * uxz);
  P.p[1] = vz * (c * uyz - b * ux);
  P.p[2] = vz * (J::constant(sigma) - c * (uxx + uyy));
  return P;
}

/// What the statics reads of a frame at sigma of a section, in the section's base frame,
/// for its first d strains (the rest zero, up to kStrains): the frame's position p and
/// rotation R; per strain a, dp_a and the frame's twist at the base origin Y_a = (dp_a -
/// w_a x p, w_a) (w_a = vee(dR_a R^T)), so that a wrench W = (f, n) at the base origin does
/// the virtual work Y_a . W; and what the second derivatives need (work_derivative).
///
/// All in closed form from the Stumpff functions (no jets): with U = [u]x, z = sigma^2 |u|^2,
///   R = I + sigma c1 U + sigma^2 c2 U^2,  V = sigma I + sigma^2 c2 U + sigma^3 c3 U^2
/// (V = the integral of exp(s U) over [0, sigma], sigma times SO(3)'s left Jacobian), p = V v,
/// w_a = V e_a for a = u_x, u_y, u_z (0 for eps), dp/deps = V e3, and dp/du the derivative of
/// (1 + eps) V e3 = (1 + eps) (sigma e3 + sigma^2 c2 u x e3 + sigma^3 c3 (u u_z - |u|^2 e3)),
/// c_k' = dc_k/dz, dz/du = 2 sigma^2 u^T. section_pose's jets are the independent check (tests).
template <typename S>
struct FrameDerivatives {
  using Square = Eigen::Matrix<S, kStrains, kStrains>;
  Mat3<S> R;
  Vec3<S> p;
  Eigen::Matrix<S, 3, kStrains> dp;
  Eigen::Matrix<S, 6, kStrains> Y;
  int d = kStrains;
  // What work_derivative needs: the strains, sigma, the Stumpff functions, V.
  Vec3<S> u;
  S nu = S(1), sigma = S(0), c2 = S(0), c3 = S(0), c2d = S(0), c3d = S(0), c2dd = S(0), c3dd = S(0);
  Mat3<S> V;

  /// Y_a . W for a wrench W = (f, n) at the base origin (a < d; the rest 0), from the pose
  /// alone (frame_pose: no dp, no Y): d(f . p)/du + V^T m with m = n - p x f, and (V e3) . f.
  Eigen::Matrix<S, kStrains, 1> generalized_force(const Vec3<S>& f, const Vec3<S>& n) const noexcept {
    const S s2 = sigma * sigma, s3 = s2 * sigma;
    const S uu = u.squaredNorm(), fu = f.dot(u);
    const Vec3<S> a(-f.y(), f.x(), S(0));
    const S A = u.dot(a), B = fu * u.z() - uu * f.z();
    const Vec3<S> gB = f * u.z() + Vec3<S>(S(0), S(0), fu) - (S(2) * f.z()) * u;
    const Vec3<S> grad1 = (s2 * c2) * a + (s3 * c3) * gB + (S(2) * s2 * (s2 * c2d * A + s3 * c3d * B)) * u;
    const Vec3<S> m = n - p.cross(f);
    Eigen::Matrix<S, kStrains, 1> Q;
    Q.template head<3>().noalias() = V.transpose() * m;
    Q.template head<3>() += nu * grad1;
    Q[3] = d == 4 ? V.col(2).dot(f) : S(0);
    return Q;
  }

  /// d(Y_a . W)/dx_b (d x d, top left; the rest zero) for a wrench W = (f, n) at the base
  /// origin held fixed (base frame): f . d2p_ab + (n - p x f) . dw_a/dx_b - (dp_b x f) . w_a,
  /// in closed form: the Hessian of f . p (a function of u times 1 + eps), the derivative of
  /// w_a . m = e_a . V^T m at fixed m = n - p x f, and e_a . V^T (f x dp_b).
  Square work_derivative(const Vec3<S>& f, const Vec3<S>& n) const noexcept {
    const S s2 = sigma * sigma, s3 = s2 * sigma;
    const S uu = u.squaredNorm();
    const Vec3<S> gz = (S(2) * s2) * u;  // dz/du
    // f . p = nu (sigma f_z + sigma^2 c2 A + sigma^3 c3 B): A = u . (e3 x f), B = (f . u) u_z - |u|^2 f_z.
    const Vec3<S> a(-f.y(), f.x(), S(0));
    const S A = u.dot(a), fu = f.dot(u), B = fu * u.z() - uu * f.z();
    const Vec3<S> gB = f * u.z() + Vec3<S>(S(0), S(0), fu) - (S(2) * f.z()) * u;
    Mat3<S> HB = -(S(2) * f.z()) * Mat3<S>::Identity();
    HB.col(2) += f;
    HB.row(2) += f.transpose();
    const Vec3<S> grad1 = s2 * (c2 * a + (c2d * A) * gz) + s3 * (c3 * gB + (c3d * B) * gz);  // d(f . p)/du / nu
    const Vec3<S> q = (s2 * c2d) * a + (s3 * c3d) * gB;  // the terms in c_k' gz^T, symmetrised
    Mat3<S> H1 = q * gz.transpose() + gz * q.transpose() + (s2 * c2dd * A + s3 * c3dd * B) * (gz * gz.transpose()) + s3 * c3 * HB;
    H1.diagonal().array() += S(2) * s2 * (s2 * c2d * A + s3 * c3d * B);
    // d(V^T m)/du at fixed m.
    const Vec3<S> m = n - p.cross(f);
    const S um = u.dot(m);
    const Vec3<S> uxm = u.cross(m), u2m = u * um - uu * m;
    Mat3<S> G = (s3 * c3) * (u * m.transpose() - S(2) * m * u.transpose());
    G.diagonal().array() += s3 * c3 * um;
    G += (s2 * c2) * (Mat3<S>() << S(0), -m.z(), m.y(), m.z(), S(0), -m.x(), -m.y(), m.x(), S(0)).finished();
    G.noalias() += (S(2) * s2) * (s3 * c3d * u2m - s2 * c2d * uxm) * u.transpose();
    Square K = Square::Zero();
    K.template topLeftCorner<3, 3>() = nu * H1 + G;
    Eigen::Matrix<S, 3, kStrains> fdp;  // f x dp_b (dp_eps = 0 when d = 3: its column stays zero)
    for (int b = 0; b < kStrains; ++b) fdp.col(b) = f.cross(Vec3<S>(dp.col(b)));
    K.template topRows<3>().noalias() += V.transpose() * fdp;
    if (d == 4) {
      K.template block<3, 1>(0, 3) += grad1;
      K.template block<1, 3>(3, 0) = grad1.transpose();
    }
    return K;
  }
};

/// The pose part of frame_derivatives (R, p, V and what work_derivative and generalized_force
/// read; dp and Y unset): enough for the generalized forces.
template <int D, typename S>
FrameDerivatives<S> frame_pose(const S* x, S sigma) noexcept {
  static_assert(D == 3 || D == 4, "a section has 3 or 4 strains");
  FrameDerivatives<S> o;
  o.d = D;
  o.u = Vec3<S>(x[0], x[1], x[2]);
  o.nu = S(1) + x[3];
  o.sigma = sigma;
  const Vec3<S>& u = o.u;
  const S s2 = sigma * sigma, s3 = s2 * sigma;
  const S uu = u.squaredNorm();
  const Stumpff<S> f = stumpff(s2 * uu);
  o.c2 = f.c[1];
  o.c3 = f.c[2];
  o.c2d = f.d1[1];
  o.c3d = f.d1[2];
  o.c2dd = f.d2[1];
  o.c3dd = f.d2[2];
  const Mat3<S> U = (Mat3<S>() << S(0), -u.z(), u.y(), u.z(), S(0), -u.x(), -u.y(), u.x(), S(0)).finished();
  Mat3<S> U2 = u * u.transpose();
  U2.diagonal().array() -= uu;
  o.R = (sigma * f.c[0]) * U + (s2 * f.c[1]) * U2;
  o.R.diagonal().array() += S(1);
  o.V = (s2 * f.c[1]) * U + (s3 * f.c[2]) * U2;
  o.V.diagonal().array() += sigma;
  o.p = o.nu * o.V.col(2);
  return o;
}

/// The FrameDerivatives of the frame at sigma [m] of a section of strains x, by its first D
/// (D = 4: u and eps; D = 3: u, eps then held at x[3]).
template <int D, typename S>
FrameDerivatives<S> frame_derivatives(const S* x, S sigma) noexcept {
  FrameDerivatives<S> o = frame_pose<D>(x, sigma);
  const Vec3<S>& u = o.u;
  const S s2 = sigma * sigma, s3 = s2 * sigma;
  const S uu = u.squaredNorm();
  const Vec3<S> Ve3 = o.V.col(2);
  // d(V e3)/du
  const Vec3<S> uxe3(u.y(), -u.x(), S(0)), u2e3(u.x() * u.z(), u.y() * u.z(), u.z() * u.z() - uu);
  Mat3<S> dV = (s3 * o.c3) * (u * Vec3<S>::UnitZ().transpose() - S(2) * Vec3<S>::UnitZ() * u.transpose());
  dV.diagonal().array() += s3 * o.c3 * u.z();
  dV(0, 1) += s2 * o.c2;  // -sigma^2 c2 [e3]x
  dV(1, 0) -= s2 * o.c2;
  dV.noalias() += (S(2) * s2) * (s2 * o.c2d * uxe3 + s3 * o.c3d * u2e3) * u.transpose();
  o.dp.template leftCols<3>() = o.nu * dV;
  o.dp.col(3) = D == 4 ? Ve3 : Vec3<S>::Zero();
  for (int a = 0; a < 3; ++a) {
    const Vec3<S> w = o.V.col(a);
    o.Y.template block<3, 1>(0, a) = o.dp.col(a) - w.cross(o.p);
    o.Y.template block<3, 1>(3, a) = w;
  }
  o.Y.template block<3, 1>(0, 3) = o.dp.col(3);
  o.Y.template block<3, 1>(3, 3).setZero();
  return o;
}

}  // namespace statics
}  // namespace ccr
