#pragma once
/// \file chart.hpp
/// Charts (the kinds of section, each with its own variables) and angle conventions.
///
/// Internally every section is described by its natural coordinates
/// xi = (s, u, v): arc length s [m] and the bending rotation vector
/// (u, v) = beta (cos theta, sin theta) [rad], theta the absolute,
/// torsion-free orientation angle. A chart maps its variables to xi; each chart is one
/// type, SectionKind<C> (sections/*.hpp), and dispatch_chart below is the one place that
/// maps the run-time value to it.

#include <type_traits>

#include "ccr/detail/config.hpp"

namespace ccr {

/// The kind of a section, by its variables.
enum class Chart {
  paper,                   ///< (kappa [1/m], beta [rad], theta [rad]), arc length s = beta / kappa free (eq. 12). Singular at straight.
  inextensible,            ///< (beta [rad], theta [rad]), arc length fixed at L0. The theta column vanishes at straight.
  exponential,             ///< (u, v) = beta (cos theta, sin theta) [rad], arc length fixed at L0. Regular everywhere.
  exponential_extensible,  ///< (u [rad], v [rad], s [m]): exponential with a free arc length. Regular for s > 0.
  planar,                  ///< (beta [rad]) in a fixed plane given by the model, arc length fixed at L0. Regular.
  planar_extensible,       ///< (beta [rad], s [m]) in a fixed plane, arc length free. Regular for s > 0.
};

/// Every chart, in the enum's order.
inline constexpr Chart kCharts[] = {Chart::paper,       Chart::inextensible, Chart::exponential, Chart::exponential_extensible,
                                    Chart::planar, Chart::planar_extensible};

/// How the orientation angles theta of the theta charts are written.
enum class AngleConvention {
  absolute,  ///< theta_i is the torsion-free angle of section i (physical; the default).
  relative,  ///< theta_i is the paper's increment: the absolute angle is theta_1 + ... + theta_i (eqs. 8-11).
};

/// True when the chart is compiled into this build (CCR_ENABLED_CHARTS, ccr/detail/config.hpp).
constexpr bool chart_enabled(Chart chart) { return (((CCR_ENABLED_CHARTS) >> static_cast<int>(chart)) & 1) != 0; }
static_assert(((CCR_ENABLED_CHARTS) & 0x3F) != 0 && ((CCR_ENABLED_CHARTS) & ~0x3F) == 0,
              "CCR_ENABLED_CHARTS: an OR of CCR_CHART_* bits, at least one");

namespace detail {
/// f(integral_constant<Chart, C>) when C is compiled in, else fallback (f is then never instantiated for C).
template <Chart C, typename R, typename F>
constexpr R call_for_chart(R fallback, F& f) {
  if constexpr (chart_enabled(C)) {
    return f(std::integral_constant<Chart, C>{});
  } else {
    return fallback;
  }
}

/// f(integral_constant<Chart, C>) for every chart, compiled in or not: for the kinds'
/// constant properties (names, variable counts; section_kinds.hpp), never for their code.
template <typename R, typename F>
constexpr R dispatch_every_chart(Chart chart, R fallback, F&& f) {
  switch (chart) {
    case Chart::paper: return f(std::integral_constant<Chart, Chart::paper>{});
    case Chart::inextensible: return f(std::integral_constant<Chart, Chart::inextensible>{});
    case Chart::exponential: return f(std::integral_constant<Chart, Chart::exponential>{});
    case Chart::exponential_extensible: return f(std::integral_constant<Chart, Chart::exponential_extensible>{});
    case Chart::planar: return f(std::integral_constant<Chart, Chart::planar>{});
    case Chart::planar_extensible: return f(std::integral_constant<Chart, Chart::planar_extensible>{});
  }
  return fallback;
}
}  // namespace detail

/// Calls f(std::integral_constant<Chart, C>{}) for C the run-time chart, so that f can run
/// code compiled for that chart (sizes and loop bounds known); fallback for a value outside
/// the enum or a chart left out of CCR_ENABLED_CHARTS. The one place where the run-time
/// chart becomes a compile-time one for code.
template <typename R, typename F>
constexpr R dispatch_chart(Chart chart, R fallback, F&& f) {
  switch (chart) {
    case Chart::paper: return detail::call_for_chart<Chart::paper>(fallback, f);
    case Chart::inextensible: return detail::call_for_chart<Chart::inextensible>(fallback, f);
    case Chart::exponential: return detail::call_for_chart<Chart::exponential>(fallback, f);
    case Chart::exponential_extensible: return detail::call_for_chart<Chart::exponential_extensible>(fallback, f);
    case Chart::planar: return detail::call_for_chart<Chart::planar>(fallback, f);
    case Chart::planar_extensible: return detail::call_for_chart<Chart::planar_extensible>(fallback, f);
  }
  return fallback;
}

/// Name as used in scenario files and Python ("absolute" or "relative").
constexpr const char* to_string(AngleConvention angles) {
  return angles == AngleConvention::absolute ? "absolute" : "relative";
}

}  // namespace ccr
