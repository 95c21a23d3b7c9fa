// Geometric reference for the lengths of driving cables: it uses NO cable formula.
//
// It walks the torsion-free backbone, places each cable hole in the disk frames
// and measures the path the hole traces:
//
//  - section i has natural coordinates (s, u, v): arc length s and the bending
//    rotation vector (u, v) = beta (cos Theta, sin Theta), Theta the ABSOLUTE
//    (torsion-free) orientation angle. The conversion from a chart's joint
//    variables (and from relative angles, by prefix sums) is written here again,
//    independently of ccr.
//  - the disk frame at arc fraction tau of the section, relative to the section's
//    start frame, is R(tau) = Rz(Theta) Ry(tau beta) Rz(-Theta), built from explicit
//    elementary rotation matrices;
//  - the backbone point is p(tau) = integral_0^tau s R(t) e_z dt, integrated
//    numerically (composite Simpson, at least 2000 panels per section), not by a
//    closed form;
//  - the frames are chained in the world frame: section i + 1 starts on the end
//    disk of section i;
//  - a hole at pitch radius r and angle sigma sits at p + R [r cos sigma, r sin sigma, 0].
//
// Continuous model: the length of the polyline through the hole at K and 2K equal
// steps of every section the cable passes, Richardson-extrapolated,
// (4 L_2K - L_K) / 3 (the polyline converges as 1/K^2; the extrapolation leaves
// O(1/K^4), < 1e-12 m for K = 1000 and bending angles of a few radians).
//
// Discrete model: m + 1 disks per section at tau = k/m. With thickness t = 0 the
// cable is the polyline through consecutive hole centres. With t > 0 every hole is a
// straight bore of length t along the disk normal, centred on the disk: the cable
// length is the sum over the m gaps of each section of the free span from the exit
// face of one disk (hole centre + R (t/2) e_z) to the entry face of the next (hole
// centre - R (t/2) e_z), plus the thickness t once per gap. A straight section then
// measures exactly its arc length.
//
// Header-only, depends on Eigen, ccr/chart.hpp (the Chart and AngleConvention
// enums only) and frames.hpp (Frame, rot_y, rot_z, shared with references.hpp).
#ifndef CCR_TEST_CABLE_REFERENCE_HPP
#define CCR_TEST_CABLE_REFERENCE_HPP

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ccr/chart.hpp"
#include "frames.hpp"

