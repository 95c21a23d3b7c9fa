#pragma once
/// \file clik.hpp
/// Closed-loop inverse kinematics (eq. 17), integrated with fixed-step RK4:
///   qdot = J* (xd_dot + Kp (xd - x)) + (I - J* J) q0dot,
///   J* = J^T (J J^T + lambda^2 I)^-1  (damped least squares),
/// the task-size matrix factored once per evaluation and reused for the null-space
/// term, so no m x m projector is ever formed. Also the hard limits, the secondary
/// objectives for q0dot, a one-shot IK to a point, and a run that streams each step.
///
/// Real-time contract: after construction, rate(), step(), solve_to() and run() allocate
/// nothing (for fixed N and for Dynamic), throw nothing and return a Status. One solver
/// per thread; the model it reads may be shared.
///
/// Damping bias: with the null-space term, the tip velocity error is
///   xd_dot - J qdot = lambda^2 A^-1 (v - J q0dot) ... see docs/solver.md; in steady
/// tracking the error settles at |e| <= lambda^2 / (sigma_min^2 + lambda^2) (|xd_dot| + |J q0dot|) / kp_min.

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "ccr/cables.hpp"
#include "ccr/detail/spd_solver.hpp"
#include "ccr/kinematics.hpp"
#include "ccr/paths.hpp"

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
};

/// Result of the one-shot IK.
template <typename S>
struct IkResult {
  Status status = Status::invalid_input;  ///< ok, limit_active (converged with a limit active), unreachable, invalid_input
  int iterations = 0;
  S error = std::numeric_limits<S>::infinity();  ///< final task error norm
};

/// One recorded instant of a run (DESIGN section 6's CSV row).
template <typename S, int N>
struct StepRecord {
  S t = S(0);                 ///< [s]
  Vec3<S> xd, xd_dot;         ///< desired tip position [m] and velocity [m/s]
  Vec3<S> x;                  ///< tip position reached [m]
  Vec3<S> e;                  ///< tracking error xd - x [m]
  S orientation_error = S(0); ///< |orientation rows of the task error| (direction, pose tasks)
  JointVector<S, N> q;        ///< configuration, in the model's chart and angle convention
  JointVector<S, N> qdot;     ///< its rate (eq. 17) [units of q / s]
  SectionVector<S, N> s;      ///< arc lengths [m]
  CableVector<S, N> delta;       ///< rest-referenced change Delta L [m]
  CableVector<S, N> delta_bend;  ///< the paper's bending-only change [m]
  CableVector<S, N> speed;       ///< d(Delta L)/dt [m/s]
  CableVector<S, N> accel;       ///< d^2(Delta L)/dt^2 [m/s^2]
  Status status = Status::ok;    ///< the step's status
};

/// Checks options against a model (sizes, signs, SPD gain). Never throws.
template <typename S, int N>
BuildResult check_solver_options(const Model<S, N>& model, const SolverOptions<S>& o, Task task) {
  using detail::fail;
  const int r = task_rows(task);
  if (!std::isfinite(o.dt) || !(o.dt > S(0))) return fail("solver.dt: must be finite and > 0 s");
  if (!o.gain.allFinite()) return fail("solver.gain: must be finite");
  const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> K = o.gain.topLeftCorner(r, r);
  if (((K - K.transpose()).cwiseAbs().maxCoeff()) > S(1e-9) * (S(1) + K.cwiseAbs().maxCoeff()))
    return fail("solver.gain: Kp must be symmetric");
  Eigen::LLT<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> llt(K);
  if (llt.info() != Eigen::Success) return fail("solver.gain: Kp must be positive definite");
  if (!std::isfinite(o.damping) || o.damping < S(0)) return fail("solver.damping: must be finite and >= 0");
  if (!std::isfinite(o.damping_max) || o.damping_max < S(0)) return fail("solver.damping_max: must be finite and >= 0");
  if (!std::isfinite(o.singular_threshold) || !(o.singular_threshold > S(0)))
    return fail("solver.singular_threshold: must be finite and > 0");
  if (o.damping_mode == DampingMode::constant && !(o.damping > S(0)))
    return fail("solver.damping: constant damping must be > 0 (lambda = 0 is undamped and fails at singularities)");
  if (!std::isfinite(o.rest_gain) || o.rest_gain < S(0)) return fail("solver.rest_gain: must be finite and >= 0");
  if (o.q_rest.size() != 0 && o.q_rest.size() != model.dof())
    return fail("solver.q_rest: has " + std::to_string(o.q_rest.size()) + " values, the model has " +
                std::to_string(model.dof()) + " joint variables");
  if (!o.q_rest.allFinite()) return fail("solver.q_rest: must be finite");
  if (o.rest_gain > S(0) && o.q_rest.size() == 0) return fail("solver.q_rest: required when rest_gain > 0");
  if (!std::isfinite(o.limit_gain) || o.limit_gain < S(0)) return fail("solver.limit_gain: must be finite and >= 0");
  if (!std::isfinite(o.limit_margin) || !(o.limit_margin > S(0)) || !(o.limit_margin < S(1)))
    return fail("solver.limit_margin: must be in (0, 1)");
  if (!o.target_direction.allFinite() || std::abs(o.target_direction.norm() - S(1)) > S(1e-6))
    return fail("solver.target_direction: must be a unit vector");
  if (!detail::is_rotation(o.target_rotation)) return fail("solver.target_rotation: must be a proper rotation matrix");
  if (!std::isfinite(o.unreachable_error) || !(o.unreachable_error > S(0)))
    return fail("solver.unreachable_error: must be > 0 m");
  if (o.unreachable_window < 1) return fail("solver.unreachable_window: must be >= 1");
  if (!std::isfinite(o.ik_tolerance) || !(o.ik_tolerance > S(0))) return fail("solver.ik_tolerance: must be > 0");
  if (o.ik_max_iterations < 1) return fail("solver.ik_max_iterations: must be >= 1");
  if (!std::isfinite(o.ik_max_step) || !(o.ik_max_step > S(0))) return fail("solver.ik_max_step: must be > 0");
  return {};
}

/// |kappa| limit of section i [1/m]: the model's kappa_max, and r kappa < 1 (with a 1e-6
/// relative margin) for the largest hole radius r through its disks.
template <typename S, int N>
S curvature_limit(const Model<S, N>& model, int i) {
  return model.hole_radius_max[i] > S(0) ? std::min(model.kappa_max[i], (S(1) - S(1e-6)) / model.hole_radius_max[i])
                                         : model.kappa_max[i];
}

