#pragma once
/// \file kinematics.hpp
/// Forward kinematics of the backbone chain (eqs. 8-11, in torsion-free frames),
/// the analytic tip Jacobians, backbone sampling and frame export.
///
/// World frame o; section i (1-based in the docs, 0-based in code) starts at the
/// end disk of section i-1 (the base for i = 1) and ends at its own end disk.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "ccr/model.hpp"
#include "ccr/section.hpp"

namespace ccr {

namespace detail {
/// World-frame vectors of one section of a theta chart (paper, inextensible), kept by the
/// forward kinematics for the Jacobian, padded to 4 (fourth component 0): the bending axis
/// a = d(omega)/d(beta), the turn d(omega)/d(theta), the end's velocity per unit beta rate
/// other than a x lever, the chord (section start to end) [m], the end position [m], and
/// s g beta [m], the end's speed about the base z axis per unit theta rate.
template <typename S>
struct ThetaVectors {
  Vec4<S> axis, turn, beta_velocity, chord, end;
  S arc_gain;
};
}  // namespace detail

/// Workspace of the chain kinematics: one per thread, built once from a model.
/// Holds the result of the last forward_kinematics call.
template <typename S, int N>
struct KinematicsData {
  /// Sizes every buffer for model (the only allocation, and only for N = Dynamic).
  explicit KinematicsData(const Model<S, N>& model) {
    detail::resize(sections, model.n);
    detail::resize(oRs, model.n);
    detail::resize(ops, model.n);
    detail::resize(theta_vectors, model.n);
    n = model.n;
  }

  int n = 0;                                ///< number of sections
  SectionArray<SectionState<S>, N> sections;  ///< per-section state at the last configuration
  SectionArray<Mat3<S>, N> oRs;             ///< world from end disk of section i, rotation (torsion-free)
  SectionArray<Vec3<S>, N> ops;             ///< world position of the end of section i [m]
  Mat3<S> oR_tip = Mat3<S>::Identity();     ///< world from tool, rotation
  Vec3<S> op_tip = Vec3<S>::Zero();         ///< world position of the tool point [m]
  Status status = Status::invalid_input;    ///< status of the last forward_kinematics (invalid_input before the first)
  /// The theta charts' per-section vectors for the Jacobian (internal; unused in the exponential charts).
  SectionArray<detail::ThetaVectors<S>, N> theta_vectors;

