#pragma once
/// \file detail/config.hpp
/// Build-time configuration: the charts compiled in, and inlining and unrolling hints for
/// the per-step kernels.

/// The bit of CCR_ENABLED_CHARTS of one kind of section (ccr::Chart; bit k = the
/// enumerator of value k, the registry CCR_SECTION_KINDS in ccr/chart.hpp), e.g.
/// CCR_CHART(paper). Expands to a C++ constant: test a mask with static_assert or if
/// constexpr (ccr::chart_enabled), not with #if.
#define CCR_CHART(kind) (1u << static_cast<unsigned>(::ccr::Chart::kind))

/// The charts compiled into the per-step code (dispatch_chart), an OR of CCR_CHART bits;
/// every registered kind by default. A firmware that uses one chart defines, e.g.,
/// -DCCR_ENABLED_CHARTS='CCR_CHART(paper)': the other charts' kinematics and solver are
/// then never instantiated, and make_model refuses them (docs/embedded.md).
#ifndef CCR_ENABLED_CHARTS
#define CCR_ENABLED_CHARTS (::ccr::kAllChartBits)
#endif

/// CCR_CABLE_TRAVEL 0 leaves the cable-travel limit (limits.cable_travel: the projection of
/// cable_travel.hpp, its limit push and its active-set rows) out of the build: make_model
/// refuses a finite cable_travel with a message naming the switch, and the solver's travel
/// code is never reached, so it is not linked. 1 (the default): compiled in. A firmware whose
/// cables have no travel limit sets it to 0 (examples/cortex_m: 5.6 KiB of the Cortex-M4F
/// image, docs/embedded.md). A preprocessor number; ccr::kCableTravel is its C++ constant.
#ifndef CCR_CABLE_TRAVEL
#define CCR_CABLE_TRAVEL 1
#endif
namespace ccr {
/// True when the cable-travel limit is compiled in (CCR_CABLE_TRAVEL).
inline constexpr bool kCableTravel = (CCR_CABLE_TRAVEL) != 0;
}  // namespace ccr

/// CCR_NO_FORCED_INLINE (define it before including ccr) turns CCR_ALWAYS_INLINE and
/// CCR_FLATTEN below into plain `inline` and nothing: the same results on targets without
/// FMA contraction (x86-64 SSE2), slower code, and a third of the compile time and two
/// thirds of the memory of a test unit (the tests and the sanitizer builds use it:
/// docs/testing.md). ccr_sim, the benchmarks, pyccr and the firmware keep the forcing.
///
/// Forces inlining of a small per-section kernel into its loop, so that its values stay in
/// registers instead of being spilled around a call.
#if defined(CCR_NO_FORCED_INLINE)
#define CCR_ALWAYS_INLINE inline
#elif defined(__GNUC__) || defined(__clang__)
#define CCR_ALWAYS_INLINE inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define CCR_ALWAYS_INLINE __forceinline
#else
#define CCR_ALWAYS_INLINE inline
#endif

/// Keeps a rarely taken path (e.g. a library fallback) out of line, so that it does not
/// crowd the registers of the hot path.
#if defined(__GNUC__) || defined(__clang__)
#define CCR_NOINLINE __attribute__((noinline, cold))
#elif defined(_MSC_VER)
#define CCR_NOINLINE __declspec(noinline)
#else
#define CCR_NOINLINE
#endif

/// Unrolls the following loop over sections by 4 (GCC; ignored elsewhere). For a fixed
/// N <= 4 the loop disappears, so the section index and its base-frame choice are constants.
#if defined(__GNUC__) && !defined(__clang__)
#define CCR_UNROLL_SECTIONS _Pragma("GCC unroll 4")
#else
#define CCR_UNROLL_SECTIONS
#endif

/// Inlines every call inside the function (GCC, Clang): the per-step kernels are made of
/// many small Eigen operations, and in a translation unit with many instantiations (a
/// binding module, a benchmark) GCC's unit-growth limits otherwise leave some of them as
/// calls, which costs far more than their arithmetic.
#if defined(CCR_NO_FORCED_INLINE)
#define CCR_FLATTEN
#elif defined(__GNUC__) || defined(__clang__)
#define CCR_FLATTEN __attribute__((flatten))
#else
#define CCR_FLATTEN
#endif
