// Seeded randomized sweeps: many random configurations per chart and angle
// convention through forward kinematics, Jacobians and cables (finite and mutually
// consistent), and random targets, reachable and not, through the one-shot IK and
// the solver (no NaN, q bounded, a status set).
//
// Counts: CCR_SWEEP_COUNT (configurations per chart and convention, default 1e5)
// and CCR_SWEEP_TARGETS (default 1e3), both scaled by CCR_SWEEP_SCALE (the sanitizer
// stage sets 0.05). Seed: CCR_TEST_SEED (default fixed).

#include <catch2/catch.hpp>

#include <ccr/ccr.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "support/platform.hpp"
#include "support/test_seed.hpp"

namespace {

long env_count(const char* name, long fallback) {
  const char* value = std::getenv(name);
  return ccr_test::scaled_count(value ? std::atol(value) : fallback);
}

unsigned seed() {
  const char* value = std::getenv("CCR_TEST_SEED");
  return value ? static_cast<unsigned>(std::strtoul(value, nullptr, 10)) : 20261213u;
}

/// A random angle regime: exactly straight, 1e-8 from straight, or generic.
double bend(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (rng() % 4) {
    case 0: return 1e-8 * u(rng);
    case 1: return 1e-4 * u(rng);
    default: return 2.5 * u(rng);
  }
}

/// A random configuration of model's chart (valid: s > 0; kappa != 0 in the paper chart).
template <int N>
ccr::JointVector<double, N> random_q(const ccr::Model<double, N>& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int d = ccr::dof_per_section(m.chart);
  ccr::JointVector<double, N> q(m.dof());
  for (int i = 0; i < m.n; ++i) {
    const double beta = bend(rng);
    const double theta = 6.0 * u(rng);
    const double s = m.lengths[i] * (1.0 + 0.5 * u(rng));
    double* qi = q.data() + i * d;
    switch (m.chart) {
      default: break;  // the planar kinds: tests/test_section_kinds.cpp
      case ccr::Chart::paper:
        qi[1] = beta == 0.0 ? 1e-9 : beta;
        qi[0] = qi[1] / s;
        qi[2] = theta;
        break;
      case ccr::Chart::inextensible:
        qi[0] = beta;
        qi[1] = theta;
        break;
      case ccr::Chart::exponential:
      case ccr::Chart::exponential_extensible:
        qi[0] = beta * std::cos(theta);
        qi[1] = beta * std::sin(theta);
        if (m.chart == ccr::Chart::exponential_extensible) qi[2] = s;
        break;
    }
  }
  return q;
}

ccr::RobotSpec<double> sweep_spec(ccr::Chart chart, ccr::AngleConvention angles) {
  ccr::RobotSpec<double> spec;
  spec.lengths = {0.3, 0.5, 0.7};
  spec.chart = chart;
  spec.angles = angles;
  spec.cables = ccr::constant_disk_cables<double>(3, 0.01);
  spec.base_position = ccr::Vec3<double>(0.1, -0.2, 0.05);
  spec.tool_offset = ccr::Vec3<double>(0.0, 0.0, 0.02);
  return spec;
}

}  // namespace

