#pragma once
/// \file statics/configuration.hpp
/// The statics' strains as the kinematic configuration q of the model's section kinds, so
/// that the rest of ccr (cables, disks, the CSV) can use an equilibrium shape. A section of
/// strains (u, eps), alike in all its pieces, is the kinds' arc of natural coordinates s =
/// L0 (1 + eps) and bending rotation vector L0 (u_x, u_y, 0) = (-v, u, 0) (section.hpp),
/// when it does not twist. A section whose pieces differ is no arc: its projection is the
/// arc of the pieces' mean strain.

#include <cmath>

#include "ccr/cables.hpp"
#include "ccr/statics/equilibrium.hpp"

namespace ccr {
namespace statics {

/// q (size model.dof()) from strains x (size mech.size()). Status: ok; near_singular for a
/// straight section of a theta kind (cables.hpp); unreachable where the kinds cannot
/// represent the shape (q is then its twist-free projection, of the pieces' mean strains): a
/// twist |u_z| L0, an axial strain of a fixed-length kind |eps|, a bending across a planar
/// section's plane, or pieces whose strains differ from their mean by more than
/// inverse_length_tolerance (relative, times L0); invalid_input for a wrong size or a
/// value not finite (q unchanged).
template <typename S, int N, typename XV, typename DQ>
Status configuration_from_strains(const Model<S, N>& model, const Mechanics<S, N>& mech, const XV& x,
                                  Eigen::MatrixBase<DQ>& q) noexcept {
  using std::abs;
  if (x.size() != mech.size() || q.size() != model.dof() || !ccr::detail::all_finite(x)) return Status::invalid_input;
  const S tol = inverse_length_tolerance<S>();
  Status status = Status::ok;
  S theta_prev = S(0);
  for (int i = 0; i < model.n; ++i) {
    const S L = model.lengths[i];
    const int pieces = mech.pieces;
    S mean[kStrains] = {S(0), S(0), S(0), S(0)};
    for (int p = i * pieces; p < (i + 1) * pieces; ++p) {
      S xp[kStrains];
      detail::piece_strains(mech, x, p, xp);
      for (int a = 0; a < kStrains; ++a) mean[a] += xp[a] / S(pieces);
    }
    for (int p = i * pieces; p < (i + 1) * pieces; ++p) {
      S xp[kStrains];
      detail::piece_strains(mech, x, p, xp);
      for (int a = 0; a < kStrains; ++a)
        if (abs(xp[a] - mean[a]) * L > tol) status = worst(status, Status::unreachable);
    }
    const S eps = mean[3];
    const S s = L * (S(1) + eps), u = L * mean[1], v = -L * mean[0];
    if (abs(mean[2]) * L > tol) status = worst(status, Status::unreachable);
    Mixed::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      if (!K::kExtensible && abs(eps) > tol) status = worst(status, Status::unreachable);
      if (K::kBending == Bending::fixed_plane &&
          abs(-std::sin(model.plane_angle[i]) * u + std::cos(model.plane_angle[i]) * v) > tol)
        status = worst(status, Status::unreachable);
      if (K::kBending == Bending::none && (abs(u) > tol || abs(v) > tol))  // a straight kind cannot bend
        status = worst(status, Status::unreachable);
      status = worst(status, ccr::detail::section_from_natural<K>(model, i, s, u, v, theta_prev, q));
    });
  }
  return status;
}

}  // namespace statics
}  // namespace ccr
