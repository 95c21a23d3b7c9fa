// libFuzzer target: arbitrary bytes -> the scenario parser (ccr::io::parse_scenario_text)
// and, from the input's "#set " lines, -> --set overrides (parse_override / apply_override).
// The harness (fuzz_harness.hpp) says what one input does. ccr::Error is the expected
// outcome of bad input; any other exception, a broken invariant, a crash, a sanitizer
// report or a hang (-timeout) is a failure.
//
// Built by tests/fuzz/CMakeLists.txt (CCR_BUILD_FUZZ=ON, clang) with
// -fsanitize=fuzzer,address,undefined, toml++ header-only and ccr_io's sources compiled
// in. Run by scripts/test_extra.sh; CCR_FUZZ_BASE_DIR overrides the folder that relative
// path.file entries resolve against (default: the repository's scenarios/).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <utility>

#include "fuzz_harness.hpp"

#ifndef CCR_FUZZ_SCENARIO_DIR
#define CCR_FUZZ_SCENARIO_DIR "scenarios"
#endif

namespace {

std::string g_base_dir = CCR_FUZZ_SCENARIO_DIR;

void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_scenario: FAILURE: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace

// toml_assert.hpp: a failed toml++ assertion is logged once per location and ignored,
// as in the NDEBUG build that ships (or aborts with CCR_FUZZ_STRICT_TOML_ASSERT=1).
void ccr_fuzz::toml_assert_failed(const char* expr, const char* file, int line) noexcept {
  static std::set<std::pair<std::string, int>> seen;
  static const bool strict = [] {
    const char* s = std::getenv("CCR_FUZZ_STRICT_TOML_ASSERT");
    return s && *s && *s != '0';
  }();
  if (strict) {
    std::fprintf(stderr, "fuzz_scenario: toml++ assertion failed: %s at %s:%d\n", expr, file, line);
    std::abort();
  }
  try {
    if (seen.insert({file, line}).second)
      std::fprintf(stderr, "fuzz_scenario: note: toml++ assertion '%s' failed at %s:%d (ignored, as in the NDEBUG build)\n",
                   expr, file, line);
  } catch (...) {
  }
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("CCR_FUZZ_BASE_DIR")) g_base_dir = dir;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ccr_fuzz::run_one(data, size, g_base_dir, fail);
  return 0;
}
