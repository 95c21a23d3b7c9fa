#pragma once
/// \file statics/forward.hpp
/// Forward statics at order 0: the strains at which the cable tensions, the tip wrench and
/// the weight are in equilibrium (statics/equilibrium.hpp), by Newton's method on F(x) = 0
/// with the analytic H = dF/dx, warm-started from the caller's x, with load stepping
/// (continuation) built in and a fixed cap on the Newton iterations; and the closed form
/// with tensions alone. Below the real-time line: StaticsSolver allocates nothing after its
/// construction, throws nothing, and its cost is bounded by max_iterations (report()).

#include <cmath>
#include <cstdint>
#include <string>

#include "ccr/detail/small_dense.hpp"
#include "ccr/statics/equilibrium.hpp"

namespace ccr {
namespace statics {

/// Outcome of a forward statics solve.
enum class StaticsStatus : std::uint8_t {
  converged = 0,     ///< x is a stable equilibrium at the full load.
  cap_reached,       ///< the iteration cap stopped it: x is the equilibrium at report().load_factor < 1 (or the start).
  unstable,          ///< x is an equilibrium at the full load, but not a stable one (H's symmetric part not positive definite: past buckling).
  invalid_input,     ///< a tension negative or not finite, a wrench not finite, or a size wrong; x unchanged.
};

/// The enumerator's name, e.g. "cap_reached".
constexpr const char* to_string(StaticsStatus s) noexcept {
  switch (s) {
    case StaticsStatus::converged: return "converged";
    case StaticsStatus::cap_reached: return "cap_reached";
    case StaticsStatus::unstable: return "unstable";
    case StaticsStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

/// Options of the forward statics.
template <typename S>
struct StaticsOptions {
  /// Newton iterations per solve, over all load steps (the cap; from the straight guess the
  /// benchmark robot's sweep needs at most 6, warm-started along a 1 kHz path 2)
  int max_iterations = 12;
  int iterations_per_step = 8;   ///< Newton iterations of one load step before it is halved
  int load_steps = 4;            ///< the continuation's first step is 1 / load_steps of the load
  /// Converged when the residual, as the turn of a piece's end it would give on the piece's
  /// elastic stiffness alone, is below this [rad] for every piece: L_p |(F_x / (L_p EI),
  /// F_y / (L_p EI), F_z / (L_p GJ), F_eps / (L_p EA))|.
  S tolerance = std::is_same<S, float>::value ? S(2e-5) : S(1e-11);
  S max_rotation_step = S(0.5);  ///< a Newton step turns no piece's end by more [rad] (longer steps are shortened)
};

/// Validates options (set-up): max_iterations >= 1, iterations_per_step >= 1, load_steps
/// >= 1, tolerance and max_rotation_step finite and > 0.
template <typename S>
BuildResult check_statics_options(const StaticsOptions<S>& o) {
  using ccr::detail::num;
  using ccr::detail::violation;
  if (o.max_iterations < 1) return violation({"statics.max_iterations"}, "must be >= 1", std::to_string(o.max_iterations));
  if (o.iterations_per_step < 1)
    return violation({"statics.iterations_per_step"}, "must be >= 1", std::to_string(o.iterations_per_step));
  if (o.load_steps < 1) return violation({"statics.load_steps"}, "must be >= 1", std::to_string(o.load_steps));
  if (!std::isfinite(o.tolerance) || !(o.tolerance > S(0)))
    return violation({"statics.tolerance"}, "must be finite and > 0 rad", num(o.tolerance));
  if (!std::isfinite(o.max_rotation_step) || !(o.max_rotation_step > S(0)))
    return violation({"statics.max_rotation_step"}, "must be finite and > 0 rad", num(o.max_rotation_step));
  return {};
}

/// What the last solve did.
template <typename S>
struct StaticsReport {
  StaticsStatus status = StaticsStatus::converged;
  int iterations = 0;      ///< Newton iterations used (<= max_iterations)
  /// evaluations of F (with H but for a Newton run's check after its last step): one per
  /// iteration, one more per Newton run (the first and each load step), one more when that
  /// check converges (H at the answer), one at the end (<= 3 max_iterations + 2: at most
  /// max_iterations + 1 runs)
  int evaluations = 0;
  int load_steps = 0;      ///< load steps taken by the continuation (0: the full load from the warm start; <= max_iterations)
  S load_factor = S(0);    ///< the load at which x is in equilibrium (1: the full load)
};

/// The closed form without tip wrench and weight: per section (each of its pieces alike) u_x
/// = -sum tau_k r_y,k / EI, u_y = sum tau_k r_x,k / EI, u_z = 0 and eps = -sum tau_k / EA
/// (extensible), the sums over the cables through the section (hole (r_x, r_y) in the
/// disk); the exact equilibrium of the model (with u_z = 0 every hole's tangent is the
/// backbone's, so dl/du is constant). invalid_input (x unchanged) for a tension negative or not finite, a wrong
/// size, or a hole that would cross the backbone's axis (1 + eps + u x r along z <= 0).
template <typename S, int N, typename TV>
StaticsStatus no_load_strains(const Model<S, N>& model, const Mechanics<S, N>& mech, const TV& tau,
                              StrainVector<S, N>& x) noexcept {
  if (tau.size() != model.cable_count || x.size() != mech.size()) return StaticsStatus::invalid_input;
  for (int k = 0; k < model.cable_count; ++k)
    if (!(tau[k] >= S(0)) || !std::isfinite(tau[k])) return StaticsStatus::invalid_input;
  // The section's strains from the tensions through it; checked for every section first.
  auto section = [&](int i, S& ux, S& uy, S& eps) {
    S mx = S(0), my = S(0), sum = S(0);
    for (int k = 0; k < model.cable_count; ++k) {
      if (model.cable_section[k] < i) continue;
      mx += tau[k] * model.cable_rs[k];
      my += tau[k] * model.cable_rc[k];
      sum += tau[k];
    }
    ux = -mx / mech.EI[i];
    uy = my / mech.EI[i];
    eps = mech.piece_size(i * mech.pieces) == 4 ? -sum / mech.EA[i] : S(0);
    bool ok = true;
    for (int k = 0; k < model.cable_count; ++k)
      ok = ok && (model.cable_section[k] < i || S(1) + eps + ux * model.cable_rs[k] - uy * model.cable_rc[k] > S(0));
    return ok;
  };
  S ux, uy, eps;
  for (int i = 0; i < model.n; ++i)
    if (!section(i, ux, uy, eps)) return StaticsStatus::invalid_input;
  for (int i = 0; i < model.n; ++i) {
    section(i, ux, uy, eps);
    for (int p = i * mech.pieces; p < (i + 1) * mech.pieces; ++p) {
      const int o = mech.offsets[p];
      x[o] = ux;
      x[o + 1] = uy;
      x[o + 2] = S(0);
      if (mech.piece_size(p) == 4) x[o + 3] = eps;
    }
  }
  return StaticsStatus::converged;
}

/// The forward statics of one robot: construct once (sizes everything), then solve per
/// control step. Not copyable across robots: it keeps references to model and mechanics.
template <typename S, int N>
class StaticsSolver {
 public:
  using Vector = StrainVector<S, N>;

  StaticsSolver(const Model<S, N>& model, const Mechanics<S, N>& mech, const StaticsOptions<S>& options = {})
      : model_(model), mech_(mech), options_(options), data_(model, mech), lu_(mech.size()), trial_(mech.size()), step_(mech.size()), start_(mech.size()), last_x_(mech.size()), last_tau_(model.cable_count), dtau_(model.cable_count),
        sym_(mech.size(), mech.size()) {}

  /// The equilibrium for tensions tau [N] (one per cable, >= 0) and the tip wrench, with
  /// the mechanics' gravity. x: in, the warm start (the last solution; any strains, e.g.
  /// zero); out, the answer (see report()). First Newton from x at the full load; if that
  /// does not converge within iterations_per_step, the continuation from the closed form
  /// without load, in load steps halved on failure and doubled on success.
  template <typename TV>
  StaticsStatus solve(const TV& tau, const TipWrench<S>& wrench, Vector& x) noexcept {
    report_ = StaticsReport<S>{};
    report_.status = StaticsStatus::invalid_input;
    if (tau.size() != model_.cable_count || x.size() != mech_.size() || !wrench.force.allFinite() ||
        !wrench.moment.allFinite())
      return report_.status;
    for (int k = 0; k < model_.cable_count; ++k)
      if (!(tau[k] >= S(0)) || !std::isfinite(tau[k])) return report_.status;
    bool done = false;
    const bool predict = at_full_load_ && x == last_x_;
    if (!predict) lu_fresh_ = false;
    if (ccr::detail::all_finite(x)) {
      trial_ = x;
      if (predict) predict_step(tau, wrench);
      lu_fresh_ = false;
      done = newton(tau, wrench, S(1), trial_, options_.iterations_per_step);
    }
    if (done) {
      x = trial_;
      report_.load_factor = S(1);
    } else {
      Vector& start = start_;
      no_load_strains(model_, mech_, tau, start);
      S lambda = S(0), dlambda = S(1) / S(options_.load_steps);
      bool at_start = false;  // data_ holds the evaluation at start
      while (report_.iterations < options_.max_iterations && report_.load_steps < options_.max_iterations &&
             lambda < S(1) && dlambda > S(1e-6)) {
        const S target = std::min(S(1), lambda + dlambda);
        trial_ = start;
        ++report_.load_steps;
        at_start = newton(tau, wrench, target, trial_, options_.iterations_per_step);
        if (at_start) {
          start = trial_;
          lambda = target;
          dlambda *= S(2);
        } else {
          dlambda /= S(2);
        }
      }
      x = start;
      report_.load_factor = lambda;
      done = lambda == S(1);
      if (!at_start) evaluate(tau, wrench, lambda, x);
    }
    at_full_load_ = done;
    last_tau_ = tau;
    last_wrench_ = wrench;
    if (!done) return report_.status = StaticsStatus::cap_reached;
    return report_.status = ccr::detail::symmetric_part_positive_definite(data_.H, sym_) ? StaticsStatus::converged
                                                                                      : StaticsStatus::unstable;
  }

  /// F, H, J_l, J_tip and the frames at the last answer (its load_factor).
  const StaticsData<S, N>& data() const noexcept { return data_; }
  /// What the last solve did.
  const StaticsReport<S>& report() const noexcept { return report_; }
  /// The cap on Newton iterations per solve, and on evaluations (3 max_iterations + 2).
  int max_iterations() const noexcept { return options_.max_iterations; }
  int max_evaluations() const noexcept { return 3 * options_.max_iterations + 2; }

  /// dx/dtau = -H^-1 J_l^T at the last answer (strains x cables).
  template <typename Out>
  void tension_sensitivity(Out& dx_dtau) const noexcept {
    factor();
    dx_dtau = data_.J_l.transpose();
    lu_.solve_in_place(dx_dtau);
    dx_dtau = -dx_dtau;
  }
  /// dx/dw = H^-1 J_tip^T at the last answer (strains x 6; w = (force, moment), base frame).
  template <typename Out>
  void wrench_sensitivity(Out& dx_dw) const noexcept {
    factor();
    dx_dw = data_.J_tip.transpose();
    lu_.solve_in_place(dx_dw);
  }

  /// The backbone's wrench on the base at the last answer (force [N], moment about the
  /// base origin [N m], base frame), by the robot's balance as a whole: the tip wrench and
  /// the weight, less the cables' pull where they leave the base (tau_k along each hole's
  /// tangent t_k(0) at its hole r_k):
  ///   n(0) = f + weight - sum tau_k t_k(0),  m(0) = m + p_tip x f + weight moment - sum r_k x tau_k t_k(0).
  template <typename TV>
  Eigen::Matrix<S, 6, 1> base_wrench(const TV& tau, const TipWrench<S>& wrench) const noexcept {
    const S lf = report_.load_factor;
    Vec3<S> n = lf * wrench.force + data_.weight_force;
    Vec3<S> m = lf * (wrench.moment + data_.tip.p.cross(wrench.force)) + data_.weight_moment;
    S x0[kStrains];
    detail::piece_strains(mech_, last_x_, 0, x0);
    for (int k = 0; k < model_.cable_count; ++k) {
      const Vec3<S> a = detail::hole_tangent(x0, model_.cable_rc[k], model_.cable_rs[k]);
      const Vec3<S> pull = tau[k] * a / a.norm();
      n -= pull;
      m -= Vec3<S>(model_.cable_rc[k], model_.cable_rs[k], S(0)).cross(pull);
    }
    Eigen::Matrix<S, 6, 1> out;
    out << n, m;
    return out;
  }

 private:
  /// F and, with_derivative, H, J_tip and the twists at x (data_; last_x_ names x only then,
  /// so that the predictor reads a whole evaluation).
  template <typename TV>
  void evaluate(const TV& tau, const TipWrench<S>& wrench, S lambda, const Vector& x,
                bool with_derivative = true) noexcept {
    evaluate_equilibrium(model_, mech_, x, tau, wrench, lambda, data_, with_derivative);
    if (with_derivative) last_x_ = x;
    ++report_.evaluations;
  }

  /// H's LU at the last answer, for the sensitivities (once per answer).
  void factor() const noexcept {
    if (lu_fresh_) return;
    lu_.compute(data_.H);
    lu_fresh_ = true;
  }

  /// When x is the last answer at the full load: one step with that answer's H to the new
  /// load (F at fixed x is linear in the tensions and the tip wrench: F + J_l^T dtau -
  /// J_tip^T dw), from trial_ (= x), counted as an iteration. It leaves the Newton that
  /// follows a residual of the load's change squared.
  template <typename TV>
  void predict_step(const TV& tau, const TipWrench<S>& wrench) noexcept {
    Eigen::Matrix<S, 6, 1> dw;
    dw << wrench.force - last_wrench_.force, wrench.moment - last_wrench_.moment;
    dtau_ = tau;
    dtau_ -= last_tau_;
    step_ = -data_.F;
    step_.noalias() -= data_.J_l.transpose() * dtau_;
    step_.noalias() += data_.J_tip.transpose() * dw;
    factor();
    lu_.solve_in_place(step_);
    ++report_.iterations;
    if (!ccr::detail::all_finite(step_)) return;
    const S turn = largest_turn(step_);
    if (turn > options_.max_rotation_step)
      trial_ += (options_.max_rotation_step / turn) * step_;
    else
      trial_ += step_;
  }

  /// The largest turn of a piece's end [rad] a step of the strains gives (|dx_p| L_p).
  S largest_turn(const Vector& step) const noexcept {
    S turn = S(0);
    for (int p = 0; p < mech_.piece_count(); ++p)
      turn = std::max(turn, step.segment(mech_.offsets[p], mech_.piece_size(p)).norm() *
                                model_.lengths[mech_.section_of(p)] / S(mech_.pieces));
    return turn;
  }

  /// The largest turn of a piece's end the residual F would give on the pieces' elastic
  /// stiffness alone [rad] (StaticsOptions::tolerance).
  S residual_turn() const noexcept {
    S most = S(0);
    for (int p = 0; p < mech_.piece_count(); ++p) {
      const int i = mech_.section_of(p), o = mech_.offsets[p];
      const S a = data_.F[o] / mech_.EI[i], b = data_.F[o + 1] / mech_.EI[i], c = data_.F[o + 2] / mech_.GJ[i];
      const S e = mech_.piece_size(p) == 4 ? data_.F[o + 3] / mech_.EA[i] : S(0);
      most = std::max(most, a * a + b * b + c * c + e * e);
    }
    return std::sqrt(most);
  }

  /// Newton at load lambda from x, at most `budget` iterations (and the solve's cap): true
  /// when the residual at x is below the tolerance (data_ then holds x's evaluation).
  /// The check after the last step it may take evaluates F alone (no step follows, so no H):
  /// H only when that check converges.
  template <typename TV>
  bool newton(const TV& tau, const TipWrench<S>& wrench, S lambda, Vector& x, int budget) noexcept {
    for (int it = 0;; ++it) {
      const bool last = it == budget || report_.iterations >= options_.max_iterations;
      evaluate(tau, wrench, lambda, x, !last);
      const S residual = residual_turn();
      if (!std::isfinite(residual)) return false;
      if (residual < options_.tolerance) {
        if (last) evaluate(tau, wrench, lambda, x);
        return true;
      }
      if (last) return false;
      lu_.compute(data_.H);
      step_ = -data_.F;
      lu_.solve_in_place(step_);
      ++report_.iterations;
      if (!ccr::detail::all_finite(step_)) return false;
      const S turn = largest_turn(step_);
      if (turn > options_.max_rotation_step)
        x += (options_.max_rotation_step / turn) * step_;
      else
        x += step_;
    }
  }

  const Model<S, N>& model_;
  const Mechanics<S, N>& mech_;
  StaticsOptions<S> options_;
  StaticsData<S, N> data_;
  StaticsReport<S> report_;
  mutable ccr::detail::SmallLU<StrainMatrix<S, N>> lu_;
  mutable bool lu_fresh_ = false;
  Vector trial_, step_, start_, last_x_;
  bool at_full_load_ = false;         // the last answer is the equilibrium at the full load
  CableVector<S, N> last_tau_, dtau_;  // its tensions and tip wrench; the change of the tensions
  TipWrench<S> last_wrench_;
  StrainMatrix<S, N> sym_;
};

}  // namespace statics
}  // namespace ccr
