// The closed-loop IK solver (ccr/clik.hpp): eq. (17) integrated by RK4 with damped
// least squares, limits, secondary objectives, one-shot IK, tasks and runs.
//
// What is proved here, and the numbers each test measured, are in docs/solver.md
// ("What the tests measured"); every test prints its measurements ("[test_clik] ...").
//
// The error floor (docs/solver.md, "Tracking error floor"): with A = J J^T + lambda^2 I,
//   J J* = I - lambda^2 A^-1,   J (I - J* J) = lambda^2 A^-1 J,
// so along eq. (17) the task error e = xd - x obeys exactly
//   e_dot = -Kp e + lambda^2 A^-1 (xd_dot + Kp e - J q0dot).
// With Kp = kp I and slowly varying data the error settles where e_dot ~ 0, at
//   |e| <= lambda^2 / (sigma_min^2 + lambda^2) (|xd_dot| + |J q0dot|) / kp   ("bound(t)"),
// to first order in lambda^2 / sigma_min^2; RK4 adds its own O(h^4) term, and a start
// transient decays as exp(-kp t).
//
// Seeded: std::mt19937 with a fixed seed; the environment variable CCR_TEST_SEED
// overrides it.
#include <catch2/catch.hpp>

#include "ccr/ccr.hpp"
#include "support/build_model.hpp"
#include "support/clik_fixtures.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_seed.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using ccr::Chart;
using ccr::Status;
using ccr::Task;

std::mt19937 make_rng(const char* what) { return ccr_test::make_rng("test_clik", what, 20240917u); }

using Model3 = ccr::Model<double, 3>;

using ccr_test::build;
using ccr_test::Joints;
using ccr_test::kPaperLimitGain;
using ccr_test::kPaperLimitMargin;
using ccr_test::kPi;
using ccr_test::paper_q0;
using ccr_test::paper_spec;
using ccr_test::sigma_min;
using ccr_test::uniform;

template <int N>
Eigen::Vector3d tip(const ccr::Model<double, N>& model, const Joints<N>& q) {
  ccr::KinematicsData<double, N> kin(model);
  REQUIRE(ccr::forward_kinematics(model, kin, q) != Status::invalid_input);
  return kin.op_tip;
}

template <int N>
Eigen::MatrixXd position_jacobian(const ccr::Model<double, N>& model, const Joints<N>& q) {
  ccr::KinematicsData<double, N> kin(model);
  REQUIRE(ccr::forward_kinematics(model, kin, q) != Status::invalid_input);
  ccr::TipJacobian<double, N> J(3, model.dof());
  REQUIRE(ccr::tip_position_jacobian(model, kin, J) != Status::invalid_input);
  return J;
}

/// A copy of what the tests keep of a StepRecord.
struct Rec {
  double t = 0;
  Eigen::Vector3d xd, xd_dot, x, e;
  Eigen::VectorXd q, qdot, s, delta, speed, accel;
  Status status = Status::ok;
};

template <int N>
Rec keep(const ccr::StepRecord<double, N>& r) {
  Rec k;
  k.t = r.t;
  k.xd = r.xd;
  k.xd_dot = r.xd_dot;
  k.x = r.x;
  k.e = r.e;
  k.q = r.q;
  k.qdot = r.qdot;
  k.s = r.s;
  k.delta = r.delta;
  k.speed = r.speed;
  k.accel = r.accel;
  k.status = r.status;
  return k;
}

bool all_finite(const Rec& r) {
  return std::isfinite(r.t) && r.xd.allFinite() && r.xd_dot.allFinite() && r.x.allFinite() && r.e.allFinite() &&
         r.q.allFinite() && r.qdot.allFinite() && r.s.allFinite() && r.delta.allFinite() && r.speed.allFinite() &&
         r.accel.allFinite();
}

/// The limit-avoidance q0dot of docs/solver.md, written from the documentation in the
/// paper chart's own variables: per section and per limit g >= 0 (g = s - s_min, s_max - s
/// with margin m = margin L0; beta_max - |beta|, m = margin beta_max; kappa_lim - |kappa|,
/// m = margin kappa_lim; infinite limits skipped) inside its margin (g < m),
/// q0dot += k_lim (m - g) a / |a|^2 with a = dg/dq by central differences.
template <int N>
Eigen::VectorXd limit_q0dot_paper(const ccr::Model<double, N>& model, const Eigen::VectorXd& q, double k_lim,
                                  double margin) {
  Eigen::VectorXd q0dot = Eigen::VectorXd::Zero(q.size());
  for (int i = 0; i < model.n; ++i) {
    const double L = model.lengths[i];
    const double kl = model.hole_radius_max[i] > 0
                          ? std::min(model.kappa_max[i], (1 - 1e-6) / model.hole_radius_max[i])
                          : model.kappa_max[i];
    // g(q) for limit k of section i.
    auto limit = [&](int k, const Eigen::VectorXd& x) {
      const double kappa = x[3 * i], beta = x[3 * i + 1], s = beta / kappa;
      switch (k) {
        case 0: return s - model.s_min[i];
        case 1: return model.s_max[i] - s;
        case 2: return model.beta_max[i] - std::abs(beta);
        default: return kl - std::abs(kappa);
      }
    };
    const double scale[4] = {L, L, model.beta_max[i], kl};
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(scale[k])) continue;
      const double m = margin * scale[k];
      const double g = limit(k, q);
      if (!(g < m)) continue;
      Eigen::VectorXd a = Eigen::VectorXd::Zero(q.size());
      for (int c = 3 * i; c < 3 * i + 3; ++c) {
        const double h = 1e-7 * std::max(1.0, std::abs(q[c]));
        Eigen::VectorXd qp = q, qm = q;
        qp[c] += h;
        qm[c] -= h;
        a[c] = (limit(k, qp) - limit(k, qm)) / (2 * h);
      }
      q0dot += k_lim * (m - g) / a.squaredNorm() * a;
    }
  }
  return q0dot;
}

/// Runs the paper path as in test 1 and keeps every record.
struct PaperRun {
  Status status = Status::invalid_input;
  std::vector<Rec> records;
};

