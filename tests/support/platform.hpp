#pragma once
/// \file platform.hpp
/// What the tests adapt to the machine they run on: the sample counts of the expensive
/// references (scaled by CCR_SWEEP_SCALE: the aarch64 stage
/// under qemu-aarch64 0.1, where long double is IEEE quad in software), and whether the
/// compiler may fuse a * b + c into one rounding (which changes results that are exact with
/// separate roundings).

#include <cstdlib>

namespace ccr_test {

/// CCR_SWEEP_SCALE when set (a positive factor), else 1.
inline double sweep_scale() {
  const char* scale = std::getenv("CCR_SWEEP_SCALE");
  return scale != nullptr && *scale != '\0' ? std::atof(scale) : 1.0;
}

/// count scaled by sweep_scale(), at least 1.
inline long scaled_count(long count) {
  const long n = static_cast<long>(static_cast<double>(count) * sweep_scale());
  return n < 1 ? 1 : n;
}

/// True where the compiler has a fused multiply-add to contract a * b + c into (GCC and
/// Clang define __FP_FAST_FMA then: aarch64, x86-64 with -mfma or -march=haswell and
/// later). GCC contracts by default (-ffp-contract=fast), so an expression such as
/// c s - s c, exactly 0 with two roundings, leaves the rounding error of one product.
#if defined(__FP_FAST_FMA)
inline constexpr bool kMayContract = true;
#else
inline constexpr bool kMayContract = false;
#endif

}  // namespace ccr_test
