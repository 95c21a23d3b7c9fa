#pragma once
/// \file clik.hpp
/// The per-cycle part of closed-loop inverse kinematics (eq. 17), integrated with
/// fixed-step RK4:
///   qdot = J* (xd_dot + Kp (xd - x)) + (I - J* J) q0dot,
///   J* = J^T (J J^T + lambda^2 I)^-1  (damped least squares),
/// the task-size matrix factored once per evaluation and reused for the null-space
/// term, so no m x m projector is ever formed.
///
/// Real-time contract: after construction, rate() and step() allocate nothing (for fixed N
/// and for Dynamic), throw nothing, return a Status and do a bounded amount of work: at
/// most max_evaluations_per_step() forward-kinematics evaluations and max_solves_per_step()
/// solves per step (a Cholesky factorisation of the damped Gram matrix, of an active set's
/// clamp or of the travel projection's rows; docs/solver.md, "What one step costs"); last_step() reports what the last step used. One solver per thread; the
/// model it reads may be shared.
///
/// The offline layer builds on it: the one-shot IK (ik.hpp), the recorded run (run.hpp,
/// recorder.hpp). Options and their check: solver_options.hpp; tasks: task.hpp; limits:
/// limits.hpp, active_set.hpp, cable_travel.hpp; secondary objectives: objectives.hpp.

#include <cmath>
#include <limits>

#include "ccr/active_set.hpp"
#include "ccr/cable_travel.hpp"
#include "ccr/detail/spd_solver.hpp"
#include "ccr/kinematics.hpp"
#include "ccr/limits.hpp"
#include "ccr/objectives.hpp"
#include "ccr/paths.hpp"
#include "ccr/solver_options.hpp"
#include "ccr/task.hpp"

namespace ccr {

namespace detail {
struct ClikAccess;
}

/// What one step (or one rate()) used: kinematics evaluations (one forward-kinematics pass,
/// with the task Jacobian for the rate evaluations) and Cholesky solves (of the damped Gram
/// matrix, of the active set's clamps and of the cable-travel projection's binding rows),
/// whether a loop stopped at its cap, and which cable binds at the step's end.
struct StepCounts {
  int evaluations = 0;
  int solves = 0;
  bool cap_reached = false;
  /// The cable at its travel at the end of the step (binding_cable, limits.hpp: 0-based, in
  /// model order), -1 when none is or the travel is not enforced; rate() leaves it -1.
  int binding_cable = -1;
};

/// Closed-loop IK solver for a model, a task and options; holds every buffer it needs.
template <typename S, int N, Task T = Task::position>
class ClikSolver {
 public:
  static constexpr int kRows = task_rows(T);
  static constexpr int kSections = N;
  static constexpr Task kTask = T;
  using Scalar = S;
  using Joints = JointVector<S, N>;
  using Task_ = TaskData<S, N, T>;
  using TaskVector = typename Task_::Vector;
  using TaskMatrix = typename Task_::Matrix;

  /// Sizes the workspace for model (which must outlive the solver) and checks options:
  /// see setup(). The only allocations happen here (Dynamic N).
  ClikSolver(const Model<S, N>& model, const SolverOptions<S>& options)
      : model_(&model),
        options_(options),
        setup_(check_solver_options(model, options, T)),
        kin_(model),
        cables_(model),
        task_(model),
        active_(model),
        travel_(model),
        q_rest_(Joints::Zero(model.dof())),
        q0dot_(Joints::Zero(model.dof())),
        k1_(model.dof()), k2_(model.dof()), k3_(model.dof()), k4_(model.dof()),
        stage_(model.dof()), start_(model.dof()),
        scratch_(Joints::Zero(model.dof())),
        end_q_(Joints::Zero(model.dof())),
        qdot_free_(Joints::Zero(model.dof())) {
    gain_ = options.gain.template topLeftCorner<kRows, kRows>();
    gain_is_scalar_ = gain_ == TaskMatrix::Identity() * gain_(0, 0);
    if (options.q_rest.size() == model.dof()) q_rest_ = options.q_rest;
    travel_limited_ = travel_limited(model);
    has_secondary_ = options.rest_gain > S(0) || options.limit_gain > S(0);
    active_set_passes_ = options.active_set_passes > 0 ? options.active_set_passes : model.dof();
    fixed_orientation();
    reset();
  }

