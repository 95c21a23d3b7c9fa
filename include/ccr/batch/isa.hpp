#pragma once
/// \file batch/isa.hpp
/// The instruction sets the batch kernels are compiled for, and the one they run with.
///
/// A build for the x86-64 baseline (SSE2: packets of two doubles) with GCC or Clang also
/// compiles the batch kernels for AVX2 (packets of four, through the target attribute), and
/// a BatchEvaluator runs that variant where the processor and the operating system support
/// AVX2: the same operations in the same order on wider registers, so the same results bit
/// for bit. (FMA is not asked for, so no multiply and add is fused differently.) A build
/// with -mavx or more already has four lanes everywhere and nothing to choose; other
/// targets have their one variant.

// CCR_BATCH_AVX2_VARIANT: the batch kernels also have an AVX2 variant in this build.
// Define CCR_BATCH_NO_DISPATCH to compile the build's own variant only.
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__AVX__) && !defined(CCR_BATCH_NO_DISPATCH)
#define CCR_BATCH_AVX2_VARIANT 1
#endif

namespace ccr {

/// Which variant of the batch kernels an evaluator runs.
enum class BatchIsa {
  automatic,  ///< the widest variant this build has and this processor runs (the default)
  baseline,   ///< the build's own flags: kBatchLanes lanes (batch/lanes.hpp; SSE2 on baseline x86-64)
  avx2,       ///< four lanes of AVX2 (x86-64 builds without -mavx; falls back to baseline elsewhere)
};

/// "automatic", "baseline" or "avx2".
constexpr const char* to_string(BatchIsa isa) noexcept {
  switch (isa) {
    case BatchIsa::automatic: return "automatic";
    case BatchIsa::baseline: return "baseline";
    case BatchIsa::avx2: return "avx2";
  }
  return "unknown";
}

/// True if this build has the AVX2 variant and this processor (and its OS) runs AVX2.
inline bool batch_avx2_available() noexcept {
#if defined(CCR_BATCH_AVX2_VARIANT)
  static const bool available = [] {
    __builtin_cpu_init();  // (a static initializer may run before libgcc's own)
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
#else
  return false;
#endif
}

/// The variant a request gets here: automatic and avx2 give avx2 where batch_avx2_available(),
/// otherwise baseline.
inline BatchIsa resolve_batch_isa(BatchIsa requested) noexcept {
  return requested != BatchIsa::baseline && batch_avx2_available() ? BatchIsa::avx2 : BatchIsa::baseline;
}

}  // namespace ccr
