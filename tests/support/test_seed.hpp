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

/// Three draws of `dist` in the order x, y, z, as a `Vec(x, y, z)`. `Vec(d(rng), d(rng), d(rng))`
/// leaves the order of its draws to the compiler (GCC right to left, clang left to right),
/// so the same seed would give other vectors, and other test cases, under each.
template <class Vec, class Dist>
Vec draw3(Dist& dist, std::mt19937& rng) {
  const auto x = dist(rng);
  const auto y = dist(rng);
  const auto z = dist(rng);
  return Vec(x, y, z);
}

/// A generator seeded by test_seed(default_seed), announced as "[test] what: seed N".
inline std::mt19937 make_rng(const char* test, const char* what, unsigned default_seed) {
  const unsigned seed = test_seed(default_seed);
  std::printf("[%s] %s: seed %u (set CCR_TEST_SEED to change)\n", test, what, seed);
  return std::mt19937(seed);
}

}  // namespace ccr_test