namespace ccr_test {
namespace cable_ref {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

/// Physical description of one section: arc length and the bending rotation
/// vector (u, v) with the absolute (torsion-free) angle.
struct Natural {
  double s = 0.0;
  double u = 0.0;
  double v = 0.0;
  double beta() const { return std::hypot(u, v); }
  double theta() const { return (u == 0.0 && v == 0.0) ? 0.0 : std::atan2(v, u); }
};

/// One cable: the section it ends on (numbered from 1), pitch radius and angle.
struct Hole {
  int section = 1;
  double r = 0.0;
  double sigma = 0.0;
};

/// The chart's joint variables to natural coordinates, written independently of ccr:
///   paper (kappa, beta, theta): s = beta / kappa;
///   inextensible (beta, theta): s = L0;
///   exponential (u, v): s = L0;   exponential_extensible (u, v, s).
/// With relative angles the absolute angle of section i is theta_1 + ... + theta_i.
inline std::vector<Natural> natural_coordinates(ccr::Chart chart, ccr::AngleConvention angles,
                                                const Eigen::VectorXd& q, const std::vector<double>& L0) {
  const int n = static_cast<int>(L0.size());
  std::vector<Natural> xs(static_cast<std::size_t>(n));
  double theta_sum = 0.0;
  int at = 0;
  for (int i = 0; i < n; ++i) {
    Natural& x = xs[static_cast<std::size_t>(i)];
    double beta = 0.0, theta = 0.0;
    bool theta_chart = true;
    switch (chart) {
      default: break;  // the planar kinds: tests/test_section_kinds.cpp
      case ccr::Chart::paper:
        x.s = q[at + 1] / q[at];
        beta = q[at + 1];
        theta = q[at + 2];
        at += 3;
        break;
      case ccr::Chart::inextensible:
        x.s = L0[static_cast<std::size_t>(i)];
        beta = q[at];
        theta = q[at + 1];
        at += 2;
        break;
      case ccr::Chart::exponential:
        x.s = L0[static_cast<std::size_t>(i)];
        x.u = q[at];
        x.v = q[at + 1];
        at += 2;
        theta_chart = false;
        break;
      case ccr::Chart::exponential_extensible:
        x.u = q[at];
        x.v = q[at + 1];
        x.s = q[at + 2];
        at += 3;
        theta_chart = false;
        break;
    }
    if (theta_chart) {
      theta_sum = angles == ccr::AngleConvention::relative ? theta_sum + theta : theta;
      x.u = beta * std::cos(theta_sum);
      x.v = beta * std::sin(theta_sum);
    }
  }
  return xs;
}

/// Torsion-free disk frame at arc fraction tau, in the section's start frame.
inline M3 section_rotation(const Natural& x, double tau) {
  const double th = x.theta();
  return rot_z(th) * rot_y(tau * x.beta()) * rot_z(-th);
}

/// Backbone tangent (third column of the disk frame) at tau, in the section's start frame.
inline V3 section_tangent(const Natural& x, double tau) { return section_rotation(x, tau).col(2); }

/// Frames of one section at tau_k = k / K (k = 0..K) in the section's start frame;
/// positions by composite Simpson on dp/dtau = s R(tau) e_z with enough panels per
/// step that every section gets at least min_panels panels.
inline std::vector<Frame> section_frames_local(const Natural& x, int K, int min_panels = 2000) {
  std::vector<Frame> frames(static_cast<std::size_t>(K) + 1);
  const int per_step = std::max(1, (min_panels + K - 1) / K);
  const double h = 1.0 / (static_cast<double>(K) * per_step);  // one Simpson panel, in tau
  V3 p = V3::Zero();
  frames[0].R = section_rotation(x, 0.0);
  frames[0].p = p;
  V3 f_left = x.s * section_tangent(x, 0.0);
  for (int k = 0; k < K; ++k) {
    const double tau0 = static_cast<double>(k) / K;
    for (int j = 0; j < per_step; ++j) {
      const double a = tau0 + j * h;
      const V3 f_mid = x.s * section_tangent(x, a + 0.5 * h);
      const V3 f_right = x.s * section_tangent(x, a + h);
      p += (h / 6.0) * (f_left + 4.0 * f_mid + f_right);
      f_left = f_right;
    }
    const double tau1 = static_cast<double>(k + 1) / K;
    frames[static_cast<std::size_t>(k) + 1].R = section_rotation(x, tau1);
    frames[static_cast<std::size_t>(k) + 1].p = p;
  }
  return frames;
}

/// The whole backbone in the world frame (base at the origin, identity rotation):
/// frames[i][k] is the disk frame of section i (0-based) at tau = k / K.
struct Backbone {
  int K = 0;
  std::vector<std::vector<Frame>> frames;
  Frame tip() const { return frames.back().back(); }
};

inline Backbone build_backbone(const std::vector<Natural>& xs, int K, int min_panels = 2000) {
  Backbone bb;
  bb.K = K;
  Frame base;
  for (const Natural& x : xs) {
    std::vector<Frame> local = section_frames_local(x, K, min_panels);
    for (Frame& f : local) {
      f.p = base.p + base.R * f.p;
      f.R = base.R * f.R;
    }
    base = local.back();
    bb.frames.push_back(std::move(local));
  }
  return bb;
}

/// World position of the hole (r, sigma) in a disk frame.
inline V3 hole_point(const Frame& f, double r, double sigma) {
  return f.p + f.R * V3(r * std::cos(sigma), r * std::sin(sigma), 0.0);
}

/// Length of the polyline through the hole at every stride-th frame of the sections
/// the cable passes (sections 1..h.section).
inline double polyline_length(const Backbone& bb, const Hole& h, int stride) {
  double length = 0.0;
  for (int i = 0; i < h.section; ++i) {
    const std::vector<Frame>& fr = bb.frames[static_cast<std::size_t>(i)];
    V3 prev = hole_point(fr[0], h.r, h.sigma);
    for (int k = stride; k <= bb.K; k += stride) {
      const V3 next = hole_point(fr[static_cast<std::size_t>(k)], h.r, h.sigma);
      length += (next - prev).norm();
      prev = next;
    }
  }
  return length;
}

/// Continuous model: Richardson extrapolation of the hole's polyline over K/2 and K
/// steps per section (bb built with an even K).
inline double continuous_length(const Backbone& bb, const Hole& h) {
  const double fine = polyline_length(bb, h, 1);
  const double coarse = polyline_length(bb, h, 2);
  return (4.0 * fine - coarse) / 3.0;
}

/// Discrete model on a backbone built with K = m (disks at tau = k/m), thickness t.
inline double discrete_length(const Backbone& bb, const Hole& h, double t) {
  double length = 0.0;
  const V3 ez = V3::UnitZ();
  for (int i = 0; i < h.section; ++i) {
    const std::vector<Frame>& fr = bb.frames[static_cast<std::size_t>(i)];
    for (int k = 0; k < bb.K; ++k) {
      const Frame& a = fr[static_cast<std::size_t>(k)];
      const Frame& b = fr[static_cast<std::size_t>(k) + 1];
      const V3 exit_face = hole_point(a, h.r, h.sigma) + a.R * (0.5 * t * ez);
      const V3 entry_face = hole_point(b, h.r, h.sigma) - b.R * (0.5 * t * ez);
      length += (entry_face - exit_face).norm() + t;
    }
  }
  return length;
}

/// Smallest signed gap, along the line between the points, between the facing disk
/// faces at radius r on the inside of the bend of one section (m gaps, thickness t):
/// <= 0 when adjacent disks touch or overlap there.
inline double inner_face_gap(const Natural& x, double r, int m, double t) {
  const std::vector<Frame> fr = section_frames_local(x, m);
  const double sigma = x.theta();  // the hole nearest the bending axis
  const V3 ez = V3::UnitZ();
  double gap = 1e300;
  for (int k = 0; k < m; ++k) {
    const Frame& a = fr[static_cast<std::size_t>(k)];
    const Frame& b = fr[static_cast<std::size_t>(k) + 1];
    const V3 ha = hole_point(a, r, sigma), hb = hole_point(b, r, sigma);
    const V3 dir = (hb - ha).normalized();
    const V3 exit_face = ha + a.R * (0.5 * t * ez);
    const V3 entry_face = hb - b.R * (0.5 * t * ez);
    gap = std::min(gap, (entry_face - exit_face).dot(dir));
  }
  return gap;
}

/// All reference quantities of one cable.
struct CableRef {
  double length = 0.0;      // L_now
  double delta = 0.0;       // L_rest - L_now, L_rest = sum of L0 over its sections
  double delta_bend = 0.0;  // (sum of s over its sections) - L_now
};

/// Reference lengths of every cable; continuous when m == 0, else discrete with m gaps
/// and thickness t. K: steps per section of the continuous model (even).
inline std::vector<CableRef> cable_reference(const std::vector<Natural>& xs, const std::vector<double>& L0,
                                             const std::vector<Hole>& holes, int m, double t, int K = 2000) {
  const Backbone bb = m == 0 ? build_backbone(xs, K) : build_backbone(xs, m);
  std::vector<CableRef> out;
  for (const Hole& h : holes) {
    CableRef c;
    c.length = m == 0 ? continuous_length(bb, h) : discrete_length(bb, h, t);
    double rest = 0.0, arc = 0.0;
    for (int i = 0; i < h.section; ++i) {
      rest += L0[static_cast<std::size_t>(i)];
      arc += xs[static_cast<std::size_t>(i)].s;
    }
    c.delta = rest - c.length;
    c.delta_bend = arc - c.length;
    out.push_back(c);
  }
  return out;
}

}  // namespace cable_ref
}  // namespace ccr_test

#endif  // CCR_TEST_CABLE_REFERENCE_HPP
