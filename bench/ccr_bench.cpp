/// \file ccr_bench.cpp
/// Timings of ccr's per-step calls: mean, p50, p99 and worst case per call, with the
/// plain-Eigen baseline (baseline.hpp) in the same run.
///
///   ccr_bench                        every combination, as a table
///   ccr_bench --case clik_step --sections 3 --iters 100000
///                                    just that case K times, untimed (for callgrind:
///                                    instructions per call = difference of two K / their difference)
///
/// Cases: fk (forward kinematics), fk_jac (and the tip position Jacobian), cables (9 cable
/// lengths from computed kinematics), clik_step (one RK4 step, paper path for n = 3),
/// baseline_step (baseline.hpp's step, n = 3), clik_run (ClikSolver::run over 1 s of the
/// paper's robot and path, reported per step: the C++ side of pyccr's Solver.run).
///
/// Options: --case {fk, fk_jac, cables, clik_step, baseline_step, clik_run}, --sections N,
/// --scalar {double, float}, --size {fixed, dynamic}, --chart {paper, inextensible,
/// exponential}, --iters K, --format {table, csv, json}, --samples S (timed batches).

#include <ccr/ccr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "baseline.hpp"

namespace {

struct Config {
  std::string case_name;  // empty: every case
  int sections = 0;       // 0: every count
  std::string scalar;     // empty: double and float
  std::string size;       // empty: fixed and dynamic
  std::string chart;      // empty: every chart
  long iters = 0;         // > 0: untimed run of one case
  std::string format = "table";
  int samples = 2000;
};

struct Result {
  std::string case_name, scalar, size, chart;
  int sections = 0;
  double mean_ns = 0, p50_ns = 0, p99_ns = 0, max_ns = 0;
  int batch = 1;
};

/// Keeps a value alive so the optimiser cannot drop the computation.
template <typename T>
void keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

ccr::Chart parse_chart(const std::string& name) {
  if (name == "inextensible") return ccr::Chart::inextensible;
  if (name == "exponential") return ccr::Chart::exponential;
  return ccr::Chart::paper;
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

  Fixture(int n, ccr::Chart chart) {
    ccr::RobotSpec<S> spec;
    for (int i = 0; i < n; ++i) spec.lengths.push_back(S(0.3 + 0.1 * (i % 3)));
    spec.chart = chart;
    spec.angles = ccr::AngleConvention::absolute;
    spec.cables = ccr::paper_cables<S>(n, S(0.01));
    spec.shared_holes = true;
    const ccr::BuildResult built = ccr::make_model(spec, model);
    if (built.status != ccr::Status::ok) {
      std::fprintf(stderr, "ccr_bench: %s\n", built.message.c_str());
      std::exit(2);
    }
    std::mt19937 rng(7);
    const int d = model.dof_per_section();
    for (int k = 0; k < 64; ++k) {
      ccr::JointVector<S, N> q(model.dof());
      for (int i = 0; i < n; ++i) bent_section<S>(chart, i, model.lengths[i], rng, q.data() + i * d);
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

/// Runs (iters > 0) or times one case for one instantiation.
template <typename S, int N>
bool run_case(const std::string& name, int n, ccr::Chart chart, const Config& cfg, Result& out) {
  Fixture<S, N> fx(n, chart);
  const ccr::Model<S, N>& m = fx.model;
  const auto count = static_cast<long>(fx.configs.size());
  ccr::KinematicsData<S, N> kin(m);
  ccr::TipJacobian<S, N> J(3, m.dof());
  ccr::CableData<S, N> cables(m);
  const int batch = n <= 4 ? 16 : 4;

  if (name == "fk" || name == "fk_jac") {
    const bool jac = name == "fk_jac";
    auto call = [&](long k) {
      ccr::Status s = ccr::forward_kinematics(m, kin, fx.configs[static_cast<std::size_t>(k % count)]);
      if (jac) s = ccr::worst(s, ccr::tip_position_jacobian(m, kin, J));
      keep(s);
      keep(kin.op_tip);
    };
    if (cfg.iters > 0) {
      for (long k = 0; k < cfg.iters; ++k) call(k);
      return true;
    }
    out = time_calls(call, cfg.samples, batch);
    return true;
  }
  if (name == "cables") {
    // From computed kinematics workspaces: the cable router reuses their trigonometry.
    std::vector<ccr::KinematicsData<S, N>> computed(static_cast<std::size_t>(count), kin);
    for (long k = 0; k < count; ++k) ccr::forward_kinematics(m, computed[static_cast<std::size_t>(k)], fx.configs[static_cast<std::size_t>(k)]);
    auto call = [&](long k) {
      keep(ccr::cable_lengths(m, computed[static_cast<std::size_t>(k % count)], cables));
      keep(cables.delta);
    };
    if (cfg.iters > 0) {
      for (long k = 0; k < cfg.iters; ++k) call(k);
      return true;
    }
    out = time_calls(call, cfg.samples, batch);
    return true;
  }
  if (name == "clik_step") {
    ccr::SolverOptions<S> options;
    options.enforce_limits = false;
    ccr::ClikSolver<S, N> solver(m, options);
    ccr::JointVector<S, N> q = fx.configs[0];
    // The paper's path for its robot; otherwise a circle about the start tip.
    ccr::forward_kinematics(m, kin, q);
    ccr::CirclePath<S> circle;
    circle.center = kin.op_tip - ccr::Vec3<S>(S(0.05), S(0), S(0));
    circle.radius = S(0.05);
    const bool paper = n == 3 && chart == ccr::Chart::paper;
    ccr::AnyPath<S> path = paper ? ccr::AnyPath<S>(ccr::PaperPath<S>{}) : ccr::AnyPath<S>(circle);
    solver.solve_to(ccr::evaluate_path(path, S(0)).position, q);
    const ccr::JointVector<S, N> q_start = q;
    S t = S(0);
    auto call = [&](long k) {
      if (k % 4096 == 0) {  // stay on a bounded stretch of the path
        q = q_start;
        t = S(0);
      }
      const ccr::Status s = std::visit([&](const auto& p) { return solver.step(p, t, q); }, path);
      keep(s);
      t += options.dt;
    };
    if (cfg.iters > 0) {
      for (long k = 0; k < cfg.iters; ++k) call(k);
      return true;
    }
    out = time_calls(call, cfg.samples, 1);
    return true;
  }
  if (name == "clik_run") {
    // The paper's robot (relative angles) and path, as pyccr.paper_robot() and pyccr.Solver.run.
    if (!(n == 3 && N == 3 && chart == ccr::Chart::paper)) return false;
    ccr::Model<S, 3> paper;
    ccr::make_model(ccr::paper_robot<S>(), paper);
    ccr::SolverOptions<S> options;
    options.enforce_limits = false;
    ccr::ClikSolver<S, 3> solver(paper, options);
    ccr::JointVector<S, 3> q0(9), q(9);
    q0 << S(1.0), S(0.3), S(0.0), S(1.0), S(0.5), S(0.5), S(1.0), S(0.7), S(0.5);
    const long steps = 1000;
    long records = 0;
    auto call = [&](long) {
      q = q0;
      keep(solver.run(ccr::PaperPath<S>{}, q, S(0), S(steps) * options.dt, [&](const auto&) { ++records; }, int(steps)));
      keep(q);
    };
    if (cfg.iters > 0) {
      for (long k = 0; k < cfg.iters; ++k) call(k);
      return true;
    }
    out = time_calls(call, std::max(10, cfg.samples / 100), 1);
    for (double* v : {&out.mean_ns, &out.p50_ns, &out.p99_ns, &out.max_ns}) *v /= double(steps);
    return true;
  }
  if (name == "baseline_step") {
    if (!(n == 3 && N == 3 && chart == ccr::Chart::paper && std::is_same<S, double>::value)) return false;
    ccr_bench::PlainClik plain;
    ccr::SolverOptions<double> options;
    ccr::Model<double, 3> relative;  // the paper's robot (relative angles), to start on the path
    ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
    ccr::make_model(spec, relative);
    ccr::ClikSolver<double, 3> on_path(relative, options);
    ccr::JointVector<double, 3> q0(9);
    q0 << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
    on_path.solve_to(ccr::PaperPath<double>{}(0).position, q0);
    const ccr_bench::PlainClik::Q q_start = q0;
    ccr_bench::PlainClik::Q q = q_start;
    double t = 0;
    auto call = [&](long k) {
      if (k % 4096 == 0) {
        q = q_start;
        t = 0;
      }
      plain.step(t, 1e-3, q);
      keep(q);
      t += 1e-3;
    };
    if (cfg.iters > 0) {
      for (long k = 0; k < cfg.iters; ++k) call(k);
      return true;
    }
    out = time_calls(call, cfg.samples, 1);
    return true;
  }
  return false;
}

template <typename S>
bool dispatch_size(const std::string& name, int n, bool fixed, ccr::Chart chart, const Config& cfg, Result& out) {
  if (!fixed) return run_case<S, ccr::Dynamic>(name, n, chart, cfg, out);
  switch (n) {
    case 1: return run_case<S, 1>(name, n, chart, cfg, out);
    case 2: return run_case<S, 2>(name, n, chart, cfg, out);
    case 3: return run_case<S, 3>(name, n, chart, cfg, out);
    case 4: return run_case<S, 4>(name, n, chart, cfg, out);
    case 8: return run_case<S, 8>(name, n, chart, cfg, out);
    default: return false;
  }
}

bool dispatch(const std::string& name, int n, const std::string& scalar, const std::string& size,
              const std::string& chart, const Config& cfg, Result& out) {
  const bool fixed = size == "fixed";
  const ccr::Chart c = parse_chart(chart);
  const bool ok = scalar == "float" ? dispatch_size<float>(name, n, fixed, c, cfg, out)
                                    : dispatch_size<double>(name, n, fixed, c, cfg, out);
  out.case_name = name;
  out.sections = n;
  out.scalar = scalar;
  out.size = size;
  out.chart = chart;
  return ok;
}

void print(const std::vector<Result>& results, const std::string& format) {
  if (format == "csv") {
    std::printf("case,sections,scalar,size,chart,mean_ns,p50_ns,p99_ns,max_ns,batch\n");
    for (const Result& r : results)
      std::printf("%s,%d,%s,%s,%s,%.1f,%.1f,%.1f,%.1f,%d\n", r.case_name.c_str(), r.sections, r.scalar.c_str(),
                  r.size.c_str(), r.chart.c_str(), r.mean_ns, r.p50_ns, r.p99_ns, r.max_ns, r.batch);
    return;
  }
  if (format == "json") {
    std::printf("[\n");
    for (std::size_t k = 0; k < results.size(); ++k) {
      const Result& r = results[k];
      std::printf(
          "  {\"case\": \"%s\", \"sections\": %d, \"scalar\": \"%s\", \"size\": \"%s\", \"chart\": \"%s\", "
          "\"mean_ns\": %.1f, \"p50_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, \"batch\": %d}%s\n",
          r.case_name.c_str(), r.sections, r.scalar.c_str(), r.size.c_str(), r.chart.c_str(), r.mean_ns, r.p50_ns,
          r.p99_ns, r.max_ns, r.batch, k + 1 < results.size() ? "," : "");
    }
    std::printf("]\n");
    return;
  }
  std::printf("%-14s %4s %-6s %-7s %-12s %10s %10s %10s %10s\n", "case", "n", "scalar", "size", "chart", "mean ns",
              "p50 ns", "p99 ns", "worst ns");
  for (const Result& r : results)
    std::printf("%-14s %4d %-6s %-7s %-12s %10.1f %10.1f %10.1f %10.1f\n", r.case_name.c_str(), r.sections,
                r.scalar.c_str(), r.size.c_str(), r.chart.c_str(), r.mean_ns, r.p50_ns, r.p99_ns, r.max_ns);
}

int usage(const char* message) {
  std::fprintf(stderr,
               "ccr_bench: %s\nusage: ccr_bench [--case fk|fk_jac|cables|clik_step|baseline_step|clik_run] [--sections N]\n"
               "                 [--scalar double|float] [--size fixed|dynamic] [--chart paper|inextensible|exponential]\n"
               "                 [--iters K] [--format table|csv|json] [--samples S]\n",
               message);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    if (key == "--help" || key == "-h") {
      usage("timings of ccr's per-step calls");
      return 0;
    }
    if (a + 1 >= argc) return usage(("missing value after " + key).c_str());
    const std::string value = argv[++a];
    if (key == "--case") cfg.case_name = value;
    else if (key == "--sections") cfg.sections = std::atoi(value.c_str());
    else if (key == "--scalar") cfg.scalar = value;
    else if (key == "--size") cfg.size = value;
    else if (key == "--chart") cfg.chart = value;
    else if (key == "--iters") cfg.iters = std::atol(value.c_str());
    else if (key == "--format") cfg.format = value;
    else if (key == "--samples") cfg.samples = std::max(10, std::atoi(value.c_str()));
    else return usage(("unknown option " + key).c_str());
  }
  const std::vector<std::string> cases = {"fk", "fk_jac", "cables", "clik_step", "baseline_step", "clik_run"};
  const std::vector<int> counts = {1, 2, 3, 4, 8, 16, 32};
  const std::vector<std::string> scalars = {"double", "float"};
  const std::vector<std::string> sizes = {"fixed", "dynamic"};
  const std::vector<std::string> charts = {"paper", "inextensible", "exponential"};
  auto pick = [](const std::vector<std::string>& all, const std::string& chosen) {
    return chosen.empty() ? all : std::vector<std::string>{chosen};
  };
  if (!cfg.case_name.empty() && std::find(cases.begin(), cases.end(), cfg.case_name) == cases.end())
    return usage(("unknown case " + cfg.case_name).c_str());
  if (cfg.iters > 0) {
    if (cfg.case_name.empty() || cfg.sections < 1) return usage("--iters needs --case and --sections");
    Result r;
    const std::string scalar = cfg.scalar.empty() ? "double" : cfg.scalar;
    const std::string size = cfg.size.empty() ? (cfg.sections <= 8 ? "fixed" : "dynamic") : cfg.size;
    const std::string chart = cfg.chart.empty() ? "paper" : cfg.chart;
    if (!dispatch(cfg.case_name, cfg.sections, scalar, size, chart, cfg, r))
      return usage("that combination is not built (fixed sizes: 1, 2, 3, 4, 8)");
    return 0;
  }
  std::vector<Result> results;
  for (const std::string& name : pick(cases, cfg.case_name))
    for (int n : cfg.sections > 0 ? std::vector<int>{cfg.sections} : counts)
      for (const std::string& chart : pick(charts, cfg.chart))
        for (const std::string& scalar : pick(scalars, cfg.scalar))
          for (const std::string& size : pick(sizes, cfg.size)) {
            Result r;
            if (dispatch(name, n, scalar, size, chart, cfg, r)) results.push_back(r);
          }
  print(results, cfg.format);
  return 0;
}
