#pragma once
/// \file active_set.hpp
/// The active set of the solver's hard limits: the limits at their bound that a rate
/// pushes further, as the orthonormal axes of a projector P. The solver clamps a rate by
/// solving again with J P and P q0dot (clik.hpp); P x removes from x its components along
/// the axes. Allocates nothing.

#include "ccr/cable_travel.hpp"  // and limits.hpp

namespace ccr {

/// The blocking-limit axes of one model (one per solver).
template <typename S, int N>
class ActiveSet {
 public:
  explicit ActiveSet(const Model<S, N>& model)
      : dense_axes_(decltype(dense_axes_)::Zero(model.dof(), model.dof())), scratch_(JointVector<S, N>::Zero(model.dof())) {
    detail::resize(sections_, model.n);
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
  /// the travel is limited) orthonormalised against all axes so far. Later passes add, as
  /// dense axes, the limits that the clamped qdot still decreases. True if it added an axis.
  bool find_blocking(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                     CableTravel<S, N>& travel, const JointVector<S, N>& qdot, bool accumulate) {
    bool added = false;
    if (!accumulate) dense_count_ = 0;
    // Appends a (m values) as a dense axis once orthogonal to every axis so far.
    auto add_dense = [&](JointVector<S, N>& a) {
      const S norm0 = a.norm();
      apply(model, a);
      const S norm = a.norm();
      if (!(norm > S(1e-9) * norm0) || dense_count_ >= dense_axes_.cols()) return;
      dense_axes_.col(dense_count_++) = a / norm;
      added = true;
    };
    if (!accumulate)
      for (int i = 0; i < model.n; ++i) sections_[i].count = 0;
    for_each_section_limit(model, kin, [&](int i, S g, S scale, auto&& gradient) {
      if (!(g <= S(1e-7) * scale)) return;
      const int d = model.section_dof(i), o = model.offset(i);
      Vec3<S> a = gradient();
      S rate_g = S(0);
      for (int c = 0; c < d; ++c) rate_g += a[c] * qdot[o + c];
      if (!(rate_g < S(0))) return;
      if (accumulate) {
        scratch_.setZero();
        for (int c = 0; c < d; ++c) scratch_[o + c] = a[c];
        add_dense(scratch_);
        return;
      }
      SectionAxes& basis = sections_[i];
      for (int j = 0; j < basis.count; ++j) a -= basis.axes.col(j).dot(a) * basis.axes.col(j);
      const S norm = a.norm();
      if (!(norm > S(1e-12))) return;
      basis.axes.col(basis.count++) = a / norm;
      added = true;
    });
    if (!travel_limited(model)) return added;
    // Cables at their travel that qdot pulls further: dg/dt = a . qdot < 0 with g = travel - |delta|.
    const CableVector<S, N>& rates = travel.rates(model, kin, cables, qdot);
    for_each_cable_limit(model, cables, [&](int j, S g, S sign) {
      if (!(g <= S(1e-7) * model.cable_travel) || !(sign * rates[j] < S(0))) return;
      travel.gradient(model, kin, cables, j, sign, scratch_);
      add_dense(scratch_);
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
  /// Axes beyond the per-section ones (cables, later passes): orthonormal, orthogonal to the
  /// section axes; the first dense_count_ columns.
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, times(3, N), times(3, N)> dense_axes_;
  int dense_count_ = 0;
  JointVector<S, N> scratch_;  ///< one limit's gradient (m values)
};

}  // namespace ccr
