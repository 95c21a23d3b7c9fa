#pragma once
/// \file section.hpp
/// One constant-curvature section, whatever its kind: its state at a configuration, its
/// shape, and the world-frame vectors the chain keeps of it, from which every kind builds
/// its Jacobian columns (sections/*.hpp; the kinds are listed in section_kinds.hpp).
///
/// Every kind maps its variables to the natural coordinates xi = (s, u, v): arc length s
/// and the bending rotation vector (u, v) = bend (cos theta, sin theta), bend the signed
/// bending angle in the direction theta (absolute, torsion-free; beta = |bend|). With
/// w = (-v, u, 0) (|w| = beta), the end frame in the section's base frame is
/// R = exp([w]x) = Rz(theta) Ry(bend) Rz(-theta) (torsion-free) and the tip is
/// p = s [u g, v g, f] with f = sin(beta)/beta, g = (1 - cos beta)/beta^2: eq. (2) turned
/// by Rz(theta), written without 1/kappa so that it is exact at and near straight.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "ccr/chart.hpp"
#include "ccr/detail/arc_functions.hpp"
#include "ccr/status.hpp"
#include "ccr/types.hpp"

namespace ccr {

/// Bending angles below this [rad] count as straight for the kinds whose bending plane is
/// a variable (paper, inextensible): their theta column vanishes there (near_singular).
template <typename S>
constexpr S near_straight_angle() {
  return S(1e-6);
}

/// The longest arc length, section length, spacer or base offset a model takes [m]
/// (1.67e299 m in double, 3.2e29 m in float): 2^-30 of the largest number, so that every
/// position of a chain of up to 2^20 sections and every Jacobian entry built from them
/// (a unit vector times a lever) stays finite. Longer ones are invalid_input. (For lanes,
/// batch/lanes.hpp: every lane the bound of their own scalar, Lanes::Scalar.)
template <typename S>
CCR_ALWAYS_INLINE S max_arc_length() {
  using T = typename lane_scalar<S>::type;
  return S(std::numeric_limits<T>::max() / T(1073741824));
}

/// 0 < s < max_arc_length() (false for NaN): an arc length a section takes. For float and
/// double in one integer comparison of the bits (the positive numbers order as their bit
/// patterns; zero, the negative numbers and NaN of either sign wrap above the bound once 1
/// is subtracted); the paper chart tests it per section and evaluation (docs/benchmarks.md).
/// For lanes, a mask of the two comparisons.
template <typename S>
CCR_ALWAYS_INLINE auto arc_length_in_range(S s) {
  if constexpr (std::is_same<S, double>::value || std::is_same<S, float>::value) {
    using Bits = std::conditional_t<sizeof(S) == sizeof(std::uint64_t), std::uint64_t, std::uint32_t>;
    static_assert(sizeof(Bits) == sizeof(S), "IEEE binary32 or binary64");
    const S longest = max_arc_length<S>();
    Bits bits, bound;
    std::memcpy(&bits, &s, sizeof(S));
    std::memcpy(&bound, &longest, sizeof(S));
    return Bits(bits - 1) < Bits(bound - 1);
  } else {
    return (s > S(0)) && (s < max_arc_length<S>());
  }
}

/// What the chain needs of one section at one configuration: its natural coordinates, arc
/// values and bending direction (its shape, R and p, is section_shape(); the derivatives of
/// its natural coordinates by its variables, its kind's natural_column()).
template <typename S>
struct SectionState {
  S s = S(0);      ///< arc length [m]
  S u = S(0);      ///< bend cos(theta) [rad], theta absolute
  S v = S(0);      ///< bend sin(theta) [rad]
  S beta = S(0);   ///< bending angle |(u, v)| >= 0 [rad]
  S bend = S(0);   ///< signed bending angle in the direction (cos_t, sin_t) [rad]
  S cos_t = S(1);  ///< cos(theta) of the bending direction (1 for a straight exponential section)
  S sin_t = S(0);  ///< sin(theta)
  S inv_kappa = S(0);                    ///< 1 / kappa [m] (paper kind only)
  detail::ArcValues<S> fn{};             ///< sin, cos, f, g of beta
};

/// A section's end frame R (torsion-free) and tip p [m], both in its base frame.
template <typename S>
struct SectionShape {
  Mat3<S> R;
  Vec3<S> p;
};

/// Sets the natural coordinates and the arc values of a section bent by `bend` in the
/// direction (ct, st_) (no chart data).
template <typename S>
CCR_ALWAYS_INLINE void evaluate_section(S s, S bend, S ct, S sn, SectionState<S>& st) {
  using std::abs;
  st.s = s;
  st.bend = bend;
  st.cos_t = ct;
  st.sin_t = sn;
  st.u = bend * ct;
  st.v = bend * sn;
  st.beta = abs(bend);
  st.fn = detail::arc_values(st.beta);
}

/// The same from (s, u, v): beta = |(u, v)|, the direction (u, v) / beta (x at straight).
template <typename S>
void evaluate_section(S s, S u, S v, SectionState<S>& st) {
  using std::sqrt;
  const S beta = sqrt(u * u + v * v);
  const auto bent = beta > S(0);
  evaluate_section(s, beta, select(bent, u / beta, S(1)), select(bent, v / beta, S(0)), st);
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

/// World-frame vectors of one section, kept by the forward kinematics for the Jacobians,
/// padded to 4 (fourth component 0): the chord from the section's start to its end [m], its
/// end position [m], and three vectors and a number that its kind keeps for its columns
/// (SectionKind::keep). The kinds that bend in a plane angle (paper, inextensible, planar)
/// keep the bending axis a = Rb Rz(theta) y (= d(omega)/d(bend)), the end's own velocity
/// per unit bend rate (their own: at fixed s or at fixed kappa), the turn d(omega)/d(theta)
/// and the end's speed along a per unit turn [m] (detail::PolarKept); the exponential kinds
/// keep their start frame's columns b0, b1, b2 (sections/exponential.hpp).
template <typename S>
struct SectionGeometry {
  Vec4<S> kept[3];
  S kept_gain;
  Vec4<S> chord, end;
};

/// World-frame tool velocity (dx) and angular velocity (dw), padded, per unit rate of one
/// variable of a section.
template <typename S>
struct SectionColumn {
  Vec4<S> dx, dw;
};

namespace detail {

/// What the kinds with a plane angle keep (SectionGeometry): kept[0] the bending axis a,
/// kept[1] the end's own velocity per unit bend, kept[2] the turn, kept_gain its gain; from
/// the frame vectors of the chain at hand: e = Rb Rz(theta) x the bending direction and
/// b2 = Rb z the tangent at the section's start, z_end the tangent at its end (world, padded).
template <typename S>
struct PolarKept {
  /// The end's velocity per unit bend at fixed s: s ((f - g) e + bend (c2 - g) b2).
  static CCR_ALWAYS_INLINE Vec4<S> bend_velocity(const SectionState<S>& st, const Vec4<S>& e, const Vec4<S>& b2) {
    return (st.s * (st.fn.f - st.fn.g)) * e + (st.s * st.bend * (arc_c2(st.beta, st.fn) - st.fn.g)) * b2;
  }
  /// The end's velocity per unit bend at fixed kappa (s = bend / kappa): along its tangent by 1 / kappa.
  static CCR_ALWAYS_INLINE Vec4<S> bend_velocity_at_fixed_curvature(const SectionState<S>& st, const Vec4<S>& z_end) {
    return st.inv_kappa * z_end;
  }
  /// The axis, the given bend velocity and d(omega)/d(theta) = Rb (z - R z) =
  /// g bend^2 b2 - sin(bend) e with gain s g bend.
  static CCR_ALWAYS_INLINE void keep(const SectionState<S>& st, const Vec4<S>& a, const Vec4<S>& velocity,
                                     const Vec4<S>& e, const Vec4<S>& b2, SectionGeometry<S>& geo) {
    const S g_bend = st.fn.g * st.bend;
    geo.kept[0] = a;
    geo.kept[1] = velocity;
    geo.kept[2] = (g_bend * st.bend) * b2 - (st.fn.f * st.bend) * e;
    geo.kept_gain = st.s * g_bend;
  }
  /// d/d(bend): the end's own velocity and the turn about the bending axis, for the lever
  /// from the section's end to the tool point (world, padded).
  static CCR_ALWAYS_INLINE SectionColumn<S> bend(const SectionGeometry<S>& geo, const Vec4<S>& lever) {
    return {geo.kept[1] + geo.kept[0].cross3(lever), geo.kept[0]};
  }
  /// d/d(theta): the turn of the bending plane.
  static CCR_ALWAYS_INLINE SectionColumn<S> turn(const SectionGeometry<S>& geo, const Vec4<S>& lever) {
    return {geo.kept_gain * geo.kept[0] + geo.kept[2].cross3(lever), geo.kept[2]};
  }
};

/// d/d(s) at fixed (bend, theta), any kind: the chord grows, no turn.
template <typename S>
CCR_ALWAYS_INLINE SectionColumn<S> arc_column(const SectionState<S>& st, const SectionGeometry<S>& geo) {
  return {geo.chord / st.s, Vec4<S>::Zero()};
}

}  // namespace detail

/// d(s, u, v)/d(bend) = (0, cos, sin) and d(s, u, v)/d(theta) = (0, -v, u) (theta absolute).
template <typename S>
CCR_ALWAYS_INLINE Vec3<S> bend_natural_column(const SectionState<S>& st) {
  return Vec3<S>(S(0), st.cos_t, st.sin_t);
}
template <typename S>
CCR_ALWAYS_INLINE Vec3<S> turn_natural_column(const SectionState<S>& st) {
  return Vec3<S>(S(0), -st.v, st.u);
}

}  // namespace ccr
