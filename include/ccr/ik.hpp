#pragma once
/// \file ik.hpp
/// The one-shot inverse kinematics to a point: iterations of the solver's damped step
/// (clik.hpp) toward a fixed target, used to start a run on its path and to reject an
/// unreachable start. Offline: its iteration count is bounded by ik_max_iterations, not by
/// the per-step budget. Allocates nothing.

#include <algorithm>
#include <limits>

#include "ccr/clik.hpp"

namespace ccr {

/// Result of the one-shot IK.
template <typename S>
struct IkResult {
  Status status = Status::invalid_input;  ///< ok, limit_active (converged with a limit active), unreachable, invalid_input
  int iterations = 0;
  S error = std::numeric_limits<S>::infinity();  ///< final task error norm
};

namespace detail {

/// |v|: norm(), or stableNorm() where the squares overflow (entries above ~1e154, e.g. a
/// target that far away), so that the result is finite for every finite v and bit for bit
/// norm()'s otherwise.
template <typename Derived>
typename Derived::Scalar finite_norm(const Eigen::MatrixBase<Derived>& v) {
  using std::isfinite;
  const typename Derived::Scalar plain = v.norm();
  return isfinite(plain) ? plain : v.stableNorm();
}

/// The solver internals the offline layer builds on (the solver's own buffers and solve).
struct ClikAccess {
  /// forward_kinematics at q into the solver's kinematics (and the cable lengths when the
  /// travel is limited), then the task Jacobian and error toward its desired point. False
  /// outside the chart.
  template <typename Solver>
  static bool evaluate_at(Solver& s, const typename Solver::Joints& q) {
    s.kin_at_end_ = false;
    if (forward_kinematics(*s.model_, s.kin_, q) == Status::invalid_input) return false;
    if (s.travel_on()) s.travel_.lengths(*s.model_, s.kin_, s.cables_);
    evaluate_task(*s.model_, s.kin_, s.desired_, s.orientation_, s.task_);
    return true;
  }

  /// One damped step dq = J* e + (I - J* J) q0dot (q0dot as the solver holds it), limits
  /// that block it clamped as in rate(). False if the solve failed or dq is not finite.
  template <typename Solver>
  static bool damped_step(Solver& s, typename Solver::Scalar lambda, typename Solver::Joints& dq) {
    bool limited = false;
    return s.template clamped_damped_solve<Dynamic>(lambda, s.task_.error, dq, limited) && dq.allFinite();
  }

  /// Adds the step dq (at most ik_max_step long) to q and projects q onto the hard limits.
  template <typename Solver>
  static void take_step(Solver& s, typename Solver::Joints& q, typename Solver::Joints& dq) {
    using S = typename Solver::Scalar;
    const S step_norm = finite_norm(dq);
    if (step_norm > s.options_.ik_max_step) dq *= s.options_.ik_max_step / step_norm;
    q += dq;
    if (s.options_.enforce_limits) s.project_to_all_limits(q);
  }

  /// Damped steps dq = J* e (no secondary objective) toward the desired point until
  /// |e| < ik_tolerance (ok), no progress for 10 iterations or ik_max_iterations
  /// (unreachable), or a q outside the chart (invalid_input); iterations counted from
  /// `done`. The solver's kinematics and task error end at q.
  template <typename Solver>
  static IkResult<typename Solver::Scalar> converge(Solver& s, typename Solver::Joints& q, int done) {
    using S = typename Solver::Scalar;
    IkResult<S> result;
    S last_error = std::numeric_limits<S>::infinity();
    int no_progress = 0;
    for (int it = done;; ++it) {
      result.iterations = it;
      if (!evaluate_at(s, q)) return result;
      const S err = finite_norm(s.task_.error);
      result.error = err;
      if (err < s.options_.ik_tolerance) {
        result.status = Status::ok;
        return result;
      }
      no_progress = err < last_error * (S(1) - S(1e-4)) ? 0 : no_progress + 1;
      if (no_progress >= 10 || it >= done + s.options_.ik_max_iterations) break;
      last_error = std::min(last_error, err);
      // Levenberg-Marquardt-like damping that shrinks as the error does.
      const S lambda = std::max(s.options_.damping, std::min(S(0.1), err));
      s.q0dot_is_zero_ = true;
      if (!damped_step(s, lambda, s.stage_)) return result;
      take_step(s, q, s.stage_);
    }
    result.status = Status::unreachable;
    return result;
  }

  /// The solver's projection onto every hard limit (section limits, then the cable travel).
  template <typename Solver>
  static bool project_to_all_limits(Solver& s, typename Solver::Joints& q) {
    return s.project_to_all_limits(q);
  }

  /// Sum over the limits inside their margin of (m - g) / m at the solver's kinematics.
  template <typename Solver>
  static typename Solver::Scalar intrusion(const Solver& s) {
    return limit_intrusion(*s.model_, s.kin_, s.cables_, s.options_.limit_margin);
  }