TEST_CASE("sweep: FK, Jacobians and cables are finite and consistent over random configurations", "[sweep]") {
  const long count = env_count("CCR_SWEEP_COUNT", 100000);
  const struct {
    ccr::Chart chart;
    ccr::AngleConvention angles;
  } combos[] = {{ccr::Chart::paper, ccr::AngleConvention::absolute},
                {ccr::Chart::paper, ccr::AngleConvention::relative},
                {ccr::Chart::inextensible, ccr::AngleConvention::absolute},
                {ccr::Chart::inextensible, ccr::AngleConvention::relative},
                {ccr::Chart::exponential, ccr::AngleConvention::absolute},
                {ccr::Chart::exponential_extensible, ccr::AngleConvention::absolute}};
  for (const auto& combo : combos) {
    const std::string name = std::string(ccr::to_string(combo.chart)) + "/" + ccr::to_string(combo.angles);
    ccr::Model<double, 3> fixed;
    ccr::Model<double, ccr::Dynamic> dynamic;
    const ccr::RobotSpec<double> spec = sweep_spec(combo.chart, combo.angles);
    REQUIRE(ccr::make_model(spec, fixed).status == ccr::Status::ok);
    REQUIRE(ccr::make_model(spec, dynamic).status == ccr::Status::ok);
    ccr::KinematicsData<double, 3> kin(fixed), kin_step(fixed);
    ccr::KinematicsData<double, ccr::Dynamic> kin_dyn(dynamic);
    ccr::CableData<double, 3> cables(fixed);
    ccr::TipJacobian<double, 3> J_x(3, fixed.dof()), J_w(3, fixed.dof());
    ccr::TipJacobian<double, ccr::Dynamic> J_x_dyn(3, dynamic.dof()), J_w_dyn(3, dynamic.dof());
    ccr::CableJacobian<double, 3> J_l(fixed.cable_count, fixed.dof());
    std::mt19937 rng(seed());
    std::normal_distribution<double> normal;
    long failures = 0;
    double worst_directional = 0.0, worst_fixed_dynamic = 0.0, worst_bend_sum = 0.0;
    for (long k = 0; k < count; ++k) {
      const ccr::JointVector<double, 3> q = random_q(fixed, rng);
      const ccr::Status st = ccr::forward_kinematics(fixed, kin, q);
      if (st == ccr::Status::invalid_input) {
        ++failures;
        continue;
      }
      ccr::tip_jacobians(fixed, kin, J_x, J_w);
      ccr::cable_lengths(fixed, kin, cables);
      ccr::cable_jacobian(fixed, kin, cables, J_l);
      const bool finite = kin.op_tip.allFinite() && kin.oR_tip.allFinite() && J_x.allFinite() && J_w.allFinite() &&
                          cables.length.allFinite() && cables.delta.allFinite() && cables.delta_bend.allFinite() &&
                          J_l.allFinite();
      if (!finite) {
        ++failures;
        continue;
      }
      // Fixed and Dynamic agree.
      ccr::forward_kinematics(dynamic, kin_dyn, q);
      ccr::tip_jacobians(dynamic, kin_dyn, J_x_dyn, J_w_dyn);
      worst_fixed_dynamic = std::max({worst_fixed_dynamic, (kin_dyn.op_tip - kin.op_tip).cwiseAbs().maxCoeff(),
                                      (J_x_dyn - J_x).cwiseAbs().maxCoeff(), (J_w_dyn - J_w).cwiseAbs().maxCoeff()});
      // J predicts a small step to first order: |x(q + h dq) - x(q) - h J dq| = O(h^2).
      // In the paper chart, kappa and beta near straight are tiny: step them relative to themselves.
      ccr::JointVector<double, 3> dq(fixed.dof());
      const int d = ccr::dof_per_section(fixed.chart);
      for (int c = 0; c < dq.size(); ++c) {
        const bool relative_scale = combo.chart == ccr::Chart::paper && c % d != d - 1;
        dq[c] = normal(rng) * (relative_scale ? std::abs(q[c]) : 1.0);
      }
      const double h = 1e-7;
      ccr::JointVector<double, 3> q_step = q + h * dq;
      if (ccr::forward_kinematics(fixed, kin_step, q_step) != ccr::Status::invalid_input) {
        const ccr::Vec3<double> predicted = kin.op_tip + h * (J_x * dq);
        const double scale = h * (1.0 + (J_x * dq).norm());
        worst_directional = std::max(worst_directional, (kin_step.op_tip - predicted).norm() / scale);
      }
      // Three cables at 120 degrees: their bending-only changes sum to zero (continuous model).
      for (int i = 0; i < 3; ++i) {
        const double sum = cables.delta_bend[3 * i] + cables.delta_bend[3 * i + 1] + cables.delta_bend[3 * i + 2];
        worst_bend_sum = std::max(worst_bend_sum, std::abs(sum));
      }
    }
    INFO(name << ": " << count << " configurations");
    CHECK(failures == 0);
    CHECK(worst_fixed_dynamic <= 1e-12);
    // The directional check is relative to h |J dq|; second-order terms over the step are far below 1e-4.
    CHECK(worst_directional < 1e-4);
    CHECK(worst_bend_sum < 1e-15);
    WARN(name << ": fixed vs dynamic " << worst_fixed_dynamic << ", directional " << worst_directional
              << ", bend sum " << worst_bend_sum);
  }
}

