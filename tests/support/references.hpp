// Independent reference implementations for the ccr tests.
//
// Nothing here calls ccr's kinematics or shares its derivation: the chart maps
// are re-derived from their definitions (chart.hpp), the backbone is obtained
// by integrating its ODE numerically, and the paper's chain is written with the
// paper's own rotation matrices (eqs. 2-9). Only plain ccr enums and RobotSpec
// (as a carrier of lengths, chart, convention, base and tool) are used.
//
// Contents (all double precision; the integrator works in long double inside):
//
//   ReferenceArc                      one section in torsion-free natural coordinates
//   arc_polar(s, beta, theta_abs)     ReferenceArc from arc length, bending angle and ABSOLUTE angle
//   reference_arcs(spec, q)           the sections of a chart vector q (any chart, either angle convention)
//   reference_backbone(...)           walk the torsion-free frames: RK4 on dp/ds = R e_z, dR/ds = R [w]x
//   reference_tip(spec, arcs)         tool frame and tool point from the integrated backbone
//   paper_chain(kappa, beta, theta)   eqs. (8)-(9) literally: T1 r1 + T1 T1y T2 r2 + ... (relative angles)
//   skew, vee                         small helpers
//   Frame, rot_x / rot_y / rot_z      from frames.hpp (shared with cable_reference.hpp)
//
// Typical use (cable tests): place a hole on every sample frame and sum chords:
//
//   auto arcs   = ccr_test::reference_arcs(spec, q);
//   auto frames = ccr_test::reference_backbone(spec, arcs, 2000);   // 1 + n * 2000 frames
//   // frames[0] is the base; frames[k * 2000] is the end disk of section k (1-based k);
//   // the hole of cable (r, sigma) on frame f sits at f.p + f.R * (r cos sigma, r sin sigma, 0).
#ifndef CCR_TEST_REFERENCES_HPP
#define CCR_TEST_REFERENCES_HPP

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "ccr/chart.hpp"
#include "ccr/model.hpp"
#include "frames.hpp"

namespace ccr_test {

/// One constant-curvature section in torsion-free natural coordinates:
/// arc length s [m] and bending rotation vector (u, v) = beta (cos theta, sin theta) [rad]
/// with theta the ABSOLUTE (torsion-free) bending-plane angle. Its body curvature
/// vector, constant along the section in the torsion-free frame, is (-v, u, 0) / s:
/// it bends toward the direction (cos theta, sin theta, 0) of its start frame.
struct ReferenceArc {
  double s = 0.0;
  double u = 0.0;
  double v = 0.0;
};

template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& w) {
  Eigen::Matrix<T, 3, 3> m;
  m << T(0), -w.z(), w.y(), w.z(), T(0), -w.x(), -w.y(), w.x(), T(0);
  return m;
}
/// The vector of the skew-symmetric part of m: vee((m - m^T) / 2).
inline Vec3 vee(const Mat3& m) {
  return Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * 0.5;
}

/// ReferenceArc from arc length s [m], bending angle beta [rad] and absolute angle theta [rad].
inline ReferenceArc arc_polar(double s, double beta, double theta_abs) {
  return {s, beta * std::cos(theta_abs), beta * std::sin(theta_abs)};
}

/// The sections described by a chart vector q, from the chart definitions
/// (chart.hpp), written independently of ccr's code:
///   paper (kappa, beta, theta): s = beta / kappa;   inextensible (beta, theta): s = L0;
///   exponential (u, v): s = L0;                      exponential_extensible (u, v, s).
/// With relative angles the absolute angle of section i is theta_1 + ... + theta_i.
inline std::vector<ReferenceArc> reference_arcs(ccr::Chart chart, ccr::AngleConvention angles,
                                                const std::vector<double>& lengths, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(lengths.size());
  const int d = (chart == ccr::Chart::paper || chart == ccr::Chart::exponential_extensible) ? 3 : 2;
  assert(q.size() == n * d);
  std::vector<ReferenceArc> arcs;
  double theta_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double* qi = q.data() + i * d;
    switch (chart) {
      default: break;  // the planar kinds: tests/test_section_kinds.cpp
      case ccr::Chart::paper:
      case ccr::Chart::inextensible: {
        const bool paper = chart == ccr::Chart::paper;
        const double beta = paper ? qi[1] : qi[0];
        const double theta = paper ? qi[2] : qi[1];
        const double s = paper ? beta / qi[0] : lengths[static_cast<std::size_t>(i)];
        theta_sum += theta;
        const double theta_abs = angles == ccr::AngleConvention::relative ? theta_sum : theta;
        arcs.push_back(arc_polar(s, beta, theta_abs));
        break;
      }
      case ccr::Chart::exponential:
        arcs.push_back({lengths[static_cast<std::size_t>(i)], qi[0], qi[1]});
        break;
      case ccr::Chart::exponential_extensible:
        arcs.push_back({qi[2], qi[0], qi[1]});
        break;
    }
  }
  return arcs;
}

inline std::vector<ReferenceArc> reference_arcs(const ccr::RobotSpec<double>& spec, const Eigen::VectorXd& q) {
  return reference_arcs(spec.chart, spec.angles, spec.lengths, q);
}

