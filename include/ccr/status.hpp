#pragma once
/// \file status.hpp
/// The one status code of the whole library, returned by every per-step call.

#include <cstdint>

namespace ccr {

/// Outcome of a call. A combined result keeps the most severe (severity()); the numeric
/// codes (written in CSV files) never change, so a newer status may have a larger code
/// than a more severe one.
enum class Status : std::uint8_t {
  ok = 0,         ///< The call did what was asked.
  limit_active,   ///< Result valid, but a limit (bending, curvature, arc length, cable travel, r kappa < 1) is active.
  near_singular,  ///< Result valid, but the chart (straight in a theta chart) or the task (sigma_min below singular_threshold) is close to singular.
  unreachable,    ///< The target lies beyond reach: the error stays large while the robot cannot follow the command.
  invalid_input,  ///< NaN or Inf, a wrong size, a bad option, or a configuration outside the chart.
  cap_reached,    ///< Result valid and within the hard limits, but a loop of the step stopped at its cap (SolverOptions: active_set_passes, travel_sweeps), so a limit holds by a shortened or approximate step.
};

/// Number of Status values (codes 0 .. kStatusCount - 1).
inline constexpr int kStatusCount = 6;

/// The enumerator's name, e.g. "limit_active".
constexpr const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::limit_active: return "limit_active";
    case Status::near_singular: return "near_singular";
    case Status::unreachable: return "unreachable";
    case Status::invalid_input: return "invalid_input";
    case Status::cap_reached: return "cap_reached";
  }
  return "unknown";
}

/// Rank of a status, 0 (ok) to 5 (invalid_input): ok < limit_active < near_singular <
/// cap_reached < unreachable < invalid_input.
constexpr int severity(Status status) noexcept {
  // Codes 0..4 rank as they count; cap_reached (5) ranks between near_singular and
  // unreachable. Branch-free: it is used several times per solver step.
  const int code = static_cast<int>(status);
  return code + (code >= 3) - 3 * (code == 5);
}

/// The more severe of two statuses.
constexpr Status worst(Status a, Status b) noexcept { return severity(a) >= severity(b) ? a : b; }

}  // namespace ccr