  /// Tip (tool point) position in the world frame [m].
  const Vec3<S>& tip_position() const { return op_tip; }
  /// Tool frame in the world frame.
  const Mat3<S>& tip_rotation() const { return oR_tip; }
};

/// World rotation of the start frame of section i (0-based): the base for i = 0.
template <typename S, int N>
const Mat3<S>& section_base_rotation(const Model<S, N>& model, const KinematicsData<S, N>& data, int i) {
  return i == 0 ? model.base_rotation : data.oRs[i - 1];
}

/// World position of the start of section i (0-based) [m].
template <typename S, int N>
const Vec3<S>& section_base_position(const Model<S, N>& model, const KinematicsData<S, N>& data, int i) {
  return i == 0 ? model.base_position : data.ops[i - 1];
}

namespace detail {

/// v padded with a fourth component 0.
template <typename Derived>
CCR_ALWAYS_INLINE Vec4<typename Derived::Scalar> pad(const Eigen::MatrixBase<Derived>& v) {
  using S = typename Derived::Scalar;
  return Vec4<S>(v[0], v[1], v[2], S(0));
}

/// R = [b0 b1 b2] and p = base, from padded vectors.
template <typename S>
CCR_ALWAYS_INLINE void store_frame(const Vec4<S>& b0, const Vec4<S>& b1, const Vec4<S>& b2, const Vec4<S>& base,
                                   Mat3<S>& R, Vec3<S>& p) {
  R.col(0) = b0.template head<3>();
  R.col(1) = b1.template head<3>();
  R.col(2) = b2.template head<3>();
  p = base.template head<3>();
}

/// Chains section i of a theta chart (st evaluated, beta its signed bending angle) onto
/// its start frame, columns b0, b1, b2 at `base` (world, padded): the end frame
/// Rb Rz(theta) Ry(beta) Rz(-theta) is taken as plane rotations of Rb's columns
/// (e = Rb Rz(theta) e_x is the bending direction, a = Rb Rz(theta) e_y the bending axis),
/// the chord is s (g beta e + f b2). Writes data.oRs[i], data.ops[i] and
/// data.theta_vectors[i], and leaves the end frame in b0, b1, b2, base.
template <Chart C, typename S, int N>
CCR_ALWAYS_INLINE void chain_theta_section(const SectionState<S>& st, S beta, int i, Vec4<S>& b0, Vec4<S>& b1,
                                           Vec4<S>& b2, Vec4<S>& base, KinematicsData<S, N>& data) {
  constexpr int c = C == Chart::paper ? 1 : 0;  // the beta column of dxi_dq
  const S ct = st.dxi_dq(1, c), sn = st.dxi_dq(2, c);
  const S sin_b = st.fn.f * beta, g_beta = st.fn.g * beta, cos_b = st.fn.cos_b;
  const Vec4<S> e = ct * b0 + sn * b1;
  const Vec4<S> a = ct * b1 - sn * b0;
  const Vec4<S> e_bent = cos_b * e - sin_b * b2;
  const Vec4<S> z_end = sin_b * e + cos_b * b2;
  detail::ThetaVectors<S>& tv = data.theta_vectors[i];
  tv.axis = a;
  tv.turn = (g_beta * beta) * b2 - sin_b * e;  // Rb (z - R z) = Rb (-f u, -f v, g beta^2)
  tv.chord = (st.s * g_beta) * e + (st.s * st.fn.f) * b2;
  tv.arc_gain = st.s * g_beta;
  if constexpr (C == Chart::paper) {
    tv.beta_velocity = st.dxi_dq(0, 1) * z_end;  // beta at fixed kappa: along the end tangent by dbeta / kappa
  } else {
    // beta at fixed s: Rb s ((f - g) cos theta, (f - g) sin theta, beta (c2 - g)).
    tv.beta_velocity = (st.s * (st.fn.f - st.fn.g)) * e + (st.s * beta * (arc_c2(st.beta, st.fn) - st.fn.g)) * b2;
  }
  base += tv.chord;
  tv.end = base;
  b0 = ct * e_bent - sn * a;
  b1 = sn * e_bent + ct * a;
  b2 = z_end;
  store_frame(b0, b1, b2, base, data.oRs[i], data.ops[i]);
}

/// forward_kinematics for a chart known at compile time (and, for fixed N, a
/// compile-time section count).
template <Chart C, typename S, int N, typename Derived>
CCR_FLATTEN Status forward_kinematics_in(const Model<S, N>& model, KinematicsData<S, N>& data,
                                         const Eigen::MatrixBase<Derived>& q) {
  constexpr int d = dof_per_section(C);
  const int n = N == Dynamic ? model.n : N;
  Status status = Status::ok;
  S theta_abs = S(0);
  const bool relative = model.angles == AngleConvention::relative;
  S q_i[d];
  // Theta charts: the start frame of the current section (columns, position), padded.
  Vec4<S> b0, b1, b2, base;
  if constexpr (has_theta(C)) {
    b0 = pad(model.base_rotation.col(0));
    b1 = pad(model.base_rotation.col(1));
    b2 = pad(model.base_rotation.col(2));
    base = pad(model.base_position);
  }
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < d; ++c) q_i[c] = q(i * d + c);
    if constexpr (has_theta(C)) theta_abs = relative ? theta_abs + q_i[d - 1] : q_i[d - 1];
    SectionState<S>& st = data.sections[i];
    const Status si = set_section_from_chart<C>(q_i, theta_abs, model.lengths[i], st);
    if (si == Status::invalid_input) return Status::invalid_input;
    status = worst(status, si);
    if constexpr (has_theta(C)) {
      chain_theta_section<C>(st, q_i[C == Chart::paper ? 1 : 0], i, b0, b1, b2, base, data);
    } else {
      const SectionShape<S> shape = section_shape(st);
      data.ops[i] = section_base_position(model, data, i);
      if (i == 0 && model.base_rotation_is_identity) {
        data.ops[i] += shape.p;
        data.oRs[i] = shape.R;
      } else {
        const Mat3<S>& Rb = section_base_rotation(model, data, i);
        data.ops[i].noalias() += Rb * shape.p;
        data.oRs[i].noalias() = Rb * shape.R;
      }
    }
  }
  if (model.tool_is_trivial) {
    if constexpr (has_theta(C)) {
      // From the registers, not by copying what was just stored: a copy of a matrix written
      // column by column as 2 + 1 values reads across those stores, which stalls.
      store_frame(b0, b1, b2, base, data.oR_tip, data.op_tip);
    } else {
      data.oR_tip = data.oRs[n - 1];
      data.op_tip = data.ops[n - 1];
    }
  } else {
    data.oR_tip.noalias() = data.oRs[n - 1] * model.tool_rotation;
    data.op_tip = data.ops[n - 1];
    data.op_tip.noalias() += data.oRs[n - 1] * model.tool_offset;
  }
  return status;
}

}  // namespace detail

