#pragma once
/// \file status.hpp
/// The one status code of the whole library, returned by every per-step call.

#include <cstdint>

namespace ccr {

/// Outcome of a call. Ordered by severity: a combined result keeps the most severe.
enum class Status : std::uint8_t {
  ok = 0,         ///< The call did what was asked.
  limit_active,   ///< Result valid, but a limit (bending, curvature, arc length, cable travel, r kappa < 1) is active.
  near_singular,  ///< Result valid, but the chart or the task is close to a singular configuration.
  unreachable,    ///< The target lies beyond reach: the error stopped decreasing.
  invalid_input,  ///< NaN or Inf, a wrong size, a bad option, or a configuration outside the chart.
};

/// The enumerator's name, e.g. "limit_active".
constexpr const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::limit_active: return "limit_active";
    case Status::near_singular: return "near_singular";
    case Status::unreachable: return "unreachable";
    case Status::invalid_input: return "invalid_input";
  }
  return "unknown";
}

/// The more severe of two statuses.
constexpr Status worst(Status a, Status b) noexcept { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }

}  // namespace ccr
