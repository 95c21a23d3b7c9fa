#pragma once
/// \file plain_check.hpp
/// The checks of the plain-main programs of tests/realtime (no Catch2: they are built with
/// their own definitions): check() prints a failure under the program's name and counts it;
/// main returns finish()'s exit code.

#include <cstdio>

namespace plain_check {

inline const char* program = "realtime";
inline int failures = 0;

inline void check(bool ok, const char* what) {
  if (!ok) {
    std::printf("%s: FAILED: %s\n", program, what);
    ++failures;
  }
}

/// 1 after a failure, else 0 with "<program>: ok".
inline int finish() {
  if (failures != 0) return 1;
  std::printf("%s: ok\n", program);
  return 0;
}

}  // namespace plain_check
