/// \file test_statics.cpp
/// The order-0 statics (include/ccr/statics): the constant-strain section against an
/// integrated backbone, the cable lengths against the hole's path, F against finite
/// differences of the potential, H against finite differences of F, the closed form
/// without load against Newton, the global balance on every answer, the sensitivities,
/// the statuses, and the inverse's round trip.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "build_model.hpp"
#include "ccr/statics/forward.hpp"
#include "ccr/statics/mechanics.hpp"
#include "test_seed.hpp"

namespace {

using namespace ccr::statics;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using VX = Eigen::VectorXd;
constexpr double kPi = 3.14159265358979323846;

// --- An independent backbone: RK4 of R' = R [u]x, p' = R v, v = (0, 0, 1 + eps). ---

M3 hat(const V3& w) {
  M3 W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

struct Pose {
  M3 R = M3::Identity();
  V3 p = V3::Zero();
};

/// One RK4 step of length h of the backbone of strains (u, eps).
void rk4_step(Pose& g, const V3& u, double eps, double h) {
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
Pose integrate(const V3& u, double eps, double sigma, int steps = 2000) {
  Pose g;
  for (int k = 0; k < steps; ++k) rk4_step(g, u, eps, sigma / steps);
  return g;
}

Pose compose(const Pose& a, const Pose& b) { return {a.R * b.R, a.p + a.R * b.p}; }

/// A test robot: its spec and mechanics spec.
struct Robot {
  ccr::RobotSpec<double> spec;
  MechanicsSpec<double> mech;
};

/// tdcr-modeling's benchmark robot (issue 25): two sections of 0.2 m, 10 disks each, NiTi rod
/// of 0.7 mm outer radius, E = 54 GPa, nu = 0.3, three cables per section at 90, -30, 210 deg, 10 mm.
Robot benchmark(double rho = 0.0, double disk_mass = 0.0) {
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
Robot general(int pieces = 3) {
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
Robot general_two() {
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

/// The frame at arc s of section i (its pieces of constant strain integrated one after the
/// other), from the section's base.
template <int N>
Pose section_frame(const Built<N>& b, const VX& x, int i, double s) {
  const int K = b.mech.pieces;
  const double Lp = b.model.lengths[i] / K;
  Pose g;
  for (int j = 0; j < K && s > j * Lp; ++j) {
    V3 u;
    double eps;
    strains_of(b.mech, x, i * K + j, u, eps);
    const double run = std::min(Lp, s - j * Lp);
    g = compose(g, integrate(u, eps, run, static_cast<int>(2000 * run / Lp) + 1));
  }
  return g;
}

/// Every lumped mass point (position and mass) and the tool frame, by the integrated backbone:
/// the trapezoidal rule over each section's disk_gaps gaps plus the disk masses.
template <int N>
void integrated_robot(const Built<N>& b, const VX& x, std::vector<V3>& points, std::vector<double>& masses, Pose& tool) {
  points.clear();
  masses.clear();
  Pose g;
  const int G = b.model.disk_gaps;
  for (int i = 0; i < b.model.n; ++i) {
    const double L = b.model.lengths[i], h = L / G;
    for (int k = 0; k <= G; ++k) {
      const Pose at = compose(g, section_frame(b, x, i, h * k));
      const double m = b.mech.mass_per_length[i] * h * (k == 0 || k == G ? 0.5 : 1.0) + (k > 0 ? b.mech.disk_mass[i] : 0.0);
      if (i == 0 && k == 0) continue;
      points.push_back(at.p);
      masses.push_back(m);
    }
    g = compose(g, section_frame(b, x, i, L));
    if (i + 1 < b.model.n) g.p += g.R.col(2) * b.model.spacer_after[i];
  }
  tool = {g.R * b.model.tool_rotation, g.p + g.R * b.model.tool_offset};
}

/// The potential of the conservative loads: elastic energy + sum tau l - f . p_tool - sum m g . p.
template <int N>
double potential(const Built<N>& b, const VX& x, const VX& tau, const V3& f) {
  double V = 0;
  for (int p = 0; p < b.mech.piece_count(); ++p) {
    V3 u;
    double eps;
    strains_of(b.mech, x, p, u, eps);
    const int i = b.mech.section_of(p);
    V += b.model.lengths[i] / b.mech.pieces / 2 *
         (b.mech.EI[i] * (u.x() * u.x() + u.y() * u.y()) + b.mech.GJ[i] * u.z() * u.z() + b.mech.EA[i] * eps * eps);
  }
  VX l(b.model.cable_count);
  strain_cable_lengths(b.model, b.mech, x, l);
  V += tau.dot(l);
  std::vector<V3> points;
  std::vector<double> masses;
  Pose tool;
  integrated_robot(b, x, points, masses, tool);
  V -= f.dot(tool.p);
  for (std::size_t k = 0; k < points.size(); ++k) V -= masses[k] * b.mech.gravity.dot(points[k]);
  return V;
}

template <int N>
VX random_strains(const Mechanics<double, N>& mech, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> U(-1, 1);
  VX x(mech.size());
  for (int k = 0; k < x.size(); ++k) x[k] = scale * U(rng);
  for (int p = 0; p < mech.piece_count(); ++p)
    if (mech.piece_size(p) == 4) x[mech.offsets[p] + 3] = 0.05 * U(rng);
  return x;
}

}  // namespace

TEST_CASE("statics: the constant-strain section against the integrated backbone, and its jets", "[statics]") {
  std::mt19937 rng = ccr_test::make_rng("test_statics", "section", 2501);
  std::uniform_real_distribution<double> U(-1, 1);
  for (double scale : {0.0, 1e-8, 1.0, 8.0, 30.0}) {
    for (int trial = 0; trial < 6; ++trial) {
      const double x[4] = {scale * U(rng), scale * U(rng), scale * U(rng), 0.1 * U(rng)};
      const double sigma = 0.2 * (0.5 + 0.5 * std::abs(U(rng)));
      const PoseJet<double> P = section_pose(x, sigma);
      const Pose ref = integrate(V3(x[0], x[1], x[2]), x[3], sigma);
      for (int r = 0; r < 3; ++r) {
        CHECK(P.p[r].v == Approx(ref.p[r]).margin(1e-12));
        for (int c = 0; c < 3; ++c) CHECK(P.R[r][c].v == Approx(ref.R(r, c)).margin(1e-11));
      }
      // Gradient and Hessian against central differences of the values.
      const double h = 1e-5;
      for (int a = 0; a < 4; ++a) {
        double xp[4], xm[4];
        std::copy(x, x + 4, xp);
        std::copy(x, x + 4, xm);
        xp[a] += h;
        xm[a] -= h;
        const PoseJet<double> Pp = section_pose(xp, sigma), Pm = section_pose(xm, sigma);
        for (int r = 0; r < 3; ++r) {
          CHECK(P.p[r].g[a] == Approx((Pp.p[r].v - Pm.p[r].v) / (2 * h)).margin(1e-8));
          for (int b = 0; b < 4; ++b) CHECK(P.p[r].h[a][b] == Approx((Pp.p[r].g[b] - Pm.p[r].g[b]) / (2 * h)).margin(1e-7));
          for (int c = 0; c < 3; ++c) {
            CHECK(P.R[r][c].g[a] == Approx((Pp.R[r][c].v - Pm.R[r][c].v) / (2 * h)).margin(1e-8));
            for (int b = 0; b < 4; ++b)
              CHECK(P.R[r][c].h[a][b] == Approx((Pp.R[r][c].g[b] - Pm.R[r][c].g[b]) / (2 * h)).margin(1e-6));
          }
        }
      }
    }
  }
}

TEST_CASE("statics: the closed-form frame derivatives against the jets", "[statics]") {
  // FrameDerivatives (closed form from the Stumpff functions) against section_pose's jets
  // (forward-mode derivatives, checked above against differences): the twists Y and the
  // derivative of their work on a fixed wrench, f . d2p_ab + (n - p x f) . dw_a/dx_b -
  // (dp_b x f) . w_a with dw_a/dx_b = vee(d2R_ab R^T + dR_a dR_b^T).
  std::mt19937 rng = ccr_test::make_rng("test_statics", "closed form", 2512);
  std::uniform_real_distribution<double> U(-1, 1);
  auto vee = [](const M3& W) -> V3 { return V3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2; };
  for (double scale : {0.0, 1e-8, 1.0, 8.0, 30.0}) {
    for (int trial = 0; trial < 4; ++trial) {
      const double x[4] = {scale * U(rng), scale * U(rng), scale * U(rng), 0.1 * U(rng)};
      const double sigma = 0.2 * (0.5 + 0.5 * std::abs(U(rng)));
      const V3 f(U(rng), U(rng), U(rng)), n(U(rng), U(rng), U(rng));
      const PoseJet<double> P = section_pose(x, sigma);
      M3 R, dR[4];
      V3 p, dp[4];
      for (int r = 0; r < 3; ++r) {
        p[r] = P.p[r].v;
        for (int c = 0; c < 3; ++c) R(r, c) = P.R[r][c].v;
      }
      for (int a = 0; a < 4; ++a)
        for (int r = 0; r < 3; ++r) {
          dp[a][r] = P.p[r].g[a];
          for (int c = 0; c < 3; ++c) dR[a](r, c) = P.R[r][c].g[a];
        }
      for (int D : {3, 4}) {
        const FrameDerivatives<double> fd = D == 4 ? frame_derivatives<4>(x, sigma) : frame_derivatives<3>(x, sigma);
        const FrameDerivatives<double> pose = D == 4 ? frame_pose<4>(x, sigma) : frame_pose<3>(x, sigma);
        CHECK((fd.R - R).norm() < 1e-13);
        CHECK((fd.p - p).norm() < 1e-13);
        CHECK((pose.p - p).norm() < 1e-13);
        const Eigen::Matrix4d K = fd.work_derivative(f, n);
        Eigen::Matrix<double, 6, 1> W;
        W << f, n;
        const Eigen::Vector4d Q = fd.Y.transpose() * W;
        for (int a = 0; a < 4; ++a) {
          const V3 w = a < D ? vee(dR[a] * R.transpose()) : V3::Zero();
          const V3 v = a < D ? V3(dp[a] - w.cross(p)) : V3::Zero();
          CHECK((fd.Y.col(a).head<3>() - v).norm() < 1e-12);
          CHECK((fd.Y.col(a).tail<3>() - w).norm() < 1e-12);
          CHECK(pose.generalized_force(f, n)[a] == Approx(Q[a]).margin(1e-12));
          for (int b2 = 0; b2 < 4; ++b2) {
            double k = 0;
            if (a < D && b2 < D) {
              M3 d2R;
              V3 d2p;
              for (int r = 0; r < 3; ++r) {
                d2p[r] = P.p[r].h[a][b2];
                for (int c = 0; c < 3; ++c) d2R(r, c) = P.R[r][c].h[a][b2];
              }
              const V3 dw = vee(d2R * R.transpose() + dR[a] * dR[b2].transpose());
              k = f.dot(d2p) + (n - p.cross(f)).dot(dw) - dp[b2].cross(f).dot(w);
            }
            CHECK(K(a, b2) == Approx(k).margin(1e-10 * (1 + std::abs(k))));
          }
        }
      }
    }
  }
}

TEST_CASE("statics: the Stumpff functions are continuous across the series' end", "[statics]") {
  const Stumpff<double> below = stumpff(1.0 - 1e-12), above = stumpff(1.0);
  for (int k = 0; k < 3; ++k) {
    CHECK(below.c[k] == Approx(above.c[k]).epsilon(1e-12));
    CHECK(below.d1[k] == Approx(above.d1[k]).epsilon(1e-10));
    CHECK(below.d2[k] == Approx(above.d2[k]).epsilon(1e-8));
  }
  // Known values: c1 = sin t / t, c2 = (1 - cos t) / t^2, c3 = (t - sin t) / t^3.
  for (double z : {0.25, 4.0}) {
    const double t = std::sqrt(z);
    const Stumpff<double> s = stumpff(z);
    CHECK(s.c[0] == Approx(std::sin(t) / t).epsilon(1e-14));
    CHECK(s.c[1] == Approx((1 - std::cos(t)) / z).epsilon(1e-13));
    CHECK(s.c[2] == Approx((t - std::sin(t)) / (z * t)).epsilon(1e-12));
  }
}

TEST_CASE("statics: cable lengths against the hole's integrated path, and J_l against their differences", "[statics]") {
  const Built<ccr::Dynamic> b = build<ccr::Dynamic>(general());
  std::mt19937 rng = ccr_test::make_rng("test_statics", "cables", 2502);
  for (double scale : {0.0, 1.0, 6.0}) {
    const VX x = random_strains(b.mech, rng, scale);
    VX l(b.model.cable_count);
    strain_cable_lengths(b.model, b.mech, x, l);
    for (int k = 0; k < b.model.cable_count; ++k) {
      // The polyline through the hole p + R r, M chords per piece (extrapolated from 1000
      // and 2000 chords: its error is O(M^-2)), plus the spacers.
      const V3 r(b.model.cable_rc[k], b.model.cable_rs[k], 0);
      auto polyline = [&](int M) {
        double len = 0;
        for (int i = 0; i <= b.model.cable_section[k]; ++i) {
          const double Lp = b.model.lengths[i] / b.mech.pieces;
          Pose g;
          V3 prev = r;
          for (int j = 0; j < b.mech.pieces; ++j) {
            V3 u;
            double eps;
            strains_of(b.mech, x, i * b.mech.pieces + j, u, eps);
            for (int s = 1; s <= M; ++s) {
              for (int sub = 0; sub < 4000 / M; ++sub) rk4_step(g, u, eps, Lp / 4000);
              const V3 hole = g.p + g.R * r;
              len += (hole - prev).norm();
              prev = hole;
            }
          }
          if (i < b.model.cable_section[k]) len += b.model.spacer_after[i];
        }
        return len;
      };
      const double len = (4 * polyline(2000) - polyline(1000)) / 3;
      CHECK(l[k] == Approx(len).epsilon(1e-10));
    }
    ccr::statics::StaticsData<double, ccr::Dynamic> d(b.model, b.mech);
    const VX tau = VX::Constant(b.model.cable_count, 1.0);
    evaluate_equilibrium(b.model, b.mech, x, tau, TipWrench<double>{}, 0.0, d);
    const double h = 1e-6;
    for (int a = 0; a < x.size(); ++a) {
      VX xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      VX lp(b.model.cable_count), lm(b.model.cable_count);
      strain_cable_lengths(b.model, b.mech, xp, lp);
      strain_cable_lengths(b.model, b.mech, xm, lm);
      for (int k = 0; k < b.model.cable_count; ++k) CHECK(d.J_l(k, a) == Approx((lp[k] - lm[k]) / (2 * h)).margin(1e-9));
    }
  }
}

TEST_CASE("statics: F is the derivative of the potential, plus the tip moment's work", "[statics]") {
  const int pieces = GENERATE(1, 2, 3);
  const Built<ccr::Dynamic> b = build<ccr::Dynamic>(general(pieces));
  std::mt19937 rng = ccr_test::make_rng("test_statics", "residual", 2503);
  std::uniform_real_distribution<double> U(-1, 1);
  for (double scale : {0.0, 1.0, 5.0}) {
    const VX x = random_strains(b.mech, rng, scale);
    VX tau(b.model.cable_count);
    for (int k = 0; k < tau.size(); ++k) tau[k] = 2 + U(rng);
    TipWrench<double> w;
    w.force = V3(U(rng), U(rng), U(rng)) * 0.3;
    w.moment = V3(U(rng), U(rng), U(rng)) * 0.02;
    StaticsData<double, ccr::Dynamic> d(b.model, b.mech);
    evaluate_equilibrium(b.model, b.mech, x, tau, w, 1.0, d);
    const double h = 1e-6;
    for (int a = 0; a < x.size(); ++a) {
      VX xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      const double dV = (potential(b, xp, tau, w.force) - potential(b, xm, tau, w.force)) / (2 * h);
      // The moment's virtual work: m . vee(dR R^T) of the integrated tool frame.
      std::vector<V3> pts;
      std::vector<double> ms;
      Pose tp, tm, t0;
      integrated_robot(b, xp, pts, ms, tp);
      integrated_robot(b, xm, pts, ms, tm);
      integrated_robot(b, x, pts, ms, t0);
      const M3 W = (tp.R - tm.R) / (2 * h) * t0.R.transpose();
      const V3 omega(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
      const double expected = dV - w.moment.dot(omega / 2);
      CHECK(d.F[a] == Approx(expected).margin(1e-8 * (1 + std::abs(expected))));
    }
    // The tool frame itself.
    std::vector<V3> pts;
    std::vector<double> ms;
    Pose t0;
    integrated_robot(b, x, pts, ms, t0);
    CHECK((d.tip.p - t0.p).norm() < 1e-11);
    CHECK((d.tip.R - t0.R).norm() < 1e-10);
  }
}

TEST_CASE("statics: H against central differences of F (tensions, tip wrench, weight)", "[statics]") {
  const int pieces = GENERATE(1, 2, 3, 4);
  INFO("pieces " << pieces);
  const Built<ccr::Dynamic> b = build<ccr::Dynamic>(general(pieces));
  std::mt19937 rng = ccr_test::make_rng("test_statics", "jacobian", 2504);
  std::uniform_real_distribution<double> U(-1, 1);
  for (double scale : {0.0, 1e-8, 1.0, 5.0}) {
    const VX x = random_strains(b.mech, rng, scale);
    VX tau(b.model.cable_count);
    for (int k = 0; k < tau.size(); ++k) tau[k] = 2 + U(rng);
    TipWrench<double> w;
    w.force = V3(U(rng), U(rng), U(rng)) * 0.3;
    w.moment = V3(U(rng), U(rng), U(rng)) * 0.02;
    StaticsData<double, ccr::Dynamic> d(b.model, b.mech), dp(b.model, b.mech), dm(b.model, b.mech);
    evaluate_equilibrium(b.model, b.mech, x, tau, w, 1.0, d);
    const double h = 1e-6;
    for (int a = 0; a < x.size(); ++a) {
      VX xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      evaluate_equilibrium(b.model, b.mech, xp, tau, w, 1.0, dp);
      evaluate_equilibrium(b.model, b.mech, xm, tau, w, 1.0, dm);
      const VX col = (dp.F - dm.F) / (2 * h);
      for (int r = 0; r < x.size(); ++r) CHECK(d.H(r, a) == Approx(col[r]).margin(1e-7 * (1 + std::abs(col[r]))));
    }
  }
}

namespace {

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

/// F = 0 to the documented tolerance: per piece, the turn it would give on the elastic
/// stiffness alone (|F| / EI ...), below 1e-11 rad.
template <int N, typename FV>
void check_residual(const Built<N>& b, const FV& F) {
  for (int p = 0; p < b.mech.piece_count(); ++p) {
    const int at = b.mech.offsets[p], i = b.mech.section_of(p);
    double turn2 = std::pow(F[at] / b.mech.EI[i], 2) + std::pow(F[at + 1] / b.mech.EI[i], 2) +
                   std::pow(F[at + 2] / b.mech.GJ[i], 2);
    if (b.mech.piece_size(p) == 4) turn2 += std::pow(F[at + 3] / b.mech.EA[i], 2);
    CHECK(std::sqrt(turn2) < 1e-11);
  }
}

/// Runs the solver and checks what every answer must satisfy: converged, F = 0, and the
/// base wrench equal to the integrated balance to 1e-9 (N, N m).
template <int N>
VX solve_checked(const Built<N>& b, StaticsSolver<double, N>& solver, const VX& tau, const TipWrench<double>& w, VX x) {
  typename StaticsSolver<double, N>::Vector xs = x;
  const StaticsStatus s = solver.solve(tau, w, xs);
  INFO("status " << to_string(s) << ", iterations " << solver.report().iterations << ", load "
                 << solver.report().load_factor);
  REQUIRE(s == StaticsStatus::converged);
  check_residual(b, solver.data().F);
  const Eigen::Matrix<double, 6, 1> base = solver.base_wrench(tau, w);
  const Eigen::Matrix<double, 6, 1> ref = integrated_base_wrench(b, xs, tau, w);
  CHECK((base - ref).template head<3>().norm() < 1e-9);
  CHECK((base - ref).template tail<3>().norm() < 1e-9);
  return xs;
}

}  // namespace

TEST_CASE("statics: the closed form without load is Newton's equilibrium", "[statics]") {
  Robot r = general();
  r.mech.gravity.setZero();
  const Built<3> b = build<3>(r);
  std::mt19937 rng = ccr_test::make_rng("test_statics", "no load", 2505);
  std::uniform_real_distribution<double> U(0, 4);
  StaticsSolver<double, 3> solver(b.model, b.mech);
  for (int trial = 0; trial < 10; ++trial) {
    VX tau(b.model.cable_count);
    for (int k = 0; k < tau.size(); ++k) tau[k] = U(rng);
    StrainVector<double, 3> closed(b.mech.size());
    REQUIRE(no_load_strains(b.model, b.mech, tau, closed) == StaticsStatus::converged);
    // Newton from the straight robot with the full load (no continuation needed).
    const VX x = solve_checked(b, solver, tau, TipWrench<double>{}, VX::Zero(b.mech.size()));
    CHECK(solver.report().load_steps == 0);
    CHECK((x - closed).norm() < 1e-10);
    // Independently: a section's curvature is its cables' moment over EI (the moment of
    // tau at hole r pulling along -z is r x (-tau e3)).
    for (int p = 0; p < b.mech.piece_count(); ++p) {
      const int i = b.mech.section_of(p);
      V3 moment = V3::Zero();
      for (int k = 0; k < b.model.cable_count; ++k)
        if (b.model.cable_section[k] >= i) moment += V3(b.model.cable_rc[k], b.model.cable_rs[k], 0).cross(V3(0, 0, -tau[k]));
      CHECK(closed[b.mech.offsets[p]] == Approx(moment.x() / b.mech.EI[i]).margin(1e-12));
      CHECK(closed[b.mech.offsets[p] + 1] == Approx(moment.y() / b.mech.EI[i]).margin(1e-12));
      CHECK(closed[b.mech.offsets[p] + 2] == 0.0);
    }
  }
  // A common tension on a section's evenly spaced cables bends nothing.
  VX tau = VX::Zero(b.model.cable_count);
  tau.segment(6, 4).setConstant(3.0);
  StrainVector<double, 3> closed(b.mech.size());
  REQUIRE(no_load_strains(b.model, b.mech, tau, closed) == StaticsStatus::converged);
  for (int p = 0; p < b.mech.piece_count(); ++p) CHECK(closed.segment(b.mech.offsets[p], 3).norm() < 1e-12);
  for (int p = b.mech.pieces; p < 2 * b.mech.pieces; ++p) CHECK(closed[b.mech.offsets[p] + 3] == Approx(-12.0 / b.mech.EA[1]));
}

TEST_CASE("statics: every answer in global equilibrium, warm and cold", "[statics]") {
  const Built<ccr::Dynamic> b = build<ccr::Dynamic>(general());
  std::mt19937 rng = ccr_test::make_rng("test_statics", "equilibrium", 2506);
  std::uniform_real_distribution<double> U(-1, 1);
  StaticsSolver<double, ccr::Dynamic> solver(b.model, b.mech);
  VX warm = VX::Zero(b.mech.size());
  for (int trial = 0; trial < 12; ++trial) {
    VX tau(b.model.cable_count);
    for (int k = 0; k < tau.size(); ++k) tau[k] = 2 + 2 * U(rng);
    TipWrench<double> w;  // below the straight robot's buckling load, about 0.2 N
    w.force = V3(U(rng), U(rng), U(rng)) * 0.1;
    w.moment = V3(U(rng), U(rng), U(rng)) * 0.01;
    const VX cold = solve_checked(b, solver, tau, w, VX::Zero(b.mech.size()));
    const VX x = solve_checked(b, solver, tau, w, warm);
    CHECK((x - cold).norm() < 1e-9);
    warm = x;
  }
}

TEST_CASE("statics: along a load path, warm from the last answer (the predictor step), as cold", "[statics]") {
  const Built<ccr::Dynamic> b = build<ccr::Dynamic>(general());
  StaticsSolver<double, ccr::Dynamic> solver(b.model, b.mech), cold_solver(b.model, b.mech);
  VX x = VX::Zero(b.mech.size());
  for (int k = 0; k < 20; ++k) {
    const double t = 0.01 * k;  // 10 ms steps of a smooth path
    VX tau(b.model.cable_count);
    for (int c = 0; c < tau.size(); ++c) tau[c] = 2 + std::sin(3 * t + c);
    TipWrench<double> w;
    w.force = V3(0.08 * std::sin(2 * t), 0.05 * std::cos(t), -0.05);
    w.moment = V3(0.005, -0.004 * std::sin(t), 0.003 * std::cos(2 * t));
    x = solve_checked(b, solver, tau, w, x);
    if (k > 0) CHECK(solver.report().iterations <= 3);
    const VX cold = solve_checked(b, cold_solver, tau, w, VX::Zero(b.mech.size()));
    CHECK((x - cold).norm() < 1e-9);
  }
}

TEST_CASE("statics: the sensitivities against differences of solves", "[statics]") {
  const Built<2> b = build<2>(general_two());
  StaticsSolver<double, 2> solver(b.model, b.mech);
  VX tau(b.model.cable_count);
  for (int k = 0; k < tau.size(); ++k) tau[k] = 1.0 + 0.3 * k;
  TipWrench<double> w;
  w.force = V3(0.1, -0.2, -0.3);
  w.moment = V3(0.01, 0.005, -0.008);
  const VX x0 = solve_checked(b, solver, tau, w, VX::Zero(b.mech.size()));
  Eigen::MatrixXd dx_dtau(b.mech.size(), b.model.cable_count), dx_dw(b.mech.size(), 6);
  solver.tension_sensitivity(dx_dtau);
  solver.wrench_sensitivity(dx_dw);
  const double h = 1e-5;
  for (int k = 0; k < tau.size(); ++k) {
    VX tp = tau, tm = tau;
    tp[k] += h;
    tm[k] -= h;
    const VX col = (solve_checked(b, solver, tp, w, x0) - solve_checked(b, solver, tm, w, x0)) / (2 * h);
    CHECK((dx_dtau.col(k) - col).norm() < 1e-6 * (1 + col.norm()));
  }
  for (int c = 0; c < 6; ++c) {
    TipWrench<double> wp = w, wm = w;
    (c < 3 ? wp.force[c] : wp.moment[c - 3]) += h;
    (c < 3 ? wm.force[c] : wm.moment[c - 3]) -= h;
    const VX col = (solve_checked(b, solver, tau, wp, x0) - solve_checked(b, solver, tau, wm, x0)) / (2 * h);
    CHECK((dx_dw.col(c) - col).norm() < 1e-6 * (1 + col.norm()));
  }
}

TEST_CASE("statics: statuses: past buckling, at the cap, bad input", "[statics]") {
  const Built<2> b = build<2>(benchmark());
  const double EI = b.mech.EI[0], L = 0.4;
  const VX tau = VX::Zero(b.model.cable_count);
  SECTION("straight under twice the buckling load: an equilibrium, not a stable one") {
    StaticsSolver<double, 2> solver(b.model, b.mech);
    TipWrench<double> w;
    w.force = V3(0, 0, -2 * kPi * kPi * EI / (4 * L * L));
    StrainVector<double, 2> x = StrainVector<double, 2>::Zero(b.mech.size());
    CHECK(solver.solve(tau, w, x) == StaticsStatus::unstable);
    CHECK(x.norm() == 0.0);
    // Below the buckling load the straight robot is stable.
    w.force.z() = -0.5 * kPi * kPi * EI / (4 * L * L);
    CHECK(solver.solve(tau, w, x) == StaticsStatus::converged);
  }
  SECTION("one iteration for a large load: cap reached, x in equilibrium at the load it reached") {
    StaticsOptions<double> o;
    o.max_iterations = 1;
    StaticsSolver<double, 2> solver(b.model, b.mech, o);
    TipWrench<double> w;
    w.force = V3(0.15, 0, 0);
    StrainVector<double, 2> x = StrainVector<double, 2>::Zero(b.mech.size());
    CHECK(solver.solve(tau, w, x) == StaticsStatus::cap_reached);
    CHECK(solver.report().iterations == 1);
    CHECK(solver.report().evaluations <= solver.max_evaluations());
    CHECK(solver.report().load_factor < 1.0);
    // F = 0 to the documented tolerance: per piece, the turn it would give on the elastic
  // stiffness alone (|F| / EI ...), below 1e-11 rad.
  check_residual(b, solver.data().F);
  }
  SECTION("a negative or NaN tension, a NaN wrench, a wrong size: invalid_input, x unchanged") {
    StaticsSolver<double, 2> solver(b.model, b.mech);
    StrainVector<double, 2> x = StrainVector<double, 2>::Constant(b.mech.size(), 0.5);
    VX bad = tau;
    bad[2] = -1;
    CHECK(solver.solve(bad, TipWrench<double>{}, x) == StaticsStatus::invalid_input);
    bad[2] = std::nan("");
    CHECK(solver.solve(bad, TipWrench<double>{}, x) == StaticsStatus::invalid_input);
    TipWrench<double> w;
    w.moment.x() = std::nan("");
    CHECK(solver.solve(tau, w, x) == StaticsStatus::invalid_input);
    CHECK(solver.solve(VX::Zero(3), TipWrench<double>{}, x) == StaticsStatus::invalid_input);
    CHECK(x == StrainVector<double, 2>::Constant(b.mech.size(), 0.5));
  }
}

TEMPLATE_TEST_CASE_SIG("statics: no allocation in a solve, fixed and dynamic sizes, float and double", "[statics]",
                       ((typename S, int N), S, N), (double, 2), (double, ccr::Dynamic), (float, 2)) {
  ccr::RobotSpec<S> spec;
  spec.lengths = {S(0.2), S(0.2)};
  spec.shared_holes = true;
  for (int j = 1; j <= 2; ++j)
    for (double deg : {90.0, -30.0, 210.0}) spec.cables.push_back({j, S(0.01), S(deg * kPi / 180)});
  MechanicsSpec<S> ms;
  SectionMechanics<S> s;
  s.youngs_modulus = S(54e9);
  s.outer_radius = S(0.7e-3);
  s.mass_per_length = S(0.01);
  ms.sections = {s, s};
  ms.gravity = ccr::Vec3<S>(S(0), S(-9.81), S(0));
  ccr::Model<S, N> model;
  REQUIRE(ccr::make_model(spec, model).status == ccr::Status::ok);
  Mechanics<S, N> mech;
  REQUIRE(make_mechanics(model, ms, mech).status == ccr::Status::ok);
  StaticsSolver<S, N> solver(model, mech);
  ccr::CableVector<S, N> tau = ccr::CableVector<S, N>::Zero(6);
  tau[0] = S(2);
  tau[4] = S(1);
  TipWrench<S> w;
  w.force = ccr::Vec3<S>(S(0.05), S(0), S(-0.05));
  StrainVector<S, N> x = StrainVector<S, N>::Zero(mech.size());
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, 4 * kMaxPieces * 2, 6> dx(mech.size(), 6);
  ccr_test::AllocationGuard guard;
  const StaticsStatus status = solver.solve(tau, w, x);
  solver.tension_sensitivity(dx);
  CHECK(guard.count() == 0);
  CHECK(status == StaticsStatus::converged);
}

// --- Against the independent references (tests/support): the Cosserat rod and the elastica. ---

#include "cosserat_reference.hpp"
#include "elastica_reference.hpp"

namespace {

/// The p-quantile of values (sorted copy, nearest rank).
double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

/// A random vector of length <= size, uniform in direction.
V3 random_vector(std::mt19937& rng, double size) {
  std::normal_distribution<double> N01(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  return V3(N01(rng), N01(rng), N01(rng)).normalized() * size * U(rng);
}

/// Tip errors [fraction of the length] of the order-0 statics against the Cosserat rod on the
/// benchmark robot over `cases` random load cases (tensions 0-5 N; tip force up to `force`,
/// moment up to `moment`), every answer also checked for balance; counts the cases where the
/// reference converged and ours did not.
std::vector<double> benchmark_sweep(int cases, double force, double moment, double rho, unsigned seed,
                                    int& missed) {
  namespace cr = ccr_test::cosserat;
  Robot robot = benchmark(rho);
  if (rho > 0) robot.mech.gravity = V3(0, -9.81, 0);
  const Built<2> b = build<2>(robot);
  const cr::Robot ref_robot = cr::tdcr_benchmark(rho);
  StaticsSolver<double, 2> solver(b.model, b.mech);
  std::mt19937 rng = ccr_test::make_rng("test_statics", "benchmark sweep", seed);
  std::uniform_real_distribution<double> U(0, 5);
  std::vector<double> errors;
  missed = 0;
  for (int c = 0; c < cases; ++c) {
    cr::Load load;
    load.tensions = Eigen::VectorXd(6);
    for (int k = 0; k < 6; ++k) load.tensions[k] = U(rng);
    load.tip_force = random_vector(rng, force);
    load.tip_moment = random_vector(rng, moment);
    load.gravity = robot.mech.gravity;
    const cr::Solution ref = cr::solve(ref_robot, load);
    if (!ref.converged) continue;
    TipWrench<double> w;
    w.force = load.tip_force;
    w.moment = load.tip_moment;
    StrainVector<double, 2> x = StrainVector<double, 2>::Zero(b.mech.size());  // the straight guess
    const StaticsStatus s = solver.solve(load.tensions, w, x);
    if (s != StaticsStatus::converged) {
      ++missed;
      continue;
    }
    const Eigen::Matrix<double, 6, 1> base = solver.base_wrench(load.tensions, w);
    const Eigen::Matrix<double, 6, 1> balance = integrated_base_wrench(b, VX(x), load.tensions, w);
    CHECK((base - balance).norm() < 1e-9);
    errors.push_back((solver.data().tip.p - ref.disks.back().p).norm() / 0.4);
  }
  return errors;
}

/// Prints a sweep's tip errors and checks its cases converged and its median and p90 bounds.
void check_sweep(const char* what, const std::vector<double>& e, int missed, std::size_t min_cases, double median,
                 double p90) {
  std::printf("[test_statics] %s: %zu cases, median %.4f %%, p90 %.4f %%, worst %.4f %% of L\n", what, e.size(),
              100 * quantile(e, 0.5), 100 * quantile(e, 0.9), 100 * quantile(e, 1.0));
  CHECK(missed == 0);
  CHECK(e.size() >= min_cases);
  CHECK(quantile(e, 0.5) <= median);
  CHECK(quantile(e, 0.9) <= p90);
}

}  // namespace

TEST_CASE("statics: the benchmark robot against the Cosserat rod, tensions alone", "[statics][reference]") {
  int missed = 0;
  const std::vector<double> e = benchmark_sweep(40, 0.0, 0.0, 0.0, 2507, missed);
  check_sweep("Cosserat, tensions alone", e, missed, 30, 0.0005, 0.0005);
  CHECK(quantile(e, 1.0) <= 0.0005);
}

TEST_CASE("statics: the benchmark robot against the Cosserat rod, with tip loads", "[statics][reference]") {
  int missed = 0;
  const std::vector<double> e = benchmark_sweep(80, 0.157, 0.02, 0.0, 2508, missed);
  // Issue 25's budget: median 0.5 %, p90 2 % of the length (three pieces per section, the
  // default; one piece gave 1.97 % / 4.07 %, see the next test for the convergence).
  check_sweep("Cosserat, tip loads", e, missed, 60, 0.005, 0.02);
}

TEST_CASE("statics: more pieces per section converge to the Cosserat rod, as split sections do", "[statics][reference]") {
  namespace cr = ccr_test::cosserat;
  const cr::Robot ref_robot = cr::tdcr_benchmark(0.0);
  std::mt19937 rng = ccr_test::make_rng("test_statics", "refinement", 2510);
  std::uniform_real_distribution<double> U(0, 5);
  std::vector<cr::Load> loads;
  std::vector<cr::Solution> refs;
  for (int c = 0; c < 6; ++c) {
    cr::Load load;
    load.tensions = Eigen::VectorXd(6);
    for (int k = 0; k < 6; ++k) load.tensions[k] = U(rng);
    load.tip_force = random_vector(rng, 0.157);
    load.tip_moment = random_vector(rng, 0.02);
    const cr::Solution ref = cr::solve(ref_robot, load);
    if (!ref.converged) continue;
    loads.push_back(load);
    refs.push_back(ref);
  }
  REQUIRE(loads.size() >= 4);
  // The tips of the benchmark robot with `pieces` pieces per section, and of the same
  // backbone split into `split` times as many sections (its cables end on the last).
  auto tips = [&](int pieces, int split) {
    Robot robot = benchmark();
    robot.mech.pieces = pieces;
    robot.spec.lengths.assign(2 * split, 0.2 / split);
    robot.spec.disk_gaps = 10 / split;
    for (int k = 0; k < 6; ++k) robot.spec.cables[k].section = (k / 3 + 1) * split;
    robot.mech.sections.assign(2 * split, robot.mech.sections[0]);
    const Built<ccr::Dynamic> b = build<ccr::Dynamic>(robot);
    StaticsSolver<double, ccr::Dynamic> solver(b.model, b.mech);
    std::vector<V3> out;
    for (const cr::Load& l : loads) {
      TipWrench<double> w;
      w.force = l.tip_force;
      w.moment = l.tip_moment;
      StrainVector<double, ccr::Dynamic> x = StrainVector<double, ccr::Dynamic>::Zero(b.mech.size());
      REQUIRE(solver.solve(l.tensions, w, x) == StaticsStatus::converged);
      out.push_back(solver.data().tip.p);
    }
    return out;
  };
  double previous = 1;
  for (int pieces : {1, 2, 4}) {
    const std::vector<V3> t = tips(pieces, 1);
    double worst = 0;
    for (std::size_t c = 0; c < loads.size(); ++c) worst = std::max(worst, (t[c] - refs[c].disks.back().p).norm() / 0.4);
    std::printf("[test_statics] %d pieces of %.3f m per section: worst tip error %.4f %% of L\n", pieces, 0.2 / pieces,
                100 * worst);
    if (pieces > 1) CHECK(worst < previous / 3);  // second order: a quarter per halving
    previous = worst;
    // k pieces per section are k sections of one piece each, sharing the cables (no weight here).
    if (pieces > 1) {
      const std::vector<V3> split = tips(1, pieces);
      for (std::size_t c = 0; c < loads.size(); ++c) CHECK((t[c] - split[c]).norm() < 1e-12);
    }
  }
  CHECK(previous < 0.003);
}

TEST_CASE("statics: the benchmark robot against the Cosserat rod, with gravity", "[statics][reference]") {
  int missed = 0;
  const std::vector<double> e = benchmark_sweep(40, 0.157, 0.02, 6450.0, 2509, missed);
  // Issue 25's budget, as without gravity (one piece per section gave 1.42 % / 3.92 %).
  check_sweep("Cosserat, tip loads and gravity", e, missed, 30, 0.005, 0.02);
}

TEST_CASE("statics: the planar cantilever against the elastica", "[statics][reference]") {
  namespace el = ccr_test::elastica;
  const Built<2> b = build<2>(benchmark());
  const double EI = b.mech.EI[0], L = 0.4;
  StaticsSolver<double, 2> solver(b.model, b.mech);
  const VX tau = VX::Zero(b.model.cable_count);
  // The elastica's clamp frame (x along the axis, y across) is (z, x) here; its z is our y.
  SECTION("a tip moment bends the robot into the arc of curvature M / EI: exact at order 0") {
    for (double M : {0.002, 0.01, 0.02}) {
      TipWrench<double> w;
      w.moment = V3(0, M, 0);
      StrainVector<double, 2> x = StrainVector<double, 2>::Zero(b.mech.size());
      REQUIRE(solver.solve(tau, w, x) == StaticsStatus::converged);
      const el::Tip t = el::tip_under_moment(L, EI, M);
      CHECK((solver.data().tip.p - V3(t.y, 0, t.x)).norm() < 1e-12);
    }
  }
  SECTION("a tip force: order 0's error, measured") {
    std::vector<double> errors;
    for (double P : {0.02, 0.05, 0.1, 0.157})
      for (double phi_deg : {30.0, 60.0, 90.0, 120.0, 150.0}) {
        const double phi = phi_deg * kPi / 180;
        TipWrench<double> w;
        w.force = V3(P * std::sin(phi), 0, P * std::cos(phi));
        StrainVector<double, 2> x = StrainVector<double, 2>::Zero(b.mech.size());
        REQUIRE(solver.solve(tau, w, x) == StaticsStatus::converged);
        const el::Tip t = el::tip_under_force(L, EI, P, phi);
        errors.push_back((solver.data().tip.p - V3(t.y, 0, t.x)).norm() / L);
      }
    std::printf("[test_statics] elastica, tip force: %zu cases, median %.4f %%, p90 %.4f %%, worst %.4f %% of L\n",
                errors.size(), 100 * quantile(errors, 0.5), 100 * quantile(errors, 0.9), 100 * quantile(errors, 1.0));
    // The Ritz error of constant curvatures under a moment that varies linearly (one piece
    // per section, small deflections: 10/32 of P L^3 / EI instead of 1/3; measured 1.47 %
    // median); two pieces per section (the default) are within issue 25's 0.5 %.
    CHECK(quantile(errors, 0.5) <= 0.005);
  }
}

#include "ccr/statics/inverse.hpp"

TEST_CASE("statics: inverse round trip, tensions -> shape -> tensions", "[statics][inverse]") {
  const Built<2> b = build<2>(benchmark());
  StaticsSolver<double, 2> forward(b.model, b.mech);
  InverseStatics<double, 2> inverse(b.model, b.mech);
  std::mt19937 rng = ccr_test::make_rng("test_statics", "inverse", 2511);
  std::uniform_real_distribution<double> U(0, 5);
  for (int trial = 0; trial < 20; ++trial) {
    // One slack cable per section: the tensions of smallest norm that hold the shape.
    VX tau(6);
    for (int k = 0; k < 6; ++k) tau[k] = U(rng);
    tau[trial % 3] = 0;
    tau[3 + (trial / 3) % 3] = 0;
    TipWrench<double> w;
    w.force = random_vector(rng, trial < 10 ? 0.0 : 0.1);
    w.moment = random_vector(rng, trial < 10 ? 0.0 : 0.01);
    const VX x = solve_checked(b, forward, tau, w, VX::Zero(b.mech.size()));
    ccr::CableVector<double, 2> back(6);
    const TensionStatus s = inverse.solve(x, w, back);
    INFO("trial " << trial << ": " << to_string(s) << ", residual " << inverse.report().residual);
    REQUIRE(s == TensionStatus::ok);
    CHECK((VX(back) - tau).norm() < 1e-6);
    CHECK(inverse.report().iterations <= inverse.max_iterations());
    // The active set starts from the last solve's: the answer is a fresh solver's.
    InverseStatics<double, 2> fresh(b.model, b.mech);
    ccr::CableVector<double, 2> cold(6);
    REQUIRE(fresh.solve(x, w, cold) == TensionStatus::ok);
    CHECK((VX(back) - VX(cold)).norm() < 1e-12);
  }
}

TEST_CASE("statics: inverse within the tension range, and what it reports when it cannot hold", "[statics][inverse]") {
  Robot robot = benchmark();
  robot.mech.tensions = {{0.5, 2.0}};
  const Built<2> b = build<2>(robot);
  StaticsSolver<double, 2> forward(b.model, b.mech);
  InverseStatics<double, 2> inverse(b.model, b.mech);
  ccr::CableVector<double, 2> tau(6);
  SECTION("the pretension floor: a common tension on a section's cables bends nothing, so all sit at tau_min or above") {
    VX t(6);
    t << 1.5, 0.5, 0.5, 0.5, 1.0, 0.5;
    const VX x = solve_checked(b, forward, t, TipWrench<double>{}, VX::Zero(b.mech.size()));
    REQUIRE(inverse.solve(x, TipWrench<double>{}, tau) == TensionStatus::ok);
    CHECK((VX(tau) - t).norm() < 1e-9);
    // The straight robot: every cable at the floor.
    REQUIRE(inverse.solve(VX::Zero(b.mech.size()), TipWrench<double>{}, tau) == TensionStatus::ok);
    CHECK((VX(tau) - VX::Constant(6, 0.5)).norm() < 1e-9);
  }
  SECTION("bent beyond what tau_max can hold: infeasible, naming the cable at its maximum") {
    VX t = VX::Zero(6);
    t[3] = 3.0;  // section 2's cable at 90 degrees, above tau_max = 2 N
    StaticsSolver<double, 2> free_forward(b.model, b.mech);
    const VX x = solve_checked(b, free_forward, t, TipWrench<double>{}, VX::Zero(b.mech.size()));
    CHECK(inverse.solve(x, TipWrench<double>{}, tau) == TensionStatus::infeasible);
    CHECK(inverse.report().binding_cable == 3);
    CHECK(inverse.report().at_upper);
    for (int k = 0; k < 6; ++k) {
      CHECK(tau[k] >= 0.5);
      CHECK(tau[k] <= 2.0);
    }
  }
  SECTION("a torsion at the straight robot: infeasible, no cable can make it") {
    TipWrench<double> w;
    w.moment = V3(0, 0, 0.01);
    CHECK(inverse.solve(VX::Zero(b.mech.size()), w, tau) == TensionStatus::infeasible);
    CHECK(inverse.report().binding_cable == -1);
  }
  SECTION("bad input") {
    tau.setConstant(7);
    VX x = VX::Zero(b.mech.size());
    x[1] = std::nan("");
    CHECK(inverse.solve(x, TipWrench<double>{}, tau) == TensionStatus::invalid_input);
    CHECK(tau == ccr::CableVector<double, 2>::Constant(6, 7));
  }
  SECTION("no allocation") {
    const VX x = VX::Constant(b.mech.size(), 1.0);
    const StrainVector<double, 2> xs = x;
    ccr_test::AllocationGuard guard;
    inverse.solve(xs, TipWrench<double>{}, tau);
    CHECK(guard.count() == 0);
  }
}

#include "ccr/statics/configuration.hpp"

TEST_CASE("statics: the equilibrium as a kinematic configuration: ccr's kinematics and cables agree", "[statics]") {
  for (ccr::Chart chart : {ccr::Chart::exponential, ccr::Chart::inextensible, ccr::Chart::paper}) {
    for (ccr::AngleConvention angles : {ccr::AngleConvention::absolute, ccr::AngleConvention::relative}) {
      if (chart == ccr::Chart::exponential && angles == ccr::AngleConvention::relative) continue;
      Robot robot = benchmark();
      robot.spec.chart = chart;
      robot.spec.angles = angles;
      const Built<2> b = build<2>(robot);
      StaticsSolver<double, 2> solver(b.model, b.mech);
      VX tau(6);
      tau << 2.0, 0.0, 0.5, 0.0, 1.5, 3.0;  // tensions alone: no twist
      const VX x = solve_checked(b, solver, tau, TipWrench<double>{}, VX::Zero(b.mech.size()));
      ccr::JointVector<double, 2> q(b.model.dof());
      REQUIRE(configuration_from_strains(b.model, b.mech, x, q) == ccr::Status::ok);
      ccr::KinematicsData<double, 2> kin(b.model);
      REQUIRE(ccr::forward_kinematics(b.model, kin, q) == ccr::Status::ok);
      CHECK((kin.tip_position() - solver.data().tip.p).norm() < 1e-12);
      ccr::CableData<double, 2> cd(b.model);
      REQUIRE(ccr::cable_lengths(b.model, kin, cd) == ccr::Status::ok);
      VX l(6);
      strain_cable_lengths(b.model, b.mech, x, l);
      CHECK((VX(cd.length) - l).norm() < 1e-12);
    }
  }
  // A twisted equilibrium (a tip moment about the axis) has no kinematic configuration.
  const Built<2> b = build<2>(benchmark());
  StaticsSolver<double, 2> solver(b.model, b.mech);
  TipWrench<double> w;
  w.moment = V3(0.002, 0.0, 0.01);
  const VX x = solve_checked(b, solver, VX::Constant(6, 1.0), w, VX::Zero(b.mech.size()));
  ccr::JointVector<double, 2> q(b.model.dof());
  CHECK(configuration_from_strains(b.model, b.mech, x, q) == ccr::Status::unreachable);
}
