#pragma once
/// \file statics/inverse.hpp
/// Inverse statics at order 0, cables that only pull: for a shape (the strains x) and a tip
/// wrench (with the mechanics' gravity), the tensions tau with every tau_k in [tau_min,
/// tau_max] that hold it: the equilibrium F(x; tau) = F(x; 0) + J_l(x)^T tau = 0
/// (statics/equilibrium.hpp) in the least-squares sense, and of the smallest norm among the
/// tensions that do (with continuous routing a common tension on a section's evenly spaced
/// cables bends nothing, so the floor tau_min costs nothing). Solved as the box-constrained
/// quadratic program min |J_l^T tau + F(x; 0)|^2 + mu |tau|^2, mu = 1e-12 of J_l J_l^T's
/// mean diagonal (the smallest norm; its bias is below rounding), by a primal active set with
/// a bounded number of iterations, started from the last solve's set (along a path it rarely
/// changes: one Cholesky of the free cables' block). F(x; 0) and J_l come from the pieces'
/// poses alone (evaluate_equilibrium without H). Allocates nothing after construction,
/// throws nothing.

#include <cmath>
#include <cstdint>

#include "ccr/detail/small_dense.hpp"
#include "ccr/detail/spd_solver.hpp"
#include "ccr/statics/equilibrium.hpp"