/// Projects q onto the model's hard limits: |beta| <= beta_max, |kappa| <= min(kappa_max,
/// (1 - 1e-6) / r_max) (r kappa < 1), s in [s_min, s_max] in the extensible charts.
/// Returns true when q was changed. Allocates nothing.
template <typename S, int N, typename Derived>
bool project_to_limits(const Model<S, N>& model, Eigen::MatrixBase<Derived>& q) {
  using std::abs;
  using std::copysign;
  using std::sqrt;
  const int d = model.dof_per_section();
  bool changed = false;
  auto clamp = [&changed](S& x, S lo, S hi) {
    if (x < lo) {
      x = lo;
      changed = true;
    } else if (x > hi) {
      x = hi;
      changed = true;
    }
  };
  for (int i = 0; i < model.n; ++i) {
    const S kappa_lim = curvature_limit(model, i);
    const S L = model.lengths[i];
    switch (model.chart) {
      case Chart::paper: {
        S& kappa = q(i * d);
        S& beta = q(i * d + 1);
        clamp(beta, -model.beta_max[i], model.beta_max[i]);
        // Feasible |kappa| for this beta: [|beta| / s_max, min(kappa_lim, |beta| / s_min)], sign of beta.
        if (beta == S(0)) break;  // outside the chart; forward_kinematics reports it
        const S b = abs(beta);
        if (b > kappa_lim * model.s_max[i]) {
          beta = copysign(kappa_lim * model.s_max[i], beta);
          changed = true;
        }
        const S lo = abs(beta) / model.s_max[i];
        const S hi = std::min(kappa_lim, abs(beta) / model.s_min[i]);
        S k = (kappa * beta > S(0)) ? abs(kappa) : S(0);  // opposite signs mean s < 0: push to s_min side
        if (!(kappa * beta > S(0))) {
          k = hi;
          changed = true;
        }
        clamp(k, lo, hi);
        if (k > S(0)) kappa = copysign(k, beta);
        break;
      }
      case Chart::inextensible: {
        const S b_lim = std::min(model.beta_max[i], kappa_lim * L);
        clamp(q(i * d), -b_lim, b_lim);
        break;
      }
      case Chart::exponential:
      case Chart::exponential_extensible: {
        if (model.chart == Chart::exponential_extensible) clamp(q(i * d + 2), model.s_min[i], model.s_max[i]);
        const S s = model.chart == Chart::exponential_extensible ? q(i * d + 2) : L;
        const S b_lim = std::min(model.beta_max[i], kappa_lim * s);
        const S b = sqrt(q(i * d) * q(i * d) + q(i * d + 1) * q(i * d + 1));
        if (b > b_lim) {
          q(i * d) *= b_lim / b;
          q(i * d + 1) *= b_lim / b;
          changed = true;
        }
        break;
      }
    }
  }
  return changed;
}

/// Closed-loop IK solver for a model, a task and options; holds every buffer it needs.
template <typename S, int N, Task T = Task::position>
class ClikSolver {
 public:
  static constexpr int kRows = task_rows(T);
  using Joints = JointVector<S, N>;
  using TaskVector = Eigen::Matrix<S, kRows, 1>;
  using TaskMatrix = Eigen::Matrix<S, kRows, kRows>;
  using TaskJacobian = Eigen::Matrix<S, kRows, Eigen::Dynamic, Eigen::ColMajor, kRows, times(3, N)>;
  using Record = StepRecord<S, N>;

  /// Sizes the workspace for model (which must outlive the solver) and checks options:
  /// see setup(). The only allocations happen here (Dynamic N).
  ClikSolver(const Model<S, N>& model, const SolverOptions<S>& options)
      : model_(&model),
        options_(options),
        setup_(check_solver_options(model, options, T)),
        kin_(model),
        cables_(model),
        J_x_(3, model.dof()),
        J_w_(3, model.dof()),
        J_(kRows, model.dof()),
        q_rest_(model.dof()),
        q0dot_(model.dof()),
        k1_(model.dof()), k2_(model.dof()), k3_(model.dof()), k4_(model.dof()),
        stage_(model.dof()), start_(model.dof()),
        qdot_plus_(model.dof()), qdot_minus_(model.dof()),
        speed_plus_(model.cable_count), speed_minus_(model.cable_count) {
    gain_ = options.gain.template topLeftCorner<kRows, kRows>();
    gain_is_scalar_ = gain_ == TaskMatrix::Identity() * gain_(0, 0);
    if (options.q_rest.size() == model.dof()) q_rest_ = options.q_rest;
    else q_rest_.setZero();
    detail::resize(blocking_, model.n);
    stage_scratch_.setZero(model.dof());
    travel_limited_ = std::isfinite(model.cable_travel) && model.cable_count > 0;
    cable_unit_.setZero(model.cable_count);
    cable_rates_.setZero(model.cable_count);
    axis_scratch_.setZero(model.dof());
    dense_axes_.setZero(model.dof(), model.dof());
    J_free_.setZero(kRows, model.dof());
    q0dot_free_.setZero(model.dof());
    // Size the record once, so that filling it never allocates.
    record_.q.setZero(model.dof());
    record_.qdot.setZero(model.dof());
    record_.s.setZero(model.n);
    record_.delta.setZero(model.cable_count);
    record_.delta_bend.setZero(model.cable_count);
    record_.speed.setZero(model.cable_count);
    record_.accel.setZero(model.cable_count);
    reset();
  }

  /// Outcome of the set-up checks: a solver whose setup() failed returns invalid_input everywhere.
  const BuildResult& setup() const { return setup_; }
  const Model<S, N>& model() const { return *model_; }
  const SolverOptions<S>& options() const { return options_; }
  /// Kinematics at the configuration of the last evaluation.
  const KinematicsData<S, N>& kinematics() const { return kin_; }
  /// Task error (xd - x, then the orientation rows) at the last evaluation.
  const TaskVector& task_error() const { return error_; }
  /// Desired point at the last evaluation.
  const PathPoint<S>& desired() const { return desired_; }
  /// lambda used at the last evaluation.
  S damping() const { return lambda_; }

  /// Forgets the stall history used to detect unreachable targets.
  void reset() {
    best_error_ = std::numeric_limits<S>::infinity();
    stall_ = 0;
    stall_status_ = Status::ok;
  }

