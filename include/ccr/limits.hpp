#pragma once
/// \file limits.hpp
/// The hard limits of a model as the solver sees them: the closed-form projection onto
/// the section limits, and visitors over every section and cable limit g >= 0 with its
/// gradient, from which the active set (active_set.hpp), the cable-travel projection
/// (cable_travel.hpp) and limit avoidance (objectives.hpp) are built. Allocates nothing.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ccr/cables.hpp"
#include "ccr/kinematics.hpp"

namespace ccr {

/// |kappa| limit of section i [1/m]: the model's kappa_max, and r kappa < 1 (with a 1e-6
/// relative margin) for the largest hole radius r through its disks.
template <typename S, int N>
S curvature_limit(const Model<S, N>& model, int i) {
  return model.hole_radius_max[i] > S(0) ? std::min(model.kappa_max[i], (S(1) - S(1e-6)) / model.hole_radius_max[i])
                                         : model.kappa_max[i];
}

/// The hard limits of section i as its kind projects onto them.
template <typename S, int N>
SectionBounds<S> section_bounds(const Model<S, N>& model, int i) {
  return {model.lengths[i], model.beta_max[i], curvature_limit(model, i), model.s_min[i], model.s_max[i]};
}

/// Projects q onto the model's hard limits, section by section (SectionKind::project):
/// |bend| <= beta_max, |kappa| <= min(kappa_max, (1 - 1e-6) / r_max) (r kappa < 1), s in
/// [s_min, s_max] in the extensible charts. Returns true when q was changed. Allocates nothing.
template <typename S, int N, typename Derived>
bool project_to_limits(const Model<S, N>& model, Eigen::MatrixBase<Derived>& q) {
  bool changed = false;
  for_each_section(model, [&](int i, auto kind) {
    using K = decltype(kind);
    S q_i[K::kDof];
    const int offset = model.offset(i);
    for (int c = 0; c < K::kDof; ++c) q_i[c] = q(offset + c);
    if (K::project(q_i, section_bounds(model, i))) {
      changed = true;
      for (int c = 0; c < K::kDof; ++c) q(offset + c) = q_i[c];
    }
  });
  return changed;
}

/// Calls visit(i, g, scale, gradient) for each finite limit g >= 0 of each section i at kin,
/// section after section (for_each_section: the kinds dispatched once for a robot of one
/// kind), with scale the limit's size: the arc length in the extensible charts (g = s -
/// s_min and s_max - s, scale L0), the bending angle (g = beta_max - |beta|, scale
/// beta_max) and the curvature (g = kappa_lim - |kappa|, scale kappa_lim). The last two
/// are skipped at beta = 0, where they are at their widest. gradient() returns a = dg/dq_i,
/// the section's own model.section_dof(i) entries (the rest of the Vec3 and of dg/dq 0),
/// computed only when called.
/// Flattened: the visits inline into the loop over sections, each test in registers (out of
/// line, one call per section, the loop cost about 650 instructions a step of the paper
/// scenario).
template <typename S, int N, typename Visit>
CCR_FLATTEN void for_each_section_limit(const Model<S, N>& model, const KinematicsData<S, N>& kin, Visit&& visit) {
  for_each_section(model, [&](int i, auto kind) {
    using K = decltype(kind);
    const SectionState<S>& st = kin.sections[i];
    // grad_xi() = dg/d(s, u, v), mapped to the section's variables by its kind; both
    // computed only when the visitor asks for the gradient.
    auto limit = [&](S g, S scale, auto&& grad_xi) {
      visit(i, g, scale, [&] {
        const Vec3<S> natural = grad_xi();
        Vec3<S> a = Vec3<S>::Zero();
        for (int c = 0; c < K::kDof; ++c) a[c] = natural.dot(K::natural_column(st, c));
        return a;
      });
    };
    if constexpr (K::kExtensible) {
      limit(st.s - model.s_min[i], model.lengths[i], [] { return Vec3<S>(S(1), S(0), S(0)); });
      if (std::isfinite(model.s_max[i]))
        limit(model.s_max[i] - st.s, model.lengths[i], [] { return Vec3<S>(S(-1), S(0), S(0)); });
    }
    if (!(st.beta > S(0))) return;
    auto dbeta = [&] { return Vec3<S>(S(0), st.u / st.beta, st.v / st.beta); };
    if (std::isfinite(model.beta_max[i]))
      limit(model.beta_max[i] - st.beta, model.beta_max[i], [&] { return Vec3<S>(-dbeta()); });
    const S kappa_lim = curvature_limit(model, i);
    if (std::isfinite(kappa_lim)) {
      const S kappa = st.beta / st.s;  // d kappa = d beta / s - kappa ds / s
      limit(kappa_lim - kappa, kappa_lim,
            [&] { return Vec3<S>(Vec3<S>(kappa / st.s, S(0), S(0)) - dbeta() / st.s); });
    }
  });
}

/// True when the model has a finite cable travel and cables to keep within it (false at
/// compile time in a build without the cable travel, CCR_CABLE_TRAVEL = 0).
template <typename S, int N>
bool travel_limited(const Model<S, N>& model) {
  return kCableTravel && std::isfinite(model.cable_travel) && model.cable_count > 0;
}

/// Calls visit(j, g, sign) for every cable j at cables (cable_lengths done) with
/// g = cable_travel - |delta_j| [m] and sign = the sign of delta_j (+1 at 0).
template <typename S, int N, typename Visit>
void for_each_cable_limit(const Model<S, N>& model, const CableData<S, N>& cables, Visit&& visit) {
  for (int j = 0; j < model.cable_count; ++j) {
    const S delta = cables.delta[j];
    visit(j, model.cable_travel - std::abs(delta), delta < S(0) ? S(-1) : S(1));
  }
}

/// Largest |delta_j| - cable_travel [m] (<= 0: every cable within its travel).
template <typename S, int N>
S cable_excess(const Model<S, N>& model, const CableData<S, N>& cables) {
  S excess = -std::numeric_limits<S>::infinity();
  for_each_cable_limit(model, cables, [&](int, S g, S) { excess = std::max(excess, -g); });
  return excess;
}

/// The cable that binds at cables (cable_lengths done): of the cables at their travel
/// (|delta_j| >= (1 - 1e-7) cable_travel) the one with the largest |delta_j|; -1 when none
/// is, or the travel is not limited.
template <typename S, int N>
int binding_cable(const Model<S, N>& model, const CableData<S, N>& cables) {
  if (!travel_limited(model)) return -1;
  int binding = -1;
  S least = S(1e-7) * model.cable_travel;
  for_each_cable_limit(model, cables, [&](int j, S g, S) {
    if (g <= least) {
      least = g;
      binding = j;
    }
  });
  return binding;
}

/// Calls visit(g, scale) for every limit of the model at kin (and cables, when the travel
/// is limited): the section limits, then the cable travels (scale: the travel).
template <typename S, int N, typename Visit>
void for_each_limit_value(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                          Visit&& visit) {
  for_each_section_limit(model, kin, [&](int, S g, S scale, auto&&) { visit(g, scale); });
  if (travel_limited(model))
    for_each_cable_limit(model, cables, [&](int, S g, S) { visit(g, model.cable_travel); });
}

/// Sum over the limits inside their margin (g < margin_fraction x scale) of (m - g) / m
/// (0: none inside).
template <typename S, int N>
S limit_intrusion(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                  S margin_fraction) {
  S total = S(0);
  for_each_limit_value(model, kin, cables, [&](S g, S scale) {
    const S margin = margin_fraction * scale;
    if (g < margin) total += (margin - g) / margin;
  });
  return total;
}

/// True when a limit sits at its bound (within 1e-7 of its size).
template <typename S, int N>
bool at_a_limit(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables) {
  bool any = false;
  for_each_limit_value(model, kin, cables, [&](S g, S scale) { any = any || g <= S(1e-7) * scale; });
  return any;
}

}  // namespace ccr
