#pragma once
/// \file detail/arc_functions.hpp
/// The even functions of the bending angle b that constant-curvature kinematics
/// is made of, exact to round-off at and near b = 0 (a Taylor series in b^2
/// below a threshold, closed forms with no cancellation-prone division above).

#include <cmath>

#include "ccr/detail/sincos.hpp"

namespace ccr {
namespace detail {

/// Values at one bending angle b >= 0.
template <typename S>
struct ArcFunctions {
  S sin_b;  ///< sin b
  S cos_b;  ///< cos b
  S f;      ///< sin(b) / b
  S g;      ///< (1 - cos b) / b^2
  S c2;     ///< (b - sin b) / b^3
  S df;     ///< f'(b) / b = (b cos b - sin b) / b^3
  S dg;     ///< g'(b) / b = (b sin b - 2 (1 - cos b)) / b^4
};

/// Below this b the series are used (9 terms: truncation < 1e-17 relative).
template <typename S>
constexpr S series_threshold() {
  return S(0.5);
}

/// Taylor coefficients in x = b^2, computed at compile time: c_k = (-1)^k / (2k + Offset)!
/// (value form) or (-1)^(k+1) (2k + 2) / (2k + Offset)! (derivative form), k = 0..8.
template <int Offset, bool DerivativeForm>
struct SeriesCoefficients {
  static constexpr int kTerms = 9;
  double c[kTerms] = {};
  constexpr SeriesCoefficients() {
    for (int k = 0; k < kTerms; ++k) {
      double factorial = 1.0;
      for (int j = 2; j <= 2 * k + Offset; ++j) factorial *= j;
      c[k] = (k % 2 == 0 ? 1.0 : -1.0) / factorial;
      if (DerivativeForm) c[k] *= -(2.0 * k + 2.0);
    }
  }
};

/// Sum_k c_k x^k by Horner with the compile-time coefficients above.
template <typename S, int Offset, bool DerivativeForm>
S series(S x) {
  static constexpr SeriesCoefficients<Offset, DerivativeForm> coefficients{};
  S result = S(coefficients.c[SeriesCoefficients<Offset, DerivativeForm>::kTerms - 1]);
  for (int k = SeriesCoefficients<Offset, DerivativeForm>::kTerms - 2; k >= 0; --k)
    result = result * x + S(coefficients.c[k]);
  return result;
}

/// All arc functions of b (b >= 0; b2 = b * b).
template <typename S>
ArcFunctions<S> arc_functions(S b, S b2) {
  ArcFunctions<S> a;
  const S half = b / S(2);
  S sh, ch;
  sincos(half, sh, ch);
  a.sin_b = S(2) * sh * ch;
  a.cos_b = S(1) - S(2) * sh * sh;
  if (b < series_threshold<S>()) {
    a.f = series<S, 1, false>(b2);
    a.g = series<S, 2, false>(b2);
    a.c2 = series<S, 3, false>(b2);
    a.df = series<S, 3, true>(b2);
    a.dg = series<S, 4, true>(b2);
  } else {
    const S inv_b2 = S(1) / b2;
    const S shb = sh / half;  // sin(b/2) / (b/2)
    a.f = shb * ch;
    a.g = S(0.5) * shb * shb;
    a.c2 = (S(1) - a.f) * inv_b2;
    a.df = (a.cos_b - a.f) * inv_b2;
    a.dg = (a.f - S(2) * a.g) * inv_b2;
  }
  return a;
}

}  // namespace detail
}  // namespace ccr