  /// Outcome of the set-up checks: a solver whose setup() failed returns invalid_input everywhere.
  const BuildResult& setup() const noexcept { return setup_; }
  const Model<S, N>& model() const noexcept { return *model_; }
  const SolverOptions<S>& options() const noexcept { return options_; }
  /// Kinematics at the configuration of the last evaluation.
  const KinematicsData<S, N>& kinematics() const noexcept { return kin_; }
  /// Cable lengths at the last evaluation (computed there only when the travel is limited).
  const CableData<S, N>& cables() const noexcept { return cables_; }
  /// Task error (xd - x, then the orientation rows) at the last evaluation.
  const TaskVector& task_error() const noexcept { return task_.error; }
  /// Desired point at the last evaluation.
  const PathPoint<S>& desired() const noexcept { return desired_; }
  /// Desired orientation at the last evaluation (direction and pose tasks): the path's when
  /// it carries one (evaluate_orientation), else the options' target_direction /
  /// target_rotation with zero rates.
  const OrientationPoint<S>& desired_orientation() const noexcept { return orientation_; }
  /// lambda used at the last evaluation.
  S damping() const noexcept { return lambda_; }
  /// unreachable when the last window of unreachable_window steps judged the target out of reach (update_stall), else ok.
  Status stall_status() const noexcept { return stall_status_; }
  /// What the last step() or rate() used.
  const StepCounts& last_step() const noexcept { return counts_; }

  /// Most forward-kinematics evaluations one step can make: 4 (one per RK4 stage) and, when
  /// the limits are enforced with a finite cable travel, travel_sweeps for the projection
  /// (at most travel_sweeps - 1 corrections) plus travel_halvings + 1 for the shortened step.
  int max_evaluations_per_step() const noexcept {
    return 4 + (options_.enforce_limits && travel_on() ? options_.travel_sweeps + options_.travel_halvings + 1 : 0);
  }
  /// Most Cholesky solves one step can make: per RK4 stage one, and with enforced limits up
  /// to active_set_passes clamps more (active_set_passes = 0 means m, the joint count); with a
  /// finite cable travel also up to active_set_passes per projection correction.
  int max_solves_per_step() const noexcept {
    if (!options_.enforce_limits) return 4;
    return 4 * (1 + active_set_passes_) + (travel_on() ? (options_.travel_sweeps - 1) * active_set_passes_ : 0);
  }

  /// Forgets the stall history used to detect unreachable targets.
  void reset() noexcept {
    stall_ = 0;
    stall_status_ = Status::ok;
  }

  /// Eq. (17) at (t, q): writes qdot. Leaves kinematics() at q. Allocates nothing. A single
  /// evaluation has no history, so it never returns unreachable (step() does). Chooses the
  /// damping and tests the task's singularity at q (near_singular), as a step does once.
  template <typename Path>
  Status rate(const Path& path, S t, const Joints& q, Joints& qdot) noexcept {
    counts_ = StepCounts{1, 1, false};  // one evaluation and one solve; the active set counts its clamps
    kin_at_end_ = false;  // rate_in moves kin_
    if (setup_.status != Status::ok || q.size() != model_->dof() || qdot.size() != model_->dof())
      return Status::invalid_input;
    const PathPoint<S> desired = desired_at(path, t);
    if (orientation_refused_) return Status::invalid_input;
    const Status s = dispatch_layout(*model_, Status::invalid_input,
                                     [&](auto layout) { return rate_in<decltype(layout)>(desired, q, qdot, true, false); });
    return with_task_singularity(s);
  }

  /// One RK4 step of size options().dt from (t, q); q is advanced in place. With
  /// enforce_limits every stage is projected onto the hard limits. Counts toward the stall
  /// history (unreachable). Allocates nothing. On invalid_input q is left unchanged.
  template <typename Path>
  Status step(const Path& path, S t, Joints& q) noexcept {
    return step(path, t, options_.dt, q);
  }