TEST_CASE("sweep: random targets through the one-shot IK and the solver stay finite and bounded", "[sweep]") {
  const long count = env_count("CCR_SWEEP_TARGETS", 1000);
  ccr::RobotSpec<double> spec = ccr::paper_robot<double>();  // s in [0.2, 3] L0
  for (ccr::SectionLimits<double>& l : spec.limits) l.beta_max = 3.0;
  ccr::Model<double, 3> model;
  REQUIRE(ccr::make_model(spec, model).status == ccr::Status::ok);
  ccr::SolverOptions<double> options;
  options.limit_gain = 1.0;
  options.ik_max_iterations = 60;
  ccr::ClikSolver<double, 3> solver(model, options);
  REQUIRE(solver.setup().status == ccr::Status::ok);
  std::mt19937 rng(seed() + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ccr::JointVector<double, 3> q_start(9);
  q_start << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
  long reached = 0, not_reached = 0, bad = 0;
  for (long k = 0; k < count; ++k) {
    // Targets inside and well outside the 1.5 m (at most 4.5 m stretched) workspace.
    const double radius = (k % 2 == 0 ? 1.0 : 6.0) * std::abs(u(rng));
    ccr::Vec3<double> dir = ccr_test::draw3<ccr::Vec3<double>>(u, rng);
    if (dir.norm() < 1e-3) dir = ccr::Vec3<double>::UnitZ();
    const ccr::Vec3<double> target = radius * dir.normalized();
    ccr::JointVector<double, 3> q = q_start;
    const ccr::IkResult<double> ik = ccr::solve_to(solver, target, q);
    const bool finite = q.allFinite() && std::isfinite(ik.error);
    const bool bounded = q.cwiseAbs().maxCoeff() < 1e3;
    if (!finite || !bounded || ik.status == ccr::Status::invalid_input) ++bad;
    if (ik.status == ccr::Status::ok || ik.status == ccr::Status::limit_active) ++reached;
    else ++not_reached;
    // A short solver run toward the same point along a line from the start tip.
    if (k % 10 == 0) {
      ccr::KinematicsData<double, 3> kin(model);
      q = q_start;
      ccr::forward_kinematics(model, kin, q);
      const ccr::LinePath<double> line{kin.op_tip, target, 0.0, 0.2};
      bool records_ok = true;
      const ccr::Status run = ccr::run(solver, 
          line, q, 0.0, 0.3,
          [&](const ccr::StepRecord<double, 3>& r) {
            records_ok = records_ok && r.q.allFinite() && r.x.allFinite() && r.delta.allFinite() &&
                         r.speed.allFinite() && r.accel.allFinite() && r.q.cwiseAbs().maxCoeff() < 1e3;
          },
          10, false);
      if (!records_ok || run == ccr::Status::invalid_input || !q.allFinite()) ++bad;
    }
  }
  INFO(count << " targets: " << reached << " reached, " << not_reached << " not");
  CHECK(bad == 0);
  CHECK(reached > 0);
  CHECK(not_reached > 0);
  WARN(count << " targets: " << reached << " reached, " << not_reached << " unreachable or stalled, " << bad
             << " bad");
}
