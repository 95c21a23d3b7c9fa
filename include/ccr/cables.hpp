#pragma once
/// \file cables.hpp
/// The cable router: lengths of the driving cables from the configuration and the
/// disk geometry (eqs. 18-23 generalised), their Jacobian J_l_q, its products in
/// O(n), and the inverse map from cable changes to section configurations.
///
/// Through one section of arc length s, bending angle beta and absolute angle
/// theta, a cable whose hole sits at radius r and angle sigma has length
///   continuous: l = s - r beta cos(theta - sigma) = s - r (u cos sigma + v sin sigma)
///   discrete:   l = sinc(phi) (s - r (u cos sigma + v sin sigma)) + m t (1 - cos phi),
///               phi = beta / (2 m), m gaps, disk thickness t
/// (the discrete model: straight chords between the faces of m + 1 rigid disks of
/// thickness t centred on the backbone; the cable runs straight through each hole;
/// lengths are counted mid-plane to mid-plane, one thickness per gap, so that a
/// straight section measures exactly L0).
/// Either way l = a - (r cos sigma) b - (r sin sigma) c with per-section (a, b, c),
/// so a cable's length is a prefix sum over the sections it passes through.
///
/// Reported changes, positive when the cable is shorter:
///   delta      = L_rest - L_now (rest-referenced: every section straight at L0; what a motor winds);
///   delta_bend = sum over its sections of (s_i - l_i), the paper's bending-only change
///                (eq. 23 for the continuous model); equal to delta when every s_i = L0.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ccr/detail/sincos.hpp"
#include "ccr/kinematics.hpp"

namespace ccr {

/// Workspace of the cable router: one per thread, built once from a model. S is the
/// model's scalar, or a packet of lanes of it (ccr::Lanes, batch/batch.hpp).
template <typename S, int N>
struct CableData {
  /// Sizes every buffer for model (the only allocation, and only for N = Dynamic).
  template <typename ModelScalar>
  explicit CableData(const Model<ModelScalar, N>& model)
      : length(model.cable_count),
        delta(model.cable_count),
        delta_bend(model.cable_count),
        a(model.n), b(model.n), c(model.n),
        D(model.n), T(model.n), k(model.n),
        prefix_a(model.n), prefix_b(model.n), prefix_c(model.n), prefix_s(model.n) {}