  /// Eq. (17) at (t, q): writes qdot. Leaves kinematics() at q. Allocates nothing. A single
  /// evaluation has no history, so it never returns unreachable (step() and run() do).
  template <typename Path>
  Status rate(const Path& path, S t, const Joints& q, Joints& qdot) {
    if (setup_.status != Status::ok || q.size() != model_->dof() || qdot.size() != model_->dof())
      return Status::invalid_input;
    const PathPoint<S> desired = evaluate_path(path, t);
    return dispatch_chart(model_->chart, Status::invalid_input,
                          [&](auto chart) { return rate_in<decltype(chart)::value>(desired, q, qdot); });
  }

  /// One RK4 step of size options().dt from (t, q); q is advanced in place. With
  /// enforce_limits every stage is projected onto the hard limits. Counts toward the stall
  /// history (unreachable). Allocates nothing. On invalid_input q is left unchanged.
  template <typename Path>
  Status step(const Path& path, S t, Joints& q) {
    if (setup_.status != Status::ok || q.size() != model_->dof()) return Status::invalid_input;
    const PathPoint<S> desired = evaluate_path(path, t);
    return dispatch_chart(model_->chart, Status::invalid_input, [&](auto chart) {
      constexpr Chart C = decltype(chart)::value;
      const Status s1 = rate_in<C>(desired, q, k1_);
      if (s1 == Status::invalid_input) return s1;
      const Status s = advance_in<C>(path, t, q, s1);
      if (s == Status::invalid_input) return s;
      return worst(s, update_stall(s1 == Status::limit_active || s == Status::limit_active));
    });
  }
  /// One-shot IK: iterates the damped step dq = J* e (no path velocity) toward a fixed
  /// target position (and the options' orientation target for the orientation tasks)
  /// until |e| < ik_tolerance. With limit_gain > 0 the converged q is then moved in the
  /// null space out of the limit margins as far as the task allows (so that a run does not
  /// start with the avoidance pushing), and converged again. Returns unreachable when the
  /// error stops decreasing above the tolerance; ok when converged, limit_active when
  /// converged with a limit at its bound. Allocates nothing.
  IkResult<S> solve_to(const Vec3<S>& target, Joints& q) {
    IkResult<S> result;
    if (setup_.status != Status::ok || q.size() != model_->dof() || !target.allFinite() || !q.allFinite())
      return result;
    desired_ = PathPoint<S>{target, Vec3<S>::Zero()};
    // Start inside the hard limits: a converged q must satisfy them even when the start does not.
    if (options_.enforce_limits) project_to_all_limits(q);
    result = converge(q, 0);
    if (result.status == Status::ok && options_.limit_gain > S(0) && limit_intrusion() > S(0)) {
      start_ = q;  // the converged q, kept in case the relaxed one does not converge again
      const int relaxed = relax_limit_margins(q, result.iterations);
      const IkResult<S> polished = converge(q, relaxed);
      if (polished.status == Status::ok) {
        result = polished;
      } else {
        q = start_;
        result.iterations = converge(q, polished.iterations).iterations;
      }
    }
    if (result.status == Status::ok && at_a_limit()) result.status = Status::limit_active;
    return result;
  }

  /// Runs from q at t0 to t_end, calling sink(const StepRecord&) at t0 and after every
  /// record_every-th step (and at the end). With start_on_path, first solves the one-shot
  /// IK to the path's start and returns unreachable (sink never called) if that fails.
  /// q ends at the final configuration. The record is owned by the solver: copy what
  /// you keep. Returns the worst step status. Allocates nothing.
  template <typename Path, typename Sink>
  Status run(const Path& path, Joints& q, S t0, S t_end, Sink&& sink, int record_every = 1,
             bool start_on_path = true) {
    if (setup_.status != Status::ok || !(t_end >= t0) || record_every < 1 || q.size() != model_->dof())
      return Status::invalid_input;
    reset();
    Status worst_status = Status::ok;
    if (start_on_path) {
      const IkResult<S> ik = solve_to(evaluate_path(path, t0).position, q);
      if (ik.status == Status::unreachable || ik.status == Status::invalid_input) return ik.status;
      worst_status = worst(worst_status, ik.status);
    } else if (options_.enforce_limits && project_to_all_limits(q)) {
      worst_status = worst(worst_status, Status::limit_active);  // start inside the hard limits, as solve_to does
    }
    const long steps = static_cast<long>(std::ceil((t_end - t0) / options_.dt - S(1e-9)));
    for (long k = 0;; ++k) {
      const S t = t0 + S(k) * options_.dt;
      const bool last = k == steps;
      const bool record = last || k % record_every == 0;
      Status st = Status::ok;
      if (record) {
        st = cable_acceleration(path, t, q);
        if (st == Status::invalid_input) return st;
      }
      const Status s1 = rate(path, t, q, k1_);
      if (s1 == Status::invalid_input) return s1;
      st = worst(st, worst(s1, stall_status_));  // the stall as of the step that led here
      if (record) {
        st = fill_record(t, q, st);
        worst_status = worst(worst_status, st);
        sink(static_cast<const Record&>(record_));
      }
      if (last) break;
      const Status sa = advance(path, t, q, s1);
      if (sa == Status::invalid_input) return sa;
      const bool limited = s1 == Status::limit_active || sa == Status::limit_active;
      worst_status = worst(worst_status, worst(sa, update_stall(limited)));
    }
    return worst_status;
  }

 private:
  /// Joint count for chart C known at compile time (fixed N), else Dynamic.
  static constexpr int joints_in(Chart C) { return N == Dynamic ? Dynamic : dof_per_section(C) * N; }
  /// x (model.dof() entries) as a vector of compile-time size M (M = Dynamic: run-time size).
  template <int M>
  static Eigen::Map<Eigen::Matrix<S, M, 1>> fixed(Joints& x) {
    return Eigen::Map<Eigen::Matrix<S, M, 1>>(x.data(), x.size());
  }
  template <int M>
  static Eigen::Map<const Eigen::Matrix<S, M, 1>> fixed(const Joints& x) {
    return Eigen::Map<const Eigen::Matrix<S, M, 1>>(x.data(), x.size());
  }
  /// J_ with M columns known at compile time (M = Dynamic: run-time count).
  template <int M>
  Eigen::Map<Eigen::Matrix<S, kRows, M>> task_jacobian() {
    return Eigen::Map<Eigen::Matrix<S, kRows, M>>(J_.data(), kRows, J_.cols());
  }
  template <int M>
  Eigen::Map<const Eigen::Matrix<S, kRows, M>> task_jacobian() const {
    return Eigen::Map<const Eigen::Matrix<S, kRows, M>>(J_.data(), kRows, J_.cols());
  }