PaperRun run_paper(const Model3& model, double lambda, double h, double limit_gain, bool enforce = true) {
  ccr::SolverOptions<double> o;
  o.dt = h;
  o.damping = lambda;
  o.gain = 10.0 * Eigen::Matrix<double, 6, 6>::Identity();
  o.limit_gain = limit_gain;
  o.limit_margin = kPaperLimitMargin;
  o.enforce_limits = enforce;
  ccr::ClikSolver<double, 3> solver(model, o);
  INFO(solver.setup().message);
  REQUIRE(solver.setup().status == Status::ok);
  Joints<3> q = paper_q0();
  PaperRun out;
  out.records.reserve(static_cast<std::size_t>(2 * kPi / h) + 2);
  out.status = ccr::run(solver, 
      ccr::PaperPath<double>{}, q, 0.0, 2 * kPi, [&out](const ccr::StepRecord<double, 3>& r) { out.records.push_back(keep(r)); });
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------
// 1. Paper path tracking and the error floor.

TEST_CASE("paper path: arc lengths stay in their limits and the error stays below the DLS floor", "[clik][paper]") {
  const Model3 model = build<3>(paper_spec(0.2, 3.0));
  const double kp = 10.0, k_lim = kPaperLimitGain, margin = kPaperLimitMargin;
  const double lambdas[] = {1e-3, 1e-2};
  const double steps[] = {1e-3, 4e-3};
  // C: slack on the first-order floor (it neglects the lag e_dot / kp of the error
  // behind the changing forcing, and lambda^2 against sigma^2).
  const double C = 1.5;
  double max_err[2][2] = {};
  double max_ratio[2][2] = {};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double lambda = lambdas[a], h = steps[b];
      CAPTURE(lambda, h);
      const PaperRun run = run_paper(model, lambda, h, k_lim);
      // The start (solve_to from q0) clamps section 1 at s_min, so the run reports limit_active.
      CHECK((run.status == Status::ok || run.status == Status::limit_active));
      REQUIRE(run.records.size() == static_cast<std::size_t>(std::ceil(2 * kPi / h - 1e-9)) + 1);
      // Start transient: the error the first step leaves decays as exp(-kp t) (rate taken as 0.9 kp).
      const double e1 = run.records[1].e.norm();
      const double t1 = run.records[1].t;
      double worst_ratio = 0, worst_t = 0, err_max = 0, err_max_late = 0, min_sigma = 1e9;
      for (const Rec& r : run.records) {
        CAPTURE(r.t);
        REQUIRE(all_finite(r));
        for (int i = 0; i < 3; ++i) {
          CHECK(r.s[i] > 0);
          CHECK(r.s[i] >= model.s_min[i] * (1 - 1e-12));
          CHECK(r.s[i] <= model.s_max[i] * (1 + 1e-12));
        }
        if (r.t < 0.5) continue;
        const Eigen::MatrixXd J = position_jacobian(model, Joints<3>(r.q));
        const double sig = sigma_min(J);
        min_sigma = std::min(min_sigma, sig);
        const Eigen::Vector3d Jq0 = J * limit_q0dot_paper(model, r.q, k_lim, margin);
        const double floor = lambda * lambda / (sig * sig + lambda * lambda) * (r.xd_dot.norm() + Jq0.norm()) / kp;
        const double transient = e1 * std::exp(-0.9 * kp * (r.t - t1));
        const double err = r.e.norm();
        CHECK(err <= C * floor + transient);
        err_max = std::max(err_max, err);
        if (r.t >= 1.5) err_max_late = std::max(err_max_late, err);
        if (err / floor > worst_ratio) {
          worst_ratio = err / floor;
          worst_t = r.t;
        }
      }
      max_err[a][b] = err_max;
      max_ratio[a][b] = worst_ratio;
      std::printf("[test_clik] paper path lambda %.0e h %.0e: max |e| after 0.5 s %.3e m (after 1.5 s %.3e m), "
                  "first-step |e| %.3e m, max |e|/bound %.3f at t = %.3f s, min sigma_min %.4f\n",
                  lambda, h, err_max, err_max_late, e1, worst_ratio, worst_t, min_sigma);
    }
  // The floor is real: it scales with lambda^2 (x100 from 1e-3 to 1e-2 while lambda << sigma_min),
  // and the error reaches a good part of it at the small step.
  const double growth = max_err[1][0] / max_err[0][0];
  std::printf("[test_clik] paper path: max error growth lambda 1e-3 -> 1e-2 at h = 1e-3: x%.2f (lambda^2 ratio 100)\n",
              growth);
  CHECK(growth > 70);
  CHECK(growth < 130);
  CHECK(max_ratio[0][0] > 0.4);
  CHECK(max_ratio[1][0] > 0.4);
  CHECK(max_ratio[1][1] > 0.4);
}

TEST_CASE("paper path: the h-dependent part of the tracking error is fourth order or better", "[clik][paper]") {
  // Same lambda, four steps; after the start transient (t >= 2.5 s, where exp(-kp t) < 1e-10)
  // the difference of the errors of runs at h and h/2 isolates the integration error in the floor.
  const Model3 model = build<3>(paper_spec(0.2, 3.0));
  const double steps[] = {4e-3, 2e-3, 1e-3, 5e-4};
  std::vector<PaperRun> runs;
  for (double h : steps) runs.push_back(run_paper(model, 1e-3, h, kPaperLimitGain));
  double diff[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const PaperRun& coarse = runs[k];
    const PaperRun& fine = runs[k + 1];
    // record j of the coarser run is record 2 j of the finer one
    for (std::size_t j = 0; j < coarse.records.size() && 2 * j < fine.records.size(); ++j) {
      const Rec& rc = coarse.records[j];
      const Rec& rf = fine.records[2 * j];
      REQUIRE(std::abs(rc.t - rf.t) < 1e-12);
      if (rc.t < 2.5) continue;
      diff[k] = std::max(diff[k], (rc.e - rf.e).norm());
    }
  }
  const double o1 = std::log2(diff[0] / diff[1]), o2 = std::log2(diff[1] / diff[2]);
  std::printf("[test_clik] paper path, lambda 1e-3, t >= 2.5 s: max |e_h - e_h/2| = %.3e, %.3e, %.3e m "
              "(h = 4e-3, 2e-3, 1e-3): observed orders %.2f, %.2f\n",
              diff[0], diff[1], diff[2], o1, o2);
  CHECK(o1 > 3.5);
  CHECK(o2 > 3.5);
  CHECK(diff[2] < 1e-9);  // at h = 1e-3 the h part is below 1e-9 m, under 0.2 % of the lambda floor
}