  /// From a converged q: steps dq = J* e + (I - J* J) p, p the limit push at unit gain
  /// (each step would remove every margin intrusion alone), until no limit is inside its
  /// margin or the total intrusion stops falling (1e-3 relative, 10 iterations); at most
  /// ik_max_iterations. Returns the iteration count, from `done`.
  template <typename Solver>
  static int relax_limit_margins(Solver& s, typename Solver::Joints& q, int done) {
    using S = typename Solver::Scalar;
    S best = intrusion(s);
    int it = done, no_progress = 0;
    while (it < done + s.options_.ik_max_iterations && no_progress < 10) {
      ++it;
      s.q0dot_.setZero();
      add_limit_push(*s.model_, s.kin_, s.cables_, s.travel_, s.options_.limit_margin, S(1), s.q0dot_);
      s.q0dot_is_zero_ = false;
      if (!damped_step(s, s.options_.damping, s.stage_)) break;
      take_step(s, q, s.stage_);
      if (!evaluate_at(s, q)) break;  // converge() reports it
      const S now = intrusion(s);
      if (!(now > S(0))) break;
      no_progress = now < best * (S(1) - S(1e-3)) ? 0 : no_progress + 1;
      best = std::min(best, now);
    }
    return it;
  }

  /// solve_to toward the fixed orientation targets of the options.
  template <typename Solver>
  static IkResult<typename Solver::Scalar> solve_to(Solver& s, const Vec3<typename Solver::Scalar>& target,
                                                    typename Solver::Joints& q) {
    s.fixed_orientation();
    return solve_to_desired(s, target, q);
  }

  /// solve_to toward the path's point and (orientation tasks) orientation at t.
  template <typename Solver, typename Path>
  static IkResult<typename Solver::Scalar> solve_to(Solver& s, const Path& path, typename Solver::Scalar t,
                                                    typename Solver::Joints& q) {
    const Vec3<typename Solver::Scalar> target = s.desired_at(path, t).position;
    if (s.orientation_refused_) return {};
    return solve_to_desired(s, target, q);
  }

  /// solve_to toward target and the orientation the solver holds.
  template <typename Solver>
  static IkResult<typename Solver::Scalar> solve_to_desired(Solver& s, const Vec3<typename Solver::Scalar>& target,
                                                            typename Solver::Joints& q) {
    using S = typename Solver::Scalar;
    IkResult<S> result;
    if (s.setup_.status != Status::ok || q.size() != s.model_->dof() || !target.allFinite() || !q.allFinite())
      return result;
    s.desired_ = PathPoint<S>{target, Vec3<S>::Zero()};
    // Start inside the hard limits: a converged q must satisfy them even when the start does not.
    if (s.options_.enforce_limits) s.project_to_all_limits(q);
    result = converge(s, q, 0);
    if (result.status == Status::ok && s.options_.limit_gain > S(0) && intrusion(s) > S(0)) {
      s.start_ = q;  // the converged q, kept in case the relaxed one does not converge again
      const int relaxed = relax_limit_margins(s, q, result.iterations);
      const IkResult<S> polished = converge(s, q, relaxed);
      if (polished.status == Status::ok) {
        result = polished;
      } else {
        q = s.start_;
        result.iterations = converge(s, q, polished.iterations).iterations;
      }
    }
    if (result.status == Status::ok && at_a_limit(*s.model_, s.kin_, s.cables_)) result.status = Status::limit_active;
    return result;
  }
};

}  // namespace detail

/// One-shot IK: iterates the damped step dq = J* e (no path velocity) toward a fixed target
/// position (and the options' orientation target for the orientation tasks) until
/// |e| < ik_tolerance. With limit_gain > 0 the converged q is then moved in the null space
/// out of the limit margins as far as the task allows (so that a run does not start with the
/// avoidance pushing), and converged again. Returns unreachable when the error stops
/// decreasing above the tolerance; ok when converged, limit_active when converged with a
/// limit at its bound; invalid_input for a bad q or target or a failed solver set-up.
/// Leaves the solver's kinematics() at q. Allocates nothing.
template <typename S, int N, Task T>
IkResult<S> solve_to(ClikSolver<S, N, T>& solver, const Vec3<S>& target, JointVector<S, N>& q) {
  return detail::ClikAccess::solve_to(solver, target, q);
}

/// The same toward a path at time t: its point and, for the orientation tasks, its desired
/// orientation there (evaluate_orientation; the options' targets when it has none). A pose
/// task on a path of directions only is invalid_input.
template <typename S, int N, Task T, typename Path>
IkResult<S> solve_to(ClikSolver<S, N, T>& solver, const Path& path, S t, JointVector<S, N>& q) {
  return detail::ClikAccess::solve_to(solver, path, t, q);
}

}  // namespace ccr