  /// rate() for chart C, at the desired point of the path (sizes checked by the caller).
  template <Chart C>
  Status rate_in(const PathPoint<S>& desired, const Joints& q, Joints& qdot) {
    constexpr int M = joints_in(C);
    desired_ = desired;
    if (!detail::all_finite(desired_.position) || !detail::all_finite(desired_.velocity)) return Status::invalid_input;
    Status status = detail::forward_kinematics_in<C>(*model_, kin_, q);
    kin_.status = status;
    if (status == Status::invalid_input) return status;
    if (travel_limited_) cable_lengths(*model_, kin_, cables_);
    task_jacobian_and_error<C>();
    TaskVector v;
    if (gain_is_scalar_) v = gain_(0, 0) * error_;
    else v.noalias() = gain_ * error_;
    v.template head<3>() += desired_.velocity;
    // A = J J^T + lambda^2 I, factored once; used for J* v and the null-space term.
    const TaskMatrix& A = task_gram_;
    lambda_ = options_.damping;
    if (options_.damping_mode == DampingMode::adaptive) {
      const S sigma_min = smallest_singular_value(A);
      const S ratio = sigma_min / options_.singular_threshold;
      if (ratio < S(1)) {
        lambda_ = std::sqrt(lambda_ * lambda_ + (S(1) - ratio * ratio) * options_.damping_max * options_.damping_max);
        status = worst(status, Status::near_singular);
      }
    }
    secondary_objective(q);
    bool limited = false;
    if (!clamped_damped_solve<M>(A, lambda_, v, qdot, limited)) return Status::invalid_input;
    if (limited) status = worst(status, Status::limit_active);
    if (!detail::all_finite(fixed<M>(qdot))) return Status::invalid_input;
    return status;
  }

  /// Fills J_ (task Jacobian) and error_ (task error) at the kinematics in kin_ (valid).
  void task_jacobian_and_error() {
    dispatch_chart(model_->chart, 0, [this](auto chart) {
      task_jacobian_and_error<decltype(chart)::value>();
      return 0;
    });
  }
  template <Chart C>
  CCR_FLATTEN void task_jacobian_and_error() {
    if constexpr (T == Task::position) {
      auto J = task_jacobian<joints_in(C)>();
      // J J^T accumulated while each column is in registers: diagonal (xx, yy, zz) and the
      // products with the column rotated, (xy, yz, zx).
      Vec4<S> diagonal = Vec4<S>::Zero(), off_diagonal = Vec4<S>::Zero();
      detail::tip_jacobians_in<C>(*model_, kin_, J, static_cast<decltype(J)*>(nullptr), [&](const Vec4<S>& c) {
        diagonal += c.cwiseProduct(c);
        off_diagonal += c.cwiseProduct(Vec4<S>(c[1], c[2], c[0], c[3]));  // c[3] = 0: a lane permutation
      });
      TaskMatrix& A = task_gram_;  // lower triangle only
      A(0, 0) = diagonal[0];
      A(1, 0) = off_diagonal[0];
      A(2, 0) = off_diagonal[2];
      A(1, 1) = diagonal[1];
      A(2, 1) = off_diagonal[1];
      A(2, 2) = diagonal[2];
    } else {
      detail::tip_jacobians_in<C>(*model_, kin_, J_x_, &J_w_);
      J_.template topRows<3>() = J_x_;
    }
    error_.template head<3>() = desired_.position - kin_.op_tip;
    if constexpr (T == Task::direction) {
      // z_dot = w x z = -[z]x w: rows -[z]x J_w (rank 2); error z_d - z.
      const Vec3<S> z = kin_.oR_tip.col(2);
      for (int c = 0; c < J_.cols(); ++c) J_.col(c).template tail<3>() = -z.cross(J_w_.col(c));
      error_.template tail<3>() = options_.target_direction - z;
    } else if constexpr (T == Task::pose) {
      J_.template bottomRows<3>() = J_w_;
      const Mat3<S>& R = kin_.oR_tip;
      const Mat3<S>& Rd = options_.target_rotation;
      error_.template tail<3>() =
          S(0.5) * (R.col(0).cross(Rd.col(0)) + R.col(1).cross(Rd.col(1)) + R.col(2).cross(Rd.col(2)));
    }
    if constexpr (T != Task::position) task_gram_ = gram<joints_in(C)>();
  }

  /// One IK iteration's step dq = J* e (error_), limits clamped; J_, its Gram and error_ current.
  bool ik_step(S lambda, Joints& dq) {
    bool limited = false;
    return clamped_damped_solve<Dynamic>(task_gram_, lambda, error_, dq, limited) && dq.allFinite();
  }

  /// Adds the step dq (at most ik_max_step long) to q and projects q onto the hard limits.
  void take_ik_step(Joints& q, Joints& dq) {
    const S step_norm = dq.norm();
    if (step_norm > options_.ik_max_step) dq *= options_.ik_max_step / step_norm;
    q += dq;
    if (options_.enforce_limits) project_to_all_limits(q);
  }

  /// forward_kinematics at q into kin_ (and the cable lengths when the travel is limited),
  /// then the task Jacobian and error. False outside the chart.
  bool evaluate_at(const Joints& q) {
    if (forward_kinematics(*model_, kin_, q) == Status::invalid_input) return false;
    if (travel_limited_) cable_lengths(*model_, kin_, cables_);
    task_jacobian_and_error();
    return true;
  }

  /// Damped steps dq = J* e (no secondary objective) toward desired_ until |e| < ik_tolerance
  /// (ok), no progress for 10 iterations or ik_max_iterations (unreachable), or a q outside
  /// the chart (invalid_input); iterations counted from `done`. kin_ and error_ end at q.
  IkResult<S> converge(Joints& q, int done) {
    IkResult<S> result;
    S last_error = std::numeric_limits<S>::infinity();
    int no_progress = 0;
    for (int it = done;; ++it) {
      result.iterations = it;
      if (!evaluate_at(q)) return result;
      const S err = error_.norm();
      result.error = err;
      if (err < options_.ik_tolerance) {
        result.status = Status::ok;
        return result;
      }
      no_progress = err < last_error * (S(1) - S(1e-4)) ? 0 : no_progress + 1;
      if (no_progress >= 10 || it >= done + options_.ik_max_iterations) break;
      last_error = std::min(last_error, err);
      // Levenberg-Marquardt-like damping that shrinks as the error does; limits that
      // block the step are clamped as in rate().
      const S lambda = std::max(options_.damping, std::min(S(0.1), err));
      q0dot_is_zero_ = true;
      if (!ik_step(lambda, stage_)) return result;
      take_ik_step(q, stage_);
    }
    result.status = Status::unreachable;
    return result;
  }