TEST_CASE("paper path without limits: eq. (17) alone drives an arc length to its floor", "[clik][paper]") {
  // s_min tiny (1e-6 L0), no limit avoidance: the projection is the only thing keeping s > 0.
  const Model3 model = build<3>(paper_spec(1e-6, 0.0));
  const PaperRun run = run_paper(model, 1e-3, 1e-3, 0.0);
  // Section 1 shrinks to s_min with kappa at its r kappa < 1 bound, so beta = kappa s_min falls below
  // near_straight_angle(): the records then say near_singular, which outranks limit_active.
  CHECK((run.status == Status::limit_active || run.status == Status::near_singular));
  int at_floor = 0, limited = 0, singular = 0;
  double beta_lowest = 1e9;
  double t_first = -1, s_lowest = 1e9;
  int section = -1;
  for (const Rec& r : run.records) {
    REQUIRE(all_finite(r));
    if (r.status == Status::limit_active) ++limited;
    if (r.status == Status::near_singular) ++singular;
    for (int i = 0; i < 3; ++i) {
      beta_lowest = std::min(beta_lowest, std::abs(r.q[3 * i + 1]));
      CHECK(r.s[i] >= model.s_min[i] * (1 - 1e-12));
      if (r.s[i] < s_lowest) s_lowest = r.s[i];
      if (r.s[i] <= model.s_min[i] * (1 + 1e-9)) {
        ++at_floor;
        if (t_first < 0) {
          t_first = r.t;
          section = i + 1;
        }
      }
    }
  }
  std::printf("[test_clik] paper path without limits: section %d reaches s_min = %.1e m at t = %.3f s; %d records "
              "at the floor; of %zu records %d limit_active, %d near_singular; lowest s %.3e m, lowest |beta| %.3e rad; "
              "run status %s\n",
              section, section > 0 ? model.s_min[section - 1] : 0.0, t_first, at_floor, run.records.size(), limited,
              singular, s_lowest, beta_lowest, ccr::to_string(run.status));
  CHECK(at_floor > 0);
  CHECK(limited + singular > 0);

  // And with the projection off the run leaves the chart (s <= 0): invalid_input, q unchanged.
  const PaperRun free = run_paper(model, 1e-3, 1e-3, 0.0, false);
  const double t_end = free.records.empty() ? -1 : free.records.back().t;
  std::printf("[test_clik] paper path, enforce_limits off: run returns %s after %zu records (last t = %.3f s)\n",
              ccr::to_string(free.status), free.records.size(), t_end);
  CHECK(free.status == Status::invalid_input);
  CHECK(t_end < 2 * kPi - 1e-9);
  for (const Rec& r : free.records) CHECK(all_finite(r));
}

// ---------------------------------------------------------------------------
// 2. RK4 is fourth order.

TEST_CASE("RK4: fourth order against a much finer step of the same ODE", "[clik][rk4]") {
  // Kp = 0 is rejected (the gain must be SPD): check_solver_options says so. A gain of
  // 1e-12 I is SPD and negligible: the ODE is open-loop eq. (17), qdot = J* xd_dot (+ 1e-12 J* e),
  // and it is the same ODE for every step size, which is all an order test needs.
  const Model3 model = build<3>(paper_spec());  // default limits: s >= 1 % L0, r kappa < 1
  {
    ccr::SolverOptions<double> zero;
    zero.gain.setZero();
    const ccr::BuildResult r = ccr::check_solver_options(model, zero, Task::position);
    CHECK(r.status == Status::invalid_input);
    CHECK(r.message.find("solver.gain") != std::string::npos);
    std::printf("[test_clik] RK4: Kp = 0 is rejected: \"%s\"; using Kp = 1e-12 I\n", r.message.c_str());
  }
  const double T = 1.0;
  auto solve = [&](double h, int& not_ok) {
    ccr::SolverOptions<double> o;
    o.dt = h;
    o.gain = 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
    o.limit_gain = 0;
    // Open loop from off the path the error never decreases, which the stall detector would
    // report as unreachable (a status only; qdot is unaffected): switch it off.
    o.unreachable_error = 1e3;
    ccr::ClikSolver<double, 3> solver(model, o);
    REQUIRE(solver.setup().status == Status::ok);
    Joints<3> q = paper_q0();
    not_ok = 0;
    const Status st = ccr::run(solver, 
        ccr::PaperPath<double>{}, q, 0.0, T,
        [&not_ok](const ccr::StepRecord<double, 3>& r) { not_ok += r.status != Status::ok; }, 1, false);
    CHECK(st == Status::ok);  // no limit active, nothing near singular, on every stage
    return Eigen::VectorXd(q);
  };
  int bad = 0;
  const double h0 = 0.02;
  const Eigen::VectorXd ref = solve(h0 / 64, bad);
  CHECK(bad == 0);
  const Eigen::VectorXd ref2 = solve(h0 / 32, bad);
  double err[3];
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd qk = solve(h0 / (1 << k), bad);
    CHECK(bad == 0);
    err[k] = (qk - ref).norm();
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  std::printf("[test_clik] RK4 over %.1f s: |q_h - q_ref| = %.3e, %.3e, %.3e (h = %.4f, %.4f, %.4f); ratios %.2f, %.2f; "
              "observed order %.3f, %.3f; reference self-check |q_ref - q_2ref| = %.2e\n",
              T, err[0], err[1], err[2], h0, h0 / 2, h0 / 4, err[0] / err[1], err[1] / err[2], p1, p2,
              (ref - ref2).norm());
  CHECK(p1 >= 3.5);
  CHECK(p1 <= 4.5);
  CHECK(p2 >= 3.5);
  CHECK(p2 <= 4.5);
  CHECK((ref - ref2).norm() < 0.05 * err[2]);
}

// ---------------------------------------------------------------------------
// 3. The damped null-space term moves the tip by O(lambda^2) only.

