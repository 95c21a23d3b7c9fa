#pragma once
/// \file statics/strains_from_configuration.hpp
/// The inverse of configuration_from_strains: the statics' strains x of a kinematic
/// configuration q. Section i of natural coordinates (s, u, v) (section.hpp: u, v the
/// bending angle's components along the torsion-free disk axes) has the constant curvature
/// (u_x, u_y) = (-v, u) / L0, no twist, and, when its mechanics make it extensible, the
/// axial strain s / L0 - 1 (an inextensible section keeps L0 and its bending angle), in each
/// of its pieces (MechanicsSpec::pieces).
/// Below the real-time line: noexcept, no allocation (KinematicsData is the caller's).

#include "ccr/kinematics.hpp"
#include "ccr/statics/mechanics.hpp"

namespace ccr {
namespace statics {

/// x (size mech.size()) from q (size model.dof()), through forward_kinematics into kin
/// (which then holds q's frames). Status: forward_kinematics' (invalid_input for a wrong
/// size or q outside its charts: x unchanged).
template <typename S, int N, typename DQ, typename XV>
Status strains_from_configuration(const Model<S, N>& model, const Mechanics<S, N>& mech,
                                  const Eigen::MatrixBase<DQ>& q, KinematicsData<S, N>& kin, XV& x) noexcept {
  if (x.size() != mech.size() || q.size() != model.dof()) return Status::invalid_input;
  const Status status = forward_kinematics(model, kin, q);
  if (status == Status::invalid_input) return status;
  for (int p = 0; p < mech.piece_count(); ++p) {  // every piece of a section the section's strain
    const int i = mech.section_of(p);
    const SectionState<S>& st = kin.sections[i];
    const S L = model.lengths[i];
    const int o = mech.offsets[p];
    x[o] = -st.v / L;
    x[o + 1] = st.u / L;
    x[o + 2] = S(0);
    if (mech.piece_size(p) == 4) x[o + 3] = st.s / L - S(1);
  }
  return status;
}

}  // namespace statics
}  // namespace ccr