  /// From a converged q: steps dq = J* e + (I - J* J) p, p the limit push of secondary_objective
  /// at unit gain (each step would remove every margin intrusion alone), until no limit is
  /// inside its margin or the total intrusion stops falling (1e-3 relative, 10 iterations);
  /// at most ik_max_iterations. Returns the iteration count, from `done`.
  int relax_limit_margins(Joints& q, int done) {
    S best = limit_intrusion();
    int it = done, no_progress = 0;
    while (it < done + options_.ik_max_iterations && no_progress < 10) {
      ++it;
      q0dot_.setZero();
      add_limit_push(S(1));
      q0dot_is_zero_ = false;
      if (!ik_step(options_.damping, stage_)) break;
      take_ik_step(q, stage_);
      if (!evaluate_at(q)) break;  // converge() reports it
      const S intrusion = limit_intrusion();
      if (!(intrusion > S(0))) break;
      no_progress = intrusion < best * (S(1) - S(1e-3)) ? 0 : no_progress + 1;
      best = std::min(best, intrusion);
    }
    return it;
  }

  /// Sum over the limits inside their margin of (m - g) / m at kin_ (0: none inside).
  S limit_intrusion() const {
    S total = S(0);
    for (int i = 0; i < model_->n; ++i)
      for_each_limit(i, [&](S g, S scale, const Vec3<S>&) {
        const S margin = options_.limit_margin * scale;
        if (g < margin) total += (margin - g) / margin;
      });
    if (travel_limited_) {
      const S margin = options_.limit_margin * model_->cable_travel;
      for_each_cable_limit([&](int, S g, S) {
        if (g < margin) total += (margin - g) / margin;
      });
    }
    return total;
  }

  /// True when a limit of kin_ sits at its bound (within 1e-7 of its size).
  bool at_a_limit() const {
    bool any = false;
    for (int i = 0; i < model_->n; ++i)
      for_each_limit(i, [&](S g, S scale, const Vec3<S>&) { any = any || g <= S(1e-7) * scale; });
    if (travel_limited_)
      for_each_cable_limit([&](int, S g, S) { any = any || g <= S(1e-7) * model_->cable_travel; });
    return any;
  }

  /// qdot = J* v + (I - J* J) q0dot_ with A = J J^T (lower triangle, undamped) + lambda^2 I,
  /// factored once. Limits at their bound that qdot pushes beyond are clamped: solved
  /// again with J P and P q0dot, P the block-diagonal per-section projector off their
  /// gradients (sets limited). Modifies J_ and q0dot_ then. False if A is not SPD.
  template <int M>
  bool clamped_damped_solve(const TaskMatrix& A, S lambda, const TaskVector& v, Joints& qdot, bool& limited) {
    lambda_sq_ = lambda * lambda;
    if (!llt_.compute(A, lambda_sq_)) return false;
    damped_solve<M>(v, qdot);
    if (!options_.enforce_limits || !find_blocking_limits(qdot, false)) return true;
    // Active set: the clamped qdot may push other limits at their bound; add them and solve
    // again until none does (each pass adds at least one axis, so at most m passes).
    J_free_ = J_;
    q0dot_free_ = q0dot_;
    do {
      J_ = J_free_;
      for (int r = 0; r < kRows; ++r) {
        stage_scratch_ = J_.row(r).transpose();
        apply_limit_projector(stage_scratch_);
        J_.row(r) = stage_scratch_.transpose();
      }
      if (!q0dot_is_zero_) {
        q0dot_ = q0dot_free_;
        apply_limit_projector(q0dot_);
      }
      if (!llt_.compute(gram<M>(), lambda_sq_)) return false;
      damped_solve<M>(v, qdot);
      apply_limit_projector(qdot);  // removes round-off along the clamped directions
    } while (find_blocking_limits(qdot, true));
    limited = true;
    return true;
  }

  /// qdot = J* v + (I - J* J) q0dot with the factored A = J J^T + lambda^2 I; also the
  /// task-velocity residual |v - J qdot| = lambda^2 |A^-1 (v - J q0dot)| and |v| (update_stall()).
  template <int M>
  CCR_FLATTEN void damped_solve(const TaskVector& v, Joints& qdot) {
    const auto J = task_jacobian<M>();
    auto x = fixed<M>(qdot);
    task_command_sq_ = v.squaredNorm();
    if (q0dot_is_zero_) {
      const TaskVector y = llt_.solve(v);
      x.noalias() = J.transpose() * y;
      task_residual_sq_ = lambda_sq_ * lambda_sq_ * y.squaredNorm();
      return;
    }
    const auto q0 = fixed<M>(static_cast<const Joints&>(q0dot_));
    TaskVector Jq0;
    Jq0.noalias() = J * q0;
    const TaskVector y = llt_.solve(v - Jq0);
    x = q0;
    x.noalias() += J.transpose() * y;
    task_residual_sq_ = lambda_sq_ * lambda_sq_ * y.squaredNorm();
  }

  /// The lower triangle of J J^T (all the factorisations read), by column outer products.
  template <int M>
  TaskMatrix gram() const {
    const auto J = task_jacobian<M>();
    TaskMatrix A = TaskMatrix::Zero();
    for (int k = 0; k < J.cols(); ++k)
      for (int r = 0; r < kRows; ++r)
        for (int c = 0; c <= r; ++c) A(r, c) += J(r, k) * J(c, k);
    return A;
  }

