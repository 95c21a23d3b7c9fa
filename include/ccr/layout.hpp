#pragma once
/// \file layout.hpp
/// How the chain's kernels see the sections of a model: all of one kind, known at compile
/// time (Uniform<C>: offsets and loop bounds constant for fixed N, no dispatch), or of
/// several kinds (Mixed: the kind of each section chosen at run time, one switch per
/// section and kernel). dispatch_layout picks one for a model; every per-step kernel is
/// written once against both.

#include "ccr/model.hpp"

namespace ccr {

/// Every section of kind C.
template <Chart C>
struct Uniform {
  static constexpr int kDof = SectionKind<C>::kDof;
  /// The joint count for N sections at compile time (Dynamic for N = Dynamic).
  template <int N>
  static constexpr int joints() {
    return N == Dynamic ? Dynamic : kDof * N;
  }
  /// Index in q of section i's first variable.
  template <typename M>
  static CCR_ALWAYS_INLINE int offset(const M&, int i) {
    return i * kDof;
  }
  /// f(SectionKind<C>{}) for section i.
  template <typename M, typename F>
  static CCR_ALWAYS_INLINE void visit(const M&, int, F&& f) {
    f(SectionKind<C>{});
  }
};

/// Sections of several kinds.
struct Mixed {
  template <int N>
  static constexpr int joints() {
    return Dynamic;
  }
  template <typename M>
  static CCR_ALWAYS_INLINE int offset(const M& model, int i) {
    return model.offsets[i];
  }
  /// f(SectionKind<C>{}) for C the kind of section i.
  template <typename M, typename F>
  static CCR_ALWAYS_INLINE void visit(const M& model, int i, F&& f) {
    dispatch_chart(model.charts[i], 0, [&](auto c) {
      f(SectionKind<decltype(c)::value>{});
      return 0;
    });
  }
};

/// True when CCR_ENABLED_CHARTS leaves one chart only: no model is then mixed, and the
/// Mixed code is never instantiated (a firmware's image holds one copy of each kernel).
constexpr bool one_chart_enabled() {
  int count = 0;
  for (const Chart c : kCharts) count += chart_enabled(c) ? 1 : 0;
  return count == 1;
}

/// f(Uniform<C>{}) when every section of model is of kind C and N is fixed, else
/// f(Mixed{}). A Dynamic model always takes Mixed: its sizes are run-time values anyway, so
/// a copy of every kernel per kind would buy only constant offsets and no per-section
/// switch (docs/benchmarks.md: clik_step with --size dynamic), for one copy instead of one per
/// chart in every unit that instantiates it (ccr_io's runs, pyccr, the tests).
template <typename S, int N, typename R, typename F>
R dispatch_layout(const Model<S, N>& model, R fallback, F&& f) {
  if constexpr (N == Dynamic && !one_chart_enabled()) {
    static_cast<void>(fallback);
    return f(Mixed{});
  } else {
    if constexpr (!one_chart_enabled()) {
      if (model.mixed) return f(Mixed{});
    }
    return dispatch_chart(model.chart, fallback, [&](auto c) { return f(Uniform<decltype(c)::value>{}); });
  }
}

/// f(i, SectionKind<C>{}) for every section i, C its kind: one dispatch for a robot of one
/// kind (dispatch_layout), one per section for a mixed one.
template <typename S, int N, typename F>
void for_each_section(const Model<S, N>& model, F&& f) {
  dispatch_layout(model, 0, [&](auto layout) {
    using L = decltype(layout);
    for (int i = 0; i < model.n; ++i) L::visit(model, i, [&](auto kind) { f(i, kind); });
    return 0;
  });
}

}  // namespace ccr