  CableVector<S, N> length;      ///< current cable length L_now [m]
  CableVector<S, N> delta;       ///< Delta L = L_rest - L_now [m]
  CableVector<S, N> delta_bend;  ///< Delta L_bend: the paper's bending-only change [m]
  // Per-section terms of l = a - (r cos sigma) b - (r sin sigma) c, and of its gradient.
  SectionVector<S, N> a, b, c;   ///< length terms [m], [rad·1], [rad·1]
  SectionVector<S, N> D, T, k;   ///< gradient terms: sinc'(phi)/(4 m^2 phi), t sinc(phi)/(4m), sinc(phi)
  SectionVector<S, N> prefix_a, prefix_b, prefix_c, prefix_s;  ///< sums of a, b, c, s over sections 1..i
  StatusOf<S> status = Status::invalid_input;  ///< status of the last cable_lengths
};

namespace detail {

/// Per-section length and gradient terms of the model's length model (X: the model's
/// scalar S or lanes of it).
template <typename S, int N, typename X>
void cable_section_terms(const Model<S, N>& model, const SectionState<X>& st, X& a, X& b, X& c, X& D, X& T, X& k) {
  if (model.cable_model == CableModel::continuous) {
    a = st.s;
    b = st.u;
    c = st.v;
    D = X(0);
    T = X(0);
    k = X(1);
    return;
  }
  const X m = X(S(model.disk_gaps));
  const X t = X(model.disk_thickness);
  const X phi = st.beta / (X(2) * m);
  const ArcFunctions<X> fn = arc_functions(phi);
  k = fn.f;
  a = k * st.s + m * t * phi * phi * fn.g;
  b = k * st.u;
  c = k * st.v;
  D = fn.df / (X(4) * m * m);
  T = t * fn.f / (X(4) * m);
}

/// Gradient of one section's cable length with respect to (s, u, v), for the hole (rc, rs) = r (cos sigma, sin sigma).
template <typename S, int N>
Vec3<S> cable_section_gradient(const CableData<S, N>& cd, const SectionState<S>& st, int i, S rc, S rs) {
  const S w = st.s - rc * st.u - rs * st.v;  // continuous length through the section
  const S D = cd.D[i], T = cd.T[i], k = cd.k[i];
  return Vec3<S>(k, D * st.u * w + T * st.u - k * rc, D * st.v * w + T * st.v - k * rs);
}

}  // namespace detail

namespace detail {

/// cable_lengths from kin's status on (X: the model's scalar S, or lanes of it, each lane
/// with its own status).
template <typename S, int N, typename X>
StatusOf<X> cable_lengths_in(const Model<S, N>& model, const KinematicsData<X, N>& kin, CableData<X, N>& cd) {
  using std::abs;
  using std::cos;
  StatusOf<X> status = kin.status;
  for (int i = 0; i < model.n; ++i) {
    const SectionState<X>& st = kin.sections[i];
    cable_section_terms(model, st, cd.a[i], cd.b[i], cd.c[i], cd.D[i], cd.T[i], cd.k[i]);
    status = worst_where(status, X(model.hole_radius_max[i]) * st.beta >= st.s, Status::limit_active);  // r kappa >= 1
  }
  X A = X(0), B = X(0), C = X(0), arc = X(0);
  for (int i = 0; i < model.n; ++i) {
    if (i > 0) {  // a spacer: the cables beyond it run straight through it
      A += X(model.spacer_after[i - 1]);
      arc += X(model.spacer_after[i - 1]);
    }
    cd.prefix_a[i] = A += cd.a[i];
    cd.prefix_b[i] = B += cd.b[i];
    cd.prefix_c[i] = C += cd.c[i];
    cd.prefix_s[i] = arc += kin.sections[i].s;
  }
  for (int j = 0; j < model.cable_count; ++j) {
    const int sec = model.cable_section[j];
    cd.length[j] = cd.prefix_a[sec] - X(model.cable_rc[j]) * cd.prefix_b[sec] - X(model.cable_rs[j]) * cd.prefix_c[sec];
    cd.delta[j] = X(model.cable_rest_length[j]) - cd.length[j];
    cd.delta_bend[j] = cd.prefix_s[sec] - cd.length[j];
    status = worst_where(status, abs(cd.delta[j]) > X(model.cable_travel), Status::limit_active);
  }
  if (model.cable_model == CableModel::discrete && model.disk_thickness > S(0)) {
    // Free span between two disks: (l_i - m t (1 - cos phi)) / m - t cos phi, for the innermost hole.
    const X m = X(S(model.disk_gaps));
    for (int i = 0; i < model.n; ++i) {
      const SectionState<X>& st = kin.sections[i];
      const X phi = st.beta / (X(2) * m);
      const X inner = cd.k[i] * (st.s - X(model.hole_radius_max[i]) * st.beta) / m;
      status = worst_where(status, inner - X(model.disk_thickness) * cos(phi) <= X(0), Status::limit_active);
    }
  }
  return status;
}

}  // namespace detail

/// Cable lengths and both changes at the configuration of the last forward_kinematics,
/// reusing its trigonometry. O(n + cables); allocates nothing; never throws.
/// Returns invalid_input if that forward_kinematics failed; limit_active if a hole
/// crosses the bending axis (r kappa >= 1 in a section it passes), adjacent disks
/// collide (discrete model with thickness) or |delta| exceeds the cable travel;
/// else the kinematics status.
template <typename S, int N>
Status cable_lengths(const Model<S, N>& model, const KinematicsData<S, N>& kin, CableData<S, N>& cd) {
  cd.status = Status::invalid_input;
  if (kin.status == Status::invalid_input) return Status::invalid_input;
  return cd.status = detail::cable_lengths_in(model, kin, cd);
}

/// The explicit cable Jacobian J_l_q = d(L_now)/dq (cables x m, pre-sized) at the state of
/// the last cable_lengths; lower block-triangular (a cable does not see the sections
/// beyond its own). O(n * cables): one pass from the tip, each section's columns turned
/// once into the three terms of l = a - rc b - rs c (the gradient terms of
/// cable_length_rates), then a cable's entry e0 + rc e1 + rs e2. With relative angles a
/// theta column adds the entry of the nearest theta column beyond it (the angles it turns),
/// up to a section that bends in a fixed plane. d(delta)/dq = -J_l_q.
template <typename S, int N, typename DJ>
Status cable_jacobian(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cd,
                      const Eigen::MatrixBase<DJ>& J_l_q_out) {
  auto& J = const_cast<Eigen::MatrixBase<DJ>&>(J_l_q_out);
  if (cd.status == Status::invalid_input || J.rows() != model.cable_count || J.cols() != model.dof())
    return Status::invalid_input;
  const bool relative = model.angles == AngleConvention::relative;
  J.setZero();
  dispatch_layout(model, 0, [&](auto layout) {
    using L = decltype(layout);
    int carry = -1;  // the theta column whose entries (sums over the sections beyond) a theta column adds
    for (int i = model.n - 1; i >= 0; --i)
      L::visit(model, i, [&](auto kind) {
        using K = decltype(kind);
        const SectionState<S>& st = kin.sections[i];
        const S D = cd.D[i], T = cd.T[i], k = cd.k[i];
        const S u = st.u, v = st.v, s = st.s;
        const int first = i == 0 ? 0 : model.cables_through[i - 1];
        for (int col = 0; col < K::kDof; ++col) {
          const Vec3<S> n = K::natural_column(st, col);
          const S e0 = n[0] * k + n[1] * (D * u * s + T * u) + n[2] * (D * v * s + T * v);
          const S e1 = n[1] * (-D * u * u - k) + n[2] * (-D * u * v);
          const S e2 = n[1] * (-D * u * v) + n[2] * (-D * v * v - k);
          const int c = L::offset(model, i) + col;
          const bool adds = relative && col == K::kThetaColumn && carry >= 0;
          for (int o = first; o < model.cable_count; ++o) {
            const int j = model.cable_order[o];
            S entry = e0 + model.cable_rc[j] * e1 + model.cable_rs[j] * e2;
            if (adds) entry += J(j, carry);
            J(j, c) = entry;
          }
        }
        if constexpr (K::kThetaColumn >= 0) carry = L::offset(model, i) + K::kThetaColumn;
        if constexpr (K::kBending == Bending::fixed_plane) carry = -1;
      });
    return 0;
  });
  return cd.status;
}

/// Cable length rates J_l_q qdot [m/s] (cables) at the state of the last cable_lengths,
/// in O(n + cables) through prefix sums, without forming J_l_q. d(delta)/dt = -rates.
template <typename S, int N, typename DQ, typename DL>
Status cable_length_rates(const Model<S, N>& model, const KinematicsData<S, N>& kin, const CableData<S, N>& cd,
                          const Eigen::MatrixBase<DQ>& qdot, const Eigen::MatrixBase<DL>& rates_out) {
  auto& rates = const_cast<Eigen::MatrixBase<DL>&>(rates_out);
  if (cd.status == Status::invalid_input || qdot.size() != model.dof() || rates.size() != model.cable_count)
    return Status::invalid_input;
  // l_dot through section i = xi_dot . (G0 + rc G1 + rs G2): prefix sums P0, P1, P2 of the three dot products.
  S P0 = S(0), P1 = S(0), P2 = S(0);
  AngleChain<S> angle_rates{model.angles == AngleConvention::relative};
  for (int i = 0; i < model.n; ++i) {
    const SectionState<S>& st = kin.sections[i];
    Vec3<S> xi_dot = Vec3<S>::Zero();
    Mixed::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      S rate[K::kDof];
      for (int col = 0; col < K::kDof; ++col) rate[col] = qdot(model.offset(i) + col);
      const S theta_rate = angle_rates.template next<K>(rate, S(0));  // a fixed plane does not turn
      for (int col = 0; col < K::kDof; ++col)
        xi_dot += K::natural_column(st, col) * (col == K::kThetaColumn ? theta_rate : rate[col]);
    });
    const S D = cd.D[i], T = cd.T[i], k = cd.k[i];
    const S u = st.u, v = st.v, s = st.s;
    P0 += xi_dot[0] * k + xi_dot[1] * (D * u * s + T * u) + xi_dot[2] * (D * v * s + T * v);
    P1 += xi_dot[1] * (-D * u * u - k) + xi_dot[2] * (-D * u * v);
    P2 += xi_dot[1] * (-D * u * v) + xi_dot[2] * (-D * v * v - k);
    // The cables ending on section i see the prefix sums through it.
    for (int o = i == 0 ? 0 : model.cables_through[i - 1]; o < model.cables_through[i]; ++o) {
      const int j = model.cable_order[o];
      rates[j] = P0 + model.cable_rc[j] * P1 + model.cable_rs[j] * P2;
    }
  }
  return cd.status;
}