TEST_CASE("null space: the rest objective moves the tip by lambda^2 A^-1 J q0dot only", "[clik][nullspace]") {
  std::mt19937 rng = make_rng("null space");
  const Model3 model = build<3>(paper_spec());
  const ccr::PaperPath<double> path;
  struct Mode {
    double lambda;
    ccr::DampingMode mode;
    const char* name;
  };
  const Mode modes[] = {{1e-3, ccr::DampingMode::constant, "constant 1e-3"},
                        {1e-2, ccr::DampingMode::constant, "constant 1e-2"},
                        {1e-3, ccr::DampingMode::adaptive, "adaptive (floor 1e-3, max 0.05, threshold 0.05)"}};
  for (const Mode& m : modes) {
    double worst_identity = 0, worst_bound_use = 0, min_motion = 1e9, max_tip = 0;
    for (int trial = 0; trial < 200; ++trial) {
      Joints<3> q(9), q_rest(9);
      for (int i = 0; i < 3; ++i) {
        q[3 * i] = uniform(rng, 0.6, 3.0) * (trial % 5 == 0 ? 0.05 : 1.0);  // some near-straight, low-sigma cases
        q[3 * i + 1] = uniform(rng, 0.1, 1.2) * (trial % 5 == 0 ? 0.05 : 1.0);
        q[3 * i + 2] = uniform(rng, -kPi, kPi);
      }
      for (int c = 0; c < 9; ++c) q_rest[c] = q[c] + uniform(rng, 0.5, 1.0) * (uniform(rng, 0, 1) < 0.5 ? -1 : 1);
      ccr::SolverOptions<double> o;
      o.damping = m.lambda;
      o.damping_mode = m.mode;
      ccr::SolverOptions<double> with = o;
      with.rest_gain = 2.0;
      with.q_rest = q_rest;
      ccr::ClikSolver<double, 3> a(model, o), b(model, with);
      REQUIRE(a.setup().status == Status::ok);
      REQUIRE(b.setup().status == Status::ok);
      const double t = uniform(rng, 0, 2 * kPi);
      Joints<3> qa(9), qb(9);
      const Status sa = a.rate(path, t, q, qa);
      const Status sb = b.rate(path, t, q, qb);
      REQUIRE(sa != Status::invalid_input);
      REQUIRE(sa != Status::limit_active);  // no limit blocks (the projector would change the identity)
      REQUIRE(sb != Status::limit_active);
      REQUIRE(sb != Status::invalid_input);
      const double lambda = b.damping();
      CHECK(lambda == a.damping());
      const Eigen::MatrixXd J = position_jacobian(model, q);
      const Eigen::Matrix3d A = J * J.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
      const Eigen::VectorXd q0dot = -2.0 * (Eigen::VectorXd(q) - Eigen::VectorXd(q_rest));
      const Eigen::VectorXd dq = Eigen::VectorXd(qb) - Eigen::VectorXd(qa);
      const Eigen::Vector3d tip_rate = J * dq;
      const Eigen::Vector3d expected = lambda * lambda * A.ldlt().solve(J * q0dot);
      // Exact identity, to round-off relative to |J q0dot|.
      const double id = (tip_rate - expected).norm() / (J * q0dot).norm();
      worst_identity = std::max(worst_identity, id);
      CHECK(id < 1e-9);
      // The bound and how much of it is used.
      const double sig = sigma_min(J);
      const double bound = lambda * lambda / (sig * sig + lambda * lambda) * (J * q0dot).norm();
      CHECK(tip_rate.norm() <= bound * (1 + 1e-9) + 1e-15);
      worst_bound_use = std::max(worst_bound_use, tip_rate.norm() / bound);
      // dq is (I - J* J) q0dot exactly, and it is a real motion of q.
      const Eigen::MatrixXd Jstar = J.transpose() * A.inverse();
      const Eigen::VectorXd projected = q0dot - Jstar * (J * q0dot);
      CHECK((dq - projected).norm() <= 1e-9 * q0dot.norm());
      const double motion = dq.norm() / q0dot.norm();
      min_motion = std::min(min_motion, motion);
      CHECK(motion > 0.2);
      max_tip = std::max(max_tip, tip_rate.norm() / dq.norm());
    }
    std::printf("[test_clik] null space, %s: identity residual %.2e, |J dq| / bound <= %.4f, |dq|/|q0dot| >= %.3f, "
                "|J dq| / |dq| <= %.2e m\n",
                m.name, worst_identity, worst_bound_use, min_motion, max_tip);
  }
}

// ---------------------------------------------------------------------------
// 4. Targets out of reach.

TEST_CASE("unreachable targets: solve_to and run report them, q stays finite and inside the limits", "[clik][unreachable]") {
  // beta_max = 0.5 rad per section: the backbone tangent stays within 1.5 rad < pi/2 of the
  // base z axis, so z > 0 everywhere and the tip is at most sum s_max = 4.5 m from the base.
  const Model3 model = build<3>(paper_spec(0.2, 3.0, 0.5));
  ccr::SolverOptions<double> o;
  o.limit_gain = 1.0;
  ccr::ClikSolver<double, 3> solver(model, o);
  REQUIRE(solver.setup().status == Status::ok);
  auto within_limits = [&model](const Joints<3>& q) {
    ccr::KinematicsData<double, 3> kin(model);
    if (ccr::forward_kinematics(model, kin, q) == Status::invalid_input) return false;
    for (int i = 0; i < 3; ++i) {
      const ccr::SectionState<double>& st = kin.sections[i];
      if (!(st.s >= model.s_min[i] * (1 - 1e-12) && st.s <= model.s_max[i] * (1 + 1e-12))) return false;
      if (!(st.beta <= model.beta_max[i] * (1 + 1e-12))) return false;
    }
    return true;
  };
  struct Target {
    Eigen::Vector3d p;
    double lower_bound;  // on the distance from any reachable point
    const char* name;
  };
  const Target targets[] = {{Eigen::Vector3d(5.0, 0.0, 0.0), 0.5, "5 m away (reach 4.5 m)"},
                            {Eigen::Vector3d(0.0, 0.0, -0.5), 0.5, "through the base (0, 0, -0.5)"},
                            {Eigen::Vector3d(0.0, 0.0, -5.0), 5.0, "5 m below the base"}};
  for (const Target& target : targets) {
    Joints<3> q = paper_q0();
    const ccr::IkResult<double> r = ccr::solve_to(solver, target.p, q);
    std::printf("[test_clik] solve_to %s: %s after %d iterations, error %.4f m (lower bound %.2f), tip (%.3f, %.3f, %.3f)\n",
                target.name, ccr::to_string(r.status), r.iterations, r.error, target.lower_bound, tip(model, q)[0],
                tip(model, q)[1], tip(model, q)[2]);
    CAPTURE(target.name);
    CHECK((r.status == Status::unreachable || r.status == Status::limit_active));
    // IkResult::limit_active means converged with a limit active: impossible here.
    CHECK(r.status == Status::unreachable);
    CHECK(std::isfinite(r.error));
    CHECK(r.error >= target.lower_bound);
    CHECK(q.allFinite());
    CHECK(within_limits(q));
    CHECK((tip(model, q) - target.p).norm() == Approx(r.error).epsilon(1e-12));
  }

  // A run along a line from the start toward a point far out of reach.
  Joints<3> q = paper_q0();
  const Eigen::Vector3d start = tip(model, q);
  const ccr::LinePath<double> line{start, Eigen::Vector3d(5.0, 2.0, 1.0), 0.0, 2.0};
  int unreachable = 0, limited = 0, ok_after = 0, records = 0;
  bool finite = true, inside = true;
  double final_error = 0;
  const Status st = ccr::run(solver, 
      line, q, 0.0, 4.0,
      [&](const ccr::StepRecord<double, 3>& r) {
        ++records;
        finite = finite && r.q.allFinite() && r.e.allFinite() && r.qdot.allFinite() && r.delta.allFinite();
        inside = inside && within_limits(r.q);
        if (r.status == Status::unreachable) ++unreachable;
        if (r.status == Status::limit_active) ++limited;
        if (r.t > 3.0 && r.status != Status::unreachable && r.status != Status::limit_active) ++ok_after;
        final_error = r.e.norm();
      },
      10);
  std::printf("[test_clik] run toward (5, 2, 1): %s; of %d records %d unreachable, %d limit_active, %d other after "
              "t = 3 s; final error %.3f m\n",
              ccr::to_string(st), records, unreachable, limited, ok_after, final_error);
  CHECK(st == Status::unreachable);
  CHECK(unreachable > 0);
  CHECK(ok_after == 0);
  CHECK(finite);
  CHECK(inside);
  CHECK(q.allFinite());
  CHECK(final_error > 0.5);
}

