// The closed-loop IK solver (ccr/clik.hpp), its other instantiations: the direction and
// pose tasks, the real-time contract (no allocation; N = Dynamic) and float. Split from
// test_clik.cpp (the position task on the paper robot) so that the two units, each with
// its own set of ClikSolver instantiations, compile in parallel (docs/testing.md).
//
// What is proved here, and the numbers each test measured, are in docs/solver.md
// ("What the tests measured"); every test prints its measurements ("[test_clik] ...").
//
// Seeded: std::mt19937 with a fixed seed (the same streams as before the split); the
// environment variable CCR_TEST_SEED overrides it.

#include <catch2/catch.hpp>

#include "ccr/ccr.hpp"
#include "support/alloc_counter.hpp"
#include "support/build_model.hpp"
#include "support/clik_fixtures.hpp"
#include "support/test_seed.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

using ccr::Status;
using ccr::Task;
using ccr_test::build;
using ccr_test::Joints;
using ccr_test::kPaperLimitGain;
using ccr_test::kPaperLimitMargin;
using ccr_test::kPi;
using ccr_test::paper_q0;
using ccr_test::paper_spec;
using ccr_test::sigma_min;
using ccr_test::uniform;
using Model3 = ccr::Model<double, 3>;

std::mt19937 make_rng(const char* what) { return ccr_test::make_rng("test_clik", what, 20240917u); }

}  // namespace

// ---------------------------------------------------------------------------
// 6. Direction (5-DoF) and pose (6-DoF) tasks.

