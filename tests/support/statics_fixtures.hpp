#pragma once
/// \file statics_fixtures.hpp
/// The statics tests' robots (issue 25's benchmark robot, and one with every feature at once)
/// built into a model and its mechanics, and an independent backbone: the shape integrated by
/// RK4 from a strain vector (R' = R [u]x, p' = R (0, 0, 1 + eps)), its lumped masses and, from
/// them, the robot's balance on its base. Shared by test_statics.cpp (the model's derivatives,
/// statuses and inverse, run sanitized) and test_statics_accuracy.cpp (the model against the
/// Cosserat rod and the elastica, run unsanitized at full scale).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "build_model.hpp"
#include "ccr/statics/forward.hpp"
#include "ccr/statics/mechanics.hpp"
#include "test_seed.hpp"

namespace ccr_test {
namespace statics_fixtures {

using namespace ccr::statics;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using VX = Eigen::VectorXd;
constexpr double kPi = 3.14159265358979323846;

// --- An independent backbone: RK4 of R' = R [u]x, p' = R v, v = (0, 0, 1 + eps). ---

inline M3 hat(const V3& w) {
  M3 W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

struct Pose {
  M3 R = M3::Identity();
  V3 p = V3::Zero();
};

/// One RK4 step of length h of the backbone of strains (u, eps).
inline void rk4_step(Pose& g, const V3& u, double eps, double h) {
  const V3 v(0, 0, 1 + eps);
  auto dR = [&](const M3& R) { return M3(R * hat(u)); };
  auto dp = [&](const M3& R) { return V3(R * v); };
  const M3 k1 = dR(g.R);
  const V3 l1 = dp(g.R);
  const M3 R2 = g.R + 0.5 * h * k1;
  const M3 k2 = dR(R2);
  const V3 l2 = dp(R2);
  const M3 R3 = g.R + 0.5 * h * k2;
  const M3 k3 = dR(R3);
  const V3 l3 = dp(R3);
  const M3 R4 = g.R + h * k3;
  const M3 k4 = dR(R4);
  const V3 l4 = dp(R4);
  g.R += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  g.p += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
}

/// The frame at arc sigma of a section of strains (u, eps), from its base, by RK4.
inline Pose integrate(const V3& u, double eps, double sigma, int steps = 2000) {
  Pose g;
  for (int k = 0; k < steps; ++k) rk4_step(g, u, eps, sigma / steps);
  return g;
}

inline Pose compose(const Pose& a, const Pose& b) { return {a.R * b.R, a.p + a.R * b.p}; }

/// A test robot: its spec and mechanics spec.
struct Robot {
  ccr::RobotSpec<double> spec;
  MechanicsSpec<double> mech;
};

/// tdcr-modeling's benchmark robot (issue 25): two sections of 0.2 m, 10 disks each, NiTi rod
/// of 0.7 mm outer radius, E = 54 GPa, nu = 0.3, three cables per section at 90, -30, 210 deg, 10 mm.
inline Robot benchmark(double rho = 0.0, double disk_mass = 0.0) {
  Robot r;
  r.spec.lengths = {0.2, 0.2};
  r.spec.chart = ccr::Chart::exponential;
  r.spec.shared_holes = true;
  r.spec.disk_gaps = 10;
  for (int j = 1; j <= 2; ++j)
    for (double deg : {90.0, -30.0, 210.0}) r.spec.cables.push_back({j, 0.01, deg * kPi / 180});
  SectionMechanics<double> s;
  s.youngs_modulus = 54e9;
  s.poisson_ratio = 0.3;
  s.outer_radius = 0.7e-3;
  s.mass_per_length = rho * kPi * 0.7e-3 * 0.7e-3;
  s.disk_mass = disk_mass;
  r.mech.sections = {s, s};
  return r;
}

/// Every feature at once: three sections (the middle one extensible), a spacer, a tool
/// offset and rotation, cables of several radii, masses and gravity off the axis; each
/// section in `pieces` pieces (4 disk gaps: with 2 pieces a disk on a piece's end, with 3
/// disks inside the pieces).
inline Robot general(int pieces = 3) {
  Robot r;
  r.mech.pieces = pieces;
  r.spec.lengths = {0.15, 0.1, 0.12};
  r.spec.chart = ccr::Chart::exponential;
  r.spec.spacers = {{1, 0.02}};
  r.spec.disk_gaps = 4;
  r.spec.tool_offset = V3(0.003, -0.002, 0.01);
  r.spec.tool_rotation = Eigen::AngleAxisd(0.3, V3(1, 2, 3).normalized()).toRotationMatrix();
  const double deg = kPi / 180;
  r.spec.cables = {{1, 0.008, 10 * deg}, {1, 0.008, 130 * deg}, {1, 0.008, 250 * deg}, {2, 0.006, 40 * deg},
                   {2, 0.006, 160 * deg}, {2, 0.006, 280 * deg}, {3, 0.004, 0}, {3, 0.004, 90 * deg},
                   {3, 0.004, 180 * deg}, {3, 0.004, 270 * deg}};
  SectionMechanics<double> a;
  a.bending_stiffness = 0.02;
  a.torsional_stiffness = 0.015;
  a.mass_per_length = 0.05;
  a.disk_mass = 0.002;
  SectionMechanics<double> b = a;
  b.extensible = true;
  b.axial_stiffness = 30.0;
  b.bending_stiffness = 0.012;
  SectionMechanics<double> c = a;
  c.youngs_modulus = 60e9;
  c.shear_modulus = 22e9;
  c.outer_radius = 0.8e-3;
  c.inner_radius = 0.3e-3;
  c.bending_stiffness = 0;
  c.torsional_stiffness = 0;
  r.mech.sections = {a, b, c};
  r.mech.gravity = V3(1.0, -2.0, -9.0);
  return r;
}

/// general() without its third section: two sections, the second extensible, a spacer, a tool.
inline Robot general_two() {
  Robot r = general();
  r.spec.lengths.pop_back();
  r.spec.cables.resize(6);
  r.mech.sections.pop_back();
  return r;
}

template <int N>
struct Built {
  ccr::Model<double, N> model;
  Mechanics<double, N> mech;
};

template <int N>
Built<N> build(const Robot& r) {
  Built<N> b;
  b.model = ccr_test::build<N>(r.spec);
  const ccr::BuildResult res = make_mechanics(b.model, r.mech, b.mech);
  INFO(res.message);
  REQUIRE(res.status == ccr::Status::ok);
  return b;
}

/// Piece p's strains (u, eps) from x.
template <int N>
void strains_of(const Mechanics<double, N>& mech, const VX& x, int p, V3& u, double& eps) {
  const int o = mech.offsets[p];
  u = x.segment<3>(o);
  eps = mech.piece_size(p) == 4 ? x[o + 3] : 0.0;
}

/// The frame at arc s1 of section i from its frame at arc s0 (0 <= s0 <= s1 <= L_i): the
/// pieces of constant strain in [s0, s1] integrated one after the other, 2000 RK4 steps per
/// piece length.
template <int N>
Pose section_span(const Built<N>& b, const VX& x, int i, double s0, double s1) {
  const int K = b.mech.pieces;
  const double Lp = b.model.lengths[i] / K;
  Pose g;
  for (int j = 0; j < K; ++j) {
    const double run = std::min(s1, (j + 1) * Lp) - std::max(s0, j * Lp);
    if (run <= 0) continue;
    V3 u;
    double eps;
    strains_of(b.mech, x, i * K + j, u, eps);
    g = compose(g, integrate(u, eps, run, static_cast<int>(2000 * run / Lp) + 1));
  }
  return g;
}

/// Every lumped mass point (position and mass) and the tool frame, by the integrated backbone
/// (from disk to disk): the trapezoidal rule over each section's disk_gaps gaps plus the disk
/// masses.
template <int N>
void integrated_robot(const Built<N>& b, const VX& x, std::vector<V3>& points, std::vector<double>& masses, Pose& tool) {
  points.clear();
  masses.clear();
  Pose g;
  const int G = b.model.disk_gaps;
  for (int i = 0; i < b.model.n; ++i) {
    const double L = b.model.lengths[i], h = L / G;
    for (int k = 0; k <= G; ++k) {
      if (k > 0) g = compose(g, section_span(b, x, i, h * (k - 1), k == G ? L : h * k));
      const double m = b.mech.mass_per_length[i] * h * (k == 0 || k == G ? 0.5 : 1.0) + (k > 0 ? b.mech.disk_mass[i] : 0.0);
      if (i == 0 && k == 0) continue;
      points.push_back(g.p);
      masses.push_back(m);
    }
    if (i + 1 < b.model.n) g.p += g.R.col(2) * b.model.spacer_after[i];
  }
  tool = {g.R * b.model.tool_rotation, g.p + g.R * b.model.tool_offset};
}

/// The backbone's wrench on the base, from the integrated shape (the robot's balance as a
/// whole: tip wrench + weight - the cables' pull where they leave the base, along each
/// hole's tangent, here the difference quotient of the integrated hole path at s = 0).
template <int N>
Eigen::Matrix<double, 6, 1> integrated_base_wrench(const Built<N>& b, const VX& x, const VX& tau, const TipWrench<double>& w) {
  std::vector<V3> points;
  std::vector<double> masses;
  Pose tool;
  integrated_robot(b, x, points, masses, tool);
  V3 n = w.force, m = w.moment + tool.p.cross(w.force);
  for (std::size_t k = 0; k < points.size(); ++k) {
    n += masses[k] * b.mech.gravity;
    m += points[k].cross(masses[k] * b.mech.gravity);
  }
  V3 u;
  double eps;
  strains_of(b.mech, x, 0, u, eps);  // the first piece's
  const double h = 1e-6;
  const Pose ahead = integrate(u, eps, h, 4), behind = integrate(u, eps, -h, 4);
  for (int k = 0; k < b.model.cable_count; ++k) {
    const V3 r(b.model.cable_rc[k], b.model.cable_rs[k], 0);
    const V3 t = ((ahead.p + ahead.R * r) - (behind.p + behind.R * r)).normalized();
    n -= tau[k] * t;
    m -= r.cross(tau[k] * t);
  }
  Eigen::Matrix<double, 6, 1> out;
  out << n, m;
  return out;
}

/// The p-quantile of values (sorted copy, nearest rank).
inline double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

/// A random vector of length <= size, uniform in direction.
inline V3 random_vector(std::mt19937& rng, double size) {
  std::normal_distribution<double> N01(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  const V3 direction = ccr_test::draw3<V3>(N01, rng).normalized();
  return direction * size * U(rng);
}

}  // namespace statics_fixtures
}  // namespace ccr_test