// ---------------------------------------------------------------------------
// 5. Straight start: exponential chart (regular) and the inextensible chart (theta column vanishes).

TEST_CASE("straight start: the exponential chart converges, the inextensible chart's theta columns vanish", "[clik][straight]") {
  std::mt19937 rng = make_rng("straight start");
  ccr::RobotSpec<double> spec;
  spec.lengths = {0.3, 0.5, 0.7};
  spec.chart = Chart::exponential;
  const Model3 expo = build<3>(spec);
  spec.chart = Chart::inextensible;
  const Model3 inext = build<3>(spec);
  spec.chart = Chart::paper;
  const Model3 paper = build<3>(spec);
  ccr::SolverOptions<double> o;
  ccr::ClikSolver<double, 3> se(expo, o), si(inext, o), sp(paper, o);

  // At exact straight: the tip is at (0, 0, sum L), and in the inextensible chart the theta columns are zero.
  const Joints<3> straight2 = Joints<3>::Zero(6);
  CHECK((tip(expo, straight2) - Eigen::Vector3d(0, 0, 1.5)).norm() < 1e-15);
  const Eigen::MatrixXd Ji = position_jacobian(inext, straight2);
  for (int i = 0; i < 3; ++i) {
    CHECK(Ji.col(2 * i + 1).norm() == 0.0);
    CHECK(Ji.col(2 * i).norm() > 0.1);
  }
  const Eigen::MatrixXd Je = position_jacobian(expo, straight2);
  std::printf("[test_clik] straight: sigma of J, exponential chart: %.4f %.4f %.4f; inextensible: %.4f %.4f %.4f "
              "(theta columns exactly 0)\n",
              Eigen::JacobiSVD<Eigen::MatrixXd>(Je).singularValues()[0], Eigen::JacobiSVD<Eigen::MatrixXd>(Je).singularValues()[1],
              Eigen::JacobiSVD<Eigen::MatrixXd>(Je).singularValues()[2], Eigen::JacobiSVD<Eigen::MatrixXd>(Ji).singularValues()[0],
              Eigen::JacobiSVD<Eigen::MatrixXd>(Ji).singularValues()[1], Eigen::JacobiSVD<Eigen::MatrixXd>(Ji).singularValues()[2]);

  int inext_ok = 0, trials = 20, expo_max_it = 0, inext_max_it = 0;
  double expo_worst = 0, inext_worst = 0;
  for (int trial = 0; trial < trials; ++trial) {
    // A reachable target: the tip of a random configuration.
    Joints<3> target_q(6);
    for (int c = 0; c < 6; ++c) target_q[c] = uniform(rng, -0.8, 0.8);
    const Eigen::Vector3d target = tip(expo, target_q);
    Joints<3> q = Joints<3>::Zero(6);
    const ccr::IkResult<double> r = ccr::solve_to(se, target, q);
    CAPTURE(trial, target.transpose());
    CHECK(r.status == Status::ok);
    CHECK(r.error < 1e-9);
    CHECK((tip(expo, q) - target).norm() < 1e-9);
    expo_worst = std::max(expo_worst, r.error);
    expo_max_it = std::max(expo_max_it, r.iterations);
    // The same target from exact straight in the inextensible chart: record what happens.
    Joints<3> qi = Joints<3>::Zero(6);
    const ccr::IkResult<double> ri = ccr::solve_to(si, target, qi);
    CHECK(ri.status != Status::invalid_input);
    CHECK(qi.allFinite());
    if (ri.status == Status::ok) {
      ++inext_ok;
      inext_max_it = std::max(inext_max_it, ri.iterations);
      inext_worst = std::max(inext_worst, ri.error);
    }
  }
  std::printf("[test_clik] straight start, exponential chart: %d/%d converge, worst error %.2e m, at most %d iterations\n",
              trials, trials, expo_worst, expo_max_it);
  std::printf("[test_clik] straight start, inextensible chart: %d/%d converge (worst error %.2e m, at most %d iterations)\n",
              inext_ok, trials, inext_worst, inext_max_it);
  // The first step only sees the beta columns (all along x at theta = 0); once beta != 0 the theta
  // columns come back, so the iteration still gets there.
  CHECK(inext_ok == trials);

  // The paper chart has no straight configuration: kappa = 0 is outside it, reported, never NaN.
  Joints<3> qp = Joints<3>::Zero(9);
  const ccr::IkResult<double> rp = ccr::solve_to(sp, Eigen::Vector3d(0.1, 0.1, 1.2), qp);
  CHECK(rp.status == Status::invalid_input);
  CHECK(qp.allFinite());
}

// ---------------------------------------------------------------------------
// 8. Hard limits and option checks.

namespace {

struct LimitCheck {
  bool inside = true;    // every limit holds
  bool on_bound = false; // some limit is at its bound (to 1e-12 relative): a projection put it there
  double kappa_lim[3] = {0, 0, 0};
};

/// Hard limits of the paper chart at q: s in [s_min, s_max], |beta| <= beta_max,
/// |kappa| <= min(kappa_max, 1/r_max) (the projection keeps (1 - 1e-6)/r_max).
template <int N>
LimitCheck check_limits(const ccr::Model<double, N>& model, const Eigen::VectorXd& q) {
  LimitCheck c;
  const double tol = 1e-12;
  for (int i = 0; i < model.n; ++i) {
    const double kappa = q[3 * i], beta = q[3 * i + 1], s = beta / kappa;
    const double kl = model.hole_radius_max[i] > 0 ? std::min(model.kappa_max[i], 1.0 / model.hole_radius_max[i])
                                                   : model.kappa_max[i];
    c.kappa_lim[i] = kl;
    c.inside = c.inside && s > 0 && s >= model.s_min[i] * (1 - tol) && s <= model.s_max[i] * (1 + tol) &&
               std::abs(beta) <= model.beta_max[i] * (1 + tol) && std::abs(kappa) <= kl * (1 + tol);
    auto near = [tol](double x, double bound) { return std::isfinite(bound) && std::abs(x - bound) <= 4 * tol * bound; };
    const double kl_proj = model.hole_radius_max[i] > 0
                               ? std::min(model.kappa_max[i], (1 - 1e-6) / model.hole_radius_max[i])
                               : model.kappa_max[i];
    c.on_bound = c.on_bound || near(s, model.s_min[i]) || near(s, model.s_max[i]) ||
                 near(std::abs(beta), model.beta_max[i]) || near(std::abs(kappa), kl_proj);
  }
  return c;
}

}  // namespace