  /// The same with a step h in (0, dt] (a run's last, shorter step).
  template <typename Path>
  Status step(const Path& path, S t, S h, Joints& q) noexcept {
    // 4 evaluations and 4 solves, one per stage; the limit loops add theirs.
    counts_ = StepCounts{4, 4, false};
    if (setup_.status != Status::ok || q.size() != model_->dof() || !(h > S(0)) || !(h <= options_.dt))
      return Status::invalid_input;
    const PathPoint<S> desired = desired_at(path, t);
    if (orientation_refused_) return Status::invalid_input;
    // The last step's projection left kin_ and cables_ at the q it returned: reused when
    // this step starts there.
    bool at_end = false;
    if (kin_at_end_) {
      at_end = q == end_q_;
      kin_at_end_ = false;
    }
    return dispatch_layout(*model_, Status::invalid_input, [&](auto layout) {
      using L = decltype(layout);
      const Status s1 = rate_in<L>(desired, q, k1_, true, at_end);
      if (s1 == Status::invalid_input) return s1;
      const Status s = advance_in<L>(path, t, h, q, s1);
      return with_task_singularity(s);
    });
  }

 private:
  friend struct detail::ClikAccess;

  /// x (model.dof() entries) as a vector of compile-time size M (M = Dynamic: run-time size).
  template <int M>
  static Eigen::Map<Eigen::Matrix<S, M, 1>> fixed(Joints& x) {
    return Eigen::Map<Eigen::Matrix<S, M, 1>>(x.data(), x.size());
  }
  template <int M>
  static Eigen::Map<const Eigen::Matrix<S, M, 1>> fixed(const Joints& x) {
    return Eigen::Map<const Eigen::Matrix<S, M, 1>>(x.data(), x.size());
  }

  /// The path at t; for the orientation tasks also its desired orientation into orientation_
  /// (the fixed targets when the path has none). A pose task on a path of directions only
  /// sets orientation_refused_ (a direction is not a rotation). The position task reads
  /// nothing more than the path's point.
  template <typename Path>
  CCR_ALWAYS_INLINE PathPoint<S> desired_at(const Path& path, S t) noexcept {
    if constexpr (T != Task::position) {
      const OrientationKind kind = evaluate_orientation(path, t, orientation_);
      if (kind == OrientationKind::none) fixed_orientation();
      orientation_refused_ = T == Task::pose && kind == OrientationKind::direction;
    }
    return evaluate_path(path, t);
  }

  /// orientation_ at the options' fixed targets, with zero rates.
  void fixed_orientation() noexcept {
    orientation_ = OrientationPoint<S>{};
    orientation_.direction = options_.target_direction;
    orientation_.rotation = options_.target_rotation;
    orientation_refused_ = false;
  }

  /// One evaluation for layout L (layout.hpp) at the desired point: forward kinematics (and the cable
  /// lengths when the travel is limited; both kept from before when kin_ready says kin_ and
  /// cables_ are at q), the task, then eq. (17) into qdot. With
  /// choose_damping (a step's first stage, or rate()) it also decides the task singularity
  /// and lambda, and evaluates the cable travels' limit push, which the step's later stages
  /// reuse (the push's gradients are rows of J_l: one J_l a step when no cable binds).
  template <typename L>
  CCR_ALWAYS_INLINE Status rate_in(const PathPoint<S>& desired, const Joints& q, Joints& qdot, bool choose_damping,
                                   bool kin_ready) {
    constexpr int M = L::template joints<N>();
    desired_ = desired;
    if (!detail::all_finite(desired_.position) || !detail::all_finite(desired_.velocity)) return Status::invalid_input;
    Status status = kin_.status;
    if (!kin_ready) {
      status = detail::forward_kinematics_in<L>(*model_, kin_, q);
      kin_.status = status;
      if (status == Status::invalid_input) return status;
      if (travel_on()) travel_.lengths(*model_, kin_, cables_);
    }
    evaluate_task<L>(*model_, kin_, desired_, orientation_, task_);
    TaskVector v;
    if (gain_is_scalar_) v = gain_(0, 0) * task_.error;
    else v.noalias() = gain_ * task_.error;
    v.template head<3>() += desired_.velocity;
    if constexpr (T == Task::direction) v.template tail<3>() += orientation_.direction_rate;
    if constexpr (T == Task::pose) v.template tail<3>() += orientation_.angular_velocity;
    if (choose_damping) {
      choose_damping_at(task_.gram);
      // What the stall detector needs of a step that starts far from its target.
      step_far_ = !(task_.error.squaredNorm() < options_.unreachable_error * options_.unreachable_error);
      if (step_far_) {
        step_desired_ = desired_.position;
        if constexpr (T == Task::direction) step_direction_ = orientation_.direction;
        step_error_ = task_.error;
        step_command_ = task_.error.dot(v);
      }
    }
    q0dot_is_zero_ =
        !has_secondary_ || !secondary_objective(*model_, kin_, cables_, travel_, options_, q_rest_, q, q0dot_, choose_damping);
    bool limited = false;
    if (!clamped_damped_solve<M>(lambda_, v, qdot, limited)) return Status::invalid_input;
    if (limited) status = worst(status, Status::limit_active);
    if (!detail::all_finite(fixed<M>(qdot))) return Status::invalid_input;
    return status;
  }