  /// Collects the unit gradients of the limits g >= 0 that sit at their bound (g <= 1e-7 of
  /// the limit's size) while qdot decreases them, as the axes of the projector P of
  /// apply_limit_projector(). First pass (accumulate = false): the section limits (arc
  /// length, bending angle, curvature; they do not depend on theta) orthonormalised within
  /// their section, then the cable travels (dense gradients) orthonormalised against all
  /// axes so far. Later passes add, as dense axes, the limits that the clamped qdot still
  /// decreases. Returns true if it added an axis.
  bool find_blocking_limits(const Joints& qdot, bool accumulate) {
    const int d = model_->dof_per_section();
    bool added = false;
    if (!accumulate) dense_axis_count_ = 0;
    // Appends a (m values) as a dense axis once orthogonal to every axis so far.
    auto add_dense = [&](Joints& a) {
      const S norm0 = a.norm();
      apply_limit_projector(a);
      const S norm = a.norm();
      if (!(norm > S(1e-9) * norm0) || dense_axis_count_ >= dense_axes_.cols()) return;
      dense_axes_.col(dense_axis_count_++) = a / norm;
      added = true;
    };
    for (int i = 0; i < model_->n; ++i) {
      LimitBasis& basis = blocking_[i];
      if (!accumulate) basis.count = 0;
      const Mat3<S>& dxi_dq = kin_.sections[i].dxi_dq;
      for_each_limit(i, [&](S g, S scale, const Vec3<S>& grad_xi) {
        if (!(g <= S(1e-7) * scale)) return;
        Vec3<S> a = Vec3<S>::Zero();
        for (int c = 0; c < d; ++c) a[c] = grad_xi.dot(dxi_dq.col(c));
        S rate_g = S(0);
        for (int c = 0; c < d; ++c) rate_g += a[c] * qdot[i * d + c];
        if (!(rate_g < S(0))) return;
        if (accumulate) {
          Joints& full = axis_scratch_;
          full.setZero();
          for (int c = 0; c < d; ++c) full[i * d + c] = a[c];
          add_dense(full);
          return;
        }
        for (int j = 0; j < basis.count; ++j) a -= basis.axes.col(j).dot(a) * basis.axes.col(j);
        const S norm = a.norm();
        if (!(norm > S(1e-12))) return;
        basis.axes.col(basis.count++) = a / norm;
        added = true;
      });
    }
    if (!travel_limited_) return added;
    // Cables at their travel that qdot pulls further: dg/dt = a . qdot < 0 with g = travel - |delta|.
    cable_length_rates(*model_, kin_, cables_, qdot, cable_rates_);
    for_each_cable_limit([&](int j, S g, S sign) {
      if (!(g <= S(1e-7) * model_->cable_travel) || !(sign * cable_rates_[j] < S(0))) return;
      cable_limit_gradient(j, sign, axis_scratch_);
      add_dense(axis_scratch_);
    });
    return added;
  }

  /// Calls visit(j, g, sign) for every cable j at kin_ (cable_lengths done) with
  /// g = cable_travel - |delta_j| [m] and sign = the sign of delta_j (+1 at 0).
  template <typename Visit>
  void for_each_cable_limit(Visit&& visit) const {
    for (int j = 0; j < model_->cable_count; ++j) {
      const S delta = cables_.delta[j];
      visit(j, model_->cable_travel - std::abs(delta), delta < S(0) ? S(-1) : S(1));
    }
  }

  /// a = dg/dq of cable j's travel limit g = cable_travel - |delta_j| (sign: of delta_j):
  /// since d(delta)/dq = -J_l, a = sign J_l^T e_j, in O(n + cables).
  void cable_limit_gradient(int j, S sign, Joints& a) {
    cable_unit_.setZero();
    cable_unit_[j] = sign;
    cable_jacobian_transpose_times(*model_, kin_, cables_, cable_unit_, a);
  }

  /// Moves q back onto the cable travel where a cable exceeds it: per sweep, the worst
  /// cable's linearised minimal-norm correction q += (|delta| - travel) a / |a|^2 (a = dg/dq),
  /// then the other hard limits again (cyclic projection); up to 32 sweeps, until every
  /// excess is below 1e-12 of the travel. Leaves kin_ and cables_ at q. True if q changed.
  bool project_to_cable_travel(Joints& q) {
    bool changed = false;
    for (int sweep = 0; sweep < 32; ++sweep) {
      if (forward_kinematics(*model_, kin_, q) == Status::invalid_input) return changed;
      cable_lengths(*model_, kin_, cables_);
      int worst_cable = -1;
      S worst_excess = S(1e-12) * model_->cable_travel, worst_sign = S(1);
      for_each_cable_limit([&](int j, S g, S sign) {
        if (-g > worst_excess) {
          worst_cable = j;
          worst_excess = -g;
          worst_sign = sign;
        }
      });
      if (worst_cable < 0) return changed;
      Joints& a = axis_scratch_;
      cable_limit_gradient(worst_cable, worst_sign, a);
      const S a2 = a.squaredNorm();
      if (!(a2 > S(0))) return changed;
      q += (worst_excess / a2) * a;
      project_to_limits(*model_, q);
      changed = true;
    }
    return changed;
  }

  /// Largest |delta_j| - cable_travel at cables_ [m] (<= 0: every cable within its travel).
  S cable_excess() const {
    S excess = -std::numeric_limits<S>::infinity();
    for_each_cable_limit([&](int, S g, S) { excess = std::max(excess, -g); });
    return excess;
  }

  /// q <- start_ + alpha (q - start_) with the largest alpha in [0, 1] (bisection, 30 halvings)
  /// that keeps every cable within its travel, then the other hard limits; start_ (the step's
  /// start) is taken as inside. Leaves kin_ and cables_ at q.
  void shorten_to_cable_travel(Joints& q) {
    S inside = S(0), outside = S(1);
    for (int it = 0; it < 30; ++it) {
      const S alpha = (inside + outside) / S(2);
      stage_ = start_ + alpha * (q - start_);
      project_to_limits(*model_, stage_);
      const bool ok = forward_kinematics(*model_, kin_, stage_) != Status::invalid_input &&
                      (cable_lengths(*model_, kin_, cables_), cable_excess() <= S(1e-12) * model_->cable_travel);
      (ok ? inside : outside) = alpha;
    }
    stage_ = start_ + inside * (q - start_);
    project_to_limits(*model_, stage_);
    q = stage_;
    forward_kinematics(*model_, kin_, q);
    cable_lengths(*model_, kin_, cables_);
  }

  /// project_to_limits, and the cable travel when it is finite.
  bool project_to_all_limits(Joints& q) {
    const bool changed = project_to_limits(*model_, q);
    return (travel_limited_ && project_to_cable_travel(q)) || changed;
  }

  /// x <- P x: removes from each section's block its components along the blocking limits.
  void apply_limit_projector(Joints& x) const {
    const int d = model_->dof_per_section();
    for (int i = 0; i < model_->n; ++i) {
      const LimitBasis& basis = blocking_[i];
      for (int j = 0; j < basis.count; ++j) {
        S dot = S(0);
        for (int c = 0; c < d; ++c) dot += basis.axes(c, j) * x[i * d + c];
        for (int c = 0; c < d; ++c) x[i * d + c] -= dot * basis.axes(c, j);
      }
    }
    for (int k = 0; k < dense_axis_count_; ++k) x -= dense_axes_.col(k).dot(x) * dense_axes_.col(k);
  }

