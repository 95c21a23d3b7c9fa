#pragma once
/// \file run.hpp
/// A recorded run of the CLIK solver along a path, from t0 to exactly t_end: the step
/// count (one rule, capped before anything runs), a run that can be advanced in chunks,
/// stopped by its sink and resumed without losing its state (a binding checks for Ctrl-C
/// between chunks), and run() that does it all in one call. Offline: allocates nothing, but
/// its cost grows with the run's length.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "ccr/ik.hpp"
#include "ccr/recorder.hpp"

namespace ccr {

/// Most RK4 steps one run may take (1e8: about 2.7 days of motion at dt = 1 ms).
inline constexpr long kMaxRunSteps = 100000000L;

/// A step must span at least this many representable values of the scalar at t0 and at
/// t_end, so that every t_k = t0 + k dt is distinct and the steps keep their size.
inline constexpr int kMinStepSpacings = 1024;

/// RK4 steps from t0 to t_end with step dt, ceil((t_end - t0) / dt - 1e-9), as a
/// floating-point count (it may exceed any integer; the last step is the shorter one).
template <typename S>
S run_steps_needed(S t0, S t_end, S dt) noexcept {
  return std::ceil((t_end - t0) / dt - S(1e-9));
}

/// The smallest step [s] the time resolution allows: kMinStepSpacings spacings of the
/// scalar at max(|t0|, |t_end|).
template <typename S>
S smallest_run_step(S t0, S t_end) noexcept {
  using std::abs;
  const S t_far = std::max(abs(t0), abs(t_end));
  return S(kMinStepSpacings) * (std::nextafter(t_far, std::numeric_limits<S>::infinity()) - t_far);
}

/// RK4 steps of a run from t0 to t_end with step dt (run_steps_needed). Returns -1 when
/// the run cannot be made: a non-finite time, t_end < t0, dt <= 0, more than
/// kMaxRunSteps steps, or dt below smallest_run_step(t0, t_end).
template <typename S>
long run_step_count(S t0, S t_end, S dt) noexcept {
  if (!std::isfinite(t0) || !std::isfinite(t_end) || !std::isfinite(dt) || !(dt > S(0)) || !(t_end >= t0)) return -1;
  if (!(dt >= smallest_run_step(t0, t_end))) return -1;
  const S steps = run_steps_needed(t0, t_end, dt);
  if (!(steps <= S(kMaxRunSteps))) return -1;
  return static_cast<long>(steps);
}

/// Records a run of `steps` steps makes with one every record_every-th step: instants
/// k = 0..steps with k % record_every == 0, and the last.
inline long run_record_count(long steps, int record_every) noexcept {
  return steps / record_every + 1 + (steps % record_every != 0 ? 1 : 0);
}

/// A run in progress: the solver, the path, the times and the recorder. start() records
/// t0, then advance() takes steps and records every record_every-th instant and the last.
template <typename S, int N, Task T, typename Path>
class ClikRun {
 public:
  using Solver = ClikSolver<S, N, T>;
  using Joints = JointVector<S, N>;
  using Record = StepRecord<S, N>;

  /// The run of solver along path (both must outlive the run) from t0 to t_end.
  /// steps() is -1 (and start() returns invalid_input) when run_step_count refuses the times.
  ClikRun(Solver& solver, const Path& path, S t0, S t_end, int record_every = 1)
      : solver_(&solver),
        path_(&path),
        t0_(t0),
        t_end_(t_end),
        record_every_(record_every),
        steps_(run_step_count(t0, t_end, solver.options().dt)),
        recorder_(solver.model()) {}

  /// RK4 steps of the whole run (run_step_count), or -1.
  long steps() const noexcept { return steps_; }
  /// Steps taken so far.
  long steps_done() const noexcept { return k_; }
  /// True once the last instant was recorded, or the run failed.
  bool finished() const noexcept { return finished_; }
  /// The worst status so far.
  Status status() const noexcept { return status_; }
  /// Time of instant k: t0 + k dt, and t_end for the last.
  S time(long k) const noexcept { return k >= steps_ ? t_end_ : t0_ + S(k) * solver_->options().dt; }

