#pragma once
/// \file sections/planar.hpp
/// The planar sections: they bend only in a fixed plane, at the angle the model gives for
/// the section (RobotSpec::plane_angles, absolute in its base disk's torsion-free frame),
/// as sections driven by two antagonistic cables do. Variables: the signed bending angle
/// bend [rad] (planar, arc length fixed at L0) and also the arc length s [m]
/// (planar_extensible). Regular everywhere, straight included.

#include "ccr/detail/sincos.hpp"
#include "ccr/sections/section_kind.hpp"

namespace ccr {

namespace detail {

/// The planar kinds, Extensible choosing whether s is a variable.
template <Chart C, bool Extensible>
struct PlanarKind {
  static constexpr Chart kChart = C;
  static constexpr int kDof = Extensible ? 2 : 1;
  static constexpr bool kExtensible = Extensible;
  static constexpr int kThetaColumn = -1;
  static constexpr Bending kBending = Bending::fixed_plane;
  static constexpr bool kRelativeAngles = true;  // the next relative angle counts from the fixed plane

  /// plane: the section's fixed plane angle [rad].
  template <typename S>
  static CCR_ALWAYS_INLINE StatusOf<S> calc(const S* q, S plane, S L0, SectionState<S>& st) {
    const S s = Extensible ? q[1] : L0;
    const auto valid = finite_values(q[0], plane) && arc_length_in_range(s);
    if (!any_lane(valid)) return section_status(valid);
    S sn, ct;
    sincos(plane, sn, ct);
    evaluate_section(s, q[0], ct, sn, st);
    return section_status(valid);
  }

  /// d(s, u, v)/dq_c: bend in the fixed plane (and s).
  template <typename S>
  static CCR_ALWAYS_INLINE Vec3<S> natural_column(const SectionState<S>& st, int c) {
    return c == 0 ? bend_natural_column(st) : Vec3<S>::UnitX();
  }

  template <typename S>
  static CCR_ALWAYS_INLINE void keep(const SectionState<S>& st, const Vec4<S>& e, const Vec4<S>& a, const Vec4<S>&,
                                     const Vec4<S>&, const Vec4<S>& b2, const Vec4<S>&, SectionGeometry<S>& geo) {
    geo.kept[0] = a;
    geo.kept[1] = PolarKept<S>::bend_velocity(st, e, b2);
  }

  template <typename S>
  static CCR_ALWAYS_INLINE void columns(const SectionState<S>& st, const SectionGeometry<S>& geo, const Vec4<S>& lever,
                                        SectionColumn<S>* out) {
    out[0] = PolarKept<S>::bend(geo, lever);
    if constexpr (Extensible) out[1] = arc_column(st, geo);
  }

  /// s within [s_min, s_max] (extensible), then |bend| <= min(beta_max, kappa_lim s).
  template <typename S>
  static bool project(S* q, const SectionBounds<S>& b) {
    const bool changed = Extensible && clamp_to(q[1], b.s_min, b.s_max);
    const S lim = std::min(b.beta_max, b.kappa_lim * (Extensible ? q[1] : b.L0));
    return clamp_to(q[0], -lim, lim) || changed;
  }

  /// theta_out: the plane angle; bend is the component of (u, v) along the plane.
  template <typename S>
  static void from_natural(S s, S u, S v, S theta_out, S* q) {
    S sn, ct;
    detail::sincos(theta_out, sn, ct);
    q[0] = u * ct + v * sn;
    if constexpr (Extensible) q[1] = s;
  }

  template <typename S>
  static void bent_start(S L0, S* q) {
    q[0] = S(0.1);
    if constexpr (Extensible) q[1] = L0;
  }

  /// theta: the fixed plane angle.
  template <typename S>
  static void written_bending(const S* q, S s, S plane, S& kappa, S& beta, S& theta) {
    write_bend(q[0], plane, s, kappa, beta, theta);
  }
};

}  // namespace detail

template <>
struct SectionKind<Chart::planar> : detail::PlanarKind<Chart::planar, false> {
  static constexpr const char* kName = "planar";
  static constexpr const char* kVariables[kDof] = {"beta"};
  static constexpr const char* kUnits[kDof] = {"rad"};
  static constexpr const char* kSummary = "(beta [rad]) in a fixed plane, arc length fixed at L0";
  static constexpr const char* kDomain = "any finite beta (signed: toward phi or phi + pi); regular everywhere, straight included";
};

template <>
struct SectionKind<Chart::planar_extensible> : detail::PlanarKind<Chart::planar_extensible, true> {
  static constexpr const char* kName = "planar_extensible";
  static constexpr const char* kVariables[kDof] = {"beta", "s"};
  static constexpr const char* kUnits[kDof] = {"rad", "m"};
  static constexpr const char* kSummary = "(beta [rad], s [m]) in a fixed plane, arc length free";
  static constexpr const char* kDomain = "s > 0; regular for s > 0";
};

}  // namespace ccr