TEST_CASE("limits: the hard limits hold after every step, and clamping is reported", "[clik][limits]") {
  // Two robots: tight bending / curvature / arc-length limits; and holes at r = 0.3 m, so
  // that r kappa < 1 (|kappa| < 3.33 1/m) is the curvature limit.
  ccr::RobotSpec<double> tight = paper_spec(0.5, 1.5, 0.6, 2.5);
  ccr::RobotSpec<double> wide_holes = paper_spec(0.2, 3.0);
  wide_holes.cables.clear();
  for (int j = 1; j <= 3; ++j)
    for (int k = 0; k < 3; ++k) wide_holes.cables.push_back({j, 0.3, ccr::paper_cable_angle<double>(k) + 0.2 * j});
  wide_holes.shared_holes = false;
  struct Case {
    ccr::RobotSpec<double> spec;
    const char* name;
  };
  const Case cases[] = {{tight, "beta <= 0.6, kappa <= 2.5, s in [0.5, 1.5] L0"}, {wide_holes, "r = 0.3 m holes"}};
  for (const Case& c : cases) {
    const Model3 model = build<3>(c.spec);
    CAPTURE(c.name);
    for (double k_lim : {0.0, 1.0}) {
      ccr::SolverOptions<double> o;
      o.limit_gain = k_lim;
      ccr::ClikSolver<double, 3> solver(model, o);
      REQUIRE(solver.setup().status == Status::ok);
      // A path that asks for more bending than the limits allow: the paper path scaled about its centre.
      const ccr::CirclePath<double> circle{Eigen::Vector3d(0.6, 0.1, 0.4), Eigen::Vector3d(0, 1, 0),
                                           Eigen::Vector3d(0.6, 0, 0.8), 0.6, 1.0, 0.0};
      Joints<3> q = paper_q0();
      const ccr::IkResult<double> ik = ccr::solve_to(solver, circle(0).position, q);
      CHECK(ik.status != Status::invalid_input);
      CHECK(check_limits(model, q).inside);  // solve_to returns a q inside the limits, even from q0 outside them
      int steps = 0, limited = 0, on_bound = 0, unreported = 0, kappa_hits = 0, worse = 0;
      for (double t = 0; t < 2 * kPi; t += o.dt) {
        const Status st = solver.step(circle, t, q);
        REQUIRE(st != Status::invalid_input);
        ++steps;
        const LimitCheck lc = check_limits(model, q);
        CAPTURE(t);
        CHECK(lc.inside);
        if (st == Status::limit_active) ++limited;
        if (st == Status::near_singular || st == Status::unreachable) ++worse;  // these outrank limit_active
        if (lc.on_bound) {
          ++on_bound;
          // q sits on a bound only because the step's projection put it there: the step says so.
          if (st == Status::ok) ++unreported;
        }
        for (int i = 0; i < 3; ++i) kappa_hits += std::abs(q[3 * i]) >= 0.999 * lc.kappa_lim[i];
      }
      std::printf("[test_clik] limits (%s, k_lim %.0f): %d steps, %d limit_active, %d near_singular/unreachable, "
                  "%d ended on a bound (%d of them reported ok), %d section-steps with |kappa| within 0.1 %% of its "
                  "limit\n",
                  c.name, k_lim, steps, limited, worse, on_bound, unreported, kappa_hits);
      CHECK(unreported == 0);
      if (k_lim == 0) {
        CHECK(limited > 0);
        CHECK(on_bound > 0);
      }
    }
  }
}

TEST_CASE("limits: the cable travel holds after every step, and the cables stop at it", "[clik][limits][cables]") {
  // The paper run needs |Delta L| up to 0.24 / 0.37 / 0.87 m (sections 1 / 2 / 3, arc-length
  // changes included); a travel of 0.2 m stops cables of every section.
  const double travel = 0.2;
  ccr::RobotSpec<double> spec = paper_spec(0.2, 3.0);
  auto run = [&](double cable_travel, double limit_gain) {
    spec.cable_travel = cable_travel;
    const Model3 model = build<3>(spec);
    ccr::SolverOptions<double> o;
    o.limit_gain = limit_gain;
    o.limit_margin = kPaperLimitMargin;
    ccr::ClikSolver<double, 3> solver(model, o);
    REQUIRE(solver.setup().status == Status::ok);
    Joints<3> q = paper_q0();
    PaperRun out;
    out.status = ccr::run(solver, ccr::PaperPath<double>{}, q, 0.0, 2 * kPi,
                            [&out](const ccr::StepRecord<double, 3>& r) { out.records.push_back(keep(r)); });
    return out;
  };
  auto largest_delta = [](const PaperRun& r) {
    double m = 0;
    for (const Rec& rec : r.records) m = std::max(m, rec.delta.cwiseAbs().maxCoeff());
    return m;
  };
  // Without a travel the run goes far past it: the checks below can fail.
  const PaperRun unlimited = run(std::numeric_limits<double>::infinity(), kPaperLimitGain);
  CHECK(largest_delta(unlimited) > 4 * travel);
  // A finite travel that is never approached changes nothing, to the last bit.
  const PaperRun far = run(10.0, kPaperLimitGain);
  REQUIRE(far.records.size() == unlimited.records.size());
  bool identical = true;
  for (std::size_t k = 0; k < far.records.size(); ++k)
    identical = identical && far.records[k].q == unlimited.records[k].q && far.records[k].delta == unlimited.records[k].delta;
  CHECK(identical);
  for (double k_lim : {0.0, kPaperLimitGain}) {
    const PaperRun r = run(travel, k_lim);
    CAPTURE(k_lim);
    REQUIRE(r.status != Status::invalid_input);
    int at_travel = 0, limited = 0, outward = 0;
    double worst_excess = 0, speed_max = 0, worst_outward = 0;
    for (const Rec& rec : r.records) {
      REQUIRE(all_finite(rec));
      speed_max = std::max(speed_max, rec.speed.cwiseAbs().maxCoeff());
      bool on = false;
      for (int j = 0; j < rec.delta.size(); ++j) {
        const double d = std::abs(rec.delta[j]);
        worst_excess = std::max(worst_excess, d / travel - 1);
        if (d >= travel * (1 - 1e-7)) {
          on = true;
          // d|Delta L|/dt of a cable at its travel: the clamp lets it only come back.
          const double out = (rec.delta[j] > 0 ? 1 : -1) * rec.speed[j];
          worst_outward = std::max(worst_outward, out);
          if (out > 1e-6) ++outward;
        }
      }
      if (on) ++at_travel;
      if (rec.status == Status::limit_active) ++limited;
    }
    std::printf("[test_clik] cable travel %.2f m, k_lim %.0f: %zu records, %d with a cable at its travel, %d "
                "limit_active, largest |Delta L| / travel - 1 = %.2e, largest outward speed at the travel %.2e m/s (%d records "
                "above 1e-6; largest |speed| %.3f m/s), run %s\n",
                travel, k_lim, r.records.size(), at_travel, limited, worst_excess, worst_outward, outward, speed_max,
                ccr::to_string(r.status));
    CHECK(worst_excess <= 1e-9);
    CHECK(at_travel > 100);
    CHECK(limited > 100);
    CHECK(outward == 0);
  }
}

