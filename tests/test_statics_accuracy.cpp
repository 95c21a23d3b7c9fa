/// \file test_statics_accuracy.cpp
/// The order-0 statics' accuracy (issue 25's budgets) against the independent references of
/// tests/support: the benchmark robot against the Cosserat rod (tensions alone, tip loads,
/// gravity), the convergence as the pieces per section grow, and the planar cantilever against
/// the elastica. Not in the sanitizer build (tests/CMakeLists.txt): the library calls here are
/// test_statics.cpp's, which runs sanitized; these sweeps are the model's numbers, the same at
/// -O1 and -O2, and at full scale they cost minutes under ASan.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cosserat_reference.hpp"
#include "elastica_reference.hpp"
#include "statics_fixtures.hpp"

using namespace ccr_test::statics_fixtures;

namespace {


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
  std::mt19937 rng = ccr_test::make_rng("test_statics_accuracy", "benchmark sweep", seed);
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
  std::printf("[test_statics_accuracy] %s: %zu cases, median %.4f %%, p90 %.4f %%, worst %.4f %% of L\n", what, e.size(),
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
  // Issue 25's budget: median 0.5 %, p90 2 % of the length (two pieces per section, the
  // default; one piece gave 1.97 % / 4.07 %, see the next test for the convergence).
  check_sweep("Cosserat, tip loads", e, missed, 60, 0.005, 0.02);
}

TEST_CASE("statics: more pieces per section converge to the Cosserat rod, as split sections do", "[statics][reference]") {
  namespace cr = ccr_test::cosserat;
  const cr::Robot ref_robot = cr::tdcr_benchmark(0.0);
  std::mt19937 rng = ccr_test::make_rng("test_statics_accuracy", "refinement", 2510);
  std::uniform_real_distribution<double> U(0, 5);
  std::vector<cr::Load> loads;
  std::vector<cr::Solution> refs;
  for (int c = 0; c < 16; ++c) {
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
  REQUIRE(loads.size() >= 12);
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
    std::printf("[test_statics_accuracy] %d pieces of %.3f m per section: worst tip error %.4f %% of L\n", pieces, 0.2 / pieces,
                100 * worst);
    if (pieces > 1) CHECK(worst < previous / 3);  // second order: a quarter per halving
    previous = worst;
    // k pieces per section are k sections of one piece each, sharing the cables (no weight here).
    if (pieces > 1) {
      const std::vector<V3> split = tips(1, pieces);
      for (std::size_t c = 0; c < loads.size(); ++c) CHECK((t[c] - split[c]).norm() < 1e-12);
    }
  }
  // Four pieces per section: the worst case within issue 25's median budget (0.5 % of L).
  CHECK(previous < 0.005);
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
    std::printf("[test_statics_accuracy] elastica, tip force: %zu cases, median %.4f %%, p90 %.4f %%, worst %.4f %% of L\n",
                errors.size(), 100 * quantile(errors, 0.5), 100 * quantile(errors, 0.9), 100 * quantile(errors, 1.0));
    // The Ritz error of constant curvatures under a moment that varies linearly (one piece
    // per section, small deflections: 10/32 of P L^3 / EI instead of 1/3; measured 1.47 %
    // median); two pieces per section (the default) are within issue 25's 0.5 %.
    CHECK(quantile(errors, 0.5) <= 0.005);
  }
}
