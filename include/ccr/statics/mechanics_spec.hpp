#pragma once
/// \file statics/mechanics_spec.hpp
/// The set-up description of a robot's mechanics (what the statics needs beyond the
/// kinematic robot), a member of RobotSpec: per section the backbone's stiffness, mass per
/// length and disk mass, the gravity vector, and per cable its tension range. Plain data:
/// statics/mechanics.hpp validates it (make_mechanics) and resolves it.

#include <limits>
#include <vector>

#include "ccr/types.hpp"

namespace ccr {
namespace statics {

/// The backbone of one section. Its stiffness is either the material's (youngs_modulus > 0,
/// with shear_modulus > 0 or poisson_ratio, and the tube's radii) or given directly
/// (bending_stiffness, torsional_stiffness and, for an extensible section, axial_stiffness),
/// not both.
template <typename S>
struct SectionMechanics {
  S youngs_modulus = S(0);       ///< E [Pa]; 0: the stiffnesses are given directly
  S shear_modulus = S(0);        ///< G [Pa]; 0: from poisson_ratio, G = E / (2 (1 + nu))
  S poisson_ratio = S(0.3);      ///< nu, in (-1, 0.5] (used when shear_modulus is 0)
  S outer_radius = S(0);         ///< the backbone tube's outer radius [m] (with youngs_modulus)
  S inner_radius = S(0);         ///< its inner radius [m], 0 for a solid rod
  S bending_stiffness = S(0);    ///< EI [N m^2] (without youngs_modulus)
  S torsional_stiffness = S(0);  ///< GJ [N m^2] (without youngs_modulus)
  S axial_stiffness = S(0);      ///< EA [N] (without youngs_modulus; extensible sections)
  S mass_per_length = S(0);      ///< the backbone's mass per length rho A [kg/m]
  S disk_mass = S(0);            ///< mass of each of the section's disk_gaps disks [kg]
  bool extensible = false;       ///< the axial strain eps is a variable (else the section is inextensible)
};

/// A cable's tension range [N]: tau_min the pretension floor that keeps it taut.
template <typename S>
struct TensionRange {
  S tau_min = S(0);
  S tau_max = std::numeric_limits<S>::infinity();
};

/// Constant-strain pieces a section can be split into (MechanicsSpec::pieces).
inline constexpr int kMaxPieces = 4;

/// Set-up description of the robot's mechanics.
template <typename S>
struct MechanicsSpec {
  std::vector<SectionMechanics<S>> sections;  ///< one per section
  /// Constant-strain pieces per section, 1..kMaxPieces: each section is `pieces` equal arcs
  /// of constant strain sharing the section's cables and stiffness (the discretisation: the
  /// tip error under tip loads falls with the square of the piece length; 2 meets issue 25's
  /// accuracy budget on its benchmark robot, docs/statics.md).
  int pieces = 2;
  Vec3<S> gravity = Vec3<S>::Zero();          ///< gravitational acceleration in the base frame [m/s^2]
  std::vector<TensionRange<S>> tensions;      ///< none ([0, inf) for every cable), one for every cable, or one per cable
};

}  // namespace statics
}  // namespace ccr
