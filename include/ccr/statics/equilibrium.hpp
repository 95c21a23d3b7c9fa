#pragma once
/// \file statics/equilibrium.hpp
/// The virtual work of the order-0 statics and its derivative: for the strains x of every
/// piece of every section (each section is Mechanics::pieces equal arcs of constant strain,
/// statics/constant_strain.hpp; u_x, u_y, u_z and, for extensible sections, eps),
/// the cable tensions tau [N] and the loads,
///   F(x) = dU/dx + J_l(x)^T tau - J_tip(x)^T w - sum_p J_p(x)^T m_p g = 0,
/// U the elastic energy sum_p L_p / 2 (EI (u_x^2 + u_y^2) + GJ u_z^2 + EA eps^2) over the
/// pieces p (L_p their length, EI... their section's), l the cable
/// lengths under continuous routing, w = (f, m) the tip wrench (base frame, at the tool
/// point), m_p g the weight lumped at points p (below), and H = dF/dx, analytic: the elastic
/// and cable Hessians, the derivative of the loads' generalised forces (the second
/// derivatives of the pieces' poses, in closed form, and the chain's Lie brackets, from the loads
/// summed per piece: O(loads + pieces^2)). H is symmetric unless a tip moment acts (a moment
/// fixed in space is not conservative).
///
/// Cables: cable k at hole offset r_k in the disks runs through sections 1..its own, whose
/// length over a piece of constant strain is L_p |e3 (1 + eps) + u x r_k| (the hole's path
/// p + R r_k has the tangent R (v + u x r_k), constant along the section); spacers add
/// constant lengths. Weight: per section the trapezoidal rule over its disk_gaps gaps (the
/// backbone's mass rho A h at each disk, half at the section's two ends) plus the disk mass
/// at each of its disks (arc fractions k / disk_gaps, k = 1..disk_gaps), each on the piece
/// it falls in; spacers are massless. All in the robot's base frame (the first section starts at the origin, along z).
///
/// Allocates nothing (StaticsData is sized once), never throws.

#include <cmath>

#include "ccr/model.hpp"
#include "ccr/statics/constant_strain.hpp"
#include "ccr/statics/mechanics.hpp"

namespace ccr {
namespace statics {

/// Strains x of a robot: 3 or 4 per piece (Mechanics::offsets), capacity 4 kMaxPieces N.
template <typename S, int N>
using StrainVector = Eigen::Matrix<S, Dynamic, 1, Eigen::ColMajor, times(kStrains * kMaxPieces, N), 1>;
/// A square matrix over the strains (H).
template <typename S, int N>
using StrainMatrix = Eigen::Matrix<S, Dynamic, Dynamic, Eigen::ColMajor, times(kStrains * kMaxPieces, N),
                                   times(kStrains * kMaxPieces, N)>;
/// cables x strains (J_l).
template <typename S, int N>
using StrainCableJacobian = Eigen::Matrix<S, Dynamic, Dynamic, Eigen::ColMajor, times(kMaxCablesPerSection, N),
                                          times(kStrains * kMaxPieces, N)>;
/// 6 x strains: a frame's twist (velocity, angular velocity; base frame) per strain.
template <typename S, int N>
using StrainTwistJacobian = Eigen::Matrix<S, 6, Dynamic, Eigen::ColMajor, 6, times(kStrains * kMaxPieces, N)>;
/// Per-piece records.
template <typename T, int N>
using PieceArray = SectionArray<T, times(kMaxPieces, N)>;

/// The tip wrench: a force and a moment at the tool point, in the base frame.
template <typename S>
struct TipWrench {
  Vec3<S> force = Vec3<S>::Zero();   ///< [N]
  Vec3<S> moment = Vec3<S>::Zero();  ///< [N m]
};

/// A frame's position and rotation in the base frame.
template <typename S>
struct Frame {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();
};

/// Point loads summed (base frame): the force F, its moment N about the base origin, the
/// pure moments Mo (included in N) and T = sum f p^T over the point forces f at p.
template <typename S>
struct LoadSum {
  Vec3<S> F = Vec3<S>::Zero(), N = Vec3<S>::Zero(), Mo = Vec3<S>::Zero();
  Mat3<S> T = Mat3<S>::Zero();

