#pragma once
/// \file solver_options.hpp
/// What the CLIK solver is asked to do and how: the task, the damping, the options of
/// eq. (17) and its limits, and their set-up check. Set-up only: nothing here runs per step.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <Eigen/Cholesky>

#include "ccr/model.hpp"

namespace ccr {

/// What the tip must follow.
enum class Task {
  position,   ///< tip position (3 rows), the paper's task
  direction,  ///< tip position and the direction of the tool z axis (5-DoF; 6 rows of rank 5)
  pose,       ///< tip position and the full tool orientation (6-DoF)
};

/// Rows of a task's Jacobian.
constexpr int task_rows(Task task) { return task == Task::position ? 3 : 6; }

/// Name as used in scenario files and Python.
constexpr const char* to_string(Task task) {
  return task == Task::position ? "position" : (task == Task::direction ? "direction" : "pose");
}

/// How lambda is chosen at each evaluation.
enum class DampingMode {
  constant,  ///< lambda = damping
  adaptive,  ///< lambda^2 = damping^2 + (1 - (sigma_min / singular_threshold)^2) damping_max^2 below the threshold
};

/// Solver parameters. docs/solver.md explains each and what it trades.
template <typename S>
struct SolverOptions {
  S dt = S(1e-3);                                              ///< RK4 step h [s], > 0
  Eigen::Matrix<S, 6, 6> gain = S(10) * Eigen::Matrix<S, 6, 6>::Identity();  ///< Kp [1/s], SPD; top-left task block used
  S damping = S(1e-3);                                         ///< lambda (constant) or its floor (adaptive), >= 0
  DampingMode damping_mode = DampingMode::constant;
  S damping_max = S(0.05);                                     ///< adaptive: extra lambda at sigma_min = 0
  S singular_threshold = S(0.05);                              ///< adaptive: sigma_min [m per unit q] where damping starts
  S rest_gain = S(0);                                          ///< k_rest [1/s]: q0dot = -k_rest (q - q_rest)
  VecX<S> q_rest;                                              ///< rest configuration in the model's chart (empty: none)
  S limit_gain = S(0);                                         ///< k_lim [1/s]: limit avoidance, a margin intrusion recedes at rate k_lim
  S limit_margin = S(0.1);                                     ///< avoidance acts within this fraction of a limit (of L0 for s)
  bool enforce_limits = true;                                  ///< project onto the hard limits after each stage
  Vec3<S> target_direction = Vec3<S>::UnitZ();                 ///< direction task: desired tool z axis (world, unit)
  Mat3<S> target_rotation = Mat3<S>::Identity();               ///< pose task: desired tool rotation (world)
  S unreachable_error = S(1e-2);                               ///< task error [m] above which a stall means unreachable
  int unreachable_window = 200;                                ///< consecutive stalled steps that mean unreachable (update_stall)
  // One-shot IK (solve_to)
  S ik_tolerance = S(std::is_same<S, float>::value ? 1e-5 : 1e-9);  ///< [m] (and rad for orientation rows)
  int ik_max_iterations = 200;
  S ik_max_step = S(0.2);                                      ///< largest |dq| per iteration (units of q)
  // Caps of the loops inside one step (docs/solver.md, "What one step costs"). A step that
  // reaches one ends with Status::cap_reached; its q is still within the hard limits.
  int active_set_passes = 0;   ///< clamps per evaluation for limits the clamped rate still pushes; 0: m (always enough)
  int travel_sweeps = 4;       ///< cable-travel projection evaluations per step (each one FK pass, then a correction but for the last), >= 1
  int travel_halvings = 30;    ///< bisection halvings of the step when the sweeps do not converge (each one FK pass), >= 1
};

/// Checks options against a model (sizes, signs, SPD gain). Never throws.
template <typename S, int N>
BuildResult check_solver_options(const Model<S, N>& model, const SolverOptions<S>& o, Task task) {
  using detail::violation;
  const int r = task_rows(task);
  if (!std::isfinite(o.dt) || !(o.dt > S(0))) return violation({"solver.dt"}, "must be finite and > 0 s");
  if (!o.gain.allFinite()) return violation({"solver.gain"}, "must be finite");
  // The task's r x r block of Kp, padded to 6 x 6 with the identity: positive definite
  // exactly when the block is. Fixed size: no heap, and a small LLT (a dynamic one brings
  // Eigen's blocked kernels into a firmware image).
  Eigen::Matrix<S, 6, 6> K = Eigen::Matrix<S, 6, 6>::Identity();
  K.topLeftCorner(r, r) = o.gain.topLeftCorner(r, r);
  // The largest |K - K^T| and |K| entries by a loop (K is finite: exact in any order);
  // Eigen's two unrolled 36-entry reductions took 0.8 KiB of a Cortex-M4F image.
  S asymmetry = S(0), largest = S(0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      asymmetry = std::max(asymmetry, std::abs(K(i, j) - K(j, i)));
      largest = std::max(largest, std::abs(K(i, j)));
    }
  if (asymmetry > S(1e-9) * (S(1) + largest)) return violation({"solver.gain"}, "Kp must be symmetric");
  Eigen::LLT<Eigen::Matrix<S, 6, 6>> llt(K);
  if (llt.info() != Eigen::Success) return violation({"solver.gain"}, "Kp must be positive definite");
  if (!std::isfinite(o.damping) || o.damping < S(0)) return violation({"solver.damping"}, "must be finite and >= 0");
  if (!std::isfinite(o.damping_max) || o.damping_max < S(0)) return violation({"solver.damping_max"}, "must be finite and >= 0");
  if (!std::isfinite(o.singular_threshold) || !(o.singular_threshold > S(0)))
    return violation({"solver.singular_threshold"}, "must be finite and > 0");
  if (o.damping_mode == DampingMode::constant && !(o.damping > S(0)))
    return violation({"solver.damping"}, "constant damping must be > 0 (lambda = 0 is undamped and fails at singularities)");
  if (!std::isfinite(o.rest_gain) || o.rest_gain < S(0)) return violation({"solver.rest_gain"}, "must be finite and >= 0");
  if (o.q_rest.size() != 0 && o.q_rest.size() != model.dof())
    return violation({"solver.q_rest"}, "has " + std::to_string(o.q_rest.size()) + " values, the model has " +
                std::to_string(model.dof()) + " joint variables");
  if (!o.q_rest.allFinite()) return violation({"solver.q_rest"}, "must be finite");
  if (o.rest_gain > S(0) && o.q_rest.size() == 0) return violation({"solver.q_rest"}, "required when rest_gain > 0");
  if (!std::isfinite(o.limit_gain) || o.limit_gain < S(0)) return violation({"solver.limit_gain"}, "must be finite and >= 0");
  if (!std::isfinite(o.limit_margin) || !(o.limit_margin > S(0)) || !(o.limit_margin < S(1)))
    return violation({"solver.limit_margin"}, "must be in (0, 1)");
  if (!o.target_direction.allFinite() || std::abs(o.target_direction.norm() - S(1)) > S(1e-6))
    return violation({"solver.target_direction"}, "must be a unit vector");
  if (!detail::is_rotation(o.target_rotation)) return violation({"solver.target_rotation"}, "must be a proper rotation matrix");
  if (!std::isfinite(o.unreachable_error) || !(o.unreachable_error > S(0)))
    return violation({"solver.unreachable_error"}, "must be > 0 m");
  if (o.unreachable_window < 1) return violation({"solver.unreachable_window"}, "must be >= 1");
  if (!std::isfinite(o.ik_tolerance) || !(o.ik_tolerance > S(0))) return violation({"solver.ik_tolerance"}, "must be > 0");
  if (o.ik_max_iterations < 1) return violation({"solver.ik_max_iterations"}, "must be >= 1");
  if (!std::isfinite(o.ik_max_step) || !(o.ik_max_step > S(0))) return violation({"solver.ik_max_step"}, "must be > 0");
  if (o.active_set_passes < 0) return violation({"solver.active_set_passes"}, "must be >= 0 (0: one per joint variable)");
  if (o.travel_sweeps < 1) return violation({"solver.travel_sweeps"}, "must be >= 1");
  if (o.travel_halvings < 1) return violation({"solver.travel_halvings"}, "must be >= 1");
  return {};
}

}  // namespace ccr