TEST_CASE("limits: run records report the clamping of the step that produced them", "[clik][limits]") {
  const Model3 model = build<3>(paper_spec(0.5, 1.5, 0.6, 2.5));
  ccr::SolverOptions<double> o;
  ccr::ClikSolver<double, 3> solver(model, o);
  const ccr::CirclePath<double> circle{Eigen::Vector3d(0.6, 0.1, 0.4), Eigen::Vector3d(0, 1, 0),
                                       Eigen::Vector3d(0.6, 0, 0.8), 0.6, 1.0, 0.0};
  Joints<3> q = paper_q0();
  ccr::project_to_limits(model, q);
  int records = 0, on_bound = 0, unreported = 0, outside = 0, count[5] = {0, 0, 0, 0, 0};
  ccr::run(solver, 
      circle, q, 0.0, 2 * kPi,
      [&](const ccr::StepRecord<double, 3>& r) {
        ++records;
        ++count[static_cast<int>(r.status)];
        const LimitCheck lc = check_limits(model, r.q);
        outside += !lc.inside;
        if (lc.on_bound) {
          ++on_bound;
          if (r.status == Status::ok) ++unreported;
        }
      },
      1, false);
  std::printf("[test_clik] run records: %d records (%d ok, %d limit_active, %d near_singular, %d unreachable), %d outside "
              "the limits, %d on a bound, %d of those with status ok\n",
              records, count[0], count[1], count[2], count[3], outside, on_bound, unreported);
  CHECK(outside == 0);
  CHECK(on_bound > 0);
  CHECK(unreported == 0);

  // Started outside the limits (q0 has beta_3 = 0.7 > 0.6) without start_on_path: the run
  // projects the start, so even its first record is inside, and the run says limit_active.
  q = paper_q0();
  REQUIRE_FALSE(check_limits(model, q).inside);
  bool first_inside = false;
  records = 0;
  const Status st = ccr::run(solver, 
      circle, q, 0.0, 0.01,
      [&](const ccr::StepRecord<double, 3>& r) {
        if (records++ == 0) first_inside = check_limits(model, r.q).inside;
      },
      1, false);
  CHECK(first_inside);
  CHECK(st != Status::ok);
  CHECK(st != Status::invalid_input);
}

TEST_CASE("check_solver_options rejects bad options with a message naming the option", "[clik][options]") {
  const Model3 model = build<3>(paper_spec());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    const char* what;
    const char* option;
    void (*apply)(ccr::SolverOptions<double>&);
  };
  const Bad bad[] = {
      {"dt = 0", "solver.dt", [](ccr::SolverOptions<double>& o) { o.dt = 0; }},
      {"dt < 0", "solver.dt", [](ccr::SolverOptions<double>& o) { o.dt = -1e-3; }},
      {"dt NaN", "solver.dt", [](ccr::SolverOptions<double>& o) { o.dt = std::numeric_limits<double>::quiet_NaN(); }},
      {"Kp NaN", "solver.gain", [](ccr::SolverOptions<double>& o) { o.gain(1, 1) = std::numeric_limits<double>::quiet_NaN(); }},
      {"Kp non-symmetric", "solver.gain", [](ccr::SolverOptions<double>& o) { o.gain(0, 1) = 1.0; }},
      {"Kp indefinite", "solver.gain", [](ccr::SolverOptions<double>& o) { o.gain(2, 2) = -1.0; }},
      {"Kp singular", "solver.gain", [](ccr::SolverOptions<double>& o) { o.gain(1, 1) = 0.0; }},
      {"Kp symmetric, not positive definite", "solver.gain",
       [](ccr::SolverOptions<double>& o) { o.gain(0, 1) = o.gain(1, 0) = 20.0; }},
      {"q_rest wrong size", "solver.q_rest",
       [](ccr::SolverOptions<double>& o) { o.q_rest = Eigen::VectorXd::Zero(6); }},
      {"q_rest NaN", "solver.q_rest",
       [](ccr::SolverOptions<double>& o) {
         o.q_rest = Eigen::VectorXd::Zero(9);
         o.q_rest[4] = std::numeric_limits<double>::quiet_NaN();
       }},
      {"rest_gain > 0 without q_rest", "solver.q_rest", [](ccr::SolverOptions<double>& o) { o.rest_gain = 1.0; }},
      {"rest_gain < 0", "solver.rest_gain", [](ccr::SolverOptions<double>& o) { o.rest_gain = -1.0; }},
      {"damping 0 (constant)", "solver.damping", [](ccr::SolverOptions<double>& o) { o.damping = 0; }},
      {"damping NaN", "solver.damping", [](ccr::SolverOptions<double>& o) { o.damping = std::numeric_limits<double>::quiet_NaN(); }},
      {"limit_gain < 0", "solver.limit_gain", [](ccr::SolverOptions<double>& o) { o.limit_gain = -1; }},
      {"limit_margin 1", "solver.limit_margin", [](ccr::SolverOptions<double>& o) { o.limit_margin = 1; }},
      {"target_direction not unit", "solver.target_direction",
       [](ccr::SolverOptions<double>& o) { o.target_direction = Eigen::Vector3d(0, 0, 2); }},
      {"target_rotation not a rotation", "solver.target_rotation",
       [](ccr::SolverOptions<double>& o) { o.target_rotation(0, 0) = -1; }},
      {"ik_max_iterations 0", "solver.ik_max_iterations", [](ccr::SolverOptions<double>& o) { o.ik_max_iterations = 0; }},
  };
  (void)nan;
  CHECK(ccr::check_solver_options(model, ccr::SolverOptions<double>{}, Task::position).status == Status::ok);
  for (const Bad& b : bad) {
    ccr::SolverOptions<double> o;
    b.apply(o);
    const ccr::BuildResult r = ccr::check_solver_options(model, o, Task::position);
    CAPTURE(b.what, r.message);
    CHECK(r.status == Status::invalid_input);
    CHECK(r.message.find(b.option) != std::string::npos);
    // A solver built with them refuses to work, and says invalid_input.
    ccr::ClikSolver<double, 3> solver(model, o);
    CHECK(solver.setup().status == Status::invalid_input);
    Joints<3> q = paper_q0(), qdot(9);
    CHECK(solver.rate(ccr::PaperPath<double>{}, 0.0, q, qdot) == Status::invalid_input);
    CHECK(solver.step(ccr::PaperPath<double>{}, 0.0, q) == Status::invalid_input);
    CHECK(ccr::solve_to(solver, Eigen::Vector3d(0.5, 0.1, 0.5), q).status == Status::invalid_input);
    CHECK(q == paper_q0());
  }
  // The orientation rows of Kp count only for the orientation tasks.
  ccr::SolverOptions<double> o;
  o.gain(4, 4) = -1;
  CHECK(ccr::check_solver_options(model, o, Task::position).status == Status::ok);
  CHECK(ccr::check_solver_options(model, o, Task::pose).status == Status::invalid_input);
  CHECK(ccr::check_solver_options(model, o, Task::pose).message.find("solver.gain") != std::string::npos);
  // Wrong sizes at call time.
  ccr::ClikSolver<double, 3> solver(model, ccr::SolverOptions<double>{});
  Joints<3> short_q = Joints<3>::Zero(6), qdot(9);
  CHECK(solver.rate(ccr::PaperPath<double>{}, 0.0, short_q, qdot) == Status::invalid_input);
  Joints<3> nan_q = paper_q0();
  nan_q[2] = nan;
  CHECK(ccr::solve_to(solver, Eigen::Vector3d(0.5, 0.1, 0.5), nan_q).status == Status::invalid_input);
  CHECK(solver.rate(ccr::PaperPath<double>{}, 0.0, nan_q, qdot) == Status::invalid_input);
}

