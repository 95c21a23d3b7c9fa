#pragma once
/// \file chart.hpp
/// Charts (the joint variables of a section) and angle conventions.
///
/// Internally every section is described by its natural coordinates
/// xi = (s, u, v): arc length s [m] and the bending rotation vector
/// (u, v) = beta (cos theta, sin theta) [rad], theta the absolute,
/// torsion-free orientation angle. A chart maps its joint variables to xi.

#include <type_traits>

#include "ccr/detail/config.hpp"

namespace ccr {

/// The joint variables of each section.
enum class Chart {
  paper,                   ///< (kappa [1/m], beta [rad], theta [rad]), arc length s = beta / kappa free (eq. 12). Singular at straight.
  inextensible,            ///< (beta [rad], theta [rad]), arc length fixed at L0. The theta column vanishes at straight.
  exponential,             ///< (u, v) = beta (cos theta, sin theta) [rad], arc length fixed at L0. Regular everywhere.
  exponential_extensible,  ///< (u [rad], v [rad], s [m]): exponential with a free arc length. Regular for s > 0.
};

/// How the orientation angles theta of the theta charts are written.
enum class AngleConvention {
  absolute,  ///< theta_i is the torsion-free angle of section i (physical; the default).
  relative,  ///< theta_i is the paper's increment: the absolute angle is theta_1 + ... + theta_i (eqs. 8-11).
};

/// Joint variables per section.
constexpr int dof_per_section(Chart chart) {
  return (chart == Chart::paper || chart == Chart::exponential_extensible) ? 3 : 2;
}

/// True when the chart has an orientation angle theta (so the angle convention applies).
constexpr bool has_theta(Chart chart) { return chart == Chart::paper || chart == Chart::inextensible; }

/// True when the arc length is a joint variable.
constexpr bool is_extensible(Chart chart) {
  return chart == Chart::paper || chart == Chart::exponential_extensible;
}

/// True when the chart is compiled into this build (CCR_ENABLED_CHARTS, ccr/detail/config.hpp).
constexpr bool chart_enabled(Chart chart) { return (((CCR_ENABLED_CHARTS) >> static_cast<int>(chart)) & 1) != 0; }
static_assert(((CCR_ENABLED_CHARTS) & 0xF) != 0 && ((CCR_ENABLED_CHARTS) & ~0xF) == 0,
              "CCR_ENABLED_CHARTS: an OR of CCR_CHART_* bits, at least one");

namespace detail {
/// f(integral_constant<Chart, C>) when C is compiled in, else fallback (f is then never instantiated for C).
template <Chart C, typename R, typename F>
R call_for_chart(R fallback, F& f) {
  if constexpr (chart_enabled(C)) {
    return f(std::integral_constant<Chart, C>{});
  } else {
    return fallback;
  }
}
}  // namespace detail

/// Calls f(std::integral_constant<Chart, C>{}) for C the run-time chart, so that f can run
/// code compiled for that chart (sizes and loop bounds known); fallback for a value outside
/// the enum or a chart left out of CCR_ENABLED_CHARTS. The one place where the run-time
/// chart becomes a compile-time one.
template <typename R, typename F>
R dispatch_chart(Chart chart, R fallback, F&& f) {
  switch (chart) {
    case Chart::paper: return detail::call_for_chart<Chart::paper>(fallback, f);
    case Chart::inextensible: return detail::call_for_chart<Chart::inextensible>(fallback, f);
    case Chart::exponential: return detail::call_for_chart<Chart::exponential>(fallback, f);
    case Chart::exponential_extensible: return detail::call_for_chart<Chart::exponential_extensible>(fallback, f);
  }
  return fallback;
}

/// Name as used in scenario files and Python ("paper", "inextensible", ...).
constexpr const char* to_string(Chart chart) {
  switch (chart) {
    case Chart::paper: return "paper";
    case Chart::inextensible: return "inextensible";
    case Chart::exponential: return "exponential";
    case Chart::exponential_extensible: return "exponential_extensible";
  }
  return "unknown";
}

/// Name as used in scenario files and Python ("absolute" or "relative").
constexpr const char* to_string(AngleConvention angles) {
  return angles == AngleConvention::absolute ? "absolute" : "relative";
}

}  // namespace ccr
