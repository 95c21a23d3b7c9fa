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

/// Everything known about one section at one configuration.
template <typename S>
struct SectionState {
  S s = S(0);      ///< arc length [m]
  S u = S(0);      ///< beta cos(theta) [rad], theta absolute
  S v = S(0);      ///< beta sin(theta) [rad]
  S beta = S(0);   ///< bending angle |(u, v)| >= 0 [rad]
  S theta = S(0);  ///< absolute orientation angle [rad] (theta charts; 0 in the exponential charts)
  detail::ArcFunctions<S> fn{};          ///< arc functions of beta
  Mat3<S> R = Mat3<S>::Identity();       ///< end frame in the section's base frame (torsion-free)
  Vec3<S> p = Vec3<S>::Zero();           ///< tip in the section's base frame [m]
  Mat3<S> dxi_dq = Mat3<S>::Zero();      ///< d(s, u, v) / d(this section's chart variables, absolute theta); dof columns used
};

/// Sets the natural coordinates and evaluates p and R (no chart data).
template <typename S>
void evaluate_section(S s, S u, S v, SectionState<S>& st) {
  using std::sqrt;
  st.s = s;
  st.u = u;
  st.v = v;
  const S b2 = u * u + v * v;
  st.beta = sqrt(b2);
  st.fn = detail::arc_functions(st.beta, b2);
  const S f = st.fn.f;
  const S g = st.fn.g;
  st.R << S(1) - g * u * u, -g * u * v, f * u,  //
      -g * u * v, S(1) - g * v * v, f * v,      //
      -f * u, -f * v, S(1) - g * b2;
  st.p << s * u * g, s * v * g, s * f;
}

/// Derivatives of the tip (dp_dxi) and the spatial angular velocity (dw_dxi) with
/// respect to (s, u, v), columns in that order, both in the section's base frame.
/// dw_dxi = J_l(w) dw/dxi with the left Jacobian J_l = I + g [w]x + c2 [w]x^2.
template <typename S>
void section_derivatives(const SectionState<S>& st, Mat3<S>& dp_dxi, Mat3<S>& dw_dxi) {
  const S u = st.u, v = st.v, s = st.s;
  const S g = st.fn.g, c2 = st.fn.c2, df = st.fn.df, dg = st.fn.dg;
  dp_dxi << u * g, s * (g + u * u * dg), s * u * v * dg,  //
      v * g, s * u * v * dg, s * (g + v * v * dg),        //
      st.fn.f, s * u * df, s * v * df;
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
Status set_section_from_chart(const S* q_i, S theta_abs, S L0, SectionState<S>& st) {
  using std::isfinite;
  if constexpr (has_theta(C)) {
    constexpr bool paper = C == Chart::paper;
    const S kappa = paper ? q_i[0] : S(0);
    const S beta = paper ? q_i[1] : q_i[0];
    const S s = paper ? beta / kappa : L0;
    if (!isfinite(s) || !(s > S(0)) || !isfinite(beta) || !isfinite(theta_abs)) return Status::invalid_input;
    S st_, ct;
    detail::sincos(theta_abs, st_, ct);
    evaluate_section(s, beta * ct, beta * st_, st);
    st.theta = theta_abs;
    st.dxi_dq.setZero();
    constexpr int b = paper ? 1 : 0;
    if (paper) st.dxi_dq(0, 0) = -s / kappa;
    st.dxi_dq.col(b) << (paper ? S(1) / kappa : S(0)), ct, st_;
    st.dxi_dq.col(b + 1) << S(0), -st.v, st.u;
    return st.beta <= near_straight_angle<S>() ? Status::near_singular : Status::ok;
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
  switch (chart) {
    case Chart::paper: return set_section_from_chart<Chart::paper>(q_i, theta_abs, L0, st);
    case Chart::inextensible: return set_section_from_chart<Chart::inextensible>(q_i, theta_abs, L0, st);
    case Chart::exponential: return set_section_from_chart<Chart::exponential>(q_i, theta_abs, L0, st);
    case Chart::exponential_extensible:
      return set_section_from_chart<Chart::exponential_extensible>(q_i, theta_abs, L0, st);
  }
  return Status::invalid_input;
}

/// M dxi/dq_c for column c of a section's chart: the combination of M's columns
/// (d/ds, d/du, d/dv) the chart's column c makes, skipping the entries the chart
/// keeps at zero.
template <Chart C, typename S, typename M>
Vec3<S> chart_column(const M& m, const Mat3<S>& dxi_dq, int c) {
  if constexpr (C == Chart::paper) {
    if (c == 0) return m.col(0) * dxi_dq(0, 0);
    if (c == 1) return m.col(0) * dxi_dq(0, 1) + m.col(1) * dxi_dq(1, 1) + m.col(2) * dxi_dq(2, 1);
    return m.col(1) * dxi_dq(1, 2) + m.col(2) * dxi_dq(2, 2);
  } else if constexpr (C == Chart::inextensible) {
    return m.col(1) * dxi_dq(1, c) + m.col(2) * dxi_dq(2, c);
  } else {
    return m.col(c == 2 ? 0 : c + 1);  // exponential charts: (u, v[, s]) are natural coordinates
  }
}

}  // namespace ccr