  S curvature_limit(int i) const { return ccr::curvature_limit(*model_, i); }

  /// sigma_min of J from A = J J^T (before damping). The direction task's 6 rows have rank 5
  /// by construction (z . z_dot = 0, eigenvector (0, z)): its smallest eigenvalue is that
  /// structural zero, so the task's own sigma_min is the second smallest.
  static S smallest_singular_value(const TaskMatrix& A) {
    Eigen::SelfAdjointEigenSolver<TaskMatrix> eig;
    eig.computeDirect(A, Eigen::EigenvaluesOnly);  // closed form for 3 x 3, iterative otherwise
    return std::sqrt(std::max(eig.eigenvalues()[T == Task::direction ? 1 : 0], S(0)));
  }

  /// Calls visit(g, scale, grad_xi) for each finite limit g >= 0 of section i at kin_, with
  /// grad_xi = dg/d(s, u, v) and scale the limit's size: the arc length in the extensible
  /// charts (g = s - s_min and s_max - s, scale L0), the bending angle (g = beta_max - |beta|,
  /// scale beta_max) and the curvature (g = kappa_lim - |kappa|, scale kappa_lim). The last
  /// two are skipped at beta = 0, where they are at their widest.
  template <typename Visit>
  void for_each_limit(int i, Visit&& visit) const {
    const SectionState<S>& st = kin_.sections[i];
    if (is_extensible(model_->chart)) {
      visit(st.s - model_->s_min[i], model_->lengths[i], Vec3<S>(S(1), S(0), S(0)));
      if (std::isfinite(model_->s_max[i]))
        visit(model_->s_max[i] - st.s, model_->lengths[i], Vec3<S>(S(-1), S(0), S(0)));
    }
    if (!(st.beta > S(0))) return;
    const Vec3<S> dbeta(S(0), st.u / st.beta, st.v / st.beta);
    if (std::isfinite(model_->beta_max[i])) visit(model_->beta_max[i] - st.beta, model_->beta_max[i], Vec3<S>(-dbeta));
    const S kappa_lim = curvature_limit(i);
    if (std::isfinite(kappa_lim)) {
      const S kappa = st.beta / st.s;  // d kappa = d beta / s - kappa ds / s
      visit(kappa_lim - kappa, kappa_lim, Vec3<S>(Vec3<S>(kappa / st.s, S(0), S(0)) - dbeta / st.s));
    }
  }

  /// q0dot_ = -k_rest (q - q_rest) + k_lim sum_k (m_k - g_k) a_k / |a_k|^2 over the limits
  /// g_k of for_each_limit inside their margin (g_k < m_k = limit_margin x scale), with
  /// a_k = dg_k/dq: each intrusion alone would recede as dg_k/dt = k_lim (m_k - g_k), a
  /// first-order return with time constant 1 / k_lim whatever the units of g_k.
  void secondary_objective(const Joints& q) {
    q0dot_is_zero_ = !(options_.rest_gain > S(0)) && !(options_.limit_gain > S(0));
    if (q0dot_is_zero_) return;
    q0dot_.setZero();
    if (options_.rest_gain > S(0)) q0dot_ = -options_.rest_gain * (q - q_rest_);
    if (options_.limit_gain > S(0)) add_limit_push(options_.limit_gain);
  }

  /// q0dot_ += gain sum_k (m_k - g_k) a_k / |a_k|^2 (secondary_objective()) at kin_.
  void add_limit_push(S gain) {
    const int d = model_->dof_per_section();
    for (int i = 0; i < model_->n; ++i) {
      const Mat3<S>& dxi_dq = kin_.sections[i].dxi_dq;
      for_each_limit(i, [&](S g, S scale, const Vec3<S>& grad_xi) {
        const S margin = options_.limit_margin * scale;
        if (!(g < margin)) return;
        Vec3<S> a = Vec3<S>::Zero();
        for (int c = 0; c < d; ++c) a[c] = grad_xi.dot(dxi_dq.col(c));
        const S a2 = a.squaredNorm();
        if (!(a2 > S(0))) return;
        const S push = gain * (margin - g) / a2;
        for (int c = 0; c < d; ++c) q0dot_[i * d + c] += push * a[c];
      });
    }
    if (!travel_limited_) return;
    const S margin = options_.limit_margin * model_->cable_travel;
    for_each_cable_limit([&](int j, S g, S sign) {
      if (!(g < margin)) return;
      Joints& a = axis_scratch_;
      cable_limit_gradient(j, sign, a);
      const S a2 = a.squaredNorm();
      if (a2 > S(0)) q0dot_ += (gain * (margin - g) / a2) * a;
    });
  }

  /// Stall detection, once per step, from its last evaluation: a step stalls when the task
  /// error is above unreachable_error, has not improved on its best by 1e-4 relative, and
  /// either a limit was clamped or projected in the step (`limited`) or most of the
  /// commanded task velocity v cannot be produced (|v - J qdot| > |v| / 2): the target pulls
  /// the tip where it cannot go. unreachable after unreachable_window consecutive stalled
  /// steps. Tracking with a steady lag and no limit (the task velocity met) never stalls.
  Status update_stall(bool limited) {
    const S err = error_.norm();
    const bool improved = err < best_error_ * (S(1) - S(1e-4));
    const bool close = err < options_.unreachable_error;
    if (improved || close) best_error_ = err;
    const bool blocked = limited || task_residual_sq_ > S(0.25) * task_command_sq_;  // |v - J qdot| > |v| / 2
    stall_ = improved || close || !blocked ? 0 : stall_ + 1;
    stall_status_ = stall_ >= options_.unreachable_window ? Status::unreachable : Status::ok;
    return stall_status_;
  }

  /// The rest of an RK4 step once k1_ = rate(t, q) is known.
  template <typename Path>
  Status advance(const Path& path, S t, Joints& q, Status status) {
    return dispatch_chart(model_->chart, Status::invalid_input,
                          [&](auto chart) { return advance_in<decltype(chart)::value>(path, t, q, status); });
  }