  void add(const Vec3<S>& p, const Vec3<S>& f, const Vec3<S>& mo) noexcept {
    F += f;
    N += p.cross(f) + mo;
    Mo += mo;
    T.noalias() += f * p.transpose();
  }
  void add(const LoadSum& o) noexcept {
    F += o.F;
    N += o.N;
    Mo += o.Mo;
    T += o.T;
  }
  bool empty() const noexcept { return F == Vec3<S>::Zero() && Mo == Vec3<S>::Zero(); }
};

/// Everything the equilibrium writes, sized once for a model and its mechanics.
template <typename S, int N>
struct StaticsData {
  using Twist = Eigen::Matrix<S, 6, kStrains>;
  StrainVector<S, N> F;                 ///< the residual F(x): work per unit strain [N m^2 per 1/m of u, N m per eps]
  StrainMatrix<S, N> H;                 ///< dF/dx
  StrainCableJacobian<S, N> J_l;        ///< dl/dx, cables x strains [m per strain unit]
  StrainTwistJacobian<S, N> J_tip;      ///< the tool point's velocity and the tip's angular velocity per strain (base frame)
  Frame<S> tip;                         ///< the tool frame: its rotation and the tool point [m]
  PieceArray<Frame<S>, N> base;         ///< each piece's base frame
  PieceArray<Frame<S>, N> end;          ///< each piece's end frame
  PieceArray<FrameDerivatives<S>, N> local;  ///< each piece's end frame and its derivatives, in the piece's base frame
  PieceArray<Twist, N> Z;               ///< each piece's end-frame twist per strain, base frame
  PieceArray<LoadSum<S>, N> at_end;     ///< the loads carried by each piece's end frame (its end, the next section's base disk, the tip)
  PieceArray<LoadSum<S>, N> inside;     ///< the loads inside each piece (moved by its own strains at their own arc)
  PieceArray<LoadSum<S>, N> beyond;     ///< the loads at or beyond each piece's end
  PieceArray<Eigen::Matrix<S, kStrains, 3>, N> turn;  ///< per piece d(its F)/d(a proximal twist's angular velocity), see evaluate_equilibrium
  PieceArray<Eigen::Matrix<S, 3, kStrains>, N> move;  ///< per piece d(moment of the loads it moves)/d(its strains)
  /// Per strain (rows, as x): its piece's angular velocity w (base frame) and its row of `turn`,
  /// gathered for the blocks of H between pieces.
  Eigen::Matrix<S, Dynamic, 3, Eigen::ColMajor, times(kStrains * kMaxPieces, N), 3> w_rows, turn_rows;
  Vec3<S> weight_force = Vec3<S>::Zero();   ///< total weight [N]
  Vec3<S> weight_moment = Vec3<S>::Zero();  ///< moment of the weight about the base origin [N m]

