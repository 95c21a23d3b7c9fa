#pragma once
/// \file objectives.hpp
/// The secondary objectives of eq. (17), q0dot, projected into the task's (damped) null
/// space by the solver: a rest posture and limit avoidance. Allocates nothing.

#include "ccr/cable_travel.hpp"
#include "ccr/limits.hpp"
#include "ccr/solver_options.hpp"

namespace ccr {

/// q0dot += gain sum_k (m_k - g_k) a_k / |a_k|^2 over the limits g_k of kin (sections, then
/// the cable travels) inside their margin (g_k < m_k = limit_margin x scale), with
/// a_k = dg_k/dq: each intrusion alone would recede as dg_k/dt = gain (m_k - g_k), a
/// first-order return with time constant 1 / gain whatever the units of g_k. The cable
/// travels' part is travel.push(): evaluated at kin when `fresh`, else the one of the last
/// fresh call (a step holds its first stage's through its later stages).
template <typename S, int N>
void add_limit_push(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                    CableTravel<S, N>& travel, S limit_margin, S gain, JointVector<S, N>& q0dot, bool fresh = true) {
  for_each_section_limit(model, kin, [&](int i, S g, S scale, auto&& gradient) {
    const S margin = limit_margin * scale;
    if (!(g < margin)) return;
    const Vec3<S> a = gradient();
    const S a2 = a.squaredNorm();
    if (!(a2 > S(0))) return;
    const S push = gain * (margin - g) / a2;
    const int d = model.section_dof(i), o = model.offset(i);
    for (int c = 0; c < d; ++c) q0dot[o + c] += push * a[c];
  });
  if (!travel_limited(model)) return;
  if (const JointVector<S, N>* push = travel.push(model, kin, cables, limit_margin, gain, fresh)) q0dot += *push;
}

/// q0dot = -k_rest (q - q_rest) + the limit push of add_limit_push at gain k_lim, at kin
/// (`fresh`: as add_limit_push's). Returns false (q0dot untouched) when both gains are 0:
/// there is no secondary objective.
template <typename S, int N>
bool secondary_objective(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cables,
                         CableTravel<S, N>& travel, const SolverOptions<S>& options, const JointVector<S, N>& q_rest,
                         const JointVector<S, N>& q, JointVector<S, N>& q0dot, bool fresh = true) {
  if (!(options.rest_gain > S(0)) && !(options.limit_gain > S(0))) return false;
  q0dot.setZero();
  if (options.rest_gain > S(0)) q0dot = -options.rest_gain * (q - q_rest);
  if (options.limit_gain > S(0))
    add_limit_push(model, kin, cables, travel, options.limit_margin, options.limit_gain, q0dot, fresh);
  return true;
}

}  // namespace ccr