  /// travel_limited_, false at compile time without the cable travel (CCR_CABLE_TRAVEL = 0),
  /// so that the travel's code is left out of such a build.
  bool travel_on() const noexcept { return kCableTravel && travel_limited_; }

  /// s with near_singular added when the step (or rate) found the task singular.
  Status with_task_singularity(Status s) const {
    return task_singular_ && s != Status::invalid_input ? worst(s, Status::near_singular) : s;
  }

  /// The task singularity and lambda from A = J J^T (undamped): near_singular when the
  /// task's sigma_min is below singular_threshold, in either damping mode; adaptive damping
  /// then raises lambda^2 by (1 - (sigma_min / threshold)^2) damping_max^2.
  void choose_damping_at(const TaskMatrix& A) {
    lambda_ = options_.damping;
    task_singular_ = task_below<T>(A, options_.singular_threshold);
    if (!task_singular_ || options_.damping_mode != DampingMode::adaptive) return;
    const S ratio = task_singular_value<T>(A) / options_.singular_threshold;
    if (ratio < S(1))
      lambda_ = std::sqrt(lambda_ * lambda_ + (S(1) - ratio * ratio) * options_.damping_max * options_.damping_max);
  }

  /// The rest of an RK4 step of size h once k1_ = rate(t, q) is known, for layout L: the
  /// stages combined in place by loops of compile-time length (fixed N), the path evaluated
  /// once for the two middle stages, then the projection onto every hard limit.
  template <typename L, typename Path>
  Status advance_in(const Path& path, S t, S h, Joints& q, Status status) {
    constexpr int M = L::template joints<N>();
    const int m = M == Dynamic ? static_cast<int>(q.size()) : M;
    for (int j = 0; j < m; ++j) start_[j] = q[j];
    bool limited = status == Status::limit_active;
    auto evaluate = [&](const Joints& k, S factor, const PathPoint<S>& desired, Joints& k_next) {
      for (int j = 0; j < m; ++j) stage_[j] = start_[j] + factor * k[j];
      if (options_.enforce_limits && project_to_limits(*model_, stage_)) limited = true;
      const Status s = rate_in<L>(desired, stage_, k_next, false, false);
      if (s == Status::limit_active) limited = true;
      status = worst(status, s);
      return s != Status::invalid_input;
    };
    const PathPoint<S> mid = desired_at(path, t + h / S(2));  // the orientation too: stages 2 and 3
    if (!evaluate(k1_, h / S(2), mid, k2_) || !evaluate(k2_, h / S(2), mid, k3_) ||
        !evaluate(k3_, h, desired_at(path, t + h), k4_)) {
      q = start_;
      return Status::invalid_input;
    }
    const S h6 = h / S(6);
    for (int j = 0; j < m; ++j) q[j] = start_[j] + h6 * (k1_[j] + S(2) * k2_[j] + S(2) * k3_[j] + k4_[j]);
    if (options_.enforce_limits && project_to_all_limits(q)) limited = true;
    if (!detail::all_finite(fixed<M>(q))) {
      q = start_;
      return Status::invalid_input;
    }
    if (options_.enforce_limits && travel_on()) {
      if (cable_excess(*model_, cables_) > S(1e-9) * model_->cable_travel) {
        // The projection did not converge within its sweeps: keep the travel by a shorter step.
        travel_.shorten(*model_, kin_, cables_, start_, q, options_.travel_halvings, counts_.evaluations);
        limited = true;
        counts_.cap_reached = true;
      }
      counts_.binding_cable = binding_cable(*model_, cables_);  // the projection left cables_ at q
      end_q_ = q;
      kin_at_end_ = kin_.status != Status::invalid_input;
    }
    if (limited) status = worst(status, Status::limit_active);
    status = worst(status, update_stall(h));
    return counts_.cap_reached ? worst(status, Status::cap_reached) : status;
  }

