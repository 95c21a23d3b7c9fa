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

/// Calls f(std::integral_constant<Chart, C>{}) for C the run-time chart, so that f can run
/// code compiled for that chart (sizes and loop bounds known); fallback for a value outside
/// the enum. The one switch over the charts: everything else goes through it.
template <typename R, typename F>
constexpr R dispatch_chart(Chart chart, R fallback, F&& f) {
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

/// Name as used in scenario files and Python ("absolute" or "relative").
constexpr const char* to_string(AngleConvention angles) {
  return angles == AngleConvention::absolute ? "absolute" : "relative";
}

}  // namespace ccr