  /// advance() for chart C: the stages combined in place by loops of compile-time length
  /// (fixed N), the path evaluated once for the two middle stages.
  template <Chart C, typename Path>
  Status advance_in(const Path& path, S t, Joints& q, Status status) {
    constexpr int M = joints_in(C);
    const int m = M == Dynamic ? static_cast<int>(q.size()) : M;
    const S h = options_.dt;
    for (int j = 0; j < m; ++j) start_[j] = q[j];
    bool limited = false;
    auto evaluate = [&](const Joints& k, S factor, const PathPoint<S>& desired, Joints& k_next) {
      for (int j = 0; j < m; ++j) stage_[j] = start_[j] + factor * k[j];
      if (options_.enforce_limits && project_to_limits(*model_, stage_)) limited = true;
      const Status s = rate_in<C>(desired, stage_, k_next);
      status = worst(status, s);
      return s != Status::invalid_input;
    };
    const PathPoint<S> mid = evaluate_path(path, t + h / S(2));
    if (!evaluate(k1_, h / S(2), mid, k2_) || !evaluate(k2_, h / S(2), mid, k3_) ||
        !evaluate(k3_, h, evaluate_path(path, t + h), k4_))
      return Status::invalid_input;
    const S h6 = h / S(6);
    for (int j = 0; j < m; ++j) q[j] = start_[j] + h6 * (k1_[j] + S(2) * k2_[j] + S(2) * k3_[j] + k4_[j]);
    if (options_.enforce_limits && project_to_all_limits(q)) limited = true;
    if (!detail::all_finite(fixed<M>(q))) {
      q = start_;
      return Status::invalid_input;
    }
    if (options_.enforce_limits && travel_limited_ && cable_excess() > S(1e-9) * model_->cable_travel) {
      shorten_to_cable_travel(q);  // the projection did not converge: keep the travel by a shorter step
      limited = true;
    }
    return limited ? worst(status, Status::limit_active) : status;
  }

  /// record_.accel: central difference of the cable speeds along the flow,
  /// (speed(t + eps, q + eps qdot) - speed(t - eps, q - eps qdot)) / (2 eps): O(eps^2).
  template <typename Path>
  Status cable_acceleration(const Path& path, S t, const Joints& q) {
    if (model_->cable_count == 0) return Status::ok;
    Status s = rate(path, t, q, k1_);
    if (s == Status::invalid_input) return s;
    const S eps = std::cbrt(std::numeric_limits<S>::epsilon()) * std::max(S(1), std::abs(t));
    for (int sign = -1; sign <= 1; sign += 2) {
      Joints& qdot = sign > 0 ? qdot_plus_ : qdot_minus_;
      CableVector<S, N>& speed = sign > 0 ? speed_plus_ : speed_minus_;
      stage_ = q + (S(sign) * eps) * k1_;
      if (options_.enforce_limits) project_to_limits(*model_, stage_);
      s = rate(path, t + S(sign) * eps, stage_, qdot);
      if (s == Status::invalid_input) return s;
      cable_lengths(*model_, kin_, cables_);
      cable_length_rates(*model_, kin_, cables_, qdot, speed);
    }
    record_.accel = -(speed_plus_ - speed_minus_) / (S(2) * eps);
    return Status::ok;
  }

  /// Fills record_ at (t, q) from the evaluation just made (kin_ at q, k1_ = qdot).
  Status fill_record(S t, const Joints& q, Status status) {
    record_.t = t;
    record_.xd = desired_.position;
    record_.xd_dot = desired_.velocity;
    record_.x = kin_.op_tip;
    record_.e = error_.template head<3>();
    record_.orientation_error = kRows > 3 ? error_.template tail<kRows - 3>().norm() : S(0);
    record_.q = q;
    record_.qdot = k1_;
    for (int i = 0; i < model_->n; ++i) record_.s[i] = kin_.sections[i].s;
    status = worst(status, cable_lengths(*model_, kin_, cables_));
    record_.delta = cables_.delta;
    record_.delta_bend = cables_.delta_bend;
    cable_length_rates(*model_, kin_, cables_, k1_, record_.speed);
    record_.speed = -record_.speed;
    record_.status = status;
    return status;
  }

  const Model<S, N>* model_;
  SolverOptions<S> options_;
  BuildResult setup_;
  KinematicsData<S, N> kin_;
  CableData<S, N> cables_;
  TipJacobian<S, N> J_x_, J_w_;
  TaskJacobian J_;
  TaskMatrix gain_;
  TaskMatrix task_gram_ = TaskMatrix::Zero();  ///< J J^T (lower triangle) of task_jacobian_and_error()
  bool gain_is_scalar_ = false;  ///< gain_ = k I: Kp e is a scaling
  detail::SpdSolver<S, kRows> llt_;
  TaskVector error_ = TaskVector::Zero();
  PathPoint<S> desired_{};
  S lambda_ = S(0);
  Joints q_rest_, q0dot_, k1_, k2_, k3_, k4_, stage_, start_, qdot_plus_, qdot_minus_;
  CableVector<S, N> speed_plus_, speed_minus_;
  Record record_{};
  /// Orthonormal gradients of the limits blocking one section (first `count` columns).
  struct LimitBasis {
    Mat3<S> axes = Mat3<S>::Zero();
    int count = 0;
  };
  SectionArray<LimitBasis, N> blocking_;
  Joints stage_scratch_;
  // Cable travel as a limit (travel_limited_: finite travel and cables).
  bool travel_limited_ = false;
  CableVector<S, N> cable_unit_, cable_rates_;  ///< e_j (signed), J_l qdot
  Joints axis_scratch_;                         ///< one limit's gradient (m values)
  /// Blocking-limit axes beyond the per-section ones (cables, later active-set passes):
  /// orthonormal, orthogonal to the section axes; the first dense_axis_count_ columns.
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, times(3, N), times(3, N)> dense_axes_;
  int dense_axis_count_ = 0;
  TaskJacobian J_free_;                         ///< J_ before clamping (clamped_damped_solve)
  Joints q0dot_free_;                           ///< q0dot_ before clamping
  S lambda_sq_ = S(0);      ///< lambda^2 of the last solve
  S task_residual_sq_ = S(0);  ///< |v - J qdot|^2 of the last solve
  S task_command_sq_ = S(0);   ///< |v|^2 of the last solve
  S best_error_ = S(0);     ///< smallest task error of the stall history
  int stall_ = 0;           ///< consecutive stalled steps
  Status stall_status_ = Status::ok;  ///< update_stall()'s last result
  bool q0dot_is_zero_ = true;  ///< no secondary objective: q0dot_ is 0 and its term is skipped
};

}  // namespace ccr