  /// project_to_limits, and the cable travel when it is finite (at most travel_sweeps
  /// evaluations, active_set_passes solves per correction). True if q changed.
  bool project_to_all_limits(Joints& q) {
    kin_at_end_ = false;
    const bool changed = project_to_limits(*model_, q);
    const bool moved = travel_on() && travel_.project(*model_, kin_, cables_, q, options_.travel_sweeps,
                                                          active_set_passes_, counts_.evaluations, counts_.solves);
    return moved || changed;
  }

  /// Stall detection, once per step of size h, over windows of unreachable_window
  /// consecutive steps whose task error is at or above unreachable_error at their start and
  /// their end: at the end of
  /// a window the target is unreachable when the error has not halved over it and the
  /// robot's own motion closed less than half of the error it was commanded to close. Per
  /// step, the commanded part is (e . v) h and the closed part e . (dxd - de) (= e . dx, the
  /// task's own displacement), e and v = xd_dot + Kp e at the step's start, dxd and de the
  /// changes of the desired point (with a turning orientation target: the direction's change,
  /// or w_d h for the pose) and of the error to the step's last evaluation. A target
  /// beyond reach and a limit that pins the robot close nothing; tracking with a steady lag
  /// (the tip moving with the target) closes what it is commanded to, and converging halves
  /// the error. The status holds until the next window ends or the error falls below
  /// unreachable_error. Costs a few dot products per step.
  Status update_stall(S h) {
    const S err2 = task_.error.squaredNorm();
    if (!step_far_ || err2 < options_.unreachable_error * options_.unreachable_error) {
      reset();
      return stall_status_;
    }
    if (stall_ == 0) {
      window_start_error2_ = err2;
      closed_sum_ = commanded_sum_ = S(0);
    }
    TaskVector moved = step_error_ - task_.error;  // -de
    moved.template head<3>() += desired_.position - step_desired_;  // + dxd
    // The orientation rows' share of dxd: the direction's change, or (pose) the rotation
    // the target turned through, w_d h to first order.
    if constexpr (T == Task::direction) moved.template tail<3>() += orientation_.direction - step_direction_;
    if constexpr (T == Task::pose) moved.template tail<3>() += h * orientation_.angular_velocity;
    closed_sum_ += step_error_.dot(moved);
    commanded_sum_ += step_command_ * h;
    if (++stall_ == options_.unreachable_window) {
      const bool stuck = err2 > S(0.25) * window_start_error2_ && closed_sum_ < S(0.5) * commanded_sum_;
      stall_status_ = stuck ? Status::unreachable : Status::ok;
      stall_ = 0;
    }
    return stall_status_;
  }

  /// qdot = J* v + (I - J* J) q0dot_ with A = J J^T (task_.gram, undamped) + lambda^2 I,
  /// factored once. Limits at their bound that qdot pushes beyond are clamped: qdot becomes
  /// the minimiser of the same damped least squares with the blocking limits' rates zero
  /// (ActiveSet::clamp, from the free qdot and the factored A; sets limited), at most
  /// active_set_passes times while the clamped qdot pushes another limit at its bound (then
  /// counts_.cap_reached). False if A is not SPD.
  template <int M>
  bool clamped_damped_solve(S lambda, const TaskVector& v, Joints& qdot, bool& limited) {
    lambda_sq_ = lambda * lambda;
    if (!llt_.compute(task_.gram, lambda_sq_)) return false;
    damped_solve<M>(v, qdot);
    if (!options_.enforce_limits || !active_.find_blocking(*model_, kin_, cables_, travel_, qdot, false)) return true;
    // Active set: the clamped qdot may push other limits at their bound; add them and clamp
    // again until none does (each pass adds at least one axis, so m passes always suffice).
    qdot_free_ = qdot;
    const auto J = task_.template jacobian<M>();
    auto weigh = [&](const Joints& n, Joints& w) {  // w = n - J^T A^-1 J n
      TaskVector Jn;
      Jn.noalias() = J * fixed<M>(n);
      const TaskVector y = llt_.solve(Jn);
      fixed<M>(w) = fixed<M>(n);
      fixed<M>(w).noalias() -= J.transpose() * y;
    };
    for (int pass = 0;; ++pass) {
      if (pass == active_set_passes_) {
        counts_.cap_reached = true;
        break;
      }
      ++counts_.solves;
      if (!active_.clamp(*model_, qdot_free_, qdot, weigh)) return false;
      active_.apply(*model_, qdot);  // removes round-off along the clamped directions
      if (!active_.find_blocking(*model_, kin_, cables_, travel_, qdot, true)) break;
    }
    limited = true;
    return true;
  }

