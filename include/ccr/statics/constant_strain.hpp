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
/// section_pose carries it through a second-order jet, so that the pose's first and second
/// derivatives by the strains are exact (the Newton matrix of the statics needs both); an
/// inextensible section's jets carry three variables, not four.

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

template <typename S>
Vec3<S> vee(const Mat3<S>& M) noexcept {
  return Vec3<S>(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)) / S(2);
}

/// vee(A B^T) without forming the product.
template <typename S>
Vec3<S> vee_of_product(const Mat3<S>& A, const Mat3<S>& B) noexcept {
  return Vec3<S>(A.row(2).dot(B.row(1)) - A.row(1).dot(B.row(2)), A.row(0).dot(B.row(2)) - A.row(2).dot(B.row(0)),
                 A.row(1).dot(B.row(0)) - A.row(0).dot(B.row(1))) /
         S(2);
}

/// What the statics reads of a frame at sigma of a section, in the section's base frame,
/// for its first d strains (the rest zero, up to kStrains): the frame's position p and
/// rotation R; per strain a, dp_a and the frame's twist at the base origin Y_a = (dp_a -
/// w_a x p, w_a) (w_a = vee(dR_a R^T)), so that a wrench W = (f, n) at the base origin does
/// the virtual work Y_a . W; and the second derivatives, d2p_ab (component c: d2p[c]) and
/// dw_a/dx_b = vee(d2R_ab R^T + dR_a dR_b^T) (component c: dw[c]).
template <typename S>
struct FrameDerivatives {
  using Square = Eigen::Matrix<S, kStrains, kStrains>;
  Mat3<S> R;
  Vec3<S> p;
  Eigen::Matrix<S, 3, kStrains> dp;
  Eigen::Matrix<S, 6, kStrains> Y;
  Square d2p[3], dw[3];
  int d = kStrains;

  /// d(Y_a . W)/dx_b (d x d, top left) for a wrench W = (f, n) at the base origin held
  /// fixed (base frame): f . d2p_ab + (n - p x f) . dw_a/dx_b - (dp_b x f) . w_a.
  Square work_derivative(const Vec3<S>& f, const Vec3<S>& n) const noexcept {
    const Vec3<S> n_p = n - p.cross(f);
    Square K = f[0] * d2p[0] + f[1] * d2p[1] + f[2] * d2p[2] + n_p[0] * dw[0] + n_p[1] * dw[1] + n_p[2] * dw[2];
    Eigen::Matrix<S, 3, kStrains> pf;  // dp_b x f
    for (int b = 0; b < d; ++b) pf.col(b) = dp.col(b).cross(f);
    K.topLeftCorner(d, d).noalias() -= Y.template bottomRows<3>().leftCols(d).transpose() * pf.leftCols(d);
    return K;
  }
};

/// The FrameDerivatives of the frame at sigma [m] of a section of strains x, by its first D.
template <int D, typename S>
FrameDerivatives<S> frame_derivatives(const S* x, S sigma) noexcept {
  const PoseJet<S, D> P = section_pose<S, D>(x, sigma);
  FrameDerivatives<S> out;
  out.d = D;
  for (int r = 0; r < 3; ++r) {
    out.p[r] = P.p[r].v;
    for (int c = 0; c < 3; ++c) out.R(r, c) = P.R[r][c].v;
  }
  out.dp.setZero();
  out.Y.setZero();
  for (int c = 0; c < 3; ++c) {
    out.d2p[c].setZero();
    out.dw[c].setZero();
  }
  Mat3<S> dR[D];
  for (int a = 0; a < D; ++a) {
    for (int r = 0; r < 3; ++r) {
      out.dp(r, a) = P.p[r].g[a];
      for (int c = 0; c < 3; ++c) dR[a](r, c) = P.R[r][c].g[a];
    }
    const Vec3<S> w = vee_of_product<S>(dR[a], out.R);
    out.Y.template block<3, 1>(0, a) = out.dp.col(a) - w.cross(out.p);
    out.Y.template block<3, 1>(3, a) = w;
  }
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b) {
      Mat3<S> d2R;
      for (int r = 0; r < 3; ++r) {
        out.d2p[r](a, b) = out.d2p[r](b, a) = P.p[r].h[a][b];
        for (int c = 0; c < 3; ++c) d2R(r, c) = P.R[r][c].h[a][b];
      }
      const Vec3<S> dw_ab = vee_of_product<S>(d2R, out.R) + vee_of_product<S>(dR[a], dR[b]);
      // dw_b/dx_a differs from dw_a/dx_b by vee(dR_b dR_a^T - dR_a dR_b^T) = -2 vee(dR_a dR_b^T).
      const Vec3<S> dw_ba = dw_ab - S(2) * vee_of_product<S>(dR[a], dR[b]);
      for (int c = 0; c < 3; ++c) {
        out.dw[c](a, b) = dw_ab[c];
        out.dw[c](b, a) = dw_ba[c];
      }
    }
  return out;
}

}  // namespace statics
}  // namespace ccr