  /// Starts the run from q: with start_on_path, the one-shot IK to the path's start
  /// (unreachable or invalid_input end the run, sink never called); else q is moved inside
  /// the hard limits (limit_active if it had to be). Then records t0 (sink(record)).
  /// Returns the status so far.
  template <typename Sink>
  Status start(Joints& q, Sink&& sink, bool start_on_path = true) {
    finished_ = true;
    status_ = Status::invalid_input;
    if (solver_->setup().status != Status::ok || steps_ < 0 || record_every_ < 1 || q.size() != solver_->model().dof())
      return status_;
    solver_->reset();
    status_ = Status::ok;
    k_ = 0;
    if (start_on_path) {
      const IkResult<S> ik = solve_to(*solver_, *path_, t0_, q);
      if (ik.status == Status::unreachable || ik.status == Status::invalid_input) return status_ = ik.status;
      status_ = worst(status_, ik.status);
    } else if (solver_->options().enforce_limits && start_inside_limits(q)) {
      status_ = worst(status_, Status::limit_active);
    }
    finished_ = false;
    record(q, sink);
    return status_;
  }

  /// Takes up to max_steps steps from q (the configuration start() or the last advance()
  /// left), recording as it goes. Stops early when the run ends, a step fails
  /// (invalid_input), or the sink returns false (a sink may return void or bool); a run
  /// stopped by its sink can be advanced again. Returns true while steps remain.
  template <typename Sink>
  bool advance(Joints& q, Sink&& sink, long max_steps) {
    for (long taken = 0; taken < max_steps && !finished_; ++taken) {
      const S t = time(k_);
      const S h = std::min(solver_->options().dt, t_end_ - t);
      const Status s = solver_->step(*path_, t, h, q);
      status_ = worst(status_, s);
      if (s == Status::invalid_input) {
        finished_ = true;
        break;
      }
      ++k_;
      if ((k_ == steps_ || k_ % record_every_ == 0) && !record(q, sink)) break;
    }
    return !finished_;
  }

 private:
  /// Records instant k_ (at q) and ends the run after the last. False when the sink asks
  /// to stop or the record failed.
  template <typename Sink>
  bool record(const Joints& q, Sink& sink) {
    const Status s = recorder_.record(*solver_, *path_, time(k_), q);
    status_ = worst(status_, s);
    if (k_ >= steps_ || s == Status::invalid_input) finished_ = true;
    if (s == Status::invalid_input) return false;
    if constexpr (std::is_same_v<decltype(sink(recorder_.last())), bool>) {
      return sink(recorder_.last());
    } else {
      sink(recorder_.last());
      return true;
    }
  }

  /// Projects q onto every hard limit (as a run's start); true if q changed.
  bool start_inside_limits(Joints& q) { return detail::ClikAccess::project_to_all_limits(*solver_, q); }

  Solver* solver_;
  const Path* path_;
  S t0_, t_end_;
  int record_every_;
  long steps_;
  StepRecorder<S, N> recorder_;
  long k_ = 0;
  bool finished_ = true;
  Status status_ = Status::invalid_input;
};

/// Runs from q at t0 to t_end, calling sink(const StepRecord&) at t0, after every
/// record_every-th step and at t_end (the last step shorter when dt does not divide the
/// span). With start_on_path, first solves the one-shot IK to the path's start and returns
/// unreachable (sink never called) if that fails. q ends at the final configuration. The
/// record is owned by the run: copy what you keep. A sink returning false stops the run.
/// Returns the worst status; invalid_input for times run_step_count refuses. Allocates nothing.
template <typename S, int N, Task T, typename Path, typename Sink>
Status run(ClikSolver<S, N, T>& solver, const Path& path, JointVector<S, N>& q, S t0, S t_end, Sink&& sink,
           int record_every = 1, bool start_on_path = true) {
  ClikRun<S, N, T, Path> r(solver, path, t0, t_end, record_every);
  const Status s = r.start(q, sink, start_on_path);
  if (r.finished()) return s;
  r.advance(q, sink, std::numeric_limits<long>::max());
  return r.status();
}

}  // namespace ccr
