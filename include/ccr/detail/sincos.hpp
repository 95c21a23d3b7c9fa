#pragma once
/// \file detail/sincos.hpp
/// sin and cos of one angle in one call, without a library call for the angles
/// kinematics meets (|x| <= 2^19 pi/2): Cody-Waite reduction by pi/2 in three parts,
/// then fdlibm's minimax kernels on [-pi/4, pi/4] (error below 1 ulp of the kernel,
/// about 1-2 ulp overall). Larger or non-finite arguments fall back to std::sin/cos.
/// float is computed in double and rounded.

#include <cmath>

#include "ccr/detail/config.hpp"

namespace ccr {
namespace detail {

/// sin and cos of one angle, returned in registers.
struct SinCos {
  double s;
  double c;
};

/// sin(r), cos(r) for |r| <= pi/4 (fdlibm __kernel_sin / __kernel_cos coefficients).
CCR_ALWAYS_INLINE SinCos sincos_kernel(double r) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = r * r;
  const double ps = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const double pc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  // cos r = 1 - z/2 + z pc, summed so that the rounding of 1 - z/2 is recovered (fdlibm's w trick).
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return {r + r * z * (S1 + z * ps), w + (((1.0 - w) - hz) + z * pc)};
}

/// The library functions, for arguments beyond the exact reduction or not finite.
CCR_NOINLINE inline SinCos sincos_libm(double x) { return {std::sin(x), std::cos(x)}; }

/// sin(x) and cos(x).
CCR_ALWAYS_INLINE SinCos sin_cos(double x) {
  if (std::abs(x) <= 0.785398163397448279) return sincos_kernel(x);  // pi/4 (rounded down): no reduction
  constexpr double kLimit = 823549.6644;  // 2^19 pi/2: the three-part reduction is exact below
  if (!(std::abs(x) <= kLimit)) return sincos_libm(x);
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;   // the rest
  // Round to nearest by the 1.5 * 2^52 trick (exact for |x 2/pi| < 2^51; no libm call).
  constexpr double kRound = 6755399441055744.0;
  const double n = (x * kTwoOverPi + kRound) - kRound;
  const SinCos k = sincos_kernel(((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_3);
  switch (static_cast<long>(n) & 3) {
    case 0: return k;
    case 1: return {k.c, -k.s};
    case 2: return {-k.s, -k.c};
    default: return {-k.c, k.s};
  }
}

/// s = sin(x), c = cos(x).
CCR_ALWAYS_INLINE void sincos(double x, double& s, double& c) {
  const SinCos r = sin_cos(x);
  s = r.s;
  c = r.c;
}

/// float: computed in double, then rounded.
inline void sincos(float x, float& s, float& c) {
  double sd, cd;
  sincos(static_cast<double>(x), sd, cd);
  s = static_cast<float>(sd);
  c = static_cast<float>(cd);
}

/// Any other scalar (e.g. long double, autodiff types): the standard functions.
template <typename S>
void sincos(S x, S& s, S& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}

}  // namespace detail
}  // namespace ccr
