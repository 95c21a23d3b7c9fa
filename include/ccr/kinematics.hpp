#pragma once
/// \file kinematics.hpp
/// Forward kinematics of the backbone chain (eqs. 8-11, in torsion-free frames) and
/// the analytic tip Jacobians. (The disk frames, hole positions and backbone sampling
/// built on them: disks.hpp.)
///
/// World frame o; section i (1-based in the docs, 0-based in code) starts at the
/// end disk of section i-1 (the base for i = 1), past the rigid spacer after it if the
/// model has one, and ends at its own end disk. Written once for every kind of section
/// (sections/*.hpp) through the layouts of layout.hpp.

#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

#include "ccr/angles.hpp"
#include "ccr/layout.hpp"
#include "ccr/section.hpp"

namespace ccr {

/// Workspace of the chain kinematics: one per thread, built once from a model.
/// Holds the result of the last forward_kinematics call. S is the model's scalar, or a
/// packet of lanes of it (ccr::Lanes: one configuration per lane, batch/batch.hpp).
template <typename S, int N>
struct KinematicsData {
  /// Sizes every buffer for model (the only allocation, and only for N = Dynamic).
  template <typename ModelScalar>
  explicit KinematicsData(const Model<ModelScalar, N>& model) {
    detail::resize(sections, model.n);
    detail::resize(oRs, model.n);
    detail::resize(ops, model.n);
    detail::resize(geometry, model.n);
    n = model.n;
  }

  int n = 0;                                ///< number of sections
  SectionArray<SectionState<S>, N> sections;  ///< per-section state at the last configuration
  SectionArray<Mat3<S>, N> oRs;             ///< world from end disk of section i, rotation (torsion-free)
  SectionArray<Vec3<S>, N> ops;             ///< world position of the end of section i [m]
  Mat3<S> oR_tip = Mat3<S>::Identity();     ///< world from tool, rotation
  Vec3<S> op_tip = Vec3<S>::Zero();         ///< world position of the tool point [m]
  StatusOf<S> status = Status::invalid_input;  ///< status of the last forward_kinematics (invalid_input before the first)
  /// Per-section world vectors for the Jacobians (internal).
  SectionArray<SectionGeometry<S>, N> geometry;