namespace {

struct Frame {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};

template <int N>
Frame tool_frame(const ccr::Model<double, N>& model, const Joints<N>& q) {
  ccr::KinematicsData<double, N> kin(model);
  REQUIRE(ccr::forward_kinematics(model, kin, q) != Status::invalid_input);
  return {kin.op_tip, kin.oR_tip};
}

/// 3 x m position and angular-velocity Jacobians at q.
template <int N>
void tip_jacobians(const ccr::Model<double, N>& model, const Joints<N>& q, Eigen::MatrixXd& Jx, Eigen::MatrixXd& Jw) {
  ccr::KinematicsData<double, N> kin(model);
  REQUIRE(ccr::forward_kinematics(model, kin, q) != Status::invalid_input);
  ccr::TipJacobian<double, N> jx(3, model.dof()), jw(3, model.dof());
  REQUIRE(ccr::tip_jacobians(model, kin, jx, jw) != Status::invalid_input);
  Jx = jx;
  Jw = jw;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

/// Random configuration near the brief's q0: kappa and beta scaled by 1 +- spread (so they
/// stay > 0, inside the paper chart), theta moved by +- spread rad.
Joints<3> near_q0(std::mt19937& rng, double spread) {
  Joints<3> q = paper_q0();
  for (int i = 0; i < 3; ++i) {
    q[3 * i] *= 1 + uniform(rng, -spread, spread);
    q[3 * i + 1] *= 1 + uniform(rng, -spread, spread);
    q[3 * i + 2] += uniform(rng, -spread, spread);
  }
  return q;
}

}  // namespace

TEST_CASE("direction and pose tasks: Jacobian rows against finite differences, rate() is eq. (17) with them",
          "[clik][tasks]") {
  std::mt19937 rng = make_rng("task Jacobians");
  const Model3 model = build<3>(paper_spec());
  double worst_dir = 0, worst_rot = 0, worst_rate[3] = {0, 0, 0};
  for (int trial = 0; trial < 30; ++trial) {
    const Joints<3> q = near_q0(rng, 0.4);
    Eigen::MatrixXd Jx, Jw;
    tip_jacobians(model, q, Jx, Jw);
    const Frame f = tool_frame(model, q);
    const Eigen::Vector3d z = f.R.col(2);
    const Eigen::MatrixXd Jdir = -skew(z) * Jw;  // the direction task's rows: z_dot = w x z
    for (int c = 0; c < 9; ++c) {
      const double h = 1e-6;
      Joints<3> qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      const Frame fp = tool_frame(model, qp), fm = tool_frame(model, qm);
      const Eigen::Vector3d dz = (fp.R.col(2) - fm.R.col(2)) / (2 * h);
      const double ed = (dz - Jdir.col(c)).norm() / std::max(1.0, Jdir.col(c).norm());
      worst_dir = std::max(worst_dir, ed);
      CHECK(ed < 1e-7);
      const Eigen::AngleAxisd aa(fp.R * fm.R.transpose());
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);
      const double ew = (w - Jw.col(c)).norm() / std::max(1.0, Jw.col(c).norm());
      worst_rot = std::max(worst_rot, ew);
      CHECK(ew < 1e-7);
    }
    // rate() of each task is J^T (J J^T + lambda^2 I)^-1 v with these rows and the documented errors.
    const ccr::PaperPath<double> path;
    const double t = uniform(rng, 0, 2 * kPi);
    const ccr::PathPoint<double> d = path(t);
    const Eigen::Vector3d zd = Eigen::AngleAxisd(uniform(rng, 0, 0.5), Eigen::Vector3d::UnitX()) * z;
    const Eigen::Matrix3d Rd = Eigen::AngleAxisd(uniform(rng, 0, 0.5), Eigen::Vector3d(1, 2, 3).normalized()) * f.R;
    ccr::SolverOptions<double> o;
    o.target_direction = zd;
    o.target_rotation = Rd;
    const double lambda = o.damping, kp = 10;
    auto expected = [&](const Eigen::MatrixXd& J, const Eigen::VectorXd& v) {
      const Eigen::MatrixXd A = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(J.rows(), J.rows());
      return Eigen::VectorXd(J.transpose() * A.ldlt().solve(v));
    };
    {
      ccr::ClikSolver<double, 3, Task::position> s(model, o);
      Joints<3> qdot(9);
      REQUIRE(s.rate(path, t, q, qdot) != Status::invalid_input);
      const Eigen::Vector3d v = d.velocity + kp * (d.position - f.p);
      const double e = (Eigen::VectorXd(qdot) - expected(Jx, v)).norm() / qdot.norm();
      worst_rate[0] = std::max(worst_rate[0], e);
      CHECK(e < 1e-9);
    }
    {
      ccr::ClikSolver<double, 3, Task::direction> s(model, o);
      Joints<3> qdot(9);
      REQUIRE(s.rate(path, t, q, qdot) != Status::invalid_input);
      Eigen::MatrixXd J(6, 9);
      J << Jx, Jdir;
      Eigen::VectorXd v(6);
      v << d.velocity + kp * (d.position - f.p), kp * (zd - z);
      const double e = (Eigen::VectorXd(qdot) - expected(J, v)).norm() / qdot.norm();
      worst_rate[1] = std::max(worst_rate[1], e);
      CHECK(e < 1e-9);
      CHECK(s.task_error().tail<3>().isApprox(zd - z, 1e-12));
    }
    {
      ccr::ClikSolver<double, 3, Task::pose> s(model, o);
      Joints<3> qdot(9);
      REQUIRE(s.rate(path, t, q, qdot) != Status::invalid_input);
      Eigen::MatrixXd J(6, 9);
      J << Jx, Jw;
      Eigen::Vector3d eo = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) eo += 0.5 * f.R.col(k).cross(Rd.col(k));
      Eigen::VectorXd v(6);
      v << d.velocity + kp * (d.position - f.p), kp * eo;
      const double e = (Eigen::VectorXd(qdot) - expected(J, v)).norm() / qdot.norm();
      worst_rate[2] = std::max(worst_rate[2], e);
      CHECK(e < 1e-9);
    }
  }
  std::printf("[test_clik] task Jacobians vs central differences: direction rows %.2e, angular rows %.2e (relative); "
              "rate() vs J^T A^-1 v: position %.1e, direction %.1e, pose %.1e\n",
              worst_dir, worst_rot, worst_rate[0], worst_rate[1], worst_rate[2]);
}

