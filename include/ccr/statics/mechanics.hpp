#pragma once
/// \file statics/mechanics.hpp
/// What the statics needs beyond the kinematic robot: per section the backbone's stiffness,
/// mass per length and disk mass, the gravity vector, and per cable its tension range.
/// MechanicsSpec is the set-up description (a companion of RobotSpec, for the same robot);
/// make_mechanics validates it against a Model, naming the field and the rule as make_model
/// does, and resolves it into the immutable Mechanics the real-time statics reads.
///
/// Conventions (DESIGN.md section 9): tensions tau >= 0 pull [N]; gravity a vector in the
/// robot's base frame [m/s^2].

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ccr/model.hpp"
#include "ccr/statics/constant_strain.hpp"
#include "ccr/statics/mechanics_spec.hpp"
#include "ccr/validation.hpp"

namespace ccr {
namespace statics {

/// The resolved mechanics (filled by make_mechanics only), read by the statics. The strains
/// x are piece by piece, section by section: piece p = i pieces + j is piece j (from the
/// base) of section i, of length lengths[i] / pieces.
template <typename S, int N>
struct Mechanics {
  int n = 0;                                ///< sections
  int pieces = 1;                           ///< constant-strain pieces per section
  SectionVector<S, N> EI, GJ, EA;           ///< stiffnesses [N m^2, N m^2, N]
  SectionVector<S, N> mass_per_length;      ///< [kg/m]
  SectionVector<S, N> disk_mass;            ///< [kg]
  /// First strain of piece p in x; offsets[piece_count()] = size of x.
  Eigen::Matrix<int, Dynamic, 1, Eigen::ColMajor, (N == Dynamic ? Dynamic : N * kMaxPieces + 1), 1> offsets;
  Vec3<S> gravity = Vec3<S>::Zero();        ///< [m/s^2], base frame
  CableVector<S, N> tau_min, tau_max;       ///< tension range per cable [N]

