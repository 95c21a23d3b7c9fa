#pragma once
/// \file detail/sincos.hpp
/// sin and cos of one angle in one call, without a library call for the angles
/// kinematics meets (|x| <= 2^19 pi/2): Cody-Waite reduction by pi/2 in four parts,
/// then fdlibm's minimax kernels on [-pi/4, pi/4]: within 1 ulp of the exact values there
/// and 2 ulp after the reduction (tests/test_sincos.cpp measures it). Larger or non-finite
/// arguments fall back to std::sin/cos. float has its own single-precision kernel. With
/// SSE2 the sine and cosine polynomials are evaluated side by side in the two lanes of one
/// register (the same operations, so the same results, in half the instructions).

#include <cmath>

// CCR_SINCOS_HAVE_SSE2: the SSE2 kernel is compiled (x86). CCR_SINCOS_SSE2: sin_cos uses it,
// unless CCR_SINCOS_PORTABLE is defined, which selects the portable scalar kernel (the one
// every other target compiles) on x86 too; tests/test_portability.cpp compares the two.
#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#include <emmintrin.h>
#define CCR_SINCOS_HAVE_SSE2 1
#if !defined(CCR_SINCOS_PORTABLE)
#define CCR_SINCOS_SSE2 1
#endif
#endif

#include "ccr/detail/config.hpp"

namespace ccr {
namespace detail {

/// sin and cos of one angle, returned in registers.
struct SinCos {
  double s;
  double c;
};

/// The kernel's coefficients (fdlibm __kernel_sin / __kernel_cos) and the reduction's constants.
namespace sincos_constants {
constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                 S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                 S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                 C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                 C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
constexpr double kPiOver4 = 0.785398163397448279;         // rounded down: no reduction up to here
constexpr double kLimit = 823549.6644;                    // 2^19 pi/2: n kPio2_1..3 are exact below
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
// pi/2 in four parts (fdlibm's pio2_1, pio2_2, pio2_3: 33 bits each, then the tail pio2_3t):
// without the tail, pi/2 has 99 bits and sin near k pi (cos near k pi + pi/2) loses up to
// ~10^4 ulp (tests/test_sincos.cpp).
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kPio2_3t = 8.47842766036889956997e-32;
constexpr double kRound = 6755399441055744.0;             // 1.5 * 2^52: x + kRound - kRound rounds x to an integer
}  // namespace sincos_constants

/// The kernel's polynomials ps = S1 + z (S2 + ... + z S6) and pc = z (C1 + z (C2 + ... + z C6)),
/// both by Horner, one after the other: the portable version.
CCR_ALWAYS_INLINE void sincos_polynomials_scalar(double z, double& ps, double& pc) {
  using namespace sincos_constants;
  ps = S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6))));
  pc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
}

#if defined(CCR_SINCOS_HAVE_SSE2)
/// The same polynomials side by side in the two lanes of one SSE2 register: the same
/// operations in the same order, so the same results (where the scalar version is not
/// contracted into fused multiply-adds), in half the instructions.
CCR_ALWAYS_INLINE void sincos_polynomials_sse2(double z, double& ps, double& pc) {
  using namespace sincos_constants;
  struct alignas(16) Pair {
    double s, c;
  };
  static constexpr Pair k[] = {{S6, C6}, {S5, C5}, {S4, C4}, {S3, C3}, {S2, C2}, {S1, C1}};
  const __m128d zz = _mm_set1_pd(z);
  __m128d p = _mm_load_pd(&k[0].s);
  for (int i = 1; i < 6; ++i) p = _mm_add_pd(_mm_load_pd(&k[i].s), _mm_mul_pd(zz, p));
  ps = _mm_cvtsd_f64(p);
  pc = z * _mm_cvtsd_f64(_mm_unpackhi_pd(p, p));
}
#endif

/// Whether sin_cos uses the SSE2 polynomials by default (CCR_SINCOS_SSE2).
#if defined(CCR_SINCOS_SSE2)
inline constexpr bool kSincosSse2 = true;
#else
inline constexpr bool kSincosSse2 = false;
#endif

