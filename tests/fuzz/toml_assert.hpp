#pragma once
// Force-included (-include) into every source of the fuzzer, before toml++.
//
// toml++ 3.3's parser states some of its input expectations as assertions
// (TOML_ASSERT_ASSUME), and fuzzed input breaks them (e.g. `x = 1979-05-27Tm` in
// parse_time, see tests/fuzz/regressions/). In the library ccr_sim and pyccr really
// use (Debian's libtomlplusplus, built by GCC with NDEBUG) these assertions are
// no-ops and the parser goes on to report a parse_error. The fuzzer builds toml++
// without NDEBUG; this handler makes a failed toml++ assertion behave as in that
// build (log it once per location and go on) instead of aborting, so the fuzzer
// tests what ships. CCR_FUZZ_STRICT_TOML_ASSERT=1 makes it abort instead.
namespace ccr_fuzz {
void toml_assert_failed(const char* expr, const char* file, int line) noexcept;
}
#define TOML_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::ccr_fuzz::toml_assert_failed(#expr, __FILE__, __LINE__))