  /// qdot = J* v + (I - J* J) q0dot with the factored A = J J^T + lambda^2 I.
  template <int M>
  CCR_FLATTEN void damped_solve(const TaskVector& v, Joints& qdot) {
    const auto J = task_.template jacobian<M>();
    auto x = fixed<M>(qdot);
    if (q0dot_is_zero_) {
      const TaskVector y = llt_.solve(v);
      x.noalias() = J.transpose() * y;
      return;
    }
    const auto q0 = fixed<M>(static_cast<const Joints&>(q0dot_));
    TaskVector Jq0;
    Jq0.noalias() = J * q0;
    const TaskVector y = llt_.solve(v - Jq0);
    x = q0;
    x.noalias() += J.transpose() * y;
  }

  const Model<S, N>* model_;
  SolverOptions<S> options_;
  BuildResult setup_;
  KinematicsData<S, N> kin_;
  CableData<S, N> cables_;
  Task_ task_;
  ActiveSet<S, N> active_;
  CableTravel<S, N> travel_;
  TaskMatrix gain_;
  bool gain_is_scalar_ = false;  ///< gain_ = k I: Kp e is a scaling
  bool travel_limited_ = false;  ///< finite cable travel and cables
  int active_set_passes_ = 0;    ///< the cap of clamped_damped_solve's clamps
  detail::SpdSolver<S, kRows> llt_;
  PathPoint<S> desired_{};
  OrientationPoint<S> orientation_{};  ///< desired orientation of the current stage (orientation tasks)
  bool orientation_refused_ = false;   ///< a pose task on a path of directions only
  S lambda_ = S(0);
  S lambda_sq_ = S(0);           ///< lambda^2 of the last solve
  bool task_singular_ = false;   ///< the task's sigma_min below singular_threshold at the step's start
  Joints q_rest_, q0dot_, k1_, k2_, k3_, k4_, stage_, start_, scratch_;
  Joints end_q_;                 ///< q at the end of the last step with a projected travel
  bool kin_at_end_ = false;      ///< kin_ and cables_ are at end_q_ (no evaluation since that step)
  bool q0dot_is_zero_ = true;    ///< no secondary objective: q0dot_ is 0 and its term is skipped
  bool has_secondary_ = false;   ///< a rest or limit gain > 0 (fixed at construction)
  Joints qdot_free_;             ///< the rate before clamping (clamped_damped_solve)
  Vec3<S> step_desired_ = Vec3<S>::Zero();   ///< desired position at the step's start [m]
  Vec3<S> step_direction_ = Vec3<S>::UnitZ();  ///< desired direction at the step's start (direction task)
  TaskVector step_error_ = TaskVector::Zero();  ///< task error e at the step's start
  S step_command_ = S(0);        ///< e . v at the step's start: the error the step is commanded to close, per second
  int stall_ = 0;                ///< steps in the current window (update_stall)
  S window_start_error2_ = S(0); ///< squared task error at the window's start
  bool step_far_ = false;        ///< the step started at least unreachable_error from its target
  S closed_sum_ = S(0);          ///< sum over the window of e . (dxd - de)
  S commanded_sum_ = S(0);       ///< sum over the window of (e . v) h
  Status stall_status_ = Status::ok;  ///< update_stall()'s last result
  StepCounts counts_{};
};

}  // namespace ccr