TEST_CASE("direction and pose tasks: solve_to reaches a reachable position and orientation", "[clik][tasks]") {
  std::mt19937 rng = make_rng("orientation tasks");
  const Model3 model = build<3>(paper_spec());
  const int trials = 20;
  /// Worst outcome over the trials of one task.
  struct Tally {
    int converged = 0, iterations = 0;
    double position = 0, angle = 0;
  };
  Tally dir, pose;
  // Solves from q0 to the target with solver, checks position and angle(tool frame) errors.
  auto attempt = [&](auto& solver, const Frame& target, auto angle, Tally& tally) {
    Joints<3> q = paper_q0();
    const ccr::IkResult<double> r = ccr::solve_to(solver, target.p, q);
    const Frame f = tool_frame(model, q);
    const double pos = (f.p - target.p).norm();
    const double ang = angle(f);
    const bool converged = r.status == Status::ok || r.status == Status::limit_active;
    CHECK(converged);
    CHECK(pos < 1e-9);
    CHECK(ang < 1e-6);
    tally.converged += converged && pos < 1e-9 && ang < 1e-6;
    tally.position = std::max(tally.position, pos);
    tally.angle = std::max(tally.angle, ang);
    tally.iterations = std::max(tally.iterations, r.iterations);
  };
  for (int trial = 0; trial < trials; ++trial) {
    const Joints<3> q_star = near_q0(rng, 0.3);  // the target is a forward-kinematics pose: reachable
    const Frame target = tool_frame(model, q_star);
    ccr::SolverOptions<double> o;
    o.target_direction = target.R.col(2);
    o.target_rotation = target.R;
    ccr::ClikSolver<double, 3, Task::direction> sd(model, o);
    ccr::ClikSolver<double, 3, Task::pose> sp(model, o);
    REQUIRE(sd.setup().status == Status::ok);
    REQUIRE(sp.setup().status == Status::ok);
    CAPTURE(trial);
    attempt(sd, target, [&](const Frame& f) {
      return std::atan2(f.R.col(2).cross(target.R.col(2)).norm(), f.R.col(2).dot(target.R.col(2)));
    }, dir);
    attempt(sp, target, [&](const Frame& f) { return Eigen::AngleAxisd(f.R.transpose() * target.R).angle(); }, pose);
  }
  std::printf("[test_clik] solve_to, direction task: %d/%d converge, position error <= %.2e m, direction error <= %.2e rad, "
              "<= %d iterations\n",
              dir.converged, trials, dir.position, dir.angle, dir.iterations);
  std::printf("[test_clik] solve_to, pose task: %d/%d converge, position error <= %.2e m, rotation error <= %.2e rad, "
              "<= %d iterations\n",
              pose.converged, trials, pose.position, pose.angle, pose.iterations);
}

// ---------------------------------------------------------------------------
// 7. The real-time contract: no allocation; float.

namespace {

/// Starts a run and advances it to its end (a run in chunks of 7 steps); returns its status.
template <typename Run, typename Joints, typename Sink>
Status run_in_chunks(Run& run, Joints& q, Sink& sink, bool start_on_path) {
  run.start(q, sink, start_on_path);
  while (run.advance(q, sink, 7)) {
  }
  return run.status();
}

/// Calls rate, step, solve_to and two runs (set up before: a Dynamic-size run sizes its
/// recorder when it is made) of one solver inside an AllocationGuard; returns the count.
/// For fixed N, ccr::run (which makes its run itself) is counted too.
template <typename S, int N, Task T, typename Path>
std::size_t allocations(ccr::ClikSolver<S, N, T>& solver, const Path& path, ccr::JointVector<S, N>& q,
                        ccr::JointVector<S, N>& qdot, const ccr::Vec3<S>& reachable, const ccr::Vec3<S>& far,
                        int& records, Status (&st)[6]) {
  ccr::ClikRun<S, N, T, Path> first(solver, path, S(0), S(0.05)), second(solver, path, S(0.05), S(0.1), 3);
  ccr_test::AllocationGuard guard;
  st[0] = solver.rate(path, S(0.1), q, qdot);
  st[1] = solver.step(path, S(0.1), q);
  st[2] = ccr::solve_to(solver, reachable, q).status;
  st[3] = ccr::solve_to(solver, far, q).status;
  auto sink = [&records](const ccr::StepRecord<S, N>& r) { records += r.status != Status::invalid_input; };
  st[4] = run_in_chunks(first, q, sink, true);
  st[5] = run_in_chunks(second, q, sink, false);
  if constexpr (N != ccr::Dynamic) st[5] = ccr::worst(st[5], ccr::run(solver, path, q, S(0.05), S(0.1), sink, 3, false));
  return guard.count();
}

template <int N, Task T>
void check_no_allocation(const char* name, ccr::DampingMode mode) {
  ccr::RobotSpec<double> spec = paper_spec(0.2, 3.0);
  const ccr::Model<double, N> model = build<N>(spec);
  ccr::SolverOptions<double> o;
  o.damping_mode = mode;
  o.limit_gain = 1.0;
  o.rest_gain = 0.5;
  o.q_rest = Eigen::VectorXd(paper_q0());
  const Frame start = tool_frame(model, Joints<N>(paper_q0<N>()));
  o.target_direction = start.R.col(2);
  o.target_rotation = start.R;
  ccr::ClikSolver<double, N, T> solver(model, o);
  REQUIRE(solver.setup().status == Status::ok);
  ccr::JointVector<double, N> q = paper_q0<N>(), qdot(model.dof());
  // Paths: built-in by value, and the run-time variant holding a waypoint path (its vectors built here).
  ccr::WaypointPath<double> wp;
  wp.times = {0.0, 0.05, 0.1};
  wp.points = {start.p, start.p + Eigen::Vector3d(0.01, 0, 0), start.p + Eigen::Vector3d(0.01, 0.01, 0)};
  const ccr::AnyPath<double> any = wp;
  int records = 0;
  Status st[6];
  const Eigen::Vector3d far(5, 0, 0);
  const std::size_t n1 = allocations(solver, ccr::PaperPath<double>{}, q, qdot, start.p, far, records, st);
  q = paper_q0<N>();
  const std::size_t n2 = allocations(solver, any, q, qdot, start.p, far, records, st);
  std::printf("[test_clik] allocations, %s: %zu (paper path), %zu (AnyPath), %d records; statuses %s %s %s %s %s %s\n", name,
              n1, n2, records, ccr::to_string(st[0]), ccr::to_string(st[1]), ccr::to_string(st[2]), ccr::to_string(st[3]),
              ccr::to_string(st[4]), ccr::to_string(st[5]));
  CHECK(n1 == 0);
  CHECK(n2 == 0);
  CHECK(records > 0);
  for (Status s : st) CHECK(s != Status::invalid_input);
  CHECK(q.allFinite());
}

}  // namespace

