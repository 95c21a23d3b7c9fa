#pragma once
/// \file test_seed.hpp
/// The seed of the randomised tests: fixed by default (reproducible runs), overridden by
/// the environment variable CCR_TEST_SEED; every generator announces the seed it used.

#include <cstdio>
#include <cstdlib>
#include <random>

namespace ccr_test {

/// CCR_TEST_SEED when set and not empty, else default_seed.
inline unsigned test_seed(unsigned default_seed) {
  const char* env = std::getenv("CCR_TEST_SEED");
  if (env != nullptr && *env != '\0') return static_cast<unsigned>(std::strtoul(env, nullptr, 10));
  return default_seed;
}

/// A generator seeded by test_seed(default_seed), announced as "[test] what: seed N".
inline std::mt19937 make_rng(const char* test, const char* what, unsigned default_seed) {
  const unsigned seed = test_seed(default_seed);
  std::printf("[%s] %s: seed %u (set CCR_TEST_SEED to change)\n", test, what, seed);
  return std::mt19937(seed);
}

}  // namespace ccr_test