  /// Number of strains (unknowns) of the statics: 3 per piece, 4 for extensible sections.
  int size() const { return offsets[n * pieces]; }
  /// Pieces of the robot, n pieces.
  int piece_count() const { return n * pieces; }
  /// The section piece p belongs to.
  int section_of(int p) const { return p / pieces; }
  /// Strains of piece p: 3 (u_x, u_y, u_z) or 4 (and eps).
  int piece_size(int p) const { return offsets[p + 1] - offsets[p]; }
  /// True when the robot has weight to carry.
  bool has_weight() const {
    return gravity != Vec3<S>::Zero() && (mass_per_length.sum() > S(0) || disk_mass.sum() > S(0));
  }
};

namespace detail {
template <typename S>
bool positive_finite(S x) {
  return std::isfinite(x) && x > S(0);
}
}  // namespace detail

/// Validates spec against model and, when valid, fills mech. Never throws.
/// Rules: one entry per section; the cables run in continuous routing (cable_model
/// continuous); per section either youngs_modulus > 0 (finite) with outer_radius >
/// inner_radius >= 0 and shear_modulus > 0 or poisson_ratio in (-1, 0.5], and no stiffness
/// given directly, or youngs_modulus = 0 with bending_stiffness > 0, torsional_stiffness > 0
/// and (extensible) axial_stiffness > 0; mass_per_length, disk_mass finite and >= 0; gravity
/// finite; tensions none, one or one per cable, each 0 <= tau_min <= tau_max (tau_max may
/// be infinite); pieces in 1..kMaxPieces. On failure mech is left unchanged.
template <typename S, int N>
BuildResult make_mechanics(const Model<S, N>& model, const MechanicsSpec<S>& spec, Mechanics<S, N>& mech) {
  using ccr::detail::num;
  using ccr::detail::violation;
  using detail::positive_finite;
  using std::isfinite;
  using std::to_string;
  const int n = model.n;
  if (static_cast<int>(spec.sections.size()) != n)
    return violation({"mechanics.sections"}, "give one entry per section (" + to_string(n) + ")",
                     to_string(spec.sections.size()) + " given");
  if (model.cable_model != CableModel::continuous)
    return violation({"cables.model"}, "the statics models continuous routing only (give \"continuous\")",
                     to_string(model.cable_model));
  if (spec.pieces < 1 || spec.pieces > kMaxPieces)
    return violation({"mechanics.pieces"}, "must be in 1.." + to_string(kMaxPieces), to_string(spec.pieces));
  Mechanics<S, N> m;
  m.n = n;
  m.pieces = spec.pieces;
  m.EI.resize(n);
  m.GJ.resize(n);
  m.EA.resize(n);
  m.mass_per_length.resize(n);
  m.disk_mass.resize(n);
  m.offsets.resize(n * spec.pieces + 1);
  m.offsets[0] = 0;
  for (int i = 0; i < n; ++i) {
    const SectionMechanics<S>& s = spec.sections[static_cast<std::size_t>(i)];
    const int at = i + 1;
    const bool direct = s.bending_stiffness != S(0) || s.torsional_stiffness != S(0) || s.axial_stiffness != S(0);
    if (s.youngs_modulus != S(0)) {
      if (!positive_finite(s.youngs_modulus))
        return violation({"mechanics.sections", at, ".youngs_modulus"}, "must be finite and > 0 Pa (or 0: stiffnesses given directly)",
                         num(s.youngs_modulus));
      if (direct)
        return violation({"mechanics.sections", at, ".bending_stiffness"},
                         "give the material (youngs_modulus, radii) or the stiffnesses, not both");
      if (!positive_finite(s.outer_radius))
        return violation({"mechanics.sections", at, ".outer_radius"}, "must be finite and > 0 m", num(s.outer_radius));
      if (!isfinite(s.inner_radius) || s.inner_radius < S(0) || !(s.inner_radius < s.outer_radius))
        return violation({"mechanics.sections", at, ".inner_radius"}, "must be >= 0 m and below outer_radius",
                         num(s.inner_radius));
      S G = s.shear_modulus;
      if (G != S(0)) {
        if (!positive_finite(G))
          return violation({"mechanics.sections", at, ".shear_modulus"}, "must be finite and > 0 Pa (or 0: from poisson_ratio)",
                           num(G));
      } else {
        if (!isfinite(s.poisson_ratio) || !(s.poisson_ratio > S(-1)) || !(s.poisson_ratio <= S(0.5)))
          return violation({"mechanics.sections", at, ".poisson_ratio"}, "must be in (-1, 0.5]", num(s.poisson_ratio));
        G = s.youngs_modulus / (S(2) * (S(1) + s.poisson_ratio));
      }
      const S ro2 = s.outer_radius * s.outer_radius, ri2 = s.inner_radius * s.inner_radius;
      const S area = S(EIGEN_PI) * (ro2 - ri2);
      const S I = S(EIGEN_PI) / S(4) * (ro2 * ro2 - ri2 * ri2);
      m.EI[i] = s.youngs_modulus * I;
      m.GJ[i] = G * S(2) * I;
      m.EA[i] = s.youngs_modulus * area;
    } else {
      if (!positive_finite(s.bending_stiffness))
        return violation({"mechanics.sections", at, ".bending_stiffness"},
                         "must be finite and > 0 N m^2 (or give youngs_modulus and the radii)", num(s.bending_stiffness));
      if (!positive_finite(s.torsional_stiffness))
        return violation({"mechanics.sections", at, ".torsional_stiffness"}, "must be finite and > 0 N m^2",
                         num(s.torsional_stiffness));
      if (s.extensible && !positive_finite(s.axial_stiffness))
        return violation({"mechanics.sections", at, ".axial_stiffness"}, "an extensible section needs a finite axial stiffness > 0 N",
                         num(s.axial_stiffness));
      m.EI[i] = s.bending_stiffness;
      m.GJ[i] = s.torsional_stiffness;
      m.EA[i] = s.axial_stiffness;
    }
    if (!isfinite(s.mass_per_length) || s.mass_per_length < S(0))
      return violation({"mechanics.sections", at, ".mass_per_length"}, "must be finite and >= 0 kg/m", num(s.mass_per_length));
    if (!isfinite(s.disk_mass) || s.disk_mass < S(0))
      return violation({"mechanics.sections", at, ".disk_mass"}, "must be finite and >= 0 kg", num(s.disk_mass));
    m.mass_per_length[i] = s.mass_per_length;
    m.disk_mass[i] = s.disk_mass;
    for (int j = 0; j < spec.pieces; ++j) {
      const int p = i * spec.pieces + j;
      m.offsets[p + 1] = m.offsets[p] + (s.extensible ? 4 : 3);
    }
  }
  if (!spec.gravity.allFinite()) return violation({"mechanics.gravity"}, "must be finite");
  m.gravity = spec.gravity;
  const int cables = model.cable_count;
  if (spec.tensions.size() > 1 && static_cast<int>(spec.tensions.size()) != cables)
    return violation({"mechanics.tensions"}, "give one range for every cable or one per cable (" + to_string(cables) + ")",
                     to_string(spec.tensions.size()) + " given");
  m.tau_min.resize(cables);
  m.tau_max.resize(cables);
  for (int k = 0; k < cables; ++k) {
    const TensionRange<S> t = spec.tensions.empty() ? TensionRange<S>{}
                              : spec.tensions[spec.tensions.size() == 1 ? 0 : static_cast<std::size_t>(k)];
    const int at = spec.tensions.size() > 1 ? k + 1 : 0;
    if (!isfinite(t.tau_min) || t.tau_min < S(0))
      return violation({"mechanics.tensions", at, ".tau_min"}, "must be finite and >= 0 N (cables only pull)", num(t.tau_min));
    if (std::isnan(t.tau_max) || !(t.tau_max >= t.tau_min))
      return violation({"mechanics.tensions", at, ".tau_max"}, "must be >= tau_min", num(t.tau_max));
    m.tau_min[k] = t.tau_min;
    m.tau_max[k] = t.tau_max;
  }
  mech = m;
  return {};
}

}  // namespace statics
}  // namespace ccr