TEST_CASE("real time: rate, step, solve_to and a run allocate nothing", "[clik][realtime]") {
  std::printf("[test_clik] allocations counted: operator new%s\n",
              ccr_test::malloc_is_counted() ? " and malloc" : " only (malloc not interposed here)");
  check_no_allocation<3, Task::position>("N = 3, position, constant damping", ccr::DampingMode::constant);
  check_no_allocation<ccr::Dynamic, Task::position>("N = Dynamic, position, constant damping", ccr::DampingMode::constant);
  check_no_allocation<3, Task::pose>("N = 3, pose, adaptive damping", ccr::DampingMode::adaptive);
  check_no_allocation<ccr::Dynamic, Task::direction>("N = Dynamic, direction, adaptive damping",
                                                     ccr::DampingMode::adaptive);
  check_no_allocation<ccr::Dynamic, Task::pose>("N = Dynamic, pose, constant damping", ccr::DampingMode::constant);
}

TEST_CASE("float: the solver compiles and tracks the paper path", "[clik][float]") {
  const ccr::RobotSpec<float> spec = ccr::paper_robot<float>();  // s in [0.2, 3] L0, as scenarios/paper.toml
  auto track = [&spec](auto model_tag) {
    using ModelF = decltype(model_tag);
    constexpr int N = ModelF::kSections;
    ModelF model;
    REQUIRE(ccr::make_model(spec, model).status == Status::ok);
    ccr::SolverOptions<float> o;  // dt = 1e-3, lambda = 1e-3, Kp = 10 I
    o.limit_gain = float(kPaperLimitGain);
    o.limit_margin = float(kPaperLimitMargin);
    ccr::ClikSolver<float, N> solver(model, o);
    REQUIRE(solver.setup().status == Status::ok);
    ccr::JointVector<float, N> q(9);
    q << 1.0f, 0.3f, 0.0f, 1.0f, 0.5f, 0.5f, 1.0f, 0.7f, 0.5f;
    float worst = 0;
    bool finite = true, inside = true;
    std::size_t n = 0;
    std::size_t allocated = 0;
    Status st;
    auto sink = [&](const ccr::StepRecord<float, N>& r) {
      ++n;
      finite = finite && r.q.allFinite() && r.e.allFinite() && r.delta.allFinite() && r.speed.allFinite();
      for (int i = 0; i < 3; ++i) inside = inside && r.s[i] >= model.s_min[i] * (1 - 1e-6f) && r.s[i] <= model.s_max[i];
      if (r.t > 0.5f) worst = std::max(worst, r.e.norm());
    };
    const ccr::PaperPath<float> path;
    ccr::ClikRun<float, N, Task::position, ccr::PaperPath<float>> run(solver, path, 0.0f, float(2 * kPi));
    {
      ccr_test::AllocationGuard guard;
      st = run_in_chunks(run, q, sink, true);
      allocated = guard.count();
    }
    std::printf("[test_clik] float, N = %s: run %s, %zu records, max |e| after 0.5 s %.3e m, %zu allocations\n",
                N == ccr::Dynamic ? "Dynamic" : "3", ccr::to_string(st), n, double(worst), allocated);
    CHECK(st != Status::invalid_input);
    CHECK(st != Status::unreachable);
    CHECK(finite);
    CHECK(inside);
    CHECK(allocated == 0);
    // Tolerance 5e-6 m: the double run's floor (8.1e-7 m, same options) plus float round-off
    // (6e-8 m per operation on a 1 m position; the kinematics, Jacobian and solve lose a few
    // hundred ulp). See docs/solver.md, section 11.
    CHECK(worst < 5e-6f);
  };
  track(ccr::Model<float, 3>{});
  track(ccr::Model<float, ccr::Dynamic>{});
}