  /// Tip (tool point) position in the world frame [m].
  const Vec3<S>& tip_position() const { return op_tip; }
  /// Tool frame in the world frame.
  const Mat3<S>& tip_rotation() const { return oR_tip; }
};

/// World rotation of the start frame of section i (0-based): the base for i = 0, else the
/// end disk of section i - 1 (a spacer does not turn).
template <typename S, int N>
const Mat3<S>& section_base_rotation(const Model<S, N>& model, const KinematicsData<S, N>& data, int i) {
  return i == 0 ? model.base_rotation : data.oRs[i - 1];
}

/// World position of the start of section i (0-based) [m]: the end of section i - 1 and
/// the spacer after it.
template <typename S, int N>
Vec3<S> section_base_position(const Model<S, N>& model, const KinematicsData<S, N>& data, int i) {
  if (i == 0) return model.base_position;
  return data.ops[i - 1] + model.spacer_after[i - 1] * data.oRs[i - 1].col(2);
}

namespace detail {

/// v padded with a fourth component 0, as a vector of T (the model's scalar or lanes of it).
template <typename T = void, typename Derived>
CCR_ALWAYS_INLINE auto pad(const Eigen::MatrixBase<Derived>& v) {
  using S = std::conditional_t<std::is_void<T>::value, typename Derived::Scalar, T>;
  return Vec4<S>(S(v[0]), S(v[1]), S(v[2]), S(0));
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

/// What the chain writes of each section besides the tool frame: its end frame (oRs, ops)
/// and the vectors its Jacobian columns are made of (geometry), or nothing (tip: what the
/// batch forward kinematics needs when no Jacobian is asked for).
enum class ChainKeep { all, tip };

/// Chains section i of kind K (st evaluated) onto its start frame, columns b0, b1, b2 at
/// `base` (world, padded): the end frame Rb Rz(theta) Ry(bend) Rz(-theta) is taken as a
/// rotation of Rb's columns in the bending plane (e = Rb Rz(theta) e_x is the bending
/// direction, a = Rb Rz(theta) e_y the bending axis), the chord is s (g bend e + f b2). With
/// ChainKeep::all, writes data.oRs[i], data.ops[i] and data.geometry[i] (K::keep); leaves the
/// end frame in b0, b1, b2, base.
template <typename K, ChainKeep Keep, typename S, int N>
CCR_ALWAYS_INLINE void chain_section(const SectionState<S>& st, int i, Vec4<S>& b0, Vec4<S>& b1, Vec4<S>& b2,
                                     Vec4<S>& base, KinematicsData<S, N>& data) {
  const S ct = st.cos_t, sn = st.sin_t;
  const S g_bend = st.fn.g * st.bend;
  const S sin_b = st.fn.f * st.bend, one_minus_cos = g_bend * st.bend;  // 1 - cos(bend), no cancellation
  const Vec4<S> e = ct * b0 + sn * b1;
  // The end frame as the start frame plus what the bend changes (exact to round-off relative
  // to the change, so near straight too): with d = (1 - cos) e + sin b2, the bending plane's
  // columns lose d in the direction e, and z gains sin e - (1 - cos) z.
  const Vec4<S> d = one_minus_cos * e + sin_b * b2;
  const Vec4<S> z_end = b2 + (sin_b * e - one_minus_cos * b2);
  const Vec4<S> chord = (st.s * g_bend) * e + (st.s * st.fn.f) * b2;
  base += chord;
  if constexpr (Keep == ChainKeep::all) {
    SectionGeometry<S>& geo = data.geometry[i];
    geo.chord = chord;
    const Vec4<S> a = ct * b1 - sn * b0;  // the bending axis
    K::keep(st, e, a, b0, b1, b2, z_end, geo);
    geo.end = base;
  }
  b0 -= ct * d;
  b1 -= sn * d;
  b2 = z_end;
  if constexpr (Keep == ChainKeep::all) store_frame(b0, b1, b2, base, data.oRs[i], data.ops[i]);
}

/// forward_kinematics for a layout L (Uniform<C> or Mixed, layout.hpp) and, for fixed N,
/// a compile-time section count. T, the scalar of q and data, is the model's S, or lanes
/// of it (batch/batch.hpp): then every lane is one configuration, with its own status.
/// Two passes: every section's own state (data.sections: its sines, arc functions and
/// checks, which depend on its variables alone), then the chain of frames. The sections'
/// work is independent, so the processor overlaps it, and the frame, which the chain carries
/// from section to section, is not spilled around it (docs/benchmarks.md).
template <typename L, ChainKeep Keep = ChainKeep::all, typename S, int N, typename T, typename Derived>
CCR_FLATTEN StatusOf<T> forward_kinematics_in(const Model<S, N>& model, KinematicsData<T, N>& data,
                                              const Eigen::MatrixBase<Derived>& q) {
  const int n = N == Dynamic ? model.n : N;
  StatusOf<T> status = Status::ok;
  AngleChain<T> angles{model.angles == AngleConvention::relative};
  for (int i = 0; i < n; ++i) {
    bool valid = true;
    L::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      const int offset = L::offset(model, i);
      T q_i[K::kDof];
      for (int c = 0; c < K::kDof; ++c) q_i[c] = q(offset + c);
      const T theta = angles.template next<K>(q_i, T(model.plane_angle[i]));
      const StatusOf<T> si = K::calc(q_i, theta, T(model.lengths[i]), data.sections[i]);
      valid = !all_invalid(si);
      status = worst(status, si);
    });
    if (!valid) return Status::invalid_input;
  }
  // The start frame of the current section (columns, position), padded.
  Vec4<T> b0 = pad<T>(model.base_rotation.col(0)), b1 = pad<T>(model.base_rotation.col(1)),
          b2 = pad<T>(model.base_rotation.col(2)), base = pad<T>(model.base_position);
  for (int i = 0; i < n; ++i) {
    L::visit(model, i, [&](auto kind) {
      chain_section<decltype(kind), Keep>(data.sections[i], i, b0, b1, b2, base, data);
    });
    if (model.has_spacers) base += T(model.spacer_after[i]) * b2;  // straight along the end tangent
  }
  // From the registers, not by copying what was just stored: a copy of a matrix written
  // column by column as 2 + 1 values reads across those stores, which stalls. (No spacer
  // follows the last section, so base is its end.)
  if (model.tool_is_trivial) {
    store_frame(b0, b1, b2, base, data.oR_tip, data.op_tip);
  } else {
    Mat3<T> R_end;
    Vec3<T> p_end;
    store_frame(b0, b1, b2, base, R_end, p_end);
    data.oR_tip.noalias() = R_end * model.tool_rotation.template cast<T>();
    data.op_tip = p_end;
    data.op_tip.noalias() += R_end * model.tool_offset.template cast<T>();
  }
  return status;
}

}  // namespace detail

