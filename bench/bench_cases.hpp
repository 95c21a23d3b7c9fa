#pragma once
/// \file bench_cases.hpp
/// The body of every ccr_bench case (fk, fk_jac, cables, clik_step, clik_run, baseline_step).

#include <type_traits>

#include "baseline.hpp"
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
    const bool paper = n == 3 && chart == ccr::Chart::paper;
    ccr::AnyPath<S> path = paper ? ccr::AnyPath<S>(ccr::PaperPath<S>{}) : ccr::AnyPath<S>(circle);
    solver.solve_to(ccr::evaluate_path(path, S(0)).position, q);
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
    if (cfg.iters > 0) return run_or_time(call, cfg, 0, 1, out);
    run_or_time(call, cfg, std::max(10, cfg.samples / 100), 1, out);
    for (double* v : {&out.mean_ns, &out.p50_ns, &out.p99_ns, &out.max_ns}) *v /= double(steps);
    return true;
  }
  if (name == "baseline_step") {
    if (!(n == 3 && N == 3 && chart == ccr::Chart::paper && std::is_same<S, double>::value)) return false;
    PlainClik plain;
    ccr::SolverOptions<double> options;
    ccr::Model<double, 3> relative;  // the paper's robot (relative angles), to start on the path
    ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
    ccr::make_model(spec, relative);
    ccr::ClikSolver<double, 3> on_path(relative, options);
    ccr::JointVector<double, 3> q0(9);
    q0 << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
    on_path.solve_to(ccr::PaperPath<double>{}(0).position, q0);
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
