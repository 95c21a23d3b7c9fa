#pragma once
/// \file bench_cases.hpp
/// The body of every ccr_bench case (fk, fk_jac, cables, clik_step, clik_step_paper,
/// clik_step_limits, clik_step_travel, clik_run, baseline_step; the batch cases: bench_batch.hpp;
/// the statics cases: bench_statics.hpp).

#include <algorithm>
#include <limits>
#include <type_traits>

#include "baseline.hpp"
#include "bench_batch.hpp"
#include "bench_statics.hpp"
#include "bench_support.hpp"

namespace ccr_bench {

/// Runs call(k) for k < cfg.iters when cfg.iters > 0 (untimed, for callgrind), else times it
/// in `samples` batches of `batch` calls into out. True (the case is built).
template <typename Call>
bool run_or_time(Call&& call, const Config& cfg, int samples, int batch, Result& out) {
  if (cfg.iters > 0) {
    for (long k = 0; k < cfg.iters; ++k) call(k);
    return true;
  }
  out = time_calls(call, samples, batch);
  return true;
}

/// The paper robot with the paper scenario's options (scenarios/paper.toml): Kp = 10 I,
/// constant damping 1e-3, s in [0.2, 3] L0, limit push 30 /s within a 0.2 margin, limits
/// enforced; `limits` false turns the limits and the push off, a finite `travel` [m] adds a
/// cable travel. Steps start on the path and restart every `span` steps. Records the
/// largest evaluation and solve counts of any step and the solver's bounds in out.
template <typename S, int N>
bool run_paper_steps(bool limits, S travel, long span, const Config& cfg, Result& out) {
  ccr::RobotSpec<S> spec = ccr::paper_robot<S>();
  spec.limits.clear();
  for (const S L : spec.lengths) {
    ccr::SectionLimits<S> l;
    l.s_min = S(0.2) * L;
    l.s_max = S(3) * L;
    spec.limits.push_back(l);
  }
  spec.cable_travel = travel;
  ccr::Model<S, N> model;
  if (ccr::make_model(spec, model).status != ccr::Status::ok) return false;
  ccr::SolverOptions<S> options;
  options.gain = S(10) * Eigen::Matrix<S, 6, 6>::Identity();
  options.damping = S(1e-3);
  options.enforce_limits = limits;
  options.limit_gain = limits ? S(30) : S(0);
  options.limit_margin = S(0.2);
  ccr::ClikSolver<S, N> solver(model, options);
  ccr::JointVector<S, N> q(9);
  q << S(1.0), S(0.3), S(0.0), S(1.0), S(0.5), S(0.5), S(1.0), S(0.7), S(0.5);
  const ccr::PaperPath<S> path;
  ccr::solve_to(solver, path(S(0)).position, q);
  const ccr::JointVector<S, N> q_start = q;
  S t = S(0);
  out.bound_evaluations = solver.max_evaluations_per_step();
  out.bound_solves = solver.max_solves_per_step();
  auto call = [&](long k) {
    if (k % span == 0) {
      q = q_start;
      t = S(0);
      solver.reset();
    }
    keep(solver.step(path, t, q));
    const ccr::StepCounts& c = solver.last_step();
    out.max_evaluations = std::max(out.max_evaluations, c.evaluations);
    out.max_solves = std::max(out.max_solves, c.solves);
    out.capped_steps += c.cap_reached ? 1 : 0;
    t += options.dt;
  };
  // Timed: whole spans, so that the statistics cover the stretch of path named.
  return run_or_time(call, cfg, static_cast<int>(std::max<long>(span, cfg.samples)), 1, out);
}

/// Runs (iters > 0) or times one case for one instantiation.
template <typename S, int N>
bool run_case(const std::string& name, int n, Kinds kinds, const Config& cfg, Result& out) {
  Fixture<S, N> fx(n, kinds);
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
    return run_or_time(call, cfg, cfg.samples, batch, out);
  }
  if (name == "cables") {
    // From computed kinematics workspaces: the cable router reuses their trigonometry.
    std::vector<ccr::KinematicsData<S, N>> computed(static_cast<std::size_t>(count), kin);
    for (long k = 0; k < count; ++k) ccr::forward_kinematics(m, computed[static_cast<std::size_t>(k)], fx.configs[static_cast<std::size_t>(k)]);
    auto call = [&](long k) {
      keep(ccr::cable_lengths(m, computed[static_cast<std::size_t>(k % count)], cables));
      keep(cables.delta);
    };
    return run_or_time(call, cfg, cfg.samples, batch, out);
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
    const bool paper = n == 3 && kinds.all(ccr::Chart::paper);
    ccr::AnyPath<S> path = paper ? ccr::AnyPath<S>(ccr::PaperPath<S>{}) : ccr::AnyPath<S>(circle);
    ccr::solve_to(solver, ccr::evaluate_path(path, S(0)).position, q);
    const ccr::JointVector<S, N> q_start = q;
    S t = S(0);
    // The path's type is resolved once, outside the measured calls, as in a controller that
    // knows its path: the step is measured, not a std::visit per call.
    return std::visit(
        [&](const auto& concrete_path) {
          auto call = [&](long k) {
            if (k % 4096 == 0) {  // stay on a bounded stretch of the path
              q = q_start;
              t = S(0);
            }
            keep(solver.step(concrete_path, t, q));
            t += options.dt;
          };
          return run_or_time(call, cfg, cfg.samples, 1, out);
        },
        path);
  }
  if (name == "clik_step_paper" || name == "clik_step_limits" || name == "clik_step_travel") {
    // The paper robot and scenario (relative angles), double, n = 3: the step as it runs.
    if (!(n == 3 && N == 3 && kinds.all(ccr::Chart::paper) && std::is_same<S, double>::value)) return false;
    if (name == "clik_step_paper")  // limits off, where the path stays in the chart (about 3 s)
      return run_paper_steps<S, N>(false, std::numeric_limits<S>::infinity(), 3000, cfg, out);
    if (name == "clik_step_limits")  // the paper scenario's options, the whole path
      return run_paper_steps<S, N>(true, std::numeric_limits<S>::infinity(), 6283, cfg, out);
    return run_paper_steps<S, N>(true, S(0.2), 6283, cfg, out);  // and a cable travel that binds
  }
  if (name == "clik_run") {
    // The paper's robot (relative angles) and path, as pyccr.paper_robot() and pyccr.Solver.run.
    if (!(n == 3 && N == 3 && kinds.all(ccr::Chart::paper))) return false;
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
      keep(ccr::run(solver, ccr::PaperPath<S>{}, q, S(0), S(steps) * options.dt, [&](const auto&) { ++records; }, int(steps)));
      keep(q);
    };
    if (cfg.iters > 0) return run_or_time(call, cfg, 0, 1, out);
    run_or_time(call, cfg, std::max(10, cfg.samples / 100), 1, out);
    for (double* v : {&out.mean_ns, &out.p50_ns, &out.p99_ns, &out.max_ns}) *v /= double(steps);
    return true;
  }
  if constexpr (std::is_same<S, double>::value && (N == 3 || N == ccr::Dynamic)) {
    if (run_batch_case<S, N>(
            name, fx, cfg, [&](auto&& batch_call, int samples) { return run_or_time(batch_call, cfg, samples, 1, out); },
            out))
      return true;
  }
  // The statics' benchmark robot is its own (bench_statics.hpp, paper chart): one row, not one
  // per chart label.
  if (name.rfind("statics_", 0) == 0)
    return kinds.all(ccr::Chart::paper) && run_statics_case<S, N>(
        name, n, cfg, [&](auto&& call, int samples) { run_or_time(call, cfg, samples, 1, out); }, out);
  if (name == "baseline_step") {
    if (!(n == 3 && N == 3 && kinds.all(ccr::Chart::paper) && std::is_same<S, double>::value)) return false;
    PlainClik plain;
    ccr::SolverOptions<double> options;
    ccr::Model<double, 3> relative;  // the paper's robot (relative angles), to start on the path
    ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
    ccr::make_model(spec, relative);
    ccr::ClikSolver<double, 3> on_path(relative, options);
    ccr::JointVector<double, 3> q0(9);
    q0 << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
    ccr::solve_to(on_path, ccr::PaperPath<double>{}(0).position, q0);
    const PlainClik::Q q_start = q0;
    PlainClik::Q q = q_start;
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
    return run_or_time(call, cfg, cfg.samples, 1, out);
  }
  return false;
}

}  // namespace ccr_bench