/// Forward kinematics at q (model.dof() values in the model's chart and angle
/// convention). Fills data; allocates nothing; never throws.
/// Returns invalid_input (data.status too, other fields unspecified) for a wrong
/// size, a non-finite entry or a configuration outside the chart; near_singular
/// within near_straight_angle() of straight in the theta charts; ok otherwise.
template <typename S, int N, typename Derived>
Status forward_kinematics(const Model<S, N>& model, KinematicsData<S, N>& data, const Eigen::MatrixBase<Derived>& q) {
  data.status = Status::invalid_input;
  if (q.size() != model.dof() || data.n != model.n) return Status::invalid_input;
  const Status status = dispatch_chart(model.chart, Status::invalid_input, [&](auto chart) {
    return detail::forward_kinematics_in<decltype(chart)::value>(model, data, q);
  });
  data.status = status;
  return status;
}

namespace detail {

/// World-frame tool velocity (dx) and angular velocity (dw) per unit rate of each of
/// one section's chart variables, in the chart's column order (exponential charts).
template <typename S>
struct SectionColumns {
  Vec3<S> dx[3];
  Vec3<S> dw[3];
};

/// SectionColumns of section st of an exponential chart with base frame Rb (world), chord
/// the vector from its start to its end and lever from its end to the tool point (world),
/// from the derivatives in natural coordinates. (The theta charts use the geometry of
/// their frames instead: ThetaVectors, chain_theta_section.)
template <Chart C, typename S>
CCR_ALWAYS_INLINE void section_columns(const SectionState<S>& st, const Mat3<S>& Rb, const Vec3<S>& chord,
                                       const Vec3<S>& lever, SectionColumns<S>& out) {
  static_assert(!has_theta(C), "the theta charts take their columns from ThetaVectors");
  Mat3<S> dp, dw;
  section_derivatives(st, dp, dw);
  for (int c = 0; c < 2; ++c) {  // u, v
    out.dw[c] = Rb * dw.col(c + 1);
    out.dx[c] = Rb * dp.col(c + 1) + out.dw[c].cross(lever);
  }
  if constexpr (C == Chart::exponential_extensible) {  // s: the chord grows, no turn
    out.dx[2] = chord / st.s;
    out.dw[2].setZero();
  }
}

/// Does nothing with a Jacobian column (tip_jacobians_in's default visitor).
struct IgnoreColumn {
  template <typename S>
  void operator()(const Vec4<S>&) const {}
};

/// tip_jacobians for a chart known at compile time; J_w_q may be null. visit(dx) sees every
/// column of J_x_q, padded to 4, as it is written (the solver accumulates J J^T from them).
template <Chart C, typename S, int N, typename JX, typename JW, typename Visit = IgnoreColumn>
CCR_ALWAYS_INLINE void tip_jacobians_in(const Model<S, N>& model, const KinematicsData<S, N>& data, JX& J_x_q,
                                        JW* J_w_q, Visit&& visit = Visit{}) {
  constexpr int d = dof_per_section(C);
  const int n = N == Dynamic ? model.n : N;
  if constexpr (has_theta(C)) {
    const bool relative_theta = model.angles == AngleConvention::relative;
    Vec3<S> theta_sum_x = Vec3<S>::Zero();  // suffix sums of the absolute-theta columns (relative angles)
    Vec3<S> theta_sum_w = Vec3<S>::Zero();
    const Vec4<S> tip = pad(data.op_tip);
    CCR_UNROLL_SECTIONS
    for (int i = n - 1; i >= 0; --i) {
      const detail::ThetaVectors<S>& tv = data.theta_vectors[i];
      const Vec4<S> lever = tip - tv.end;
      constexpr int b = C == Chart::paper ? 1 : 0;  // the beta column; theta follows it
      Vec4<S> dx[3], dw[3];
      dw[b] = tv.axis;
      dx[b] = tv.beta_velocity + tv.axis.cross3(lever);  // cross3: of x, y, z; 0 in the fourth lane
      dw[b + 1] = tv.turn;
      dx[b + 1] = tv.arc_gain * tv.axis + tv.turn.cross3(lever);
      if constexpr (C == Chart::paper) {
        dx[0] = -data.sections[i].dxi_dq(0, 1) * tv.chord;  // kappa at fixed beta scales the chord
        dw[0].setZero();
      }
      if (relative_theta) {
        // d/d(theta_rel_i) = sum over sections k >= i of d/d(theta_abs_k).
        theta_sum_x += dx[d - 1].template head<3>();
        dx[d - 1].template head<3>() = theta_sum_x;
        theta_sum_w += dw[d - 1].template head<3>();
        dw[d - 1].template head<3>() = theta_sum_w;
      }
      for (int k = 0; k < d; ++k) {
        J_x_q.col(i * d + k) = dx[k].template head<3>();
        if (J_w_q) J_w_q->col(i * d + k) = dw[k].template head<3>();
        visit(dx[k]);
      }
    }
  } else {
    SectionColumns<S> cols;
    CCR_UNROLL_SECTIONS
    for (int i = n - 1; i >= 0; --i) {
      const Vec3<S> lever = data.op_tip - data.ops[i];
      const Vec3<S> chord = data.ops[i] - section_base_position(model, data, i);
      section_columns<C>(data.sections[i], section_base_rotation(model, data, i), chord, lever, cols);
      for (int c = 0; c < d; ++c) {
        J_x_q.col(i * d + c) = cols.dx[c];
        if (J_w_q) J_w_q->col(i * d + c) = cols.dw[c];
        visit(pad(cols.dx[c]));
      }
    }
  }
}

/// Checks sizes and dispatches on the chart; J_w_q may be null.
template <typename S, int N, typename JX, typename JW>
CCR_FLATTEN Status tip_jacobians_impl(const Model<S, N>& model, const KinematicsData<S, N>& data, JX& J_x_q,
                                      JW* J_w_q) {
  if (data.status == Status::invalid_input || J_x_q.rows() != 3 || J_x_q.cols() != model.dof() ||
      (J_w_q && (J_w_q->rows() != 3 || J_w_q->cols() != model.dof())))
    return Status::invalid_input;
  return dispatch_chart(model.chart, Status::invalid_input, [&](auto chart) {
    tip_jacobians_in<decltype(chart)::value>(model, data, J_x_q, J_w_q);
    return data.status;
  });
}

}  // namespace detail