/// J_l_q^T y (m values) for a weight y per cable, at the state of the last cable_lengths,
/// in O(n + cables) through suffix sums, without forming J_l_q.
template <typename S, int N, typename DY, typename DG>
Status cable_jacobian_transpose_times(const Model<S, N>& model, const KinematicsData<S, N>& kin,
                                      const CableData<S, N>& cd, const Eigen::MatrixBase<DY>& y,
                                      const Eigen::MatrixBase<DG>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<DG>&>(out_);
  if (cd.status == Status::invalid_input || y.size() != model.cable_count || out.size() != model.dof())
    return Status::invalid_input;
  // Y0, Y1, Y2: suffix sums over the cables ending at or beyond section i of y, y rc, y rs.
  S Y0 = S(0), Y1 = S(0), Y2 = S(0);
  AngleSuffix<S> turns{model.angles == AngleConvention::relative, S(0)};
  for (int i = model.n - 1; i >= 0; --i) {
    for (int o = i == 0 ? 0 : model.cables_through[i - 1]; o < model.cables_through[i]; ++o) {
      const int j = model.cable_order[o];
      Y0 += y[j];
      Y1 += y[j] * model.cable_rc[j];
      Y2 += y[j] * model.cable_rs[j];
    }
    const SectionState<S>& st = kin.sections[i];
    const S D = cd.D[i], T = cd.T[i], k = cd.k[i];
    const S u = st.u, v = st.v, s = st.s;
    const Vec3<S> grad(Y0 * k, Y0 * (D * u * s + T * u) + Y1 * (-D * u * u - k) + Y2 * (-D * u * v),
                       Y0 * (D * v * s + T * v) + Y1 * (-D * u * v) + Y2 * (-D * v * v - k));
    Mixed::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      for (int col = 0; col < K::kDof; ++col) {
        S& entry = out[model.offset(i) + col];
        entry = grad.dot(K::natural_column(st, col));
        if (col == K::kThetaColumn) turns.template turn<K>(entry);
      }
      turns.template passed<K>(S(0));
    });
  }
  return cd.status;
}

