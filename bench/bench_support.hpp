#pragma once
/// \file bench_support.hpp
/// What ccr_bench's translation units share: the options, the result of one case, the
/// fixture (a model and 64 bent configurations), the timer, and run_case, which each
/// bench_instance.cpp instantiates for one scalar and one section count, so that every
/// instantiation is compiled the way a user's translation unit would compile it.

#include <ccr/ccr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace ccr_bench {

struct Config {
  std::string case_name;  // empty: every case
  int sections = 0;       // 0: every count
  std::string scalar;     // empty: double and float
  std::string size;       // empty: fixed and dynamic
  std::string chart;      // empty: every chart
  long iters = 0;         // > 0: untimed run of one case
  std::string format = "table";
  int samples = 2000;
  int threads = 0;        // batch cases: threads (0: 1 and 2)
  std::string isa;        // batch cases: automatic, baseline or avx2 (empty: automatic, and baseline
                          // where it differs)
};

struct Result {
  std::string case_name, scalar, size, chart;
  int sections = 0;
  double mean_ns = 0, p50_ns = 0, p99_ns = 0, max_ns = 0;
  int batch = 1;
  int threads = 0;  // batch cases: the threads used
  // Solver cases: the largest evaluation and solve counts of any step, the solver's bounds
  // (max_evaluations_per_step, max_solves_per_step) and the steps that reached a cap.
  int max_evaluations = 0, max_solves = 0, bound_evaluations = 0, bound_solves = 0;
  long capped_steps = 0;
};

/// Keeps a value alive so the optimiser cannot drop the computation.
template <typename T>
void keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

/// The kinds of a benchmark robot's sections: all of one chart, or mixed (section i of
/// kMixedCycle[i % 3]: paper, inextensible, exponential), which the kernels run through their
/// per-section dispatch (layout.hpp's Mixed) even at fixed N.
struct Kinds {
  static constexpr ccr::Chart kMixedCycle[3] = {ccr::Chart::paper, ccr::Chart::inextensible, ccr::Chart::exponential};
  ccr::Chart chart = ccr::Chart::paper;
  bool mixed = false;
  ccr::Chart of(int i) const { return mixed ? kMixedCycle[i % 3] : chart; }
  /// True for a robot all of chart c.
  bool all(ccr::Chart c) const { return !mixed && chart == c; }
};

/// "paper", "inextensible", "exponential" or "mixed".
inline Kinds parse_kinds(const std::string& name) {
  Kinds k;
  if (name == "inextensible") k.chart = ccr::Chart::inextensible;
  if (name == "exponential") k.chart = ccr::Chart::exponential;
  k.mixed = name == "mixed";
  return k;
}

/// A moderately bent configuration of section i in the chart (absolute angles).
template <typename S>
void bent_section(ccr::Chart chart, int i, S L, std::mt19937& rng, S* q) {
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  const S beta = S(0.4 + 0.2 * std::sin(i) + jitter(rng));
  const S theta = S(0.7 * i + jitter(rng));
  switch (chart) {
    case ccr::Chart::paper:
      q[0] = beta / L;
      q[1] = beta;
      q[2] = theta;
      break;
    case ccr::Chart::inextensible:
      q[0] = beta;
      q[1] = theta;
      break;
    default:
      q[0] = beta * std::cos(theta);
      q[1] = beta * std::sin(theta);
      break;
  }
}

template <typename S, int N>
struct Fixture {
  ccr::Model<S, N> model;
  std::vector<ccr::JointVector<S, N>> configs;

  Fixture(int n, Kinds kinds) {
    ccr::RobotSpec<S> spec;
    for (int i = 0; i < n; ++i) spec.lengths.push_back(S(0.3 + 0.1 * (i % 3)));
    spec.chart = kinds.of(0);
    if (kinds.mixed)
      for (int i = 0; i < n; ++i) spec.section_charts.push_back(kinds.of(i));
    spec.angles = ccr::AngleConvention::absolute;
    spec.cables = ccr::paper_cables<S>(n, S(0.01));
    spec.shared_holes = true;
    const ccr::BuildResult built = ccr::make_model(spec, model);
    if (built.status != ccr::Status::ok) {
      std::fprintf(stderr, "ccr_bench: %s\n", built.message.c_str());
      std::exit(2);
    }
    std::mt19937 rng(7);
    for (int k = 0; k < 64; ++k) {
      ccr::JointVector<S, N> q(model.dof());
      for (int i = 0; i < n; ++i) bent_section<S>(kinds.of(i), i, model.lengths[i], rng, q.data() + model.offset(i));
      configs.push_back(q);
    }
  }
};

/// Times `call(k)` in batches of `batch` calls; per-call statistics of the batches.
template <typename Call>
Result time_calls(Call&& call, int samples, int batch) {
  std::vector<double> per_call(static_cast<std::size_t>(samples));
  for (int warm = 0; warm < samples / 10 * batch; ++warm) call(warm);
  long k = 0;
  for (int s = 0; s < samples; ++s) {
    const auto start = std::chrono::steady_clock::now();
    for (int b = 0; b < batch; ++b) call(k++);
    const auto stop = std::chrono::steady_clock::now();
    per_call[static_cast<std::size_t>(s)] = std::chrono::duration<double, std::nano>(stop - start).count() / batch;
  }
  std::vector<double> sorted = per_call;
  std::sort(sorted.begin(), sorted.end());
  Result r;
  double sum = 0;
  for (double v : per_call) sum += v;
  r.mean_ns = sum / samples;
  r.p50_ns = sorted[sorted.size() / 2];
  r.p99_ns = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
  r.max_ns = sorted.back();
  r.batch = batch;
  return r;
}

/// Runs (cfg.iters > 0) or times (into out) the case `name` for n sections in `chart` with
/// scalar S and compile-time size N; false when that combination is not built. Defined in
/// bench_cases.hpp, instantiated once per translation unit by bench_instance.cpp.
template <typename S, int N>
bool run_case(const std::string& name, int n, Kinds kinds, const Config& cfg, Result& out);

}  // namespace ccr_bench