namespace ccr {
namespace statics {

/// Outcome of an inverse statics solve.
enum class TensionStatus : std::uint8_t {
  ok = 0,         ///< tau holds the shape (residual below the tolerance), every tension in its range.
  infeasible,     ///< no tensions in range hold it: tau is the closest (least squares) in range; binding_cable names the cable whose bound holds it back most (-1: the cables cannot make the missing load at all, e.g. a torsion).
  cap_reached,    ///< the active set did not settle within its iteration cap: tau is in range, not optimal.
  invalid_input,  ///< x or the wrench not finite, or a wrong size; tau unchanged.
};

/// The enumerator's name, e.g. "infeasible".
constexpr const char* to_string(TensionStatus s) noexcept {
  switch (s) {
    case TensionStatus::ok: return "ok";
    case TensionStatus::infeasible: return "infeasible";
    case TensionStatus::cap_reached: return "cap_reached";
    case TensionStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

/// What the last inverse solve did.
template <typename S>
struct TensionReport {
  TensionStatus status = TensionStatus::ok;
  int binding_cable = -1;  ///< infeasible: the cable (0-based) whose bound binds most; else -1
  bool at_upper = false;   ///< that cable is at tau_max (else at tau_min)
  S residual = S(0);       ///< |F(x; tau)| [the units of F]
  int iterations = 0;      ///< active-set iterations (<= max_iterations())
};

/// The inverse statics of one robot: construct once, then solve per control step.
template <typename S, int N>
class InverseStatics {
 public:
  using Matrix = Eigen::Matrix<S, Dynamic, Dynamic, Eigen::ColMajor, times(kMaxCablesPerSection, N),
                               times(kMaxCablesPerSection, N)>;
  using Tensions = CableVector<S, N>;

  /// relative_tolerance: ok when |F(x; tau)| <= relative_tolerance (|F(x; 0)| + |J_l| |tau|).
  InverseStatics(const Model<S, N>& model, const Mechanics<S, N>& mech,
                 S relative_tolerance = std::is_same<S, float>::value ? S(1e-4) : S(1e-9))
      : model_(model), mech_(mech), tolerance_(relative_tolerance), data_(model, mech),
        Q_(model.cable_count, model.cable_count), M_(model.cable_count, model.cable_count), g_(model.cable_count),
        rhs_(model.cable_count), grad_(model.cable_count), tau_(model.cable_count),
        zero_(Tensions::Zero(model.cable_count)), state_(model.cable_count), free_(model.cable_count), b_(mech.size()) {
    state_.setConstant(kAtLower);  // the first solve starts with every cable at tau_min
    tau_ = mech.tau_min;
  }

  /// The active set's cap: 3 per cable, plus 3.
  int max_iterations() const noexcept { return 3 * model_.cable_count + 3; }
  const TensionReport<S>& report() const noexcept { return report_; }
  /// Forgets the last solve's active set: the next solve starts as a fresh solver's (every
  /// cable at tau_min), for cases that are not neighbours (a batch of independent rows).
  void reset() noexcept { state_.setConstant(kAtLower); }

  /// The tensions [N] that hold strains x under the tip wrench (and the mechanics' gravity).
  template <typename XV>
  TensionStatus solve(const XV& x, const TipWrench<S>& wrench, Tensions& tau) noexcept {
    report_ = TensionReport<S>{};
    const int c = model_.cable_count;
    if (x.size() != mech_.size() || tau.size() != c || !ccr::detail::all_finite(x) || !wrench.force.allFinite() ||
        !wrench.moment.allFinite())
      return report_.status = TensionStatus::invalid_input;
    evaluate_equilibrium(model_, mech_, x, zero_, wrench, S(1), data_, false);  // F and J_l, not H
    const auto& A = data_.J_l;  // cables x strains: the equilibrium is A^T tau = b
    const int m = static_cast<int>(A.cols());
    b_ = -data_.F;
    // Q = A A^T (symmetric: the upper triangle, then mirrored) and g = A b, by plain loops
    // over A's columns (column-major, c rows; a cable's entries are zero beyond its section).
    S* q = Q_.data();
    S* g = g_.data();
    for (int i = 0; i < c * c; ++i) q[i] = S(0);
    for (int i = 0; i < c; ++i) g[i] = S(0);
    for (int col = 0; col < m; ++col) {
      const S* a = A.data() + static_cast<std::ptrdiff_t>(col) * c;
      const S bc = b_[col];
      for (int i = 0; i < c; ++i) {
        const S ai = a[i];
        if (ai == S(0)) continue;
        g[i] += ai * bc;
        S* qi = q + i * c;  // column i: rows 0..i
        for (int j = 0; j <= i; ++j) qi[j] += ai * a[j];
      }
    }
    S trace = S(0);  // |A|_F^2
    for (int i = 0; i < c; ++i) trace += q[i * c + i];
    const S mu = S(1e-12) * (c > 0 ? trace / S(c) : S(1));
    for (int i = 0; i < c; ++i) {
      q[i * c + i] += mu;
      for (int j = 0; j < i; ++j) q[j * c + i] = q[i * c + j];
    }
    // Start from the last solve's active set (the first: every cable at tau_min), with the
    // free cables' last tensions clamped into range: any feasible start reaches the same
    // optimum (the problem is strictly convex); along a path the set rarely changes, so
    // that the first candidate is usually the answer.
    for (int k = 0; k < c; ++k) {
      if (state_[k] == kAtLower) tau_[k] = mech_.tau_min[k];
      else if (state_[k] == kAtUpper) tau_[k] = mech_.tau_max[k];
      else tau_[k] = std::min(std::max(tau_[k], mech_.tau_min[k]), mech_.tau_max[k]);
    }
    bool settled = false;
    while (report_.iterations < max_iterations()) {
      ++report_.iterations;
      // The free cables' optimum with the others at their bounds: the free rows of Q, the
      // bound cables' pull moved to the right-hand side, by Cholesky of the free block.
      int nf = 0;
      for (int k = 0; k < c; ++k)
        if (state_[k] == kFree) free_[nf++] = k;
      for (int a = 0; a < nf; ++a) {
        const int k = free_[a];
        const S* qk = q + k * c;  // Q's column k = its row k
        S r = g[k];
        for (int j = 0; j < c; ++j)
          if (state_[j] != kFree) r -= qk[j] * tau_[j];
        rhs_[a] = r;
        for (int e = 0; e <= a; ++e) M_(a, e) = qk[free_[e]];
      }
      if (!ccr::detail::cholesky_factor_in_place(M_, nf)) break;
      ccr::detail::cholesky_solve_in_place(M_, nf, rhs_);
      // Step towards it as far as the bounds allow.
      S alpha = S(1);
      int blocking = -1;
      for (int a = 0; a < nf; ++a) {
        const int k = free_[a];
        const S d = rhs_[a] - tau_[k];
        if (rhs_[a] < mech_.tau_min[k] && d < S(0)) {
          const S t = (mech_.tau_min[k] - tau_[k]) / d;
          if (t < alpha) alpha = t, blocking = a;
        } else if (rhs_[a] > mech_.tau_max[k] && d > S(0)) {
          const S t = (mech_.tau_max[k] - tau_[k]) / d;
          if (t < alpha) alpha = t, blocking = a;
        }
      }
      for (int a = 0; a < nf; ++a) tau_[free_[a]] += alpha * (rhs_[a] - tau_[free_[a]]);
      if (blocking >= 0) {
        const int k = free_[blocking];
        const bool upper = rhs_[blocking] > mech_.tau_max[k];
        tau_[k] = upper ? mech_.tau_max[k] : mech_.tau_min[k];
        state_[k] = upper ? kAtUpper : kAtLower;
        continue;
      }
      // At the optimum of this set: free the bound cable whose multiplier has the wrong sign most.
      int release = -1;
      S worst = S(0);
      for (int k = 0; k < c; ++k) {
        if (state_[k] == kFree) continue;
        const S* qk = q + k * c;
        S grad = -g[k];
        for (int j = 0; j < c; ++j) grad += qk[j] * tau_[j];
        const S pull = state_[k] == kAtLower ? -grad : grad;
        if (pull > worst) worst = pull, release = k;
      }
      if (release < 0) {
        settled = true;
        break;
      }
      state_[release] = kFree;
    }
    tau = tau_;
    S r2 = S(0);  // |A^T tau - b|^2
    for (int col = 0; col < m; ++col) {
      const S* a = A.data() + static_cast<std::ptrdiff_t>(col) * c;
      S r = -b_[col];
      for (int i = 0; i < c; ++i) r += a[i] * tau_[i];
      r2 += r * r;
    }
    report_.residual = std::sqrt(r2);
    // The size of the terms summed in the equilibrium: the load and the tensions' work.
    const S A_norm = std::sqrt(trace);
    const S scale = b_.norm() + A_norm * tau_.norm();
    if (!settled) return report_.status = TensionStatus::cap_reached;
    if (report_.residual <= tolerance_ * scale + std::numeric_limits<S>::min()) return report_.status = TensionStatus::ok;
    // Infeasible: the bound cable whose bound holds the residual back most (largest multiplier,
    // above rounding of the multipliers' own size, |J_l| times the equilibrium's scale).
    grad_.noalias() = Q_ * tau_ - g_;
    S most = tolerance_ * A_norm * scale;
    for (int k = 0; k < c; ++k) {
      if (state_[k] == kFree) continue;
      const S pull = std::abs(grad_[k]);
      if (pull > most) most = pull, report_.binding_cable = k, report_.at_upper = state_[k] == kAtUpper;
    }
    return report_.status = TensionStatus::infeasible;
  }

 private:
  enum : std::uint8_t { kFree = 0, kAtLower = 1, kAtUpper = 2 };

  const Model<S, N>& model_;
  const Mechanics<S, N>& mech_;
  S tolerance_;
  StaticsData<S, N> data_;
  TensionReport<S> report_;
  Matrix Q_, M_;
  Tensions g_, rhs_, grad_, tau_, zero_;
  Eigen::Matrix<std::uint8_t, Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> state_;
  Eigen::Matrix<int, Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> free_;
  StrainVector<S, N> b_;
};

}  // namespace statics
}  // namespace ccr