/// Tip position Jacobian J_x_q only (3 x m, pre-sized). See tip_jacobians.
/// The output may be a matrix or a writable block (Eigen's const_cast idiom).
template <typename S, int N, typename DX>
Status tip_position_jacobian(const Model<S, N>& model, const KinematicsData<S, N>& data,
                             const Eigen::MatrixBase<DX>& J_x_q) {
  auto& jx = const_cast<Eigen::MatrixBase<DX>&>(J_x_q);
  return detail::tip_jacobians_impl(model, data, jx, static_cast<Eigen::MatrixBase<DX>*>(nullptr));
}

/// Tip Jacobians at the configuration of the last forward_kinematics, each 3 x m and
/// pre-sized (matrices or writable blocks): J_x_q, d(tip position)/dq [m per unit q],
/// and J_w_q, the world-frame angular velocity of the tool per unit qdot. Linear in n;
/// allocates nothing. Returns invalid_input if the last forward_kinematics failed or a
/// size is wrong, else the status of that forward_kinematics.
template <typename S, int N, typename DX, typename DW>
Status tip_jacobians(const Model<S, N>& model, const KinematicsData<S, N>& data, const Eigen::MatrixBase<DX>& J_x_q,
                     const Eigen::MatrixBase<DW>& J_w_q) {
  auto& jx = const_cast<Eigen::MatrixBase<DX>&>(J_x_q);
  auto& jw = const_cast<Eigen::MatrixBase<DW>&>(J_w_q);
  return detail::tip_jacobians_impl(model, data, jx, &jw);
}

