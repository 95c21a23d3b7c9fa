#pragma once
/// \file sections/prismatic.hpp
/// The prismatic section: a straight section of variable length, as the stages of
/// concentric extensible and telescopic continuum robots are. One variable, the length
/// s [m] (l in [l_min, l_max]: the scenario's limits.s_min and s_max); it never bends
/// (u = v = 0), so its cables run straight and parallel to its axis and each one's length
/// through it is s. It has no plane angle: with relative angles the next section's angle
/// counts from the previous one's. Regular everywhere (s > 0).

#include "ccr/sections/section_kind.hpp"

namespace ccr {

template <>
struct SectionKind<Chart::prismatic> {
  static constexpr Chart kChart = Chart::prismatic;
  static constexpr const char* kName = "prismatic";
  static constexpr int kDof = 1;
  static constexpr bool kExtensible = true;
  static constexpr int kThetaColumn = -1;
  static constexpr Bending kBending = Bending::none;
  static constexpr bool kRelativeAngles = true;  // passes the previous angle through
  static constexpr const char* kVariables[kDof] = {"s"};
  static constexpr const char* kUnits[kDof] = {"m"};
  static constexpr const char* kSummary = "(s [m]) straight, of variable length";
  static constexpr const char* kDomain = "s > 0; regular for s > 0, straight by definition";

  template <typename S>
  static CCR_ALWAYS_INLINE StatusOf<S> calc(const S* q, S, S, SectionState<S>& st) {
    const S s = q[0];
    const auto valid = arc_length_in_range(s);  // also rejects NaN and inf
    if (!any_lane(valid)) return section_status(valid);
    evaluate_section(s, S(0), S(1), S(0), st);
    return section_status(valid);
  }

  /// d(s, u, v)/ds.
  template <typename S>
  static CCR_ALWAYS_INLINE Vec3<S> natural_column(const SectionState<S>&, int) {
    return Vec3<S>::UnitX();
  }

  /// Nothing: its one column is the chord's growth (detail::arc_column).
  template <typename S>
  static CCR_ALWAYS_INLINE void keep(const SectionState<S>&, const Vec4<S>&, const Vec4<S>&, const Vec4<S>&,
                                     const Vec4<S>&, const Vec4<S>&, const Vec4<S>&, SectionGeometry<S>&) {}

  template <typename S>
  static CCR_ALWAYS_INLINE void columns(const SectionState<S>& st, const SectionGeometry<S>& geo, const Vec4<S>&,
                                        SectionColumn<S>* out) {
    out[0] = detail::arc_column(st, geo);
  }

  /// s within [s_min, s_max].
  template <typename S>
  static bool project(S* q, const SectionBounds<S>& b) {
    return detail::clamp_to(q[0], b.s_min, b.s_max);
  }

  template <typename S>
  static void from_natural(S s, S, S, S, S* q) {
    q[0] = s;
  }

  /// L0 (straight is regular here).
  template <typename S>
  static void bent_start(S L0, S* q) {
    q[0] = L0;
  }

  /// Straight: kappa = beta = theta = 0.
  template <typename S>
  static void written_bending(const S*, S, S, S& kappa, S& beta, S& theta) {
    kappa = beta = theta = S(0);
  }
};

}  // namespace ccr