/// Forward kinematics at q (model.dof() values in the model's charts and angle
/// convention). Fills data; allocates nothing; never throws.
/// Returns invalid_input (data.status too, other fields unspecified) for a wrong
/// size, a non-finite entry or a configuration outside a section's chart; near_singular
/// within near_straight_angle() of straight in a section of the paper or inextensible chart;
/// ok otherwise.
template <typename S, int N, typename Derived>
Status forward_kinematics(const Model<S, N>& model, KinematicsData<S, N>& data, const Eigen::MatrixBase<Derived>& q) {
  data.status = Status::invalid_input;
  if (q.size() != model.dof() || data.n != model.n) return Status::invalid_input;
  const Status status = dispatch_layout(model, Status::invalid_input, [&](auto layout) {
    return detail::forward_kinematics_in<decltype(layout)>(model, data, q);
  });
  data.status = status;
  return status;
}

namespace detail {

/// Does nothing with a Jacobian column (tip_jacobians_in's default visitor).
struct IgnoreColumn {
  template <typename S>
  void operator()(const Vec4<S>&) const {}
};

/// tip_jacobians for a layout L; J_w_q may be null. visit(dx) sees every column of J_x_q,
/// padded to 4, as it is written (the solver accumulates J J^T from them). Each section's
/// kind writes its columns from the polar columns of its geometry (SectionKind::columns).
template <typename L, typename S, int N, typename T, typename JX, typename JW, typename Visit = IgnoreColumn>
CCR_ALWAYS_INLINE void tip_jacobians_in(const Model<S, N>& model, const KinematicsData<T, N>& data, JX& J_x_q,
                                        JW* J_w_q, Visit&& visit = Visit{}) {
  const int n = N == Dynamic ? model.n : N;
  const bool relative = model.angles == AngleConvention::relative;
  AngleSuffix<Vec4<T>> turn_x{relative, Vec4<T>::Zero()}, turn_w{relative, Vec4<T>::Zero()};
  const Vec4<T> tip = pad(data.op_tip);
  CCR_UNROLL_SECTIONS
  for (int i = n - 1; i >= 0; --i) {
    L::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      const SectionGeometry<T>& geo = data.geometry[i];
      const Vec4<T> lever = tip - geo.end;
      const int offset = L::offset(model, i);
      // Every column computed before any is stored (a store to J could alias the state it reads).
      SectionColumn<T> cols[K::kDof];
      K::columns(data.sections[i], geo, lever, cols);
      if constexpr (K::kThetaColumn >= 0) {
        turn_x.template turn<K>(cols[K::kThetaColumn].dx);
        turn_w.template turn<K>(cols[K::kThetaColumn].dw);
      }
      for (int k = 0; k < K::kDof; ++k) {
        J_x_q.col(offset + k) = cols[k].dx.template head<3>();
        if (J_w_q) J_w_q->col(offset + k) = cols[k].dw.template head<3>();
        visit(cols[k].dx);
      }
      turn_x.template passed<K>(Vec4<T>::Zero());
      turn_w.template passed<K>(Vec4<T>::Zero());
    });
  }
}

/// Checks sizes and dispatches on the layout; J_w_q may be null.
template <typename S, int N, typename JX, typename JW>
CCR_FLATTEN Status tip_jacobians_impl(const Model<S, N>& model, const KinematicsData<S, N>& data, JX& J_x_q,
                                      JW* J_w_q) {
  if (data.status == Status::invalid_input || J_x_q.rows() != 3 || J_x_q.cols() != model.dof() ||
      (J_w_q && (J_w_q->rows() != 3 || J_w_q->cols() != model.dof())))
    return Status::invalid_input;
  dispatch_layout(model, 0, [&](auto layout) {
    tip_jacobians_in<decltype(layout)>(model, data, J_x_q, J_w_q);
    return 0;
  });
  return data.status;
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
/// torsion-free frame turned about its tangent by the absolute angle Theta_i of its bending
/// direction (cos, sin): in the exponential charts Theta_i = atan2(v, u) (0 at straight), a
/// planar section's is its plane angle.
template <typename S, int N>
Mat3<S> paper_frame_rotation(const Model<S, N>&, const KinematicsData<S, N>& data, int i) {
  const SectionState<S>& st = data.sections[i];
  Mat3<S> Rz;
  Rz << st.cos_t, -st.sin_t, S(0), st.sin_t, st.cos_t, S(0), S(0), S(0), S(1);
  return data.oRs[i] * Rz;
}

}  // namespace ccr
