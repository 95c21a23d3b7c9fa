#pragma once
/// \file active_set.hpp
/// The active set of the solver's hard limits: the limits at their bound that a rate
/// pushes further, as the orthonormal axes of a projector P. The solver clamps a rate to
/// the damped least-squares minimiser with the axes' rates zero (clamp(), the same as
/// solving again with J P and P q0dot; clik.hpp); P x removes from x its components along
/// the axes. Allocates nothing.

#include <cmath>

#include "ccr/cable_travel.hpp"  // and limits.hpp
#include "ccr/detail/spd_solver.hpp"

namespace ccr {

/// The blocking-limit axes of one model (one per solver).
template <typename S, int N>
class ActiveSet {
 public:
  explicit ActiveSet(const Model<S, N>& model)
      : dense_axes_(Square::Zero(model.dof(), model.dof())),
        axes_(Square::Zero(model.dof(), model.dof())),
        weighted_(Square::Zero(model.dof(), model.dof())),
        factor_(Square::Zero(model.dof(), model.dof())),
        candidate_section_(decltype(candidate_section_)::Zero(4 * model.n)),
        candidate_gradient_(decltype(candidate_gradient_)::Zero(3, 4 * model.n)),
        candidate_cable_(decltype(candidate_cable_)::Zero(model.cable_count)),
        scratch_(JointVector<S, N>::Zero(model.dof())),
        weight_(JointVector<S, N>::Zero(model.dof())) {
    detail::resize(sections_, model.n);
  }

