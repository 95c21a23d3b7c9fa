#pragma once
/// \file section.hpp
/// One constant-curvature section: tip position, end rotation and their
/// derivatives in natural coordinates xi = (s, u, v), and the chart maps.
///
/// With w = (-v, u, 0) the rotation vector of the bend (|w| = beta), the end
/// frame in the section's base frame is R = exp([w]x) = Rz(theta) Ry(beta) Rz(-theta)
/// (torsion-free) and the tip is p = s [u g, v g, f] with f = sin(beta)/beta,
/// g = (1 - cos beta)/beta^2: eq. (2) turned by Rz(theta), written without 1/kappa
/// so that it is exact at and near straight.

#include <cmath>

#include "ccr/chart.hpp"
#include "ccr/detail/arc_functions.hpp"
#include "ccr/status.hpp"
#include "ccr/types.hpp"

namespace ccr {

/// Bending angles below this [rad] count as straight for the theta charts (near_singular).
template <typename S>
constexpr S near_straight_angle() {
  return S(1e-6);
}

/// What the chain needs of one section at one configuration: its natural coordinates,
/// arc values and chart derivatives (its shape, R and p, is section_shape()).
template <typename S>
struct SectionState {
  S s = S(0);      ///< arc length [m]
  S u = S(0);      ///< beta cos(theta) [rad], theta absolute
  S v = S(0);      ///< beta sin(theta) [rad]
  S beta = S(0);   ///< bending angle |(u, v)| >= 0 [rad]
  S theta = S(0);  ///< absolute orientation angle [rad] (theta charts; 0 in the exponential charts)
  detail::ArcValues<S> fn{};             ///< sin, cos, f, g of beta
  Mat3<S> dxi_dq = Mat3<S>::Zero();      ///< d(s, u, v) / d(this section's chart variables, absolute theta); dof columns used
};

/// A section's end frame R (torsion-free) and tip p [m], both in its base frame.
template <typename S>
struct SectionShape {
  Mat3<S> R;
  Vec3<S> p;
};

/// Sets the natural coordinates and the arc values (no chart data); beta = |(u, v)|.
template <typename S>
CCR_ALWAYS_INLINE void evaluate_section(S s, S u, S v, S beta, SectionState<S>& st) {
  st.s = s;
  st.u = u;
  st.v = v;
  st.beta = beta;
  st.fn = detail::arc_values(beta);
}

/// The same, beta computed from (u, v).
template <typename S>
void evaluate_section(S s, S u, S v, SectionState<S>& st) {
  using std::sqrt;
  evaluate_section(s, u, v, sqrt(u * u + v * v), st);
}

/// R = exp([w]x) and p = s (g u, g v, f) of an evaluated section (see the file comment).
template <typename S>
CCR_ALWAYS_INLINE SectionShape<S> section_shape(const SectionState<S>& st) {
  const S f = st.fn.f;
  const S gu = st.fn.g * st.u, gv = st.fn.g * st.v;
  SectionShape<S> shape;
  Mat3<S>& R = shape.R;
  R(0, 0) = S(1) - gu * st.u;
  R(1, 0) = -gu * st.v;
  R(2, 0) = -f * st.u;
  R(0, 1) = R(1, 0);
  R(1, 1) = S(1) - gv * st.v;
  R(2, 1) = -f * st.v;
  R(0, 2) = -R(2, 0);
  R(1, 2) = -R(2, 1);
  R(2, 2) = st.fn.cos_b;
  shape.p = Vec3<S>(st.s * gu, st.s * gv, st.s * f);
  return shape;
}

/// Derivatives of the tip (dp_dxi) and the spatial angular velocity (dw_dxi) with
/// respect to (s, u, v), columns in that order, both in the section's base frame.
/// dw_dxi = J_l(w) dw/dxi with the left Jacobian J_l = I + g [w]x + c2 [w]x^2.
template <typename S>
void section_derivatives(const SectionState<S>& st, Mat3<S>& dp_dxi, Mat3<S>& dw_dxi) {
  const detail::ArcFunctions<S> fn = detail::arc_functions(st.beta, st.fn);
  const S u = st.u, v = st.v, s = st.s;
  const S g = fn.g, c2 = fn.c2, df = fn.df, dg = fn.dg;
  dp_dxi << u * g, s * (g + u * u * dg), s * u * v * dg,  //
      v * g, s * u * v * dg, s * (g + v * v * dg),        //
      fn.f, s * u * df, s * v * df;
  dw_dxi << S(0), -c2 * u * v, S(-1) + c2 * u * u,  //
      S(0), S(1) - c2 * v * v, c2 * u * v,           //
      S(0), -g * v, g * u;
}

/// Maps one section's chart variables q_i (dof_per_section(C) values) to natural
/// coordinates, evaluates the section and fills dxi_dq. theta_abs is the absolute
/// angle for the theta charts (the caller sums relative angles), L0 the nominal length.
/// Returns invalid_input outside the chart (paper: kappa = 0 or s = beta/kappa <= 0;
/// exponential_extensible: s <= 0; any non-finite value) without touching st,
/// near_singular at most near_straight_angle() from straight for the theta charts.
/// The chart is a template parameter so that the per-step code knows its structure.
template <Chart C, typename S>
CCR_ALWAYS_INLINE Status set_section_from_chart(const S* q_i, S theta_abs, S L0, SectionState<S>& st) {
  using std::abs;
  using std::isfinite;
  if constexpr (has_theta(C)) {
    constexpr bool paper = C == Chart::paper;
    const S beta = paper ? q_i[1] : q_i[0];
    const S s = paper ? beta / q_i[0] : L0;
    // s in (0, inf) also rejects kappa = 0 and NaN.
    if (!(s > S(0)) || !isfinite(s) || !isfinite(beta) || !isfinite(theta_abs)) return Status::invalid_input;
    const S inv_kappa = paper ? S(1) / q_i[0] : S(0);
    S st_, ct;
    detail::sincos(theta_abs, st_, ct);
    const S b = abs(beta);
    evaluate_section(s, beta * ct, beta * st_, b, st);
    st.theta = theta_abs;
    Mat3<S>& D = st.dxi_dq;
    constexpr int c = paper ? 1 : 0;  // the beta column
    if (paper) {
      D(0, 0) = -s * inv_kappa;
      D(1, 0) = S(0);
      D(2, 0) = S(0);
    }
    D(0, c) = inv_kappa;
    D(1, c) = ct;
    D(2, c) = st_;
    D(0, c + 1) = S(0);
    D(1, c + 1) = -st.v;
    D(2, c + 1) = st.u;
    if (!paper) D.col(2).setZero();
    return b <= near_straight_angle<S>() ? Status::near_singular : Status::ok;
  } else {
    constexpr bool ext = C == Chart::exponential_extensible;
    const S s = ext ? q_i[2] : L0;
    if (!isfinite(q_i[0]) || !isfinite(q_i[1]) || !isfinite(s) || !(s > S(0))) return Status::invalid_input;
    evaluate_section(s, q_i[0], q_i[1], st);
    st.theta = S(0);
    st.dxi_dq << S(0), S(0), S(1),  //
        S(1), S(0), S(0),           //
        S(0), S(1), S(0);
    return Status::ok;
  }
}

/// The same with the chart chosen at run time.
template <typename S>
Status set_section_from_chart(Chart chart, const S* q_i, S theta_abs, S L0, SectionState<S>& st) {
  return dispatch_chart(chart, Status::invalid_input, [&](auto c) {
    return set_section_from_chart<decltype(c)::value>(q_i, theta_abs, L0, st);
  });
}

}  // namespace ccr