  StaticsData() = default;
  StaticsData(const Model<S, N>& model, const Mechanics<S, N>& mech) {
    const int m = mech.size(), P = mech.piece_count();
    F.setZero(m);
    H.setZero(m, m);
    J_l.setZero(model.cable_count, m);
    J_tip.setZero(6, m);
    w_rows.setZero(m, 3);
    turn_rows.setZero(m, 3);
    ccr::detail::resize(base, P);
    ccr::detail::resize(end, P);
    ccr::detail::resize(local, P);
    ccr::detail::resize(Z, P);
    ccr::detail::resize(at_end, P);
    ccr::detail::resize(inside, P);
    ccr::detail::resize(beyond, P);
    ccr::detail::resize(turn, P);
    ccr::detail::resize(move, P);
  }
};

namespace detail {

/// The strains of piece p as four numbers (eps = 0 for an inextensible section).
template <typename S, int N, typename V>
void piece_strains(const Mechanics<S, N>& mech, const V& x, int p, S* out) {
  const int o = mech.offsets[p];
  out[0] = x[o];
  out[1] = x[o + 1];
  out[2] = x[o + 2];
  out[3] = mech.piece_size(p) == 4 ? x[o + 3] : S(0);
}

/// The FrameDerivatives at sigma of a piece of d (3 or 4) strains x; with_derivative false:
/// the pose part only (frame_pose).
template <typename S>
FrameDerivatives<S> piece_frame(const S* x, int d, S sigma, bool with_derivative) noexcept {
  if (!with_derivative) return d == 4 ? frame_pose<4>(x, sigma) : frame_pose<3>(x, sigma);
  return d == 4 ? frame_derivatives<4>(x, sigma) : frame_derivatives<3>(x, sigma);
}

/// A twist (velocity at the origin, angular velocity) from a piece's base frame to the base frame.
template <typename S>
Eigen::Matrix<S, 6, kStrains> to_base(const Frame<S>& g, const Eigen::Matrix<S, 6, kStrains>& Y) {
  Eigen::Matrix<S, 6, kStrains> Z;
  Z.template bottomRows<3>().noalias() = g.R * Y.template bottomRows<3>();
  Z.template topRows<3>().noalias() = g.R * Y.template topRows<3>();
  for (int a = 0; a < kStrains; ++a)
    Z.template block<3, 1>(0, a) += g.p.cross(Vec3<S>(Z.template block<3, 1>(3, a)));
  return Z;
}

/// The cable-hole tangent a = e3 (1 + eps) + u x r (section body frame) for hole (rc, rs).
template <typename S>
Vec3<S> hole_tangent(const S* x, S rc, S rs) {
  return Vec3<S>(-x[2] * rs, x[2] * rc, S(1) + x[3] + x[0] * rs - x[1] * rc);
}

/// The terms of the cables through piece p of section i (its D strains xp at offset o, its
/// length L [m]): its columns of J_l, J_l^T tau added to F and, with_derivative, the cables'
/// Hessian sum_k tau_k d2l_k/dx2 added to H's diagonal block. Per cable l = L |a|, a =
/// hole_tangent, t = a / |a|, dl = L A^T t, d2l = L / |a| (A^T A - (A^T t) (A^T t)^T), A =
/// da/dx: its columns (0, 0, r_s), (0, 0, -r_c), (-r_s, r_c, 0), (0, 0, 1), so A^T A is written out.
template <int D, typename S, int N, typename TV>
void add_cable_terms(const Model<S, N>& model, int i, const S* xp, S L, int o, const TV& tau, StaticsData<S, N>& d,
                     bool with_derivative) noexcept {
  S f[D] = {}, h[D][D] = {};  // sum tau A^T t; sum tau / |a| (A^T A - (A^T t) (A^T t)^T), lower triangle
  S* J = &d.J_l(0, o);          // the piece's columns of J_l (column-major)
  const Eigen::Index ld = d.J_l.outerStride();
  for (int k = 0; k < model.cable_count; ++k) {
    if (model.cable_section[k] < i) continue;
    const S rc = model.cable_rc[k], rs = model.cable_rs[k];
    const Vec3<S> a = hole_tangent(xp, rc, rs);
    const S inv = S(1) / a.norm();
    const S tx = a.x() * inv, ty = a.y() * inv, tz = a.z() * inv;
    const S At[4] = {rs * tz, -rc * tz, rc * ty - rs * tx, tz};
    const S tk = tau[k];
    for (int c = 0; c < D; ++c) {
      J[c * ld + k] = L * At[c];
      f[c] += tk * At[c];
    }
    if (!with_derivative) continue;
    const S AtA[4][4] = {{rs * rs, -rs * rc, S(0), rs},
                         {-rs * rc, rc * rc, S(0), -rc},
                         {S(0), S(0), rs * rs + rc * rc, S(0)},
                         {rs, -rc, S(0), S(1)}};
    const S w = tk * inv;
    for (int r = 0; r < D; ++r)
      for (int c = 0; c <= r; ++c) h[r][c] += w * (AtA[r][c] - At[r] * At[c]);
  }
  for (int c = 0; c < D; ++c) d.F[o + c] += L * f[c];
  if (!with_derivative) return;
  for (int r = 0; r < D; ++r)
    for (int c = 0; c <= r; ++c) {
      d.H(o + r, o + c) += L * h[r][c];
      if (c != r) d.H(o + c, o + r) += L * h[r][c];
    }
}

/// H's block of rows x cols at (r0, c0) minus the top left corner of the piece-pair block A.
template <typename M, typename S>
void subtract_corner(M& H, int r0, int c0, int rows, int cols, const Eigen::Matrix<S, kStrains, kStrains>& A) noexcept {
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) H(r0 + r, c0 + c) -= A(r, c);
}

/// The change of the loads' wrench (force, moment about the origin) relative to frames that
/// turn with angular velocity w while the loads stay fixed in space, per unit w (6 x 3):
/// (-w x F, -tr(T) w + T w - w x Mo).
template <typename S>
Eigen::Matrix<S, 6, 3> relative_turn(const LoadSum<S>& L) {
  Eigen::Matrix<S, 6, 3> A;
  const Mat3<S> hatF = (Mat3<S>() << S(0), -L.F.z(), L.F.y(), L.F.z(), S(0), -L.F.x(), -L.F.y(), L.F.x(), S(0)).finished();
  const Mat3<S> hatM =
      (Mat3<S>() << S(0), -L.Mo.z(), L.Mo.y(), L.Mo.z(), S(0), -L.Mo.x(), -L.Mo.y(), L.Mo.x(), S(0)).finished();
  A.template topRows<3>() = hatF;  // -w x F = F x w
  A.template bottomRows<3>() = L.T + hatM - L.T.trace() * Mat3<S>::Identity();
  return A;
}

/// The change of the moment (about the origin) of point loads moved with twist (v, w), per
/// strain of Z's columns (3 x 4): v x F + T^T w - tr(T) w.
template <typename S>
Eigen::Matrix<S, 3, kStrains> moved_moment(const LoadSum<S>& L, const Eigen::Matrix<S, 6, kStrains>& Z) {
  Eigen::Matrix<S, 3, kStrains> out;
  out.noalias() = L.T.transpose() * Z.template bottomRows<3>();
  for (int b = 0; b < kStrains; ++b)
    out.col(b) += Vec3<S>(Z.template block<3, 1>(0, b)).cross(L.F) - L.T.trace() * Z.template block<3, 1>(3, b);
  return out;
}

/// The local (piece base frame) form of a wrench (force, moment about the base origin).
template <typename S>
void wrench_to_local(const Frame<S>& g, const Vec3<S>& F, const Vec3<S>& N, Vec3<S>& f, Vec3<S>& n) {
  f = g.R.transpose() * F;
  n = g.R.transpose() * (N - g.p.cross(F));
}

}  // namespace detail

/// Cable lengths [m] at strains x under continuous routing: per cable the sum over the
/// pieces it runs through of L_p |e3 (1 + eps) + u x r| and the spacers between sections.
template <typename S, int N, typename XV, typename LV>
void strain_cable_lengths(const Model<S, N>& model, const Mechanics<S, N>& mech, const XV& x, LV& lengths) noexcept {
  const int K = mech.pieces;
  for (int k = 0; k < model.cable_count; ++k) {
    S l = S(0);
    for (int i = 0; i <= model.cable_section[k]; ++i) {
      const S Lp = model.lengths[i] / S(K);
      for (int j = 0; j < K; ++j) {
        S xp[kStrains];
        detail::piece_strains(mech, x, i * K + j, xp);
        l += Lp * detail::hole_tangent(xp, model.cable_rc[k], model.cable_rs[k]).norm();
      }
      if (i < model.cable_section[k]) l += model.spacer_after[i];
    }
    lengths[k] = l;
  }
}

/// The residual F and its derivative H (see the file comment) at strains x, tensions tau
/// [N] and the tip wrench and weight scaled by load_factor (1: the full load; the
/// continuation of statics/forward.hpp steps it). Also fills J_l, J_tip and the frames.
/// with_derivative false: F, J_l and the frames only (H, J_tip and the twists Z are left
/// as they were; the pieces' poses without their derivatives: the inverse statics' use, and the
/// forward's check after a Newton run's last step).
/// Sizes: x mech.size(), tau model.cable_count (the caller checks them).
///
/// The loads' part, per piece i with strains a and end-frame twists Z_i = (v, w) (base
/// frame), the loads B_i at or beyond its end and those inside it (each with its own twist
/// Zq): F_i -= Z_i^T B_i + sum_q Zq^T W_q; H_ii from the second derivatives of the pieces'
/// poses (FrameDerivatives::work_derivative) and from the loads its strains move; H_ij for
/// j > i, -w_i . (the change of B_i's moment as piece j moves the loads beyond its base:
/// `move`); for j < i, the loads turning relative to piece i's frames as piece j turns them
/// all (detail::relative_turn, summed in `turn`).
template <typename S, int N, typename XV, typename TV>
void evaluate_equilibrium(const Model<S, N>& model, const Mechanics<S, N>& mech, const XV& x, const TV& tau,
                          const TipWrench<S>& wrench, S load_factor, StaticsData<S, N>& d,
                          bool with_derivative = true) noexcept {
  using Twist = Eigen::Matrix<S, 6, kStrains>;
  using Square = Eigen::Matrix<S, kStrains, kStrains>;
  const int n = model.n, K = mech.pieces, P = mech.piece_count();
  d.F.setZero();
  if (with_derivative) d.H.setZero();
  d.J_l.setZero();
  // The chain: every piece's base and end frames and its end frame's twists; elasticity and cables.
  Frame<S> g;
  for (int p = 0; p < P; ++p) {
    const int i = p / K, o = mech.offsets[p], np = mech.piece_size(p);
    const S L = model.lengths[i] / S(K);
    S xp[kStrains];
    detail::piece_strains(mech, x, p, xp);
    d.base[p] = g;
    d.local[p] = detail::piece_frame(xp, np, L, with_derivative);
    const FrameDerivatives<S>& fd = d.local[p];
    if (with_derivative) d.Z[p] = detail::to_base(g, fd.Y);
    d.end[p].R = g.R * fd.R;
    d.end[p].p = g.p + g.R * fd.p;
    d.at_end[p] = LoadSum<S>{};
    d.inside[p] = LoadSum<S>{};
    d.move[p].setZero();
    d.turn[p].setZero();
    g = d.end[p];
    if (p % K == K - 1 && i + 1 < n) g.p += g.R.col(2) * model.spacer_after[i];
    // Elasticity.
    d.F[o] += L * mech.EI[i] * xp[0];
    d.F[o + 1] += L * mech.EI[i] * xp[1];
    d.F[o + 2] += L * mech.GJ[i] * xp[2];
    if (np == 4) d.F[o + 3] += L * mech.EA[i] * xp[3];
    if (with_derivative) {
      d.H(o, o) += L * mech.EI[i];
      d.H(o + 1, o + 1) += L * mech.EI[i];
      d.H(o + 2, o + 2) += L * mech.GJ[i];
      if (np == 4) d.H(o + 3, o + 3) += L * mech.EA[i];
    }
    if (np == 4)
      detail::add_cable_terms<4>(model, i, xp, L, o, tau, d, with_derivative);
    else
      detail::add_cable_terms<3>(model, i, xp, L, o, tau, d, with_derivative);
  }
  // The tool frame and its Jacobian.
  const Frame<S>& e = d.end[P - 1];
  d.tip.R = e.R * model.tool_rotation;
  d.tip.p = e.p + e.R * model.tool_offset;
  for (int p = 0; p < P && with_derivative; ++p)
    for (int a = 0; a < mech.piece_size(p); ++a) {
      const Vec3<S> v = d.Z[p].template block<3, 1>(0, a), w = d.Z[p].template block<3, 1>(3, a);
      d.J_tip.template block<3, 1>(0, mech.offsets[p] + a) = v + w.cross(d.tip.p);
      d.J_tip.template block<3, 1>(3, mech.offsets[p] + a) = w;
    }
  // The loads: the tip wrench at the last piece's end, then the weight.
  const Vec3<S> f_tip = load_factor * wrench.force, m_tip = load_factor * wrench.moment;
  if (f_tip != Vec3<S>::Zero() || m_tip != Vec3<S>::Zero()) d.at_end[P - 1].add(d.tip.p, f_tip, m_tip);
  d.weight_force.setZero();
  d.weight_moment.setZero();
  if (mech.has_weight() && load_factor != S(0)) {
    const Vec3<S> g_acc = load_factor * mech.gravity, none = Vec3<S>::Zero();
    const int G = model.disk_gaps;
    for (int i = 0; i < n; ++i) {
      const S h = model.lengths[i] / S(G), L = model.lengths[i] / S(K);
      for (int k = 0; k <= G; ++k) {
        if (i == 0 && k == 0) continue;  // the base carries it
        const S mass = mech.mass_per_length[i] * h * (k == 0 || k == G ? S(0.5) : S(1)) +
                       (k > 0 ? mech.disk_mass[i] : S(0));
        if (mass == S(0)) continue;
        const Vec3<S> f = mass * g_acc;
        Vec3<S> pt;
        if (k == 0 || (k * K) % G == 0) {  // on a piece's end frame (the section's base: the previous piece's)
          const int q = k == 0 ? i * K - 1 : i * K + k * K / G - 1;
          pt = k == 0 ? d.base[i * K].p : d.end[q].p;
          d.at_end[q].add(pt, f, none);
        } else {  // inside piece q at arc sigma: its own frame's derivatives
          const int j = k * K / G, q = i * K + j, o = mech.offsets[q], nq = mech.piece_size(q);
          S xq[kStrains];
          detail::piece_strains(mech, x, q, xq);
          const FrameDerivatives<S> fd = detail::piece_frame(xq, nq, h * S(k) - L * S(j), with_derivative);
          const Frame<S>& b = d.base[q];
          pt = b.p + b.R * fd.p;
          LoadSum<S> one;
          one.add(pt, f, none);
          Vec3<S> fl, nl;
          detail::wrench_to_local(b, one.F, one.N, fl, nl);
          d.F.segment(o, nq) -= fd.generalized_force(fl, nl).head(nq);
          if (with_derivative) {
            const Twist Zq = detail::to_base(b, fd.Y);
            const Eigen::Matrix<S, 3, kStrains> moved = detail::moved_moment(one, Zq);
            Square Hqq = fd.work_derivative(fl, nl);
            Hqq.noalias() += Zq.template bottomRows<3>().transpose() * moved;
            detail::subtract_corner(d.H, o, o, nq, nq, Hqq);
            d.move[q] += moved;
            d.turn[q].noalias() += Zq.transpose() * detail::relative_turn(one);
          }
          d.inside[q].add(pt, f, none);
        }
        d.weight_force += f;
        d.weight_moment += pt.cross(f);
      }
    }
  }
  // The loads at or beyond each piece's end, from the tip down.
  for (int p = P - 1; p >= 0; --p) {
    d.beyond[p] = d.at_end[p];
    if (p + 1 < P) {
      d.beyond[p].add(d.beyond[p + 1]);
      d.beyond[p].add(d.inside[p + 1]);
    }
  }
  for (int p = 0; p < P; ++p) {
    const LoadSum<S>& B = d.beyond[p];
    if (B.empty()) continue;
    const int o = mech.offsets[p], np = mech.piece_size(p);
    Vec3<S> fl, nl;
    detail::wrench_to_local(d.base[p], B.F, B.N, fl, nl);
    d.F.segment(o, np) -= d.local[p].generalized_force(fl, nl).head(np);
    if (!with_derivative) continue;
    const Twist& Zp = d.Z[p];
    const Eigen::Matrix<S, 3, kStrains> moved = detail::moved_moment(B, Zp);
    Square Hpp = d.local[p].work_derivative(fl, nl);
    Hpp.noalias() += Zp.template bottomRows<3>().transpose() * moved;
    detail::subtract_corner(d.H, o, o, np, np, Hpp);
    d.move[p] += moved;
    d.turn[p].noalias() += Zp.transpose() * detail::relative_turn(B);
  }
  if (!with_derivative) return;
  // Between pieces, column by column of piece j (strain a): H_ij -= w_i^T move_j e_a for j > i
  // (j moves the loads beyond its base; w_i = Z_i's angular rows) and H_ij -= turn_i w_j e_a for
  // j < i (j turns the loads relative to i): over the rows of the strains before and after piece j.
  const int m = mech.size();
  for (int p = 0; p < P; ++p)
    for (int a = 0; a < mech.piece_size(p); ++a) {
      d.w_rows.row(mech.offsets[p] + a) = d.Z[p].template block<3, 1>(3, a).transpose();
      d.turn_rows.row(mech.offsets[p] + a) = d.turn[p].row(a);
    }
  const S* __restrict W0 = d.w_rows.data();
  const S* __restrict W1 = W0 + m;
  const S* __restrict W2 = W1 + m;
  const S* __restrict T0 = d.turn_rows.data();
  const S* __restrict T1 = T0 + m;
  const S* __restrict T2 = T1 + m;
  for (int j = 0; j < P; ++j) {
    const int oj = mech.offsets[j], nj = mech.piece_size(j);
    for (int a = 0; a < nj; ++a) {
      S* __restrict Hc = &d.H(0, oj + a);
      const S m0 = d.move[j](0, a), m1 = d.move[j](1, a), m2 = d.move[j](2, a);
      const S w0 = W0[oj + a], w1 = W1[oj + a], w2 = W2[oj + a];
      for (int r = 0; r < oj; ++r) Hc[r] -= W0[r] * m0 + W1[r] * m1 + W2[r] * m2;
      for (int r = oj + nj; r < m; ++r) Hc[r] -= T0[r] * w0 + T1[r] * w1 + T2[r] * w2;
    }
  }
}

}  // namespace statics
}  // namespace ccr
