#pragma once
/// \file paper_run.hpp
/// The application of the firmware example, shared by the firmware (firmware.cpp) and its
/// host reference (host_reference.cpp): the paper's robot (n = 3, ccr::paper_robot) on the
/// paper's path (eq. 24) with the options of scenarios/paper.toml, the CLIK solver with its
/// limits enforced. Set-up (make_model, the solver's construction, the one-shot IK to the
/// path's start) may allocate; step() allocates nothing.

#include <ccr/ccr.hpp>

#include "report.hpp"

namespace paper_run {

/// The solver options of scenarios/paper.toml: dt = 1 ms, Kp = 10 I, constant damping
/// lambda = 1e-3, limit push 30 1/s within 0.2 of a limit, limits enforced.
template <typename S>
ccr::SolverOptions<S> options() {
  ccr::SolverOptions<S> o;
  o.dt = S(1e-3);
  o.gain = S(10) * Eigen::Matrix<S, 6, 6>::Identity();
  o.damping_mode = ccr::DampingMode::constant;
  o.damping = S(1e-3);
  o.limit_gain = S(30);
  o.limit_margin = S(0.2);
  o.enforce_limits = true;
  return o;
}

/// One run along the paper's path from t = 0: the solver, the path, the configuration, and
/// what the run has seen so far. Holds no pointer into the heap that step() uses.
template <typename S>
struct Run {
  using Joints = ccr::JointVector<S, 3>;

  explicit Run(const ccr::Model<S, 3>& model) : solver(model, options<S>()), kin(model), q(model.dof()) {
    // scenarios/paper.toml's q0: (kappa, beta, theta) per section, every arc at its L0.
    q << S(1), S(0.3), S(0), S(1), S(0.5), S(0.5), S(1), S(0.7), S(0.5);
  }

  /// The one-shot IK from q0 to the path's start (start_on_path = true in the scenario).
  ccr::Status start() {
    const ccr::IkResult<S> ik = ccr::solve_to(solver, path(S(0)).position, q);
    ik_iterations = ik.iterations;
    worst = ik.status;
    return ik.status;
  }

  /// One RK4 step from t_k = k dt (what a controller calls per cycle). Allocates nothing.
  /// Not inlined, so that -fstack-usage reports its frame on its own.
  __attribute__((noinline)) ccr::Status step() {
    const ccr::Status s = solver.step(path, S(k) * solver.options().dt, q);
    worst = ccr::worst(worst, s);
    ++k;
    return s;
  }

  /// The tracking error |x_d(t_k) - x(q_k)| after a step, by its own forward kinematics (not
  /// the solver's last stage); keeps the largest. Allocates nothing.
  ccr::Status track() {
    if (ccr::forward_kinematics(solver.model(), kin, q) == ccr::Status::invalid_input) return ccr::Status::invalid_input;
    const S e = (path(S(k) * solver.options().dt).position - kin.tip_position()).norm();
    if (e > max_error) max_error = e;
    return ccr::Status::ok;
  }

  ccr::ClikSolver<S, 3> solver;
  ccr::KinematicsData<S, 3> kin;
  ccr::PaperPath<S> path;
  Joints q;
  long k = 0;                        ///< steps taken
  S max_error = S(0);                ///< largest tracking error at a step's end [m]
  int ik_iterations = 0;
  ccr::Status worst = ccr::Status::ok;
};

/// Steps of the run: one period of eq. (24), 2 pi s at dt = 1 ms (scenarios/paper.toml).
constexpr long kSteps = 6284;

/// The lines the test compares with the host (scripts/check_firmware.py): steps and the
/// worst status, the final tip position [m] and the largest tracking error [m].
template <typename S>
void report_run(report::Sink out, const Run<S>& run) {
  report::Line(out).text("steps ").integer(run.k).text(" worst ").text(ccr::to_string(run.worst));
  const char* names[3] = {"tip_x ", "tip_y ", "tip_z "};
  for (int i = 0; i < 3; ++i) report::Line(out).text(names[i]).number(run.kin.tip_position()[i]);
  report::Line(out).text("max_error ").number(run.max_error);
}

}  // namespace paper_run
