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
/// a bounded number of iterations. Allocates nothing after construction, throws nothing.

#include <cmath>
#include <cstdint>

#include <Eigen/Cholesky>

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
        Q_(model.cable_count, model.cable_count), M_(model.cable_count, model.cable_count), llt_(model.cable_count),
        g_(model.cable_count), rhs_(model.cable_count), candidate_(model.cable_count), grad_(model.cable_count),
        tau_(model.cable_count), zero_(Tensions::Zero(model.cable_count)), state_(model.cable_count),
        b_(mech.size()), r_(mech.size()) {}

  /// The active set's cap: 3 per cable, plus 3.
  int max_iterations() const noexcept { return 3 * model_.cable_count + 3; }
  const TensionReport<S>& report() const noexcept { return report_; }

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
    b_ = -data_.F;
    Q_.noalias() = A * A.transpose();
    const S mu = S(1e-12) * (c > 0 ? Q_.trace() / S(c) : S(1));
    Q_.diagonal().array() += mu;
    g_.noalias() = A * b_;
    // Start at the floor: every cable at tau_min (feasible).
    for (int k = 0; k < c; ++k) {
      tau_[k] = mech_.tau_min[k];
      state_[k] = kAtLower;
    }
    bool settled = false;
    while (report_.iterations < max_iterations()) {
      ++report_.iterations;
      // The free cables' optimum with the others at their bounds: rows of bound cables pinned.
      M_ = Q_;
      rhs_ = g_;
      for (int k = 0; k < c; ++k) {
        if (state_[k] == kFree) continue;
        rhs_ -= Q_.col(k) * tau_[k];
      }
      for (int k = 0; k < c; ++k) {
        if (state_[k] == kFree) continue;
        M_.row(k).setZero();
        M_.col(k).setZero();
        M_(k, k) = S(1);
        rhs_[k] = tau_[k];
      }
      llt_.compute(M_);
      candidate_ = llt_.solve(rhs_);
      // Step towards it as far as the bounds allow.
      S alpha = S(1);
      int blocking = -1;
      for (int k = 0; k < c; ++k) {
        if (state_[k] != kFree) continue;
        const S d = candidate_[k] - tau_[k];
        if (candidate_[k] < mech_.tau_min[k] && d < S(0)) {
          const S a = (mech_.tau_min[k] - tau_[k]) / d;
          if (a < alpha) alpha = a, blocking = k;
        } else if (candidate_[k] > mech_.tau_max[k] && d > S(0)) {
          const S a = (mech_.tau_max[k] - tau_[k]) / d;
          if (a < alpha) alpha = a, blocking = k;
        }
      }
      for (int k = 0; k < c; ++k)
        if (state_[k] == kFree) tau_[k] += alpha * (candidate_[k] - tau_[k]);
      if (blocking >= 0) {
        const bool upper = candidate_[blocking] > mech_.tau_max[blocking];
        tau_[blocking] = upper ? mech_.tau_max[blocking] : mech_.tau_min[blocking];
        state_[blocking] = upper ? kAtUpper : kAtLower;
        continue;
      }
      // At the optimum of this set: free the bound cable whose multiplier has the wrong sign most.
      grad_.noalias() = Q_ * tau_ - g_;
      int release = -1;
      S worst = S(0);
      for (int k = 0; k < c; ++k) {
        const S pull = state_[k] == kAtLower ? -grad_[k] : (state_[k] == kAtUpper ? grad_[k] : S(0));
        if (pull > worst) worst = pull, release = k;
      }
      if (release < 0) {
        settled = true;
        break;
      }
      state_[release] = kFree;
    }
    tau = tau_;
    r_.noalias() = A.transpose() * tau_;
    r_ -= b_;
    report_.residual = r_.norm();
    // The size of the terms summed in the equilibrium: the load and the tensions' work.
    const S scale = b_.norm() + A.norm() * tau_.norm();
    if (!settled) return report_.status = TensionStatus::cap_reached;
    if (report_.residual <= tolerance_ * scale + std::numeric_limits<S>::min()) return report_.status = TensionStatus::ok;
    // Infeasible: the bound cable whose bound holds the residual back most (largest multiplier,
    // above rounding of the multipliers' own size, |J_l| times the equilibrium's scale).
    grad_.noalias() = Q_ * tau_ - g_;
    S most = tolerance_ * A.norm() * scale;
    for (int k = 0; k < c; ++k) {
      if (state_[k] == kFree) continue;
      const S m = std::abs(grad_[k]);
      if (m > most) most = m, report_.binding_cable = k, report_.at_upper = state_[k] == kAtUpper;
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
  Eigen::LLT<Matrix> llt_;
  Tensions g_, rhs_, candidate_, grad_, tau_, zero_;
  Eigen::Matrix<std::uint8_t, Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> state_;
  StrainVector<S, N> b_, r_;
};

}  // namespace statics
}  // namespace ccr
