#pragma once
/// \file sections/exponential.hpp
/// The exponential sections: variables (u, v) = bend (cos theta, sin theta) [rad], the
/// bending rotation vector itself, with the arc length fixed at L0 (exponential) or free as
/// a third variable s [m] (exponential_extensible). Regular everywhere (for s > 0).

#include "ccr/sections/section_kind.hpp"

namespace ccr {

namespace detail {

/// The exponential kinds, Extensible choosing whether s is a variable.
template <Chart C, bool Extensible>
struct ExponentialKind {
  static constexpr Chart kChart = C;
  static constexpr int kDof = Extensible ? 3 : 2;
  static constexpr bool kExtensible = Extensible;
  static constexpr int kThetaColumn = -1;
  static constexpr Bending kBending = Bending::any_plane;
  static constexpr bool kRelativeAngles = false;  // (u, v) is defined in absolute angles

  template <typename S>
  static CCR_ALWAYS_INLINE StatusOf<S> calc(const S* q, S, S L0, SectionState<S>& st) {
    const S s = Extensible ? q[2] : L0;
    // s beta^2 = s (u^2 + v^2) finite rejects a NaN or infinite u or v and bends so large
    // (above ~1e154 rad at s ~ 1 m) that beta^2 or the Jacobian's s u v products overflow.
    const auto valid = finite_values(s * (q[0] * q[0] + q[1] * q[1])) && arc_length_in_range(s);
    if (!any_lane(valid)) return section_status(valid);
    evaluate_section(s, q[0], q[1], st);
    return section_status(valid);
  }

  /// d(s, u, v)/dq_c: the unit vectors of u, v (and s).
  template <typename S>
  static CCR_ALWAYS_INLINE Vec3<S> natural_column(const SectionState<S>&, int c) {
    return Vec3<S>::Unit(c == 2 ? 0 : c + 1);
  }

  /// u = bend cos, v = bend sin: d/du = cos d/d(bend) - sin d/d(theta) / bend, d/dv likewise.
  /// Its start frame's columns b0, b1, b2 (FrameKept): u and v mix bending and turning,
  /// so its columns come from the derivatives in natural coordinates, exact at straight.
  template <typename S>
  static CCR_ALWAYS_INLINE void keep(const SectionState<S>&, const Vec4<S>&, const Vec4<S>&, const Vec4<S>& b0,
                                     const Vec4<S>& b1, const Vec4<S>& b2, const Vec4<S>&, SectionGeometry<S>& geo) {
    geo.kept[0] = b0;
    geo.kept[1] = b1;
    geo.kept[2] = b2;
  }

  /// Columns u, v (and s): the tip's and the turn's derivatives in natural coordinates in the
  /// section's start frame (dp/dxi and J_l(w) dw/dxi, J_l = I + g [w]x + c2 [w]x^2),
  /// turned into the world by the kept frame, plus the turn about the lever.
  template <typename S>
  static CCR_ALWAYS_INLINE void columns(const SectionState<S>& st, const SectionGeometry<S>& geo, const Vec4<S>& lever,
                                        SectionColumn<S>* out) {
    const ArcFunctions<S> fn = arc_functions(st.beta, st.fn);
    const S u = st.u, v = st.v, s = st.s;
    const Vec4<S>& b0 = geo.kept[0];
    const Vec4<S>& b1 = geo.kept[1];
    const Vec4<S>& b2 = geo.kept[2];
    // d/du: dp = s (g + u^2 dg, u v dg, u df), dw = (-c2 u v, 1 - c2 v^2, -g v); d/dv likewise.
    const Vec4<S> dw_u = (-fn.c2 * u * v) * b0 + (S(1) - fn.c2 * v * v) * b1 - (fn.g * v) * b2;
    const Vec4<S> dw_v = (S(-1) + fn.c2 * u * u) * b0 + (fn.c2 * u * v) * b1 + (fn.g * u) * b2;
    const Vec4<S> dp_u = (s * (fn.g + u * u * fn.dg)) * b0 + (s * u * v * fn.dg) * b1 + (s * u * fn.df) * b2;
    const Vec4<S> dp_v = (s * u * v * fn.dg) * b0 + (s * (fn.g + v * v * fn.dg)) * b1 + (s * v * fn.df) * b2;
    out[0] = SectionColumn<S>{dp_u + dw_u.cross3(lever), dw_u};
    out[1] = SectionColumn<S>{dp_v + dw_v.cross3(lever), dw_v};
    if constexpr (Extensible) out[2] = arc_column(st, geo);
  }

  /// s within [s_min, s_max] (extensible), then |(u, v)| <= min(beta_max, kappa_lim s) radially.
  template <typename S>
  static bool project(S* q, const SectionBounds<S>& b) {
    using std::sqrt;
    bool changed = Extensible && clamp_to(q[2], b.s_min, b.s_max);
    const S s = Extensible ? q[2] : b.L0;
    const S lim = std::min(b.beta_max, b.kappa_lim * s);
    const S beta = sqrt(q[0] * q[0] + q[1] * q[1]);
    if (beta > lim) {
      q[0] *= lim / beta;
      q[1] *= lim / beta;
      changed = true;
    }
    return changed;
  }

  template <typename S>
  static void from_natural(S s, S u, S v, S, S* q) {
    q[0] = u;
    q[1] = v;
    if constexpr (Extensible) q[2] = s;
  }

  template <typename S>
  static void bent_start(S L0, S* q) {
    q[0] = S(0.1);
    q[1] = S(0);
    if constexpr (Extensible) q[2] = L0;
  }

  /// beta = |(u, v)|, theta = atan2(v, u) (absolute, 0 at straight).
  template <typename S>
  static void written_bending(const S* q, S s, S, S& kappa, S& beta, S& theta) {
    using std::atan2;
    using std::hypot;
    const S bend = hypot(q[0], q[1]);
    write_bend(bend, bend > S(0) ? atan2(q[1], q[0]) : S(0), s, kappa, beta, theta);
  }
};

}  // namespace detail

template <>
struct SectionKind<Chart::exponential> : detail::ExponentialKind<Chart::exponential, false> {
  static constexpr const char* kName = "exponential";
  static constexpr const char* kVariables[kDof] = {"u", "v"};
  static constexpr const char* kUnits[kDof] = {"rad", "rad"};
  static constexpr const char* kSummary = "(u, v) = beta (cos theta, sin theta) [rad], arc length fixed at L0";
  static constexpr const char* kDomain = "any finite (u, v); regular everywhere";
};

template <>
struct SectionKind<Chart::exponential_extensible> : detail::ExponentialKind<Chart::exponential_extensible, true> {
  static constexpr const char* kName = "exponential_extensible";
  static constexpr const char* kVariables[kDof] = {"u", "v", "s"};
  static constexpr const char* kUnits[kDof] = {"rad", "rad", "m"};
  static constexpr const char* kSummary = "(u [rad], v [rad], s [m]): exponential with a free arc length";
  static constexpr const char* kDomain = "s > 0; regular for s > 0";
};

}  // namespace ccr
