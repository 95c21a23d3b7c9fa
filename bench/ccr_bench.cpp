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
/// lengths from computed kinematics), clik_step (one RK4 step, paper path for n = 3, limits
/// off, a fixture robot), clik_step_paper / clik_step_limits / clik_step_travel (one step of
/// the paper robot with the paper scenario's gains: limits off over the first 3 s; the
/// scenario's limits over the whole path; and a binding 0.2 m cable travel; with the largest
/// evaluation and solve counts of any step), baseline_step (baseline.hpp's step, n = 3),
/// clik_run (ccr::run over 1 s of the paper's robot and path, reported per step: the C++
/// side of pyccr's Solver.run); batch_fk, batch_fk_jac, loop_fk, loop_fk_jac (per
/// configuration: the batch kernels, batch/batch.hpp, on --threads threads, and the
/// one-at-a-time loop beside them; double, n = 3 or Dynamic; bench_batch.hpp); statics_forward,
/// statics_forward_cap, statics_no_load, statics_inverse (n = 2: the statics benchmark robot,
/// bench_statics.hpp).
///
/// Options: --case {fk, fk_jac, cables, clik_step, clik_step_paper, clik_step_limits,
/// clik_step_travel, baseline_step, clik_run, batch_fk, batch_fk_jac, loop_fk, loop_fk_jac},
/// --sections N, --threads T (batch cases; default: 1 and 2), --isa {automatic, baseline,
/// avx2} (batch cases: the kernels' variant, batch/isa.hpp; default: automatic, and baseline
/// beside it where the two differ),
/// --scalar {double, float}, --size {fixed, dynamic}, --chart {paper, inextensible,
/// exponential, mixed: the three in turn, section by section}, --iters K, --format {table, csv, json}, --samples S (timed batches).

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <ccr/batch/isa.hpp>

#include "bench_support.hpp"

