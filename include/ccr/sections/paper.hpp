#pragma once
/// \file sections/paper.hpp
/// The paper's section (eq. 12): variables (kappa [1/m], bend [rad], theta [rad]), arc
/// length s = bend / kappa free. Singular at straight (kappa = 0 is outside it, and the
/// theta column vanishes as bend -> 0).

#include "ccr/detail/sincos.hpp"
#include "ccr/sections/section_kind.hpp"

namespace ccr {

template <>
struct SectionKind<Chart::paper> {
  static constexpr Chart kChart = Chart::paper;
  static constexpr const char* kName = "paper";
  static constexpr int kDof = 3;
  static constexpr bool kExtensible = true;
  static constexpr int kThetaColumn = 2;
  static constexpr Bending kBending = Bending::any_plane;
  static constexpr bool kRelativeAngles = true;
  static constexpr const char* kVariables[kDof] = {"kappa", "beta", "theta"};
  static constexpr const char* kUnits[kDof] = {"1/m", "rad", "rad"};
  static constexpr const char* kSummary = "(kappa [1/m], beta [rad], theta [rad]), arc length beta / kappa free (eq. 12)";
  static constexpr const char* kDomain =
      "kappa != 0, s = beta/kappa > 0 (so kappa and beta share a sign); straight is outside the chart; the kappa and "
      "beta columns grow like 1/kappa; `near_singular` when beta < 1e-6 rad";

  template <typename S>
  static CCR_ALWAYS_INLINE StatusOf<S> calc(const S* q, S theta_abs, S, SectionState<S>& st) {
    using detail::sincos;
    const S bend = q[1];
    const S s = bend / q[0];
    const S inv_kappa = S(1) / q[0];
    // s in (0, max_arc_length) also rejects kappa = 0, NaN and a non-finite bend; s / kappa
    // (the kappa column's scale, bend / kappa^2) finite rejects curvatures so small that the
    // Jacobian would overflow.
    const auto valid = arc_length_in_range(s) && detail::finite_values(s * inv_kappa, theta_abs);
    if (!any_lane(valid)) return section_status(valid);
    S sn, ct;
    sincos(theta_abs, sn, ct);
    evaluate_section(s, bend, ct, sn, st);
    st.inv_kappa = inv_kappa;
    return section_status(valid, st.beta <= near_straight_angle<S>());
  }

  /// d(s, u, v)/dq_c: kappa at fixed bend (s = bend / kappa), bend at fixed kappa, theta.
  template <typename S>
  static CCR_ALWAYS_INLINE Vec3<S> natural_column(const SectionState<S>& st, int c) {
    if (c == 0) return Vec3<S>(-st.s * st.inv_kappa, S(0), S(0));
    if (c == 1) return Vec3<S>(st.inv_kappa, st.cos_t, st.sin_t);
    return turn_natural_column(st);
  }

  template <typename S>
  static CCR_ALWAYS_INLINE void keep(const SectionState<S>& st, const Vec4<S>& e, const Vec4<S>& a, const Vec4<S>& b0,
                                     const Vec4<S>& b1, const Vec4<S>& b2, const Vec4<S>& z_end, SectionGeometry<S>& geo) {
    (void)b0, (void)b1;
    detail::PolarKept<S>::keep(st, a, detail::PolarKept<S>::bend_velocity_at_fixed_curvature(st, z_end), e, b2, geo);
  }

  template <typename S>
  static CCR_ALWAYS_INLINE void columns(const SectionState<S>& st, const SectionGeometry<S>& geo, const Vec4<S>& lever,
                                        SectionColumn<S>* out) {
    out[0] = SectionColumn<S>{-st.inv_kappa * geo.chord, Vec4<S>::Zero()};  // kappa at fixed bend scales the chord
    out[1] = detail::PolarKept<S>::bend(geo, lever);
    out[2] = detail::PolarKept<S>::turn(geo, lever);
  }

  /// bend within beta_max and kappa_lim s_max, then |kappa| within [|bend| / s_max,
  /// min(kappa_lim, |bend| / s_min)] with the sign of bend.
  template <typename S>
  static bool project(S* q, const SectionBounds<S>& b) {
    using std::abs;
    using std::copysign;
    S& kappa = q[0];
    S& bend = q[1];
    bool changed = detail::clamp_to(bend, -b.beta_max, b.beta_max);
    if (bend == S(0)) return changed;  // outside the chart; forward_kinematics reports it
    if (abs(bend) > b.kappa_lim * b.s_max) {
      bend = copysign(b.kappa_lim * b.s_max, bend);
      changed = true;
    }
    const S lo = abs(bend) / b.s_max;
    const S hi = std::min(b.kappa_lim, abs(bend) / b.s_min);
    S k = abs(kappa);
    if (!(kappa * bend > S(0))) {  // opposite signs mean s < 0: push to the s_min side
      k = hi;
      changed = true;
    }
    changed = detail::clamp_to(k, lo, hi) || changed;
    if (k > S(0)) kappa = copysign(k, bend);
    return changed;
  }

  template <typename S>
  static void from_natural(S s, S u, S v, S theta_out, S* q) {
    using std::sqrt;
    const S beta = sqrt(u * u + v * v);
    q[0] = beta / s;
    q[1] = beta;
    q[2] = theta_out;
  }

  template <typename S>
  static void bent_start(S L0, S* q) {
    q[0] = S(0.1) / L0;
    q[1] = S(0.1);
    q[2] = S(0);
  }

  /// kappa as it is (not beta / s: the same up to rounding).
  template <typename S>
  static void written_bending(const S* q, S, S, S& kappa, S& beta, S& theta) {
    kappa = q[0];
    beta = q[1];
    theta = q[2];
  }
};

}  // namespace ccr
