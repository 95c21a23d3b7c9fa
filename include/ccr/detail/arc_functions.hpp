#pragma once
/// \file detail/arc_functions.hpp
/// The even functions of the bending angle b that constant-curvature kinematics
/// is made of, exact to round-off at and near b = 0.
///
/// f and g come from one sincos of b/2 with no cancellation at any b
/// (f = sinc(b/2) cos(b/2), g = sinc(b/2)^2 / 2). The three derivative functions
/// cancel for small b in closed form, so below a threshold they are Taylor series
/// in b^2 (only the Jacobians of the charts other than the paper's need them).

#include <cmath>

#include "ccr/detail/lanewise.hpp"
#include "ccr/detail/sincos.hpp"

namespace ccr {
namespace detail {

/// Values at one bending angle b >= 0 (what positions and rotations need).
template <typename S>
struct ArcValues {
  S cos_b;  ///< cos b
  S f;      ///< sin(b) / b
  S g;      ///< (1 - cos b) / b^2
};

/// ArcValues and the derivative functions (what the Jacobians of the (s, u, v) charts need).
template <typename S>
struct ArcFunctions : ArcValues<S> {
  S c2;  ///< (b - sin b) / b^3
  S df;  ///< f'(b) / b = (b cos b - sin b) / b^3 = c2 - g
  S dg;  ///< g'(b) / b = (b sin b - 2 (1 - cos b)) / b^4
};

/// Below this b the derivative functions are series.
template <typename S>
constexpr S series_threshold() {
  return S(0.5);
}

/// Taylor coefficients in x = b^2, computed at compile time: c_k = (-1)^k / (2k + Offset)!
/// (value form) or (-1)^(k+1) (2k + 2) / (2k + Offset)! (derivative form). As many terms
/// as keep the first omitted one below 2^-56 of c_0 at the threshold (7 for c2 and dg).
template <int Offset, bool DerivativeForm>
struct SeriesCoefficients {
  static constexpr int kMaxTerms = 12;
  double c[kMaxTerms] = {};
  int terms = 0;
  constexpr SeriesCoefficients() {
    const double x = 0.25;  // series_threshold()^2
    double x_k = 1.0;
    for (int k = 0; k < kMaxTerms; ++k, x_k *= x) {
      double factorial = 1.0;
      for (int j = 2; j <= 2 * k + Offset; ++j) factorial *= j;
      c[k] = (k % 2 == 0 ? 1.0 : -1.0) / factorial;
      if (DerivativeForm) c[k] *= -(2.0 * k + 2.0);
      const double rel = (c[k] < 0 ? -c[k] : c[k]) * x_k / (c[0] < 0 ? -c[0] : c[0]);
      if (terms == 0 && k > 0 && rel < 1.0 / 72057594037927936.0) terms = k;  // 2^-56
    }
  }
};

/// Sum_k c_k x^k by Horner with the compile-time coefficients above.
template <typename S, int Offset, bool DerivativeForm>
S series(S x) {
  static constexpr SeriesCoefficients<Offset, DerivativeForm> coefficients{};
  static_assert(coefficients.terms > 0, "series does not converge fast enough at the threshold");
  S result = S(coefficients.c[coefficients.terms - 1]);
  for (int k = coefficients.terms - 2; k >= 0; --k) result = result * x + S(coefficients.c[k]);
  return result;
}

/// cos b, f and g of b >= 0 (sin b = f b).
template <typename S>
CCR_ALWAYS_INLINE ArcValues<S> arc_values(S b) {
  const S half = b / S(2);
  S sh, ch;
  sincos(half, sh, ch);
  const S shb = select(half > S(0), sh / half, S(1));  // sin(b/2) / (b/2)
  return {S(1) - S(2) * sh * sh, shb * ch, S(0.5) * shb * shb};
}

/// c2 = (b - sin b) / b^3 from b and its ArcValues (lanes: the series only where a lane needs it).
template <typename S>
S arc_c2(S b, const ArcValues<S>& a) {
  return blend_where(
      b < series_threshold<S>(), [&] { return series<S, 3, false>(b * b); }, [&] { return (S(1) - a.f) / (b * b); });
}

/// dg = (f - 2 g) / b^2 from b and its ArcValues.
template <typename S>
S arc_dg(S b, const ArcValues<S>& a) {
  return blend_where(
      b < series_threshold<S>(), [&] { return series<S, 4, true>(b * b); },
      [&] { return (a.f - S(2) * a.g) / (b * b); });
}

/// The derivative functions added to b's ArcValues.
template <typename S>
ArcFunctions<S> arc_functions(S b, const ArcValues<S>& values) {
  ArcFunctions<S> a;
  static_cast<ArcValues<S>&>(a) = values;
  a.c2 = arc_c2(b, values);
  a.df = a.c2 - a.g;
  a.dg = arc_dg(b, values);
  return a;
}

/// All arc functions of b >= 0.
template <typename S>
ArcFunctions<S> arc_functions(S b) {
  return arc_functions(b, arc_values(b));
}

}  // namespace detail
}  // namespace ccr
