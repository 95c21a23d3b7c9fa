/// \file test_statics.cpp
/// The order-0 statics (include/ccr/statics): the constant-strain section against an
/// integrated backbone, the cable lengths against the hole's path, F against finite
/// differences of the potential, H against finite differences of F, the closed form
/// without load against Newton, the global balance on every answer, the sensitivities,
/// the statuses, and the inverse's round trip. The accuracy against the Cosserat rod and the
/// elastica is test_statics_accuracy.cpp's.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "statics_fixtures.hpp"
#include "test_seed.hpp"

using namespace ccr_test::statics_fixtures;

namespace {

/// The potential of the conservative loads: elastic energy + sum tau l - f . p_tool - sum m g . p;
/// the integrated tool frame it used in `tool`.
template <int N>
double potential(const Built<N>& b, const VX& x, const VX& tau, const V3& f, Pose& tool) {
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
      const V3 f = ccr_test::draw3<V3>(U, rng);
      const V3 n = ccr_test::draw3<V3>(U, rng);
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
    w.force = ccr_test::draw3<V3>(U, rng) * 0.3;
    w.moment = ccr_test::draw3<V3>(U, rng) * 0.02;
    StaticsData<double, ccr::Dynamic> d(b.model, b.mech);
    evaluate_equilibrium(b.model, b.mech, x, tau, w, 1.0, d);
    std::vector<V3> pts;
    std::vector<double> ms;
    Pose t0;
    integrated_robot(b, x, pts, ms, t0);
    const double h = 1e-6;
    for (int a = 0; a < x.size(); ++a) {
      VX xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      // dV by central differences, and the moment's virtual work, m . vee(dR R^T), from the
      // tool frames the two potentials integrated.
      Pose tp, tm;
      const double dV = (potential(b, xp, tau, w.force, tp) - potential(b, xm, tau, w.force, tm)) / (2 * h);
      const M3 W = (tp.R - tm.R) / (2 * h) * t0.R.transpose();
      const V3 omega(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
      const double expected = dV - w.moment.dot(omega / 2);
      CHECK(d.F[a] == Approx(expected).margin(1e-8 * (1 + std::abs(expected))));
    }
    // The tool frame itself.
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
    w.force = ccr_test::draw3<V3>(U, rng) * 0.3;
    w.moment = ccr_test::draw3<V3>(U, rng) * 0.02;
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
    w.force = ccr_test::draw3<V3>(U, rng) * 0.1;
    w.moment = ccr_test::draw3<V3>(U, rng) * 0.01;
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