/// Paper frame (eqs. 8-11: T1 T1y ... Ti Tiy) of the end of section i (0-based): the
/// torsion-free frame turned about its tangent by the absolute angle Theta_i.
/// In the exponential charts Theta_i = atan2(v, u) (0 at straight).
template <typename S, int N>
Mat3<S> paper_frame_rotation(const Model<S, N>& model, const KinematicsData<S, N>& data, int i) {
  using std::atan2;
  const SectionState<S>& st = data.sections[i];
  const S theta = has_theta(model.chart) ? st.theta : (st.beta > S(0) ? atan2(st.v, st.u) : S(0));
  return data.oRs[i] * Eigen::AngleAxis<S>(theta, Vec3<S>::UnitZ()).toRotationMatrix();
}

/// Homogeneous 4x4 world-from-disk transforms along the backbone at the last
/// forward_kinematics: the base, then per_section frames per section at arc
/// fractions k / per_section (k = 1..per_section, so each section's end disk is
/// included), all torsion-free. Set-up / plotting use: allocates the result.
template <typename S, int N>
std::vector<Mat4<S>> sample_backbone(const Model<S, N>& model, const KinematicsData<S, N>& data, int per_section) {
  std::vector<Mat4<S>> frames;
  if (per_section < 1 || data.status == Status::invalid_input) return frames;
  frames.reserve(static_cast<std::size_t>(1 + model.n * per_section));
  auto push = [&frames](const Mat3<S>& R, const Vec3<S>& p) {
    Mat4<S> T = Mat4<S>::Identity();
    T.template topLeftCorner<3, 3>() = R;
    T.template topRightCorner<3, 1>() = p;
    frames.push_back(T);
  };
  push(model.base_rotation, model.base_position);
  SectionState<S> part;
  for (int i = 0; i < model.n; ++i) {
    const SectionState<S>& st = data.sections[i];
    const Mat3<S>& oR = section_base_rotation(model, data, i);
    const Vec3<S>& op = section_base_position(model, data, i);
    for (int k = 1; k <= per_section; ++k) {
      const S tau = S(k) / S(per_section);
      evaluate_section(tau * st.s, tau * st.u, tau * st.v, part);
      const SectionShape<S> shape = section_shape(part);
      push(oR * shape.R, op + oR * shape.p);
    }
  }
  return frames;
}

/// Frames as rows of 16 numbers, each 4x4 matrix column-major (the CRVisToolkit format).
template <typename S>
MatX<S> frames_as_rows(const std::vector<Mat4<S>>& frames) {
  MatX<S> rows(static_cast<Eigen::Index>(frames.size()), 16);
  for (std::size_t k = 0; k < frames.size(); ++k)
    rows.row(static_cast<Eigen::Index>(k)) = Eigen::Map<const Eigen::Matrix<S, 1, 16>>(frames[k].data());
  return rows;
}

}  // namespace ccr