TEST_CASE("adaptive damping: lambda follows the task's own smallest singular value", "[clik][tasks][adaptive]") {
  // lambda^2 = damping^2 + (1 - (sigma/threshold)^2) damping_max^2 below the threshold, else damping^2.
  // The direction task has 6 rows of rank 5 (z . z_dot = 0): its structural zero singular value is
  // not a singularity and must not switch the damping on.
  std::mt19937 rng = make_rng("adaptive damping");
  const Model3 model = build<3>(paper_spec());
  ccr::SolverOptions<double> o;
  o.damping_mode = ccr::DampingMode::adaptive;
  o.damping = 1e-3;
  o.damping_max = 0.05;
  o.singular_threshold = 0.05;
  const ccr::PaperPath<double> path;
  int checked[3] = {0, 0, 0}, damped[3] = {0, 0, 0};
  for (int trial = 0; trial < 100; ++trial) {
    // Mix ordinary configurations with near-straight ones (small sigma_min of the position rows).
    Joints<3> q = near_q0(rng, 0.5);
    if (trial % 4 == 0)
      for (int i = 0; i < 3; ++i) {
        q[3 * i] *= 0.02;
        q[3 * i + 1] *= 0.02;
      }
    const Frame f = tool_frame(model, q);
    o.target_direction = f.R.col(2);
    o.target_rotation = f.R;
    Eigen::MatrixXd Jx, Jw;
    tip_jacobians(model, q, Jx, Jw);
    Eigen::MatrixXd Jd(6, 9), Jp(6, 9);
    Jd << Jx, -skew(f.R.col(2)) * Jw;
    Jp << Jx, Jw;
    const Eigen::VectorXd sd = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();  // descending
    const Eigen::VectorXd sp = Eigen::JacobiSVD<Eigen::MatrixXd>(Jp).singularValues();
    const double sigma[3] = {sigma_min(Jx), sd[4], sp[5]};  // direction: the 5th, the 6th is structural
    CHECK(sd[5] < 1e-12 * sd[0]);
    auto expected_lambda = [&o](double s) {
      const double r = s / o.singular_threshold;
      return r < 1 ? std::sqrt(o.damping * o.damping + (1 - r * r) * o.damping_max * o.damping_max) : o.damping;
    };
    Joints<3> qdot(9);
    double lambda[3];
    Status st[3];
    {
      ccr::ClikSolver<double, 3, Task::position> s(model, o);
      st[0] = s.rate(path, 0.3, q, qdot);
      lambda[0] = s.damping();
    }
    {
      ccr::ClikSolver<double, 3, Task::direction> s(model, o);
      st[1] = s.rate(path, 0.3, q, qdot);
      lambda[1] = s.damping();
    }
    {
      ccr::ClikSolver<double, 3, Task::pose> s(model, o);
      st[2] = s.rate(path, 0.3, q, qdot);
      lambda[2] = s.damping();
    }
    for (int k = 0; k < 3; ++k) {
      CAPTURE(trial, k, sigma[k], lambda[k]);
      // sigma near the threshold: the eigenvalue route and the SVD may round to either side.
      if (std::abs(sigma[k] - o.singular_threshold) < 1e-9) continue;
      ++checked[k];
      CHECK(lambda[k] == Approx(expected_lambda(sigma[k])).epsilon(1e-6));
      const bool below = sigma[k] < o.singular_threshold;
      damped[k] += below;
      if (below) CHECK(st[k] == Status::near_singular);
      else CHECK(st[k] != Status::near_singular);
    }
  }
  std::printf("[test_clik] adaptive damping: lambda matches the task's sigma_min in %d/%d/%d cases "
              "(position/direction/pose); damped below threshold in %d/%d/%d\n",
              checked[0], checked[1], checked[2], damped[0], damped[1], damped[2]);
}