/// sin(r), cos(r) for |r| <= pi/4 (fdlibm's kernels); Sse2 picks the polynomials' version.
template <bool Sse2 = kSincosSse2>
CCR_ALWAYS_INLINE SinCos sincos_kernel(double r) {
  const double z = r * r;
  double ps, pc;
#if defined(CCR_SINCOS_HAVE_SSE2)
  if constexpr (Sse2) {
    sincos_polynomials_sse2(z, ps, pc);
  } else {
    sincos_polynomials_scalar(z, ps, pc);
  }
#else
  static_assert(!Sse2, "the SSE2 kernel needs SSE2");
  sincos_polynomials_scalar(z, ps, pc);
#endif
  // cos r = 1 - z/2 + z pc, summed so that the rounding of 1 - z/2 is recovered (fdlibm's w trick).
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return {r + r * z * ps, w + (((1.0 - w) - hz) + z * pc)};
}

/// The library functions, for arguments beyond the exact reduction or not finite.
CCR_NOINLINE inline SinCos sincos_libm(double x) { return {std::sin(x), std::cos(x)}; }

/// sin(x) and cos(x); Sse2 picks the kernel's polynomials (tests compare the two).
template <bool Sse2 = kSincosSse2>
CCR_ALWAYS_INLINE SinCos sin_cos(double x) {
  using namespace sincos_constants;
  if (std::abs(x) <= kPiOver4) return sincos_kernel<Sse2>(x);
  if (!(std::abs(x) <= kLimit)) return sincos_libm(x);
  // Round to nearest by the 1.5 * 2^52 trick (exact for |x 2/pi| < 2^51; no libm call).
  const double n = (x * kTwoOverPi + kRound) - kRound;
  const SinCos k = sincos_kernel<Sse2>((((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_3) - n * kPio2_3t);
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

/// The single-precision kernel's coefficients (Cephes sinf / cosf, minimax on [-pi/4, pi/4])
/// and its reduction by pi/2 in four float parts: three of 11 bits (n P1, n P2 and n P3 are
/// exact for |n| < 2^13), then the tail, about 57 bits of pi/2 in all.
namespace sincos_constants_f {
constexpr float S1 = -1.6666654611e-1f, S2 = 8.3321608736e-3f, S3 = -1.9515295891e-4f;
constexpr float C1 = 4.166664568298827e-2f, C2 = -1.388731625493765e-3f, C3 = 2.443315711809948e-5f;
constexpr float kPiOver4 = 0.785398163f;
constexpr float kLimit = 8192.0f;  // beyond, the reduction is no longer exact: libm
constexpr float kTwoOverPi = 0.636619772f;
constexpr float kP1 = 1.5703125f, kP2 = 4.8375129699707031e-4f, kP3 = 7.5495336204767227e-8f;
constexpr float kP3t = 2.5633441516e-12f;
constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: x + kRound - kRound rounds x to an integer
}  // namespace sincos_constants_f

/// float: in single precision throughout, so that a single-precision FPU (the Cortex-M4F's)
/// computes it without a software double operation. Within 2 ulp of the correctly rounded
/// float value for |x| <= 8192 (tests/test_sincos.cpp measures it); beyond, or not finite,
/// std::sin / std::cos in float.
inline void sincos(float x, float& s, float& c) {
  using namespace sincos_constants_f;
  const float ax = std::abs(x);
  if (!(ax <= kLimit)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  float n = 0.0f, r = x;
  if (ax > kPiOver4) {
    n = (x * kTwoOverPi + kRound) - kRound;
    r = (((x - n * kP1) - n * kP2) - n * kP3) - n * kP3t;
  }
  const float z = r * r;
  const float ks = r + r * z * (S1 + z * (S2 + z * S3));
  const float kc = 1.0f - 0.5f * z + z * z * (C1 + z * (C2 + z * C3));
  switch (static_cast<long>(n) & 3) {
    case 0: s = ks; c = kc; break;
    case 1: s = kc; c = -ks; break;
    case 2: s = -ks; c = -kc; break;
    default: s = -kc; c = ks; break;
  }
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