/// Motor angles [rad] that wind the changes delta [m] on spools of radius spool_radius [m].
template <typename S, int N>
CableVector<S, N> motor_angles(const CableVector<S, N>& delta, S spool_radius) {
  return delta / spool_radius;
}

/// Relative tolerance on |s - L0| / L0 of the inverse cable map in the fixed-length
/// charts: 1e-6 (1 um per metre; 64 eps for float, whose rounding is larger).
template <typename S>
constexpr S inverse_length_tolerance() noexcept {
  return std::max(S(1e-6), S(64) * std::numeric_limits<S>::epsilon());
}

namespace detail {

/// The inverse cable map's unknowns of section i from the cables ending on it: the sums
/// (A, B, C) of the length terms through section i, given those through section i - 1
/// (prev, spacer included). Three unknowns from exactly three cables at non-collinear
/// holes; for a fixed plane at angle phi, (B, C) - prev move along (cos phi, sin phi), so
/// two unknowns (A and that move w) from two or more cables at distinct positions across
/// the plane, by least squares; for a straight kind (B, C) stay, so one unknown A from one
/// or more cables, their mean (residual: the largest misfit [m]). False for another layout.
template <typename S, int N, typename DD>
bool section_sums(const Model<S, N>& model, const DD& delta, int i, Bending bending, const Vec3<S>& prev,
                  Vec3<S>& sums, S& residual) {
  using std::abs;
  residual = S(0);
  // Cable j's pull beyond the sections before: its length terms through section i.
  auto through = [&](int j) {
    return model.cable_rest_length[j] - delta[j] - (prev[0] - model.cable_rc[j] * prev[1] - model.cable_rs[j] * prev[2]);
  };
  if (bending == Bending::none) {
    S a = S(0);
    int found = 0;
    for (int j = 0; j < model.cable_count; ++j)
      if (model.cable_section[j] == i) a += through(j), ++found;
    if (found < 1) return false;
    a /= S(found);
    for (int j = 0; j < model.cable_count; ++j)
      if (model.cable_section[j] == i) residual = std::max(residual, abs(a - through(j)));
    sums = prev + Vec3<S>(a, S(0), S(0));
    return true;
  }
  if (bending == Bending::any_plane) {
    Mat3<S> M;
    Vec3<S> rhs;
    int found = 0;
    for (int j = 0; j < model.cable_count; ++j) {
      if (model.cable_section[j] != i) continue;
      if (found == 3) return false;
      M.row(found) << S(1), -model.cable_rc[j], -model.cable_rs[j];
      rhs[found] = model.cable_rest_length[j] - delta[j];
      ++found;
    }
    if (found != 3) return false;
    const S det = M.determinant();
    const S scale = M.cwiseAbs().rowwise().sum().prod();
    if (!(abs(det) > S(1e-9) * scale)) return false;
    sums = M.inverse() * rhs;
    return true;
  }
  S cp, sp;
  sincos(model.plane_angle[i], sp, cp);
  // Cable j: rest_j - delta_j - (A' - rc B' - rs C') = a - w p_j, p_j = rc cos phi + rs sin phi.
  Eigen::Matrix<S, 2, 2> normal = Eigen::Matrix<S, 2, 2>::Zero();
  Eigen::Matrix<S, 2, 1> rhs = Eigen::Matrix<S, 2, 1>::Zero();
  int found = 0;
  S p_min = std::numeric_limits<S>::infinity(), p_max = -p_min, r_max = S(0);
  for (int j = 0; j < model.cable_count; ++j) {
    if (model.cable_section[j] != i) continue;
    const S p = model.cable_rc[j] * cp + model.cable_rs[j] * sp;
    const S y = through(j);
    const Eigen::Matrix<S, 2, 1> row(S(1), -p);
    normal += row * row.transpose();
    rhs += row * y;
    p_min = std::min(p_min, p);
    p_max = std::max(p_max, p);
    r_max = std::max(r_max, model.cable_radius[j]);
    ++found;
  }
  if (found < 2 || !(p_max - p_min > S(1e-6) * r_max)) return false;
  const Eigen::Matrix<S, 2, 1> x = normal.inverse() * rhs;  // (a, w)
  for (int j = 0; j < model.cable_count; ++j) {
    if (model.cable_section[j] != i) continue;
    const S p = model.cable_rc[j] * cp + model.cable_rs[j] * sp;
    residual = std::max(residual, abs(x[0] - x[1] * p - through(j)));
  }
  sums = prev + Vec3<S>(x[0], x[1] * cp, x[1] * sp);
  return true;
}


/// Writes section i's variables (kind K) into q from its natural coordinates (s, u, v)
/// (section.hpp), theta_prev the previous section's absolute plane angle (relative angles),
/// updated to this one's. near_singular for a straight section of a theta kind (the paper
/// kind then just off straight), else ok.
template <typename K, typename S, int N, typename DQ>
Status section_from_natural(const Model<S, N>& model, int i, S s, S u, S v, S& theta_prev, Eigen::MatrixBase<DQ>& q) {
  using std::atan2;
  using std::sqrt;
  Status status = Status::ok;
  S theta = K::kBending == Bending::fixed_plane ? model.plane_angle[i] : K::kBending == Bending::none ? theta_prev : atan2(v, u);
  if constexpr (K::kThetaColumn >= 0) {
    if (sqrt(u * u + v * v) < near_straight_angle<S>()) {
      status = Status::near_singular;
      if (u == S(0) && v == S(0)) theta = S(0);
      if constexpr (K::kChart == Chart::paper) {  // no paper coordinates at straight: just off it
        u = near_straight_angle<S>() * std::cos(theta);
        v = near_straight_angle<S>() * std::sin(theta);
      }
    }
  }
  const bool relative = model.angles == AngleConvention::relative && K::kThetaColumn >= 0;
  S q_i[K::kDof];
  K::from_natural(s, u, v, relative ? theta - theta_prev : theta, q_i);
  for (int c = 0; c < K::kDof; ++c) q(model.offset(i) + c) = q_i[c];
  theta_prev = theta;
  return status;
}

}  // namespace detail