// ---------------------------------------------------------------------------
// 9. Cable speeds and accelerations in the records.

TEST_CASE("run records: cable speed and acceleration are the time derivatives of delta", "[clik][cables]") {
  // No limit active (default limits, no avoidance; checked), so the trajectory is smooth.
  // Central differences of consecutive records: (f_{k+1} - f_{k-1}) / 2h = f'(t_k) + h^2 f'''(t_k) / 6 + O(h^4),
  // and the recorded trajectory is RK4's, O(h^4) from the ODE's. Tolerance: h^2/6 times the
  // largest third derivative, estimated from the records by third differences, times 1.5, + 1e-12.
  const Model3 model = build<3>(paper_spec());
  double worst_ratio_speed[2] = {0, 0}, worst_ratio_accel[2] = {0, 0}, dev_speed[2] = {0, 0}, dev_accel[2] = {0, 0};
  const double steps[] = {2e-3, 1e-3};
  for (int k = 0; k < 2; ++k) {
    const double h = steps[k];
    ccr::SolverOptions<double> o;
    o.dt = h;
    ccr::ClikSolver<double, 3> solver(model, o);
    Joints<3> q = paper_q0();
    std::vector<Rec> rec;
    const Status st = ccr::run(solver, ccr::PaperPath<double>{}, q, 0.0, 1.5,
                                 [&rec](const ccr::StepRecord<double, 3>& r) { rec.push_back(keep(r)); });
    CHECK(st == Status::ok);
    REQUIRE(rec.size() > 10);
    const int m = static_cast<int>(rec.front().delta.size());
    REQUIRE(m == 9);
    // Third derivatives of delta and of speed, by third differences.
    double d3_delta = 0, d3_speed = 0;
    for (std::size_t j = 1; j + 2 < rec.size(); ++j) {
      d3_delta = std::max(d3_delta, ((rec[j + 2].delta - 3 * rec[j + 1].delta + 3 * rec[j].delta - rec[j - 1].delta) /
                                     (h * h * h)).cwiseAbs().maxCoeff());
      d3_speed = std::max(d3_speed, ((rec[j + 2].speed - 3 * rec[j + 1].speed + 3 * rec[j].speed - rec[j - 1].speed) /
                                     (h * h * h)).cwiseAbs().maxCoeff());
    }
    const double tol_speed = 1.5 * h * h / 6 * d3_delta + 1e-12;
    const double tol_accel = 1.5 * h * h / 6 * d3_speed + 1e-10;  // accel itself is a central difference (eps ~ 6e-6)
    for (std::size_t j = 1; j + 1 < rec.size(); ++j) {
      REQUIRE(rec[j].status == Status::ok);
      const Eigen::VectorXd fd_speed = (rec[j + 1].delta - rec[j - 1].delta) / (2 * h);
      const Eigen::VectorXd fd_accel = (rec[j + 1].speed - rec[j - 1].speed) / (2 * h);
      const double ds = (fd_speed - rec[j].speed).cwiseAbs().maxCoeff();
      const double da = (fd_accel - rec[j].accel).cwiseAbs().maxCoeff();
      CAPTURE(h, rec[j].t, ds, tol_speed, da, tol_accel);
      CHECK(ds <= tol_speed);
      CHECK(da <= tol_accel);
      dev_speed[k] = std::max(dev_speed[k], ds);
      dev_accel[k] = std::max(dev_accel[k], da);
      worst_ratio_speed[k] = std::max(worst_ratio_speed[k], ds / tol_speed);
      worst_ratio_accel[k] = std::max(worst_ratio_accel[k], da / tol_accel);
    }
    double max_speed = 0, max_accel = 0;
    for (const Rec& r : rec) {
      max_speed = std::max(max_speed, r.speed.cwiseAbs().maxCoeff());
      max_accel = std::max(max_accel, r.accel.cwiseAbs().maxCoeff());
    }
    std::printf("[test_clik] cable records, h = %.0e: |speed - FD(delta)| <= %.2e m/s (tolerance %.2e, max |speed| %.3e), "
                "|accel - FD(speed)| <= %.2e m/s^2 (tolerance %.2e, max |accel| %.3e)\n",
                h, dev_speed[k], tol_speed, max_speed, dev_accel[k], tol_accel, max_accel);
  }
  // The discrepancies are the O(h^2) of the central differences: halving h divides them by ~4.
  const double rs = dev_speed[0] / dev_speed[1], ra = dev_accel[0] / dev_accel[1];
  std::printf("[test_clik] cable records: deviation ratios h = 2e-3 -> 1e-3: speed %.2f, accel %.2f (expected ~4)\n", rs, ra);
  CHECK(rs > 3.5);
  CHECK(rs < 4.5);
  CHECK(ra > 3.0);
  CHECK(ra < 5.0);
}
