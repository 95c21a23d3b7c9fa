#pragma once
/// \file cable_travel.hpp
/// The cable travel |Delta L_j| <= cable_travel as a hard limit of the solver: the gradient
/// of each cable's limit, the cyclic projection of q back onto the travel and, when that
/// does not converge within its sweeps, the shortened step. Every loop has a cap given by
/// the caller; each pass is one forward-kinematics evaluation, counted. Allocates nothing.

#include <cmath>

#include "ccr/limits.hpp"

namespace ccr {

/// Workspace of the cable-travel limit for one model (one per solver).
template <typename S, int N>
class CableTravel {
 public:
  using Joints = JointVector<S, N>;

  explicit CableTravel(const Model<S, N>& model)
      : unit_(CableVector<S, N>::Zero(model.cable_count)),
        rates_(CableVector<S, N>::Zero(model.cable_count)),
        gradient_(Joints::Zero(model.dof())),
        stage_(Joints::Zero(model.dof())) {}

  /// a = dg/dq of cable j's travel limit g = cable_travel - |delta_j| (sign: of delta_j):
  /// since d(delta)/dq = -J_l, a = sign J_l^T e_j, in O(n + cables).
  void gradient(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables, int j,
                S sign, Joints& a) {
    unit_.setZero();
    unit_[j] = sign;
    cable_jacobian_transpose_times(model, kin, cables, unit_, a);
  }
  /// The gradient of cable j into this workspace's own buffer.
  const Joints& gradient(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                         int j, S sign) {
    gradient(model, kin, cables, j, sign, gradient_);
    return gradient_;
  }

  /// J_l qdot at kin (cable_lengths done) into this workspace; returns it.
  const CableVector<S, N>& rates(const Model<S, N>& model, const KinematicsData<S, N>& kin,
                                 const CableData<S, N>& cables, const Joints& qdot) {
    cable_length_rates(model, kin, cables, qdot, rates_);
    return rates_;
  }

  /// Moves q back onto the cable travel where a cable exceeds it: per sweep, the worst
  /// cable's linearised minimal-norm correction q += (|delta| - travel) a / |a|^2 (a = dg/dq),
  /// then the section limits again (cyclic projection); at most `sweeps` sweeps (each one
  /// evaluation, added to evaluations), until every excess is below 1e-12 of the travel.
  /// Leaves kin and cables at the last evaluated q (the caller reads cable_excess there).
  /// Returns whether q changed.
  bool project(const Model<S, N>& model, KinematicsData<S, N>& kin, CableData<S, N>& cables, Joints& q, int sweeps,
               int& evaluations) {
    bool changed = false;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      ++evaluations;
      if (forward_kinematics(model, kin, q) == Status::invalid_input) return changed;
      cable_lengths(model, kin, cables);
      int worst_cable = -1;
      S worst_excess = S(1e-12) * model.cable_travel, worst_sign = S(1);
      for_each_cable_limit(model, cables, [&](int j, S g, S sign) {
        if (-g > worst_excess) {
          worst_cable = j;
          worst_excess = -g;
          worst_sign = sign;
        }
      });
      if (worst_cable < 0) return changed;
      const Joints& a = gradient(model, kin, cables, worst_cable, worst_sign);
      const S a2 = a.squaredNorm();
      if (!(a2 > S(0))) return changed;
      q += (worst_excess / a2) * a;
      project_to_limits(model, q);
      changed = true;
    }
    return changed;
  }

  /// q <- start + alpha (q - start) with the largest alpha in [0, 1] found by `halvings`
  /// bisection halvings that keeps every cable within its travel, then the section limits;
  /// start is taken as inside. halvings + 1 evaluations (added to evaluations). Leaves kin
  /// and cables at q.
  void shorten(const Model<S, N>& model, KinematicsData<S, N>& kin, CableData<S, N>& cables, const Joints& start,
               Joints& q, int halvings, int& evaluations) {
    S inside = S(0), outside = S(1);
    for (int it = 0; it < halvings; ++it) {
      const S alpha = (inside + outside) / S(2);
      stage_ = start + alpha * (q - start);
      project_to_limits(model, stage_);
      ++evaluations;
      const bool ok = forward_kinematics(model, kin, stage_) != Status::invalid_input &&
                      (cable_lengths(model, kin, cables), cable_excess(model, cables) <= S(1e-12) * model.cable_travel);
      (ok ? inside : outside) = alpha;
    }
    stage_ = start + inside * (q - start);
    project_to_limits(model, stage_);
    q = stage_;
    ++evaluations;
    forward_kinematics(model, kin, q);
    cable_lengths(model, kin, cables);
  }

 private:
  CableVector<S, N> unit_, rates_;  ///< e_j (signed), J_l qdot
  Joints gradient_;                 ///< one cable limit's gradient (m values)
  Joints stage_;                    ///< the bisection's trial configuration
};

}  // namespace ccr