namespace {

using ccr_bench::Config;
using ccr_bench::Result;
using ccr_bench::run_case;

template <typename S>
bool dispatch_size(const std::string& name, int n, bool fixed, ccr_bench::Kinds kinds, const Config& cfg, Result& out) {
  if (!fixed) return run_case<S, ccr::Dynamic>(name, n, kinds, cfg, out);
  switch (n) {
    case 1: return run_case<S, 1>(name, n, kinds, cfg, out);
    case 2: return run_case<S, 2>(name, n, kinds, cfg, out);
    case 3: return run_case<S, 3>(name, n, kinds, cfg, out);
    case 4: return run_case<S, 4>(name, n, kinds, cfg, out);
    case 8: return run_case<S, 8>(name, n, kinds, cfg, out);
    default: return false;
  }
}

bool dispatch(const std::string& name, int n, const std::string& scalar, const std::string& size,
              const std::string& chart, const Config& cfg, Result& out) {
  const bool fixed = size == "fixed";
  const ccr_bench::Kinds c = ccr_bench::parse_kinds(chart);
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
    std::printf(
        "case,sections,scalar,size,chart,mean_ns,p50_ns,p99_ns,max_ns,batch,max_evaluations,max_solves,"
        "bound_evaluations,bound_solves,capped_steps\n");
    for (const Result& r : results)
      std::printf("%s,%d,%s,%s,%s,%.1f,%.1f,%.1f,%.1f,%d,%d,%d,%d,%d,%ld\n", r.case_name.c_str(), r.sections,
                  r.scalar.c_str(), r.size.c_str(), r.chart.c_str(), r.mean_ns, r.p50_ns, r.p99_ns, r.max_ns, r.batch,
                  r.max_evaluations, r.max_solves, r.bound_evaluations, r.bound_solves, r.capped_steps);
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
  std::printf("%-16s %4s %-6s %-7s %-12s %10s %10s %10s %10s %14s\n", "case", "n", "scalar", "size", "chart",
              "mean ns", "p50 ns", "p99 ns", "worst ns", "evals/solves");
  for (const Result& r : results) {
    std::printf("%-16s %4d %-6s %-7s %-12s %10.1f %10.1f %10.1f %10.1f", r.case_name.c_str(), r.sections,
                r.scalar.c_str(), r.size.c_str(), r.chart.c_str(), r.mean_ns, r.p50_ns, r.p99_ns, r.max_ns);
    if (r.bound_evaluations > 0)
      std::printf("  %d/%d of %d/%d", r.max_evaluations, r.max_solves, r.bound_evaluations, r.bound_solves);
    std::printf("\n");
  }
}

int usage(const char* message) {
  std::fprintf(stderr,
               "ccr_bench: %s\nusage: ccr_bench [--case fk|fk_jac|cables|clik_step|clik_step_paper|clik_step_limits|\n"
               "                         clik_step_travel|baseline_step|clik_run|batch_fk|batch_fk_jac|loop_fk|\n"
               "                         loop_fk_jac] [--sections N] [--threads T] [--isa automatic|baseline|avx2]\n"
               "                 [--scalar double|float] [--size fixed|dynamic] [--chart paper|inextensible|exponential|mixed]\n"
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
    else if (key == "--threads") cfg.threads = std::max(1, std::atoi(value.c_str()));
    else if (key == "--isa") {
      if (value != "automatic" && value != "baseline" && value != "avx2")
        return usage(("--isa takes automatic, baseline or avx2, not " + value).c_str());
      cfg.isa = value;
    }
    else return usage(("unknown option " + key).c_str());
  }
  const std::vector<std::string> cases = {"fk",         "fk_jac",           "cables",        "clik_step",
                                          "clik_step_paper", "clik_step_limits", "clik_step_travel", "baseline_step",
                                          "clik_run",   "batch_fk",         "batch_fk_jac",  "loop_fk",
                                          "loop_fk_jac", "statics_forward", "statics_forward_cap", "statics_no_load",
                                          "statics_inverse"};
  const std::vector<int> counts = {1, 2, 3, 4, 8, 16, 32};
  const std::vector<std::string> scalars = {"double", "float"};
  const std::vector<std::string> sizes = {"fixed", "dynamic"};
  const std::vector<std::string> charts = {"paper", "inextensible", "exponential", "mixed"};
  auto pick = [](const std::vector<std::string>& all, const std::string& chosen) {
    return chosen.empty() ? all : std::vector<std::string>{chosen};
  };
  if (!cfg.case_name.empty() && std::find(cases.begin(), cases.end(), cfg.case_name) == cases.end())
    return usage(("unknown case " + cfg.case_name).c_str());
  if (!cfg.chart.empty() && std::find(charts.begin(), charts.end(), cfg.chart) == charts.end())
    return usage(("unknown chart " + cfg.chart).c_str());
  if (cfg.iters > 0) {
    if (cfg.case_name.empty() || cfg.sections < 1) return usage("--iters needs --case and --sections");
    Result r;
    const std::string scalar = cfg.scalar.empty() ? "double" : cfg.scalar;
    const std::string size = cfg.size.empty() ? (cfg.sections <= 8 ? "fixed" : "dynamic") : cfg.size;
    const std::string chart = cfg.chart.empty() ? "paper" : cfg.chart;
    if (!dispatch(cfg.case_name, cfg.sections, scalar, size, chart, cfg, r))
      return usage("that combination is not built (fixed sizes: 1, 2, 3, 4, 8)");
    // The statics cases report Newton (forward) or active-set (inverse) iterations per call
    // against the solver's cap in the evaluation fields (bench_statics.hpp).
    if (r.bound_evaluations > 0 && cfg.case_name.rfind("statics_", 0) == 0)
      std::fprintf(stderr, "counts: largest per call %d iterations; cap %d\n", r.max_evaluations, r.bound_evaluations);
    else if (r.bound_evaluations > 0)
      std::fprintf(stderr, "counts: largest per step %d evaluations, %d solves; bounds %d, %d; %ld steps capped\n",
                   r.max_evaluations, r.max_solves, r.bound_evaluations, r.bound_solves, r.capped_steps);
    return 0;
  }
  std::vector<Result> results;
  for (const std::string& name : pick(cases, cfg.case_name))
    for (int n : cfg.sections > 0 ? std::vector<int>{cfg.sections} : counts)
      for (const std::string& chart : pick(charts, cfg.chart))
        for (const std::string& scalar : pick(scalars, cfg.scalar))
          for (const std::string& size : pick(sizes, cfg.size)) {
            const bool batch = name.rfind("batch_", 0) == 0;
            if ((batch || name.rfind("loop_", 0) == 0) && n != 3) continue;  // the batch cases: n = 3 only
            if (chart == "mixed" && n < 2) continue;                            // one section is of one kind
            // The batch cases in the variant a user gets (automatic) and, where the build has
            // an AVX2 variant for this processor, in the build's own (suffix /sse2) beside it.
            std::vector<std::string> isas{cfg.isa};
            if (batch && cfg.isa.empty() && ccr::batch_avx2_available()) isas = {"automatic", "baseline"};
            for (const int threads : batch && cfg.threads == 0 ? std::vector<int>{1, 2} : std::vector<int>{cfg.threads})
              for (const std::string& isa : isas) {
                Config c = cfg;
                c.threads = threads;
                c.isa = isa;
                Result r;
                if (!dispatch(name, n, scalar, size, chart, c, r)) continue;
                if (batch) r.case_name += "/t" + std::to_string(threads) + (isa == "baseline" ? "/sse2" : "");
                results.push_back(r);
              }
          }
  print(results, cfg.format);
  return 0;
}