  /// The clamped rate x = free - W (N^T W)^-1 N^T free, N the axes collected (every blocking
  /// limit's), W = lambda^2 H^-1 N with H = J^T J + lambda^2 I the Hessian of the damped
  /// least-squares objective |J x - v|^2 + lambda^2 |x - q0dot|^2 whose minimiser is free:
  /// the minimiser of the same objective with N^T x = 0, what solving again with J P and
  /// P q0dot gives, without a new factorisation of the task's Gram matrix. weigh(n, w) writes
  /// w = lambda^2 H^-1 n = n - J^T (J J^T + lambda^2 I)^-1 J n. One Cholesky factorisation of
  /// the k x k N^T W (k the axes). False if it is not positive definite.
  template <typename Weigh>
  bool clamp(const Model<S, N>& model, const JointVector<S, N>& free, JointVector<S, N>& x, Weigh&& weigh) {
    int k = 0;
    for (int i = 0; i < model.n; ++i) {
      const int d = model.section_dof(i), o = model.offset(i);
      for (int j = 0; j < sections_[i].count; ++j, ++k) {
        axes_.col(k).setZero();
        for (int c = 0; c < d; ++c) axes_(o + c, k) = sections_[i].axes(c, j);
      }
    }
    for (int j = 0; j < dense_count_; ++j, ++k) axes_.col(k) = dense_axes_.col(j);
    // W's columns; L L^T = N^T W (symmetric: N^T H^-1 N); L L^T c = N^T free.
    for (int a = 0; a < k; ++a) {
      scratch_ = axes_.col(a);
      weigh(scratch_, weight_);
      weighted_.col(a) = weight_;
    }
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b <= a; ++b) {
        S g = axes_.col(a).dot(weighted_.col(b));
        for (int c = 0; c < b; ++c) g -= factor_(a, c) * factor_(b, c);
        if (b < a) {
          factor_(a, b) = g / factor_(b, b);
        } else {
          if (!(g > S(0))) return false;
          factor_(a, a) = std::sqrt(g);
        }
      }
    }
    for (int a = 0; a < k; ++a) scratch_[a] = axes_.col(a).dot(free);
    detail::cholesky_solve_in_place(factor_, k, scratch_);
    x = free;
    for (int a = 0; a < k; ++a) x -= scratch_[a] * weighted_.col(a);
    return true;
  }

  /// x <- P x: removes from each section's block its components along the blocking limits,
  /// then the components along the dense axes.
  template <typename Vector>
  void apply(const Model<S, N>& model, Vector& x) const {
    for (int i = 0; i < model.n; ++i) {
      const int d = model.section_dof(i), o = model.offset(i);
      const SectionAxes& basis = sections_[i];
      for (int j = 0; j < basis.count; ++j) {
        S dot = S(0);
        for (int c = 0; c < d; ++c) dot += basis.axes(c, j) * x[o + c];
        for (int c = 0; c < d; ++c) x[o + c] -= dot * basis.axes(c, j);
      }
    }
    for (int k = 0; k < dense_count_; ++k) x -= dense_axes_.col(k).dot(x) * dense_axes_.col(k);
  }

  /// Collects the unit gradients of the limits g >= 0 that sit at their bound (g <= 1e-7 of
  /// the limit's size) while qdot decreases them. First pass (accumulate = false): the
  /// section limits (arc length, bending angle, curvature; they do not depend on theta)
  /// orthonormalised within their section, then the cable travels (dense gradients, when
  /// the travel is limited) orthonormalised against all axes so far; the limits at their
  /// bound are kept as candidates. Later passes (the same kin, a clamped qdot) add, as dense
  /// axes, the candidates that the clamped qdot still decreases (a cable already an axis is
  /// not looked at again). True if it added an axis.
  bool find_blocking(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                     CableTravel<S, N>& travel, const JointVector<S, N>& qdot, bool accumulate) {
    bool added = false;
    // Appends a (m values) as a dense axis once orthogonal to every axis so far.
    auto add_dense = [&](JointVector<S, N>& a) {
      const S norm0 = a.norm();
      apply(model, a);
      const S norm = a.norm();
      if (!(norm > S(1e-9) * norm0) || dense_count_ >= dense_axes_.cols()) return false;
      dense_axes_.col(dense_count_++) = a / norm;
      added = true;
      return true;
    };
    if (accumulate) {
      for (int k = 0; k < section_candidates_; ++k) {
        const int i = candidate_section_[k], d = model.section_dof(i), o = model.offset(i);
        S rate_g = S(0);
        for (int c = 0; c < d; ++c) rate_g += candidate_gradient_(c, k) * qdot[o + c];
        if (!(rate_g < S(0))) continue;
        scratch_.setZero();
        for (int c = 0; c < d; ++c) scratch_[o + c] = candidate_gradient_(c, k);
        add_dense(scratch_);
      }
      // (No cable candidates without the cable travel, CCR_CABLE_TRAVEL = 0: left out.)
      for (int k = 0; kCableTravel && k < cable_candidates_; ++k) {
        if (candidate_cable_[k] < 0) continue;  // already an axis
        const int j = candidate_cable_[k];
        travel.gradient(model, kin, cables, j, cables.delta[j] < S(0) ? S(-1) : S(1), scratch_);
        if (scratch_.dot(qdot) < S(0) && add_dense(scratch_)) candidate_cable_[k] = -1;
      }
      return added;
    }
    dense_count_ = section_candidates_ = cable_candidates_ = 0;
    for (int i = 0; i < model.n; ++i) sections_[i].count = 0;
    for_each_section_limit(model, kin, [&](int i, S g, S scale, auto&& gradient) {
      if (!(g <= S(1e-7) * scale)) return;
      const int d = model.section_dof(i), o = model.offset(i);
      Vec3<S> a = gradient();
      candidate_section_[section_candidates_] = i;
      candidate_gradient_.col(section_candidates_++) = a;
      S rate_g = S(0);
      for (int c = 0; c < d; ++c) rate_g += a[c] * qdot[o + c];
      if (!(rate_g < S(0))) return;
      SectionAxes& basis = sections_[i];
      for (int j = 0; j < basis.count; ++j) a -= basis.axes.col(j).dot(a) * basis.axes.col(j);
      const S norm = a.norm();
      if (!(norm > S(1e-12))) return;
      basis.axes.col(basis.count++) = a / norm;
      added = true;
    });
    if (!travel_limited(model)) return added;
    // Cables at their travel that qdot pulls further: dg/dt = a . qdot < 0 with g = travel - |delta|.
    for_each_cable_limit(model, cables, [&](int j, S g, S sign) {
      if (!(g <= S(1e-7) * model.cable_travel)) return;
      travel.gradient(model, kin, cables, j, sign, scratch_);
      const bool axis = scratch_.dot(qdot) < S(0) && add_dense(scratch_);
      candidate_cable_[cable_candidates_++] = axis ? -1 : j;
    });
    return added;
  }

 private:
  /// Orthonormal gradients of the limits blocking one section (first `count` columns).
  struct SectionAxes {
    Mat3<S> axes = Mat3<S>::Zero();
    int count = 0;
  };
  SectionArray<SectionAxes, N> sections_;
  using Square = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, times(3, N), times(3, N)>;
  /// Axes beyond the per-section ones (cables, later passes): orthonormal, orthogonal to the
  /// section axes; the first dense_count_ columns.
  Square dense_axes_;
  int dense_count_ = 0;
  Square axes_, weighted_, factor_;  ///< clamp(): N (every axis, m values each), W, the Cholesky factor of N^T W
  /// The limits at their bound at the first pass: sections (index, gradient in its own
  /// variables) and cables (index, or -1 once an axis).
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, times(4, N), 1> candidate_section_;
  Eigen::Matrix<S, 3, Eigen::Dynamic, Eigen::ColMajor, 3, times(4, N)> candidate_gradient_;
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> candidate_cable_;
  int section_candidates_ = 0, cable_candidates_ = 0;
  JointVector<S, N> scratch_;        ///< one limit's gradient (m values); clamp()'s multipliers
  JointVector<S, N> weight_;         ///< one column of W
};

}  // namespace ccr