/// Walks the torsion-free frames of the backbone: integrates
///   dp/ds = R e_z,   dR/ds = R [w]x,   w = (-v, u, 0) / s_i  (constant body curvature, w_z = 0: no torsion)
/// through each section with classical RK4 (long double, R integrated as a plain 3x3 matrix, never
/// re-orthonormalised), starting from (base_R, base_p).
/// Returns 1 + n * samples_per_section frames: the base, then for each section the frames at arc
/// fractions k / samples_per_section, k = 1..samples_per_section (the last one is the section's end disk).
/// steps_per_sample RK4 steps are taken between samples (0: enough for >= 1024 steps per section;
/// the global error is about beta (beta / steps)^4 / 120, below 1e-12 for |beta| <= pi at 1024 steps).
inline std::vector<Frame> reference_backbone(const Mat3& base_R, const Vec3& base_p,
                                             const std::vector<ReferenceArc>& arcs, int samples_per_section,
                                             int steps_per_sample = 0) {
  using LD = long double;
  using M3 = Eigen::Matrix<LD, 3, 3>;
  using V3 = Eigen::Matrix<LD, 3, 1>;
  assert(samples_per_section >= 1);
  if (steps_per_sample <= 0) steps_per_sample = std::max(1, (1024 + samples_per_section - 1) / samples_per_section);
  std::vector<Frame> out;
  out.reserve(1 + arcs.size() * static_cast<std::size_t>(samples_per_section));
  out.push_back({base_R, base_p});
  M3 R = base_R.cast<LD>();
  V3 p = base_p.cast<LD>();
  const V3 ez(0, 0, 1);
  for (const ReferenceArc& a : arcs) {
    const LD s = a.s;
    const V3 w(-LD(a.v) / s, LD(a.u) / s, LD(0));
    const M3 W = skew<LD>(w);
    const LD h = s / LD(samples_per_section * steps_per_sample);
    for (int k = 0; k < samples_per_section; ++k) {
      for (int step = 0; step < steps_per_sample; ++step) {
        // y' = F(y) with y = (R, p), F(R, p) = (R W, R e_z); autonomous.
        const M3 k1R = R * W;
        const V3 k1p = R * ez;
        const M3 R2 = R + (h / 2) * k1R;
        const M3 k2R = R2 * W;
        const V3 k2p = R2 * ez;
        const M3 R3 = R + (h / 2) * k2R;
        const M3 k3R = R3 * W;
        const V3 k3p = R3 * ez;
        const M3 R4 = R + h * k3R;
        const M3 k4R = R4 * W;
        const V3 k4p = R4 * ez;
        R += (h / 6) * (k1R + 2 * k2R + 2 * k3R + k4R);
        p += (h / 6) * (k1p + 2 * k2p + 2 * k3p + k4p);
      }
      out.push_back({R.cast<double>(), p.cast<double>()});
    }
  }
  return out;
}

/// Same, with the base transform of spec.
inline std::vector<Frame> reference_backbone(const ccr::RobotSpec<double>& spec, const std::vector<ReferenceArc>& arcs,
                                             int samples_per_section, int steps_per_sample = 0) {
  return reference_backbone(spec.base_rotation, spec.base_position, arcs, samples_per_section, steps_per_sample);
}

/// The tool frame of spec at the integrated backbone: R = R_n tool_rotation, p = p_n + R_n tool_offset.
inline Frame reference_tip(const ccr::RobotSpec<double>& spec, const std::vector<ReferenceArc>& arcs,
                           int steps_per_section = 1024) {
  const std::vector<Frame> f = reference_backbone(spec, arcs, 1, steps_per_section);
  const Frame& end = f.back();
  return {end.R * spec.tool_rotation, end.p + end.R * spec.tool_offset};
}

/// The paper's chain, eqs. (2)-(9) and (11), literally, with relative angles theta (the paper's):
///   r_i = [(1 - cos beta_i) / kappa_i, 0, sin(beta_i) / kappa_i]                  (eqs. 2, 5)
///   r_0i = r_0(i-1) + T_1 T_1y ... T_(i-1) T_(i-1)y T_i r_i,  T_i = Rz(theta_i), T_iy = Ry(beta_i)   (eqs. 8, 9, 11)
/// ends[i] is the end point of section i + 1; frames[i] = T_1 T_1y ... T_(i+1) T_(i+1)y, the paper's frame
/// at that end. Naive 1/kappa form (as printed): use it away from straight only.
struct PaperChain {
  std::vector<Vec3> ends;
  std::vector<Mat3> frames;
};
inline PaperChain paper_chain(const std::vector<double>& kappa, const std::vector<double>& beta,
                              const std::vector<double>& theta) {
  PaperChain c;
  Mat3 M = Mat3::Identity();
  Vec3 r0 = Vec3::Zero();
  for (std::size_t i = 0; i < kappa.size(); ++i) {
    const Vec3 ri((1 - std::cos(beta[i])) / kappa[i], 0, std::sin(beta[i]) / kappa[i]);
    const Mat3 Ti = M * rot_z(theta[i]);
    r0 += Ti * ri;
    M = Ti * rot_y(beta[i]);
    c.ends.push_back(r0);
    c.frames.push_back(M);
  }
  return c;
}

}  // namespace ccr_test

#endif  // CCR_TEST_REFERENCES_HPP