/// Inverse cable map: the configuration q (model.dof(), in the model's charts and angle
/// convention) that produces the rest-referenced changes delta (one per cable). Closed
/// form, section by section from the base (spacers add their length to every cable beyond
/// them and have no unknowns). A section whose plane is a variable (paper, inextensible,
/// exponential charts) needs exactly three cables ending on it at non-collinear holes; a
/// planar section two or more at distinct positions across its plane, a straight one
/// (prismatic) one or more (with more, the least-squares fit, and unreachable when its
/// misfit exceeds inverse_length_tolerance L0). Which applies is the kind's kBending.
/// In the extensible charts it recovers the arc lengths; in the fixed-length charts
/// (inextensible, exponential, planar) the recovered arc length is written to arc_lengths
/// (if given) and the bending is returned for s = L0. There a common pull that implies
/// |s - L0| > inverse_length_tolerance<S>() L0 is one no configuration of the chart
/// produces: the status is then unreachable (the result is the bending of the section at
/// L0; arc_lengths shows the residual s - L0).
/// A straight section has no paper-chart coordinates: it is returned at beta =
/// near_straight_angle() with status near_singular.
/// Returns invalid_input for a wrong size, non-finite delta, another cable layout, or
/// changes no configuration produces (arc length <= 0, discrete chord beyond reach).
template <typename S, int N, typename DD, typename DQ>
Status configuration_from_cables(const Model<S, N>& model, const Eigen::MatrixBase<DD>& delta,
                                 const Eigen::MatrixBase<DQ>& q_out, SectionVector<S, N>* arc_lengths = nullptr) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  auto& q = const_cast<Eigen::MatrixBase<DQ>&>(q_out);
  if (delta.size() != model.cable_count || q.size() != model.dof() || !delta.allFinite()) return Status::invalid_input;
  Status status = Status::ok;
  Vec3<S> prev = Vec3<S>::Zero();  // (A, B, C) through the previous section and its spacer
  S theta_prev = S(0);             // absolute plane angle of the previous section
  bool valid = true;
  for (int i = 0; i < model.n && valid; ++i) {
    if (i > 0) prev[0] += model.spacer_after[i - 1];
    Mixed::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      Vec3<S> sums;
      S misfit = S(0);
      if (!detail::section_sums(model, delta, i, K::kBending, prev, sums, misfit)) {
        valid = false;
        return;
      }
      if (misfit > inverse_length_tolerance<S>() * model.lengths[i]) status = worst(status, Status::unreachable);
      const Vec3<S> terms = sums - prev;  // (a, b, c) of section i
      prev = sums;
      // Undo the length model: continuous a = s, (b, c) = (u, v); discrete see cable_lengths.
      S s = terms[0], u = terms[1], v = terms[2];
      if (model.cable_model == CableModel::discrete) {
        const S m = S(model.disk_gaps);
        const S chord = sqrt(u * u + v * v) / (S(2) * m);  // = sin(phi)
        if (!(chord <= S(1))) {
          valid = false;
          return;
        }
        const S phi = asin(chord);
        const detail::ArcFunctions<S> fn = detail::arc_functions(phi);
        u /= fn.f;
        v /= fn.f;
        s = (terms[0] - m * model.disk_thickness * phi * phi * fn.g) / fn.f;
      }
      if (!(s > S(0))) {
        valid = false;
        return;
      }
      if (arc_lengths) (*arc_lengths)[i] = s;
      if (!K::kExtensible && std::abs(s - model.lengths[i]) > inverse_length_tolerance<S>() * model.lengths[i])
        status = worst(status, Status::unreachable);
      status = worst(status, detail::section_from_natural<K>(model, i, s, u, v, theta_prev, q));
    });
  }
  return valid ? status : Status::invalid_input;
}

}  // namespace ccr
