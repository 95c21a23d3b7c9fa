// The cable router (ccr/cables.hpp) against references that use no cable formula.
//
// The reference (support/cable_reference.hpp) walks the torsion-free backbone,
// places every hole at p + R [r cos sigma, r sin sigma, 0] and measures the path the
// hole traces: a Richardson-extrapolated fine polyline (continuous model) or the
// spans between m + 1 disks per section (discrete model, optionally thick disks).
// Every comparison records its largest deviation, printed at the end of each test
// case ("[test_cables] ...").
//
// Seeded: std::mt19937 with a fixed seed; the environment variable CCR_TEST_SEED
// overrides it.
#include <catch2/catch.hpp>

#include "ccr/ccr.hpp"
#include "support/alloc_counter.hpp"
#include "support/platform.hpp"
#include "support/test_seed.hpp"
#include "support/cable_reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {

using ccr::AngleConvention;
using ccr::CableModel;
using ccr::Chart;
using ccr::Status;
namespace ref = ccr_test::cable_ref;

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

constexpr unsigned kDefaultSeed = 20240611u;

std::mt19937 make_rng() { return ccr_test::make_rng("test_cables", "random configurations", kDefaultSeed); }

double uniform(std::mt19937& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

/// Largest deviation of one kind of comparison, printed when the test case ends.
struct Deviation {
  std::string what;
  double max = 0.0;
  explicit Deviation(std::string w) : what(std::move(w)) {}
  ~Deviation() { std::printf("[test_cables] %-70s largest deviation %.3e\n", what.c_str(), max); }
  double add(double d) {
    max = std::max(max, std::abs(d));
    return std::abs(d);
  }
};

// ---------------------------------------------------------------------------
// Robots, layouts, length models, configurations.

enum class Layout { paper, constant, varied, explicit4 };

const char* name(Layout l) {
  switch (l) {
    case Layout::paper: return "paper";
    case Layout::constant: return "constant-disks";
    case Layout::varied: return "varied-disks";
    case Layout::explicit4: return "explicit-4-per-section";
  }
  return "?";
}

std::vector<ccr::CableSpec<double>> make_cables(Layout l, int n) {
  switch (l) {
    case Layout::paper: return ccr::paper_cables<double>(n, 0.01);
    case Layout::constant: return ccr::constant_disk_cables<double>(n, 0.012);
    case Layout::varied: {
      std::vector<double> radii;
      for (int j = 0; j < n; ++j) radii.push_back(0.008 + 0.004 * j);
      return ccr::varied_disk_cables<double>(radii);
    }
    case Layout::explicit4: {
      std::vector<ccr::CableSpec<double>> c;
      for (int j = 1; j <= n; ++j)
        for (int k = 0; k < 4; ++k) c.push_back({j, 0.008 + 0.003 * j, 0.3 * j + 0.5 * kPi * k + 0.1 * k * k});
      return c;
    }
  }
  return {};
}

struct LengthModel {
  CableModel model;
  int gaps;
  double thickness;
  std::string label() const {
    if (model == CableModel::continuous) return "continuous";
    return "discrete m=" + std::to_string(gaps) + (thickness > 0 ? " t=" + std::to_string(thickness) : " t=0");
  }
};

const std::vector<LengthModel> kLengthModels = {
    {CableModel::continuous, 10, 0.0}, {CableModel::discrete, 1, 0.0},    {CableModel::discrete, 4, 0.0},
    {CableModel::discrete, 10, 0.0},   {CableModel::discrete, 10, 0.004}, {CableModel::discrete, 3, 0.02},
};

std::vector<double> lengths_for(int n) {
  const std::vector<double> all = {0.3, 0.5, 0.7, 0.4, 0.25};
  return std::vector<double>(all.begin(), all.begin() + n);
}

ccr::RobotSpec<double> make_spec(Chart chart, AngleConvention angles, Layout layout, const LengthModel& lm, int n) {
  ccr::RobotSpec<double> spec;
  spec.lengths = lengths_for(n);
  spec.chart = chart;
  spec.angles = angles;
  spec.cables = make_cables(layout, n);
  spec.shared_holes = layout == Layout::paper;
  spec.cable_model = lm.model;
  spec.disk_gaps = lm.gaps;
  spec.disk_thickness = lm.thickness;
  return spec;
}

std::vector<ref::Hole> holes_of(const ccr::RobotSpec<double>& spec) {
  std::vector<ref::Hole> h;
  for (const auto& c : spec.cables) h.push_back({c.section, c.radius, c.angle});
  return h;
}

template <int N>
struct Robot {
  ccr::RobotSpec<double> spec;
  ccr::Model<double, N> model;
  std::optional<ccr::KinematicsData<double, N>> kin;
  std::optional<ccr::CableData<double, N>> cd;

  explicit Robot(const ccr::RobotSpec<double>& s) : spec(s) {
    const ccr::BuildResult b = ccr::make_model(spec, model);
    INFO(b.message);
    REQUIRE(b.status == Status::ok);
    kin.emplace(model);
    cd.emplace(model);
  }
  /// forward_kinematics then cable_lengths.
  Status eval(const Eigen::VectorXd& q) {
    const Status s = ccr::forward_kinematics(model, *kin, q);
    if (s == Status::invalid_input) return s;
    return ccr::cable_lengths(model, *kin, *cd);
  }
  Eigen::VectorXd lengths() const { return cd->length; }
};

enum class Regime { straight, near_straight, random, mixed };

const char* name(Regime r) {
  switch (r) {
    case Regime::straight: return "straight";
    case Regime::near_straight: return "1e-8 from straight";
    case Regime::random: return "random";
    case Regime::mixed: return "random, section 2 straight";
  }
  return "?";
}

/// A configuration in the chart's own variables (theta as given: absolute or relative
/// increments, both drawn in [-pi, pi]). Straight: beta = 0 and s = L0 (not for the
/// paper chart, which has no straight configuration). Near straight: beta = 1e-8.
Eigen::VectorXd make_q(Chart chart, Regime regime, const std::vector<double>& L0, std::mt19937& g) {
  const int n = static_cast<int>(L0.size());
  const int d = ccr::dof_per_section(chart);
  Eigen::VectorXd q(n * d);
  for (int i = 0; i < n; ++i) {
    const double L = L0[static_cast<std::size_t>(i)];
    double beta = uniform(g, 0.05, 2.5);
    double s = uniform(g, 0.6, 1.4) * L;
    const double theta = uniform(g, -kPi, kPi);
    if (regime == Regime::straight || (regime == Regime::mixed && i == 1 && chart != Chart::paper)) {
      beta = 0.0;
      s = L;
    } else if (regime == Regime::near_straight || (regime == Regime::mixed && i == 1)) {
      beta = 1e-8;
    } else if (uniform(g, 0.0, 1.0) < 0.25) {
      beta = -beta;  // bent the other way: the same shape as (|beta|, theta + pi)
    }
    switch (chart) {
      default: break;  // the planar kinds: tests/test_section_kinds.cpp
      case Chart::paper: q.segment(3 * i, 3) << beta / s, beta, theta; break;
      case Chart::inextensible: q.segment(2 * i, 2) << beta, theta; break;
      case Chart::exponential: q.segment(2 * i, 2) << beta * std::cos(theta), beta * std::sin(theta); break;
      case Chart::exponential_extensible:
        q.segment(3 * i, 3) << beta * std::cos(theta), beta * std::sin(theta), s;
        break;
    }
  }
  return q;
}

struct ChartConv {
  Chart chart;
  AngleConvention angles;
};

const std::vector<ChartConv> kChartConvs = {
    {Chart::paper, AngleConvention::absolute},        {Chart::paper, AngleConvention::relative},
    {Chart::inextensible, AngleConvention::absolute}, {Chart::inextensible, AngleConvention::relative},
    {Chart::exponential, AngleConvention::absolute},  {Chart::exponential_extensible, AngleConvention::absolute},
};

std::string label(const ChartConv& cc) {
  return std::string(ccr::to_string(cc.chart)) + "/" + ccr::to_string(cc.angles);
}

/// The reference for the spec at q.
std::vector<ref::CableRef> reference(const ccr::RobotSpec<double>& spec, const Eigen::VectorXd& q) {
  const std::vector<ref::Natural> xs = ref::natural_coordinates(spec.chart, spec.angles, q, spec.lengths);
  const int m = spec.cable_model == CableModel::continuous ? 0 : spec.disk_gaps;
  return ref::cable_reference(xs, spec.lengths, holes_of(spec), m, spec.disk_thickness);
}

/// Compares ccr's three outputs with the reference; returns the largest deviation.
template <int N>
double compare(Robot<N>& robot, const Eigen::VectorXd& q, const std::vector<ref::CableRef>& r) {
  const Status st = robot.eval(q);
  REQUIRE(st != Status::invalid_input);
  double worst = 0.0;
  for (int j = 0; j < robot.model.cable_count; ++j) {
    const ref::CableRef& c = r[static_cast<std::size_t>(j)];
    worst = std::max({worst, std::abs(robot.cd->length[j] - c.length), std::abs(robot.cd->delta[j] - c.delta),
                      std::abs(robot.cd->delta_bend[j] - c.delta_bend)});
  }
  return worst;
}

// ---------------------------------------------------------------------------
// Eq. (23) of the paper, written literally: cable k (1, 2, 3) of section j,
//   Delta L_j1 = r sum_{i<=j} beta_i cos(theta_i),
//   Delta L_j2 = r sum_{i<=j} beta_i cos(theta_i - 2 pi / 3),
//   Delta L_j3 = r sum_{i<=j} beta_i cos(theta_i + 2 pi / 3).
double eq23(double r, const std::vector<double>& beta, const std::vector<double>& theta, int section, int cable) {
  double sum = 0.0;
  for (int i = 0; i < section; ++i) {
    const double b = beta[static_cast<std::size_t>(i)], t = theta[static_cast<std::size_t>(i)];
    if (cable == 1) sum += r * b * std::cos(t);
    if (cable == 2) sum += r * b * std::cos(t - 2.0 * kPi / 3.0);
    if (cable == 3) sum += r * b * std::cos(t + 2.0 * kPi / 3.0);
  }
  return sum;
}

/// beta and theta (as written in q) of a theta chart.
void beta_theta(Chart chart, const Eigen::VectorXd& q, int n, std::vector<double>& beta, std::vector<double>& theta) {
  const int d = ccr::dof_per_section(chart);
  const int b = chart == Chart::paper ? 1 : 0;
  beta.assign(static_cast<std::size_t>(n), 0.0);
  theta.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    beta[static_cast<std::size_t>(i)] = q[i * d + b];
    theta[static_cast<std::size_t>(i)] = q[i * d + b + 1];
  }
}

}  // namespace

// ===========================================================================
TEST_CASE("reference: converges and its backbone matches the chain", "[cables][reference]") {
  std::mt19937 g = make_rng();
  Deviation conv("reference: K=1000 vs K=2000 Richardson (m)");
  Deviation tip("reference: backbone tip vs ccr forward_kinematics tip (m)");
  Deviation arc("reference: r->0 hole path vs arc length s (m)");
  for (const ChartConv& cc : kChartConvs) {
    for (int trial = 0; trial < 3; ++trial) {
      const ccr::RobotSpec<double> spec =
          make_spec(cc.chart, cc.angles, Layout::explicit4, kLengthModels[0], 3);
      Robot<ccr::Dynamic> robot(spec);
      const Eigen::VectorXd q = make_q(cc.chart, Regime::random, spec.lengths, g);
      const auto xs = ref::natural_coordinates(cc.chart, cc.angles, q, spec.lengths);
      const auto fine = ref::cable_reference(xs, spec.lengths, holes_of(spec), 0, 0.0, 2000);
      const auto coarse = ref::cable_reference(xs, spec.lengths, holes_of(spec), 0, 0.0, 1000);
      for (std::size_t j = 0; j < fine.size(); ++j) CHECK(conv.add(fine[j].length - coarse[j].length) < 1e-11);
      REQUIRE(robot.eval(q) != Status::invalid_input);
      const ref::Backbone bb = ref::build_backbone(xs, 8);
      CHECK(tip.add((bb.tip().p - robot.kin->tip_position()).cwiseAbs().maxCoeff()) < 1e-12);
      CHECK((bb.tip().R - robot.kin->tip_rotation()).cwiseAbs().maxCoeff() < 1e-12);
      // A hole on the backbone traces the backbone: its length is the arc length.
      const ref::Backbone bbf = ref::build_backbone(xs, 2000);
      double s_total = 0.0;
      for (const auto& x : xs) s_total += x.s;
      CHECK(arc.add(ref::continuous_length(bbf, {3, 0.0, 0.0}) - s_total) < 1e-12);
    }
  }
}

// ===========================================================================
TEST_CASE("cable_lengths match the geometric reference: charts, conventions, layouts, models, regimes",
          "[cables][reference]") {
  std::mt19937 g = make_rng();
  const Layout layouts[] = {Layout::paper, Layout::constant, Layout::varied, Layout::explicit4};
  const Regime regimes[] = {Regime::straight, Regime::near_straight, Regime::random, Regime::mixed};
  for (const LengthModel& lm : kLengthModels) {
    Deviation dev("lengths vs reference, " + lm.label() + " (m)");
    for (const ChartConv& cc : kChartConvs) {
      for (Layout layout : layouts) {
        const ccr::RobotSpec<double> spec = make_spec(cc.chart, cc.angles, layout, lm, 3);
        Robot<3> fixed(spec);
        Robot<ccr::Dynamic> dyn(spec);
        for (Regime regime : regimes) {
          if (cc.chart == Chart::paper && regime == Regime::straight) continue;  // not in the paper chart
          // The fine geometric reference is the cost: scaled by CCR_SWEEP_SCALE (platform.hpp).
          const long trials = ccr_test::scaled_count(regime == Regime::random ? 4 : (regime == Regime::straight ? 1 : 2));
          for (long trial = 0; trial < trials; ++trial) {
            const Eigen::VectorXd q = make_q(cc.chart, regime, spec.lengths, g);
            const auto r = reference(spec, q);
            INFO(label(cc) << ", " << name(layout) << ", " << lm.label() << ", " << name(regime) << ", q = "
                           << q.transpose());
            CHECK(dev.add(compare(fixed, q, r)) < 1e-9);
            CHECK(dev.add(compare(dyn, q, r)) < 1e-9);
            // Fixed N and Dynamic agree.
            CHECK((fixed.cd->length - dyn.cd->length).cwiseAbs().maxCoeff() <= 1e-15);
            if (regime == Regime::straight) {
              // Exactly straight at L0: every change is exactly zero.
              for (int j = 0; j < fixed.model.cable_count; ++j) {
                CHECK(fixed.cd->delta[j] == 0.0);
                CHECK(fixed.cd->delta_bend[j] == 0.0);
                CHECK(dyn.cd->delta[j] == 0.0);
                CHECK(dyn.cd->delta_bend[j] == 0.0);
              }
            }
          }
        }
      }
    }
  }
}

TEST_CASE("cable_lengths match the reference with one and five sections", "[cables][reference]") {
  std::mt19937 g = make_rng();
  const LengthModel models[] = {kLengthModels[0], kLengthModels[4]};
  for (int n : {1, 5}) {
    Deviation dev("lengths vs reference, n = " + std::to_string(n) + " (m)");
    for (const LengthModel& lm : models)
      for (const ChartConv& cc : kChartConvs)
        for (Layout layout : {Layout::paper, Layout::constant, Layout::explicit4}) {
          const ccr::RobotSpec<double> spec = make_spec(cc.chart, cc.angles, layout, lm, n);
          Robot<ccr::Dynamic> dyn(spec);
          for (Regime regime : {Regime::straight, Regime::random, Regime::mixed}) {
            if (cc.chart == Chart::paper && regime == Regime::straight) continue;
            if (n == 1 && regime == Regime::mixed) continue;
            const Eigen::VectorXd q = make_q(cc.chart, regime, spec.lengths, g);
            INFO(label(cc) << ", " << name(layout) << ", " << lm.label() << ", " << name(regime));
            CHECK(dev.add(compare(dyn, q, reference(spec, q))) < 1e-9);
            if (regime == Regime::straight)
              for (int j = 0; j < dyn.model.cable_count; ++j) {
                INFO("cable " << j + 1 << " of section " << dyn.model.cable_section[j] + 1);
                CHECK(dyn.cd->delta[j] == 0.0);
                CHECK(dyn.cd->delta_bend[j] == 0.0);
              }
          }
        }
  }
}

TEST_CASE("absolute and relative angles describe the same cables", "[cables][reference]") {
  std::mt19937 g = make_rng();
  Deviation dev("relative q vs its prefix-summed absolute q, lengths (m)");
  for (Chart chart : {Chart::paper, Chart::inextensible})
    for (const LengthModel& lm : {kLengthModels[0], kLengthModels[5]}) {
      Robot<3> rel(make_spec(chart, AngleConvention::relative, Layout::constant, lm, 3));
      Robot<3> abs_(make_spec(chart, AngleConvention::absolute, Layout::constant, lm, 3));
      for (int trial = 0; trial < 10; ++trial) {
        const Eigen::VectorXd q = make_q(chart, Regime::random, rel.spec.lengths, g);
        Eigen::VectorXd qa = q;
        const int d = ccr::dof_per_section(chart);
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) {
          sum += q[i * d + d - 1];
          qa[i * d + d - 1] = sum;
        }
        REQUIRE(rel.eval(q) != Status::invalid_input);
        REQUIRE(abs_.eval(qa) != Status::invalid_input);
        CHECK(dev.add((rel.cd->length - abs_.cd->length).cwiseAbs().maxCoeff()) < 1e-14);
      }
    }
}

// ===========================================================================
TEST_CASE("eq. (23) literally: absolute angles match, raw relative angles describe no routing", "[cables][eq23]") {
  std::mt19937 g = make_rng();
  Deviation abs_dev("eq. (23) with absolute angles vs ccr delta_bend (m)");
  Deviation abs_ref("eq. (23) with absolute angles vs reference delta_bend (m)");
  Deviation pre_dev("eq. (23) with prefix sums Theta_i vs reference delta_bend (m)");
  Deviation pre_ccr("eq. (23) with prefix sums Theta_i vs ccr delta_bend, relative (m)");
  double smallest_raw_gap = 1e300;  // smallest (over configurations) largest (over cables) raw error
  for (Chart chart : {Chart::paper, Chart::inextensible}) {
    Robot<3> absolute(make_spec(chart, AngleConvention::absolute, Layout::paper, kLengthModels[0], 3));
    Robot<3> relative(make_spec(chart, AngleConvention::relative, Layout::paper, kLengthModels[0], 3));
    for (int trial = 0; trial < 20; ++trial) {
      // Generic: |beta_i| >= 0.5 rad and |theta_1| >= 0.3 rad, so that the raw relative angle
      // of section 2 differs from Theta_2 (its cables then err by >= r beta_2 2 sin(0.15) sin(60 deg)).
      Eigen::VectorXd q = make_q(chart, Regime::random, absolute.spec.lengths, g);
      const int d = ccr::dof_per_section(chart);
      const int b = chart == Chart::paper ? 1 : 0;
      for (int i = 0; i < 3; ++i) {
        const double beta_i = (uniform(g, 0, 1) < 0.25 ? -1.0 : 1.0) * uniform(g, 0.5, 2.5);
        if (chart == Chart::paper) q[3 * i] *= beta_i / q[3 * i + 1];  // keep s = beta / kappa
        q[i * d + b] = beta_i;
      }
      q[b + 1] = (uniform(g, 0, 1) < 0.5 ? -1.0 : 1.0) * uniform(g, 0.3, kPi);
      std::vector<double> beta, theta;
      beta_theta(chart, q, 3, beta, theta);

      // Absolute angles: eq. (23) is the physical routing.
      REQUIRE(absolute.eval(q) != Status::invalid_input);
      const auto ra = reference(absolute.spec, q);
      for (int j = 0; j < 9; ++j) {
        const double e = eq23(0.01, beta, theta, j / 3 + 1, j % 3 + 1);
        CHECK(abs_dev.add(e - absolute.cd->delta_bend[j]) < 1e-12);
        CHECK(abs_ref.add(e - ra[static_cast<std::size_t>(j)].delta_bend) < 1e-9);
      }

      // Relative angles: the same numbers q are increments.
      REQUIRE(relative.eval(q) != Status::invalid_input);
      const auto rr = reference(relative.spec, q);
      std::vector<double> Theta(3);
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) Theta[static_cast<std::size_t>(i)] = sum += theta[static_cast<std::size_t>(i)];
      double raw_gap = 0.0;
      for (int j = 0; j < 9; ++j) {
        const double geometric = rr[static_cast<std::size_t>(j)].delta_bend;
        const double raw = eq23(0.01, beta, theta, j / 3 + 1, j % 3 + 1);
        const double prefixed = eq23(0.01, beta, Theta, j / 3 + 1, j % 3 + 1);
        raw_gap = std::max(raw_gap, std::abs(raw - geometric));
        CHECK(pre_dev.add(prefixed - geometric) < 1e-9);
        CHECK(pre_ccr.add(prefixed - relative.cd->delta_bend[j]) < 1e-12);
      }
      INFO("q = " << q.transpose());
      CHECK(raw_gap > 1e-4);
      smallest_raw_gap = std::min(smallest_raw_gap, raw_gap);
    }
  }
  std::printf("[test_cables] eq. (23) on raw relative angles vs reference: the smallest (over configurations) "
              "largest error is %.3e m\n",
              smallest_raw_gap);
}

TEST_CASE("three cables at 120 degrees: delta_bend sums to zero, delta sees the arc length", "[cables]") {
  std::mt19937 g = make_rng();
  Deviation sum_dev("sum of the three delta_bend of a section (m)");
  Deviation eq_dev("delta - delta_bend at s = L0 (m)");
  Deviation arc_dev("delta - delta_bend - sum (L0 - s) (m)");
  for (Layout layout : {Layout::paper, Layout::constant, Layout::varied})
    for (const ChartConv& cc : kChartConvs) {
      Robot<3> robot(make_spec(cc.chart, cc.angles, layout, kLengthModels[0], 3));
      for (int trial = 0; trial < 6; ++trial) {
        // With s = L0 (the paper chart: kappa = beta / L0).
        Eigen::VectorXd q = make_q(cc.chart, Regime::random, robot.spec.lengths, g);
        if (cc.chart == Chart::paper)
          for (int i = 0; i < 3; ++i) q[3 * i] = q[3 * i + 1] / robot.spec.lengths[static_cast<std::size_t>(i)];
        if (cc.chart == Chart::exponential_extensible)
          for (int i = 0; i < 3; ++i) q[3 * i + 2] = robot.spec.lengths[static_cast<std::size_t>(i)];
        REQUIRE(robot.eval(q) != Status::invalid_input);
        for (int j = 0; j < 9; ++j) CHECK(eq_dev.add(robot.cd->delta[j] - robot.cd->delta_bend[j]) < 1e-15);
        for (int i = 0; i < 3; ++i)
          CHECK(sum_dev.add(robot.cd->delta_bend.segment(3 * i, 3).sum()) < 1e-15);
        if (!ccr::is_extensible(cc.chart)) continue;
        // Arc lengths away from L0: delta and delta_bend differ by sum (L0 - s).
        q = make_q(cc.chart, Regime::random, robot.spec.lengths, g);
        for (int i = 0; i < 3; ++i) {  // s_i = (1.05 ... 1.4) L0_i
          const double s_i = uniform(g, 1.05, 1.4) * robot.spec.lengths[static_cast<std::size_t>(i)];
          if (cc.chart == Chart::paper) q[3 * i] = q[3 * i + 1] / s_i;
          if (cc.chart == Chart::exponential_extensible) q[3 * i + 2] = s_i;
        }
        REQUIRE(robot.eval(q) != Status::invalid_input);
        const auto xs = ref::natural_coordinates(cc.chart, cc.angles, q, robot.spec.lengths);
        for (int j = 0; j < 9; ++j) {
          double expected = 0.0;
          for (int i = 0; i <= j / 3; ++i)
            expected += robot.spec.lengths[static_cast<std::size_t>(i)] - xs[static_cast<std::size_t>(i)].s;
          CHECK(expected < -0.01);
          CHECK(arc_dev.add(robot.cd->delta[j] - robot.cd->delta_bend[j] - expected) < 1e-14);
        }
        for (int i = 0; i < 3; ++i) CHECK(sum_dev.add(robot.cd->delta_bend.segment(3 * i, 3).sum()) < 1e-15);
      }
    }
}

// ===========================================================================
namespace {

/// Central-difference step of joint variable c (section-local column col).
double fd_step(Chart chart, int col, double value, double L0) {
  if (chart == Chart::paper && col <= 1) return 1e-6 * std::abs(value);  // kappa, beta: stay in the chart
  if (ccr::is_extensible(chart) && chart == Chart::exponential_extensible && col == 2) return 1e-6 * L0;
  return 1e-6;
}

/// Checks J_l_q against central differences of length. Tolerance per entry:
/// 1e-7 |J| + 50 eps max(L) / h (truncation + the rounding floor of the difference).
/// used: largest error / tolerance; rel: largest error / |J| over entries well above the floor.
template <int N>
void check_jacobian(Robot<N>& robot, const Eigen::VectorXd& q, Deviation& used, Deviation& rel) {
  REQUIRE(robot.eval(q) != Status::invalid_input);
  const int m = robot.model.dof(), nc = robot.model.cable_count, d = ccr::dof_per_section(robot.model.chart);
  Eigen::MatrixXd J(nc, m);
  REQUIRE(ccr::cable_jacobian(robot.model, *robot.kin, *robot.cd, J) != Status::invalid_input);
  // Lower block-triangular: exactly zero beyond the cable's own section.
  for (int j = 0; j < nc; ++j)
    for (int c = (robot.model.cable_section[j] + 1) * d; c < m; ++c) CHECK(J(j, c) == 0.0);
  const double Lmax = robot.cd->length.cwiseAbs().maxCoeff();
  for (int c = 0; c < m; ++c) {
    const double h = fd_step(robot.model.chart, c % d, q[c], robot.spec.lengths[static_cast<std::size_t>(c / d)]);
    Eigen::VectorXd qp = q, qm = q;
    qp[c] += h;
    qm[c] -= h;
    REQUIRE(robot.eval(qp) != Status::invalid_input);
    const Eigen::VectorXd lp = robot.lengths();
    REQUIRE(robot.eval(qm) != Status::invalid_input);
    const Eigen::VectorXd lm = robot.lengths();
    const Eigen::VectorXd fd = (lp - lm) / (2.0 * h);
    const double floor = 50.0 * kEps * Lmax / h;
    for (int j = 0; j < nc; ++j) {
      const double err = std::abs(J(j, c) - fd[j]);
      const double tol = 1e-7 * std::abs(J(j, c)) + floor;
      INFO("column " << c << ", cable " << j << ": J = " << J(j, c) << ", fd = " << fd[j] << ", q = " << q.transpose());
      CHECK(err <= tol);
      used.add(err / tol);
      if (std::abs(J(j, c)) > 1e7 * floor) rel.add(err / std::abs(J(j, c)));
    }
  }
  REQUIRE(robot.eval(q) != Status::invalid_input);
}

}  // namespace

TEST_CASE("cable_jacobian against central differences: every chart, convention, length model, regime",
          "[cables][jacobian]") {
  std::mt19937 g = make_rng();
  Deviation dev("J_l_q vs central differences: error / tolerance");
  Deviation rel("J_l_q vs central differences: error / |J| where |J| > 1e7 rounding floor");
  const LengthModel models[] = {kLengthModels[0], {CableModel::discrete, 5, 0.01}, kLengthModels[1]};
  for (const LengthModel& lm : models)
    for (const ChartConv& cc : kChartConvs)
      for (Layout layout : {Layout::paper, Layout::explicit4}) {
        Robot<ccr::Dynamic> robot(make_spec(cc.chart, cc.angles, layout, lm, 3));
        for (Regime regime : {Regime::straight, Regime::near_straight, Regime::random, Regime::mixed}) {
          if (cc.chart == Chart::paper && regime == Regime::straight) continue;
          const int trials = regime == Regime::random ? 3 : 1;
          for (int t = 0; t < trials; ++t) {
            INFO(label(cc) << ", " << name(layout) << ", " << lm.label() << ", " << name(regime));
            check_jacobian(robot, make_q(cc.chart, regime, robot.spec.lengths, g), dev, rel);
          }
        }
      }
}

TEST_CASE("cable_length_rates and cable_jacobian_transpose_times equal the products with J_l_q",
          "[cables][jacobian]") {
  std::mt19937 g = make_rng();
  Deviation rates_dev("rates vs J qdot, relative to sum_c max_j |J_jc| |qdot_c|");
  Deviation tr_dev("J^T y product vs J^T y, relative to max_j |J_jc| sum_j |y_j|");
  Deviation perm_dev("lengths, unsorted vs sorted cable order (m)");
  const LengthModel models[] = {kLengthModels[0], {CableModel::discrete, 5, 0.01}};
  for (const LengthModel& lm : models)
    for (const ChartConv& cc : kChartConvs)
      for (Layout layout : {Layout::paper, Layout::explicit4, Layout::varied})
        for (bool shuffled : {false, true}) {
          ccr::RobotSpec<double> spec = make_spec(cc.chart, cc.angles, layout, lm, 3);
          std::vector<int> order(spec.cables.size());
          for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
          if (shuffled) {
            // Sections out of order, e.g. 3, 1, 2, 1, 3, ...
            std::shuffle(order.begin(), order.end(), g);
            std::vector<ccr::CableSpec<double>> c;
            for (int k : order) c.push_back(spec.cables[static_cast<std::size_t>(k)]);
            spec.cables = c;
          }
          Robot<3> robot(spec);
          Robot<ccr::Dynamic> sorted(make_spec(cc.chart, cc.angles, layout, lm, 3));
          const int m = robot.model.dof(), nc = robot.model.cable_count;
          for (Regime regime : {Regime::near_straight, Regime::random, Regime::mixed}) {
            const Eigen::VectorXd q = make_q(cc.chart, regime, spec.lengths, g);
            REQUIRE(robot.eval(q) != Status::invalid_input);
            REQUIRE(sorted.eval(q) != Status::invalid_input);
            for (int j = 0; j < nc; ++j)
              CHECK(perm_dev.add(robot.cd->length[j] - sorted.cd->length[order[static_cast<std::size_t>(j)]]) <=
                    1e-15);
            Eigen::MatrixXd J(nc, m);
            REQUIRE(ccr::cable_jacobian(robot.model, *robot.kin, *robot.cd, J) != Status::invalid_input);
            Eigen::VectorXd qdot(m), y(nc), rates(nc), jty(m);
            for (int c = 0; c < m; ++c) qdot[c] = uniform(g, -1, 1);
            for (int j = 0; j < nc; ++j) y[j] = uniform(g, -1, 1);
            REQUIRE(ccr::cable_length_rates(robot.model, *robot.kin, *robot.cd, qdot, rates) != Status::invalid_input);
            REQUIRE(ccr::cable_jacobian_transpose_times(robot.model, *robot.kin, *robot.cd, y, jty) !=
                    Status::invalid_input);
            const Eigen::VectorXd Jq = J * qdot, Jty = J.transpose() * y;
            // Relative to the column norms of J (rounding of the prefix sums is relative to the
            // size of the partial products, not to the possibly cancelling result).
            const Eigen::VectorXd colmax = J.cwiseAbs().colwise().maxCoeff().transpose();
            const Eigen::VectorXd scale_r =
                Eigen::VectorXd::Constant(nc, colmax.cwiseProduct(qdot.cwiseAbs()).sum());
            const Eigen::VectorXd scale_t = colmax * y.cwiseAbs().sum();
            INFO(label(cc) << ", " << name(layout) << ", " << lm.label() << ", " << name(regime)
                           << (shuffled ? ", shuffled" : ""));
            for (int j = 0; j < nc; ++j)
              CHECK(rates_dev.add((rates[j] - Jq[j]) / std::max(scale_r[j], 1e-300)) <= 1e-14);
            for (int c = 0; c < m; ++c)
              CHECK(tr_dev.add((jty[c] - Jty[c]) / std::max(scale_t[c], 1e-300)) <= 1e-14);
          }
        }
}

// ===========================================================================
TEST_CASE("configuration_from_cables: round trip, same shape, arc lengths recovered", "[cables][inverse]") {
  std::mt19937 g = make_rng();
  Deviation ddev("inverse round trip: delta' - delta (m)");
  Deviation tdev("inverse round trip: tip' - tip (m)");
  Deviation sdev("inverse round trip: recovered arc length (m)");
  const LengthModel models[] = {kLengthModels[0], kLengthModels[3], {CableModel::discrete, 5, 0.01}, kLengthModels[1]};
  for (const LengthModel& lm : models)
    for (const ChartConv& cc : kChartConvs)
      for (Layout layout : {Layout::paper, Layout::constant, Layout::varied})
        for (bool shuffled : {false, true}) {
          ccr::RobotSpec<double> spec = make_spec(cc.chart, cc.angles, layout, lm, 3);
          if (shuffled) std::shuffle(spec.cables.begin(), spec.cables.end(), g);
          Robot<3> robot(spec);
          Robot<3> back(spec);
          for (Regime regime : {Regime::random, Regime::mixed}) {
            if (regime == Regime::mixed && cc.chart == Chart::paper) continue;  // no straight paper section
            for (int trial = 0; trial < 3; ++trial) {
              const Eigen::VectorXd q = make_q(cc.chart, regime, spec.lengths, g);
              INFO(label(cc) << ", " << name(layout) << ", " << lm.label() << ", " << name(regime)
                             << (shuffled ? ", shuffled" : "") << ", q = " << q.transpose());
              REQUIRE(robot.eval(q) != Status::invalid_input);
              Eigen::VectorXd q2(robot.model.dof());
              ccr::SectionVector<double, 3> arcs;
              const Status st = ccr::configuration_from_cables(robot.model, robot.cd->delta, q2, &arcs);
              INFO("status " << ccr::to_string(st) << ", q' = " << q2.transpose());
              if (regime == Regime::mixed && ccr::has_theta(cc.chart))
                CHECK(st == Status::near_singular);
              else
                CHECK(st == Status::ok);
              REQUIRE(back.eval(q2) != Status::invalid_input);
              CHECK(ddev.add((back.cd->delta - robot.cd->delta).cwiseAbs().maxCoeff()) < 1e-12);
              CHECK(tdev.add((back.kin->tip_position() - robot.kin->tip_position()).cwiseAbs().maxCoeff()) < 1e-12);
              const auto xs = ref::natural_coordinates(cc.chart, cc.angles, q, spec.lengths);
              const auto xs2 = ref::natural_coordinates(cc.chart, cc.angles, q2, spec.lengths);
              for (int i = 0; i < 3; ++i) {
                CHECK(sdev.add(arcs[i] - xs[static_cast<std::size_t>(i)].s) < 1e-12);
                CHECK(sdev.add(xs2[static_cast<std::size_t>(i)].s - xs[static_cast<std::size_t>(i)].s) < 1e-12);
              }
            }
          }
        }
}

TEST_CASE("configuration_from_cables: rejections and the straight paper section", "[cables][inverse]") {
  SECTION("a layout without exactly three cables per section") {
    Robot<3> four(make_spec(Chart::paper, AngleConvention::absolute, Layout::explicit4, kLengthModels[0], 3));
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(four.model.cable_count), q(9);
    CHECK(ccr::configuration_from_cables(four.model, delta, q) == Status::invalid_input);
    ccr::RobotSpec<double> spec = make_spec(Chart::paper, AngleConvention::absolute, Layout::varied, kLengthModels[0], 3);
    spec.cables.pop_back();  // section 3 has two
    Robot<3> two(spec);
    Eigen::VectorXd d8 = Eigen::VectorXd::Zero(8);
    CHECK(ccr::configuration_from_cables(two.model, d8, q) == Status::invalid_input);
    spec.cables.push_back({1, 0.02, 1.0});  // section 1 has four, section 2 four, section 3 two
    spec.cables.push_back({2, 0.02, 2.0});
    Robot<3> mixed(spec);
    Eigen::VectorXd d10 = Eigen::VectorXd::Zero(10);
    CHECK(ccr::configuration_from_cables(mixed.model, d10, q) == Status::invalid_input);
  }
  SECTION("NaN and wrong sizes") {
    Robot<ccr::Dynamic> robot(
        make_spec(Chart::inextensible, AngleConvention::relative, Layout::constant, kLengthModels[0], 3));
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(9), q(6);
    CHECK(ccr::configuration_from_cables(robot.model, delta, q) == Status::near_singular);
    delta[4] = std::numeric_limits<double>::quiet_NaN();
    CHECK(ccr::configuration_from_cables(robot.model, delta, q) == Status::invalid_input);
    delta[4] = std::numeric_limits<double>::infinity();
    CHECK(ccr::configuration_from_cables(robot.model, delta, q) == Status::invalid_input);
    Eigen::VectorXd d8 = Eigen::VectorXd::Zero(8), q7(7);
    CHECK(ccr::configuration_from_cables(robot.model, d8, q) == Status::invalid_input);
    CHECK(ccr::configuration_from_cables(robot.model, Eigen::VectorXd::Zero(9), q7) == Status::invalid_input);
  }
  SECTION("a straight section in the paper chart: near_singular and a q forward_kinematics accepts") {
    std::mt19937 g = make_rng();
    for (Layout layout : {Layout::paper, Layout::constant}) {
      // Changes of a robot whose section 2 is straight (inextensible chart: arc lengths at L0).
      Robot<3> source(make_spec(Chart::inextensible, AngleConvention::relative, layout, kLengthModels[0], 3));
      Robot<3> paper(make_spec(Chart::paper, AngleConvention::relative, layout, kLengthModels[0], 3));
      const Eigen::VectorXd q = make_q(Chart::inextensible, Regime::mixed, source.spec.lengths, g);
      REQUIRE(source.eval(q) != Status::invalid_input);
      Eigen::VectorXd qp(9);
      CHECK(ccr::configuration_from_cables(paper.model, source.cd->delta, qp) == Status::near_singular);
      // Accepted: beta_2 = near_straight_angle() sits on the threshold (ok or near_singular).
      const Status fk = paper.eval(qp);
      CHECK((fk == Status::ok || fk == Status::near_singular));
      CHECK(qp.allFinite());
      CHECK(qp[3] > 0.0);
      CHECK(qp[4] == Approx(ccr::near_straight_angle<double>()));
      // The same shape, up to the substitute bending angle 1e-6 rad of section 2.
      CHECK((paper.kin->tip_position() - source.kin->tip_position()).norm() < 1e-5);
      CHECK((paper.cd->delta - source.cd->delta).cwiseAbs().maxCoeff() < 0.01 * 1e-6 * 2);
      // All straight.
      Eigen::VectorXd zero = Eigen::VectorXd::Zero(9);
      CHECK(ccr::configuration_from_cables(paper.model, zero, qp) == Status::near_singular);
      const Status fk0 = paper.eval(qp);
      CHECK((fk0 == Status::ok || fk0 == Status::near_singular));
      CHECK(paper.kin->tip_position().z() == Approx(1.5).epsilon(1e-10));
    }
  }
}

TEST_CASE("configuration_from_cables: a common pull a fixed-length section cannot follow is unreachable",
          "[cables][inverse]") {
  // One section: pulling all three cables by the same extra amount c asks for s = L0 - c.
  for (Chart chart : {Chart::inextensible, Chart::exponential, Chart::paper}) {
    Robot<1> robot(make_spec(chart, AngleConvention::absolute, Layout::constant, kLengthModels[0], 1));
    Eigen::VectorXd q(robot.model.dof());
    if (chart == Chart::paper) q << 0.5 / 0.3, 0.5, 0.2;
    else q << 0.5, 0.2;  // (beta, theta) or (u, v)
    REQUIRE(robot.eval(q) == Status::ok);
    const double L0 = robot.model.lengths[0];
    const double tol = ccr::inverse_length_tolerance<double>() * L0;
    for (double c : {0.0, 0.5 * tol, 2 * tol, 0.04 * L0, -0.04 * L0}) {
      INFO(ccr::to_string(chart) << ", common pull " << c << " m");
      const Eigen::VectorXd delta = robot.cd->delta + Eigen::VectorXd::Constant(3, c);
      Eigen::VectorXd q2(robot.model.dof());
      ccr::SectionVector<double, 1> arcs;
      const Status st = ccr::configuration_from_cables(robot.model, delta, q2, &arcs);
      CHECK(arcs[0] == Approx(L0 - c).margin(1e-12));
      if (chart == Chart::paper || std::abs(c) <= tol)
        CHECK(st == Status::ok);
      else
        CHECK(st == Status::unreachable);
    }
  }
}

// ===========================================================================
TEST_CASE("limits in status: r kappa >= 1, cable travel, disk collision", "[cables][limits]") {
  SECTION("a hole crossing the bending axis (r kappa >= 1) in a section the cable passes") {
    ccr::RobotSpec<double> spec;
    spec.lengths = {0.1, 0.2};
    spec.chart = Chart::paper;
    spec.cables = ccr::varied_disk_cables<double>({0.01, 0.05});
    Robot<2> robot(spec);
    Eigen::VectorXd q(6);
    // Section 1 at kappa = 19 1/m: r kappa = 0.95 for the section-2 cables passing through it.
    q << 19.0, 1.0, 0.3, 2.0, 0.4, 0.2;
    CHECK(robot.eval(q) == Status::ok);
    q[0] = 20.0;  // r kappa = 1 exactly (0.05 * 20)
    CHECK(robot.eval(q) == Status::limit_active);
    q[0] = 25.0;  // r kappa = 1.25 for r = 0.05; its own cables only 0.25
    CHECK(robot.eval(q) == Status::limit_active);
    q << 2.0, 0.3, 0.3, 25.0, 1.0, 0.2;  // section 2: 0.05 * 25 = 1.25
    CHECK(robot.eval(q) == Status::limit_active);
    q[3] = 19.0;
    CHECK(robot.eval(q) == Status::ok);
  }
  SECTION("|delta| beyond the cable travel") {
    ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
    spec.cable_travel = 0.002;
    Robot<3> robot(spec);
    Eigen::VectorXd q(9);
    q << 0.1 / 0.3, 0.1, 0.2, 0.05 / 0.5, 0.05, 0.1, 0.05 / 0.7, 0.05, 0.3;  // s = L0, |delta| <= 0.002
    CHECK(robot.eval(q) == Status::ok);
    CHECK(robot.cd->delta.cwiseAbs().maxCoeff() < 0.002);
    q[1] = 0.3;  // Delta L_11 = 0.003 cos(0.2) > 0.002
    q[0] = 0.3 / 0.3;
    CHECK(robot.eval(q) == Status::limit_active);
    CHECK(robot.cd->delta.cwiseAbs().maxCoeff() > 0.002);
    q[1] = 0.1;
    q[0] = 0.1 / 0.31;  // s_1 = 0.31: every cable 10 mm longer
    CHECK(robot.eval(q) == Status::limit_active);
  }
  SECTION("thick disks colliding (discrete model) against the geometric gap between disk faces") {
    ccr::RobotSpec<double> spec;
    spec.lengths = {0.1};
    spec.chart = Chart::inextensible;
    spec.cables = ccr::constant_disk_cables<double>(1, 0.01);
    spec.cable_model = CableModel::discrete;
    spec.disk_gaps = 10;
    spec.disk_thickness = 0.009;
    Robot<1> robot(spec);
    int collided = 0, free_ = 0;
    for (int k = 0; k <= 200; ++k) {
      const double beta = 2.0 * k / 200.0;
      Eigen::VectorXd q(2);
      q << beta, 0.7;
      const Status st = robot.eval(q);
      const double gap = ref::inner_face_gap({0.1, beta * std::cos(0.7), beta * std::sin(0.7)}, 0.01, 10, 0.009);
      if (std::abs(gap) < 1e-12) continue;
      INFO("beta = " << beta << ", geometric gap = " << gap);
      CHECK((st == Status::limit_active) == (gap <= 0.0));
      CHECK(st != Status::invalid_input);
      (gap <= 0.0 ? collided : free_)++;
    }
    CHECK(collided > 10);
    CHECK(free_ > 10);
    // The same robot with thin disks sees no limit at the largest bend.
    spec.disk_thickness = 0.001;
    Robot<1> thin(spec);
    Eigen::VectorXd q(2);
    q << 2.0, 0.7;
    CHECK(thin.eval(q) == Status::ok);
  }
}

TEST_CASE("motor_angles = delta / spool radius", "[cables]") {
  std::mt19937 g = make_rng();
  Robot<3> fixed(ccr::paper_robot<double>());
  Robot<ccr::Dynamic> dyn(ccr::paper_robot<double>());
  const Eigen::VectorXd q = make_q(Chart::paper, Regime::random, fixed.spec.lengths, g);
  REQUIRE(fixed.eval(q) != Status::invalid_input);
  REQUIRE(dyn.eval(q) != Status::invalid_input);
  const auto a = ccr::motor_angles<double, 3>(fixed.cd->delta, 0.015);
  const auto b = ccr::motor_angles<double, ccr::Dynamic>(dyn.cd->delta, 0.015);
  REQUIRE(a.size() == 9);
  REQUIRE(b.size() == 9);
  for (int j = 0; j < 9; ++j) {
    CHECK(a[j] == fixed.cd->delta[j] / 0.015);
    CHECK(b[j] == dyn.cd->delta[j] / 0.015);
  }
}

// ===========================================================================
TEST_CASE("the paper's numbers: eqs. (19)-(21) by hand for the paper robot", "[cables][paper]") {
  // ccr::paper_robot: L0 = 0.3, 0.5, 0.7 m, r = 10 mm, relative angles, paper chart.
  Robot<3> robot(ccr::paper_robot<double>());
  REQUIRE(robot.model.angles == AngleConvention::relative);
  // Section 1: kappa 1 1/m, beta 0.3 rad, theta 30 deg       (s = 0.3 = L0)
  // Section 2: kappa 0.8,   beta 0.4,     theta 60 deg (relative: Theta_2 = 90 deg)   (s = 0.5 = L0)
  // Section 3: kappa 0.5,   beta 0.35,    theta -45 deg (Theta_3 = 45 deg)            (s = 0.7 = L0)
  Eigen::VectorXd q(9);
  q << 1.0, 0.3, kPi / 6, 0.8, 0.4, kPi / 3, 0.5, 0.35, -kPi / 4;
  REQUIRE(robot.eval(q) == Status::ok);
  // Eq. (19), r beta_1 = 3 mm:
  //   dL11 = 3 mm cos(30)        = 1.5 sqrt(3) mm =  2.598076211353316 mm
  //   dL12 = 3 mm cos(30 - 120)  = 3 mm cos(-90) =  0
  //   dL13 = 3 mm cos(30 + 120)  = 3 mm cos(150) = -2.598076211353316 mm
  // Eq. (21) with Theta_2 = 90 deg, r beta_2 = 4 mm:
  //   dL21 = dL11 + 4 mm cos(90)              =  2.598076211353316 mm
  //   dL22 = dL12 + 4 mm cos(90 - 120) = 2 sqrt(3) mm =  3.464101615137754 mm
  //   dL23 = dL13 + 4 mm cos(90 + 120) = -3.5 sqrt(3) mm = -6.062177826491071 mm
  const double expected[6] = {2.598076211353316e-3, 0.0, -2.598076211353316e-3,
                              2.598076211353316e-3, 3.464101615137754e-3, -6.062177826491071e-3};
  Deviation dev("paper numbers, eqs. (19) and (21) by hand (m)");
  for (int j = 0; j < 6; ++j) {
    INFO("cable " << j % 3 + 1 << " of section " << j / 3 + 1);
    CHECK(dev.add(robot.cd->delta_bend[j] - expected[j]) < 1e-15);
    CHECK(dev.add(robot.cd->delta[j] - expected[j]) < 1e-15);  // s = L0: the two changes agree
  }
  // Section 3, eq. (22) with Theta_3 = 45 deg, r beta_3 = 3.5 mm: dL31 = dL21 + 3.5 mm cos 45.
  CHECK(dev.add(robot.cd->delta_bend[6] - (2.598076211353316e-3 + 3.5e-3 * 0.7071067811865476)) < 1e-15);
  // The raw relative angle in eq. (21) (cos 60 instead of cos 90) gives another, unphysical number.
  CHECK(std::abs(robot.cd->delta_bend[3] - (2.598076211353316e-3 + 4e-3 * 0.5)) > 1.9e-3);
  // Eq. (20): section 2 (nearly) straight, its cables change as section 1's (r_2 = r_1).
  q << 1.0, 0.3, kPi / 6, 1e-12, 0.5e-12, kPi / 3, 0.5, 0.35, -kPi / 4;
  REQUIRE(robot.eval(q) == Status::near_singular);
  for (int k = 0; k < 3; ++k) CHECK(dev.add(robot.cd->delta_bend[3 + k] - expected[k]) < 1e-14);
  // Arc lengths away from L0 (s_1 = 0.33 m): delta_bend is unchanged, delta grows by L0 - s = -30 mm.
  q << 0.3 / 0.33, 0.3, kPi / 6, 0.8, 0.4, kPi / 3, 0.5, 0.35, -kPi / 4;
  REQUIRE(robot.eval(q) == Status::ok);
  for (int j = 0; j < 6; ++j) {
    CHECK(dev.add(robot.cd->delta_bend[j] - expected[j]) < 1e-15);
    CHECK(dev.add(robot.cd->delta[j] - (expected[j] - 0.03)) < 1e-15);
  }
}

TEST_CASE("layouts: Fig. 3 spreads nine holes evenly, Fig. 4 uses one circle per section", "[cables][layout]") {
  const auto c = ccr::constant_disk_cables<double>(3, 0.01);
  REQUIRE(c.size() == 9);
  std::vector<double> angles;
  for (std::size_t k = 0; k < c.size(); ++k) {
    CHECK(c[k].section == static_cast<int>(k) / 3 + 1);
    CHECK(c[k].radius == 0.01);
    double a = std::fmod(c[k].angle, 2 * kPi);
    if (a < 0) a += 2 * kPi;
    angles.push_back(a);
  }
  // Section j: 0, +120, -120 deg turned by (j - 1) 40 deg.
  const double deg = kPi / 180;
  const double expected_per_cable[9] = {0, 120, 240, 40, 160, 280, 80, 200, 320};
  for (int k = 0; k < 9; ++k) CHECK(std::abs(angles[static_cast<std::size_t>(k)] - expected_per_cable[k] * deg) < 1e-14);
  std::sort(angles.begin(), angles.end());
  for (int k = 0; k < 9; ++k) CHECK(std::abs(angles[static_cast<std::size_t>(k)] - k * 40 * deg) < 1e-14);
  // No shared holes needed; the idealised paper layout needs them.
  ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
  ccr::Model<double, 3> model;
  spec.cables = c;
  spec.shared_holes = false;
  CHECK(ccr::make_model(spec, model).status == Status::ok);
  spec.cables = ccr::paper_cables<double>(3, 0.01);
  CHECK(ccr::make_model(spec, model).status == Status::invalid_input);
  const auto v = ccr::varied_disk_cables<double>({0.01, 0.015, 0.02});
  REQUIRE(v.size() == 9);
  for (std::size_t k = 0; k < 9; ++k) {
    CHECK(v[k].section == static_cast<int>(k) / 3 + 1);
    CHECK(v[k].radius == (k < 3 ? 0.01 : k < 6 ? 0.015 : 0.02));
    CHECK(v[k].angle == ccr::paper_cable_angle<double>(static_cast<int>(k % 3)));
  }
  spec.cables = v;
  CHECK(ccr::make_model(spec, model).status == Status::ok);
  CHECK(ccr::paper_cable_angle<double>(1) == Approx(2 * kPi / 3).epsilon(1e-15));
  CHECK(ccr::paper_cable_angle<double>(2) == Approx(-2 * kPi / 3).epsilon(1e-15));
}

// ===========================================================================
namespace {

template <int N>
void check_no_allocation(Chart chart, AngleConvention angles, const LengthModel& lm) {
  std::mt19937 g(ccr_test::test_seed(kDefaultSeed));
  Robot<N> robot(make_spec(chart, angles, Layout::constant, lm, 3));
  const int m = robot.model.dof(), nc = robot.model.cable_count;
  const Eigen::VectorXd q = make_q(chart, Regime::random, robot.spec.lengths, g);
  ccr::JointVector<double, N> qv = q, qdot = ccr::JointVector<double, N>::Ones(m), jty(m), q2(m);
  ccr::CableVector<double, N> y = ccr::CableVector<double, N>::Ones(nc), rates(nc), delta(nc);
  ccr::CableJacobian<double, N> J(nc, m);
  ccr::SectionVector<double, N> arcs(3);
  Status s[6];
  std::size_t count = 0;
  {
    ccr_test::AllocationGuard guard;
    s[0] = ccr::forward_kinematics(robot.model, *robot.kin, qv);
    s[1] = ccr::cable_lengths(robot.model, *robot.kin, *robot.cd);
    s[2] = ccr::cable_jacobian(robot.model, *robot.kin, *robot.cd, J);
    s[3] = ccr::cable_length_rates(robot.model, *robot.kin, *robot.cd, qdot, rates);
    s[4] = ccr::cable_jacobian_transpose_times(robot.model, *robot.kin, *robot.cd, y, jty);
    delta = robot.cd->delta;
    s[5] = ccr::configuration_from_cables(robot.model, delta, q2, &arcs);
    count = guard.count();
  }
  CHECK(count == 0);
  for (Status st : s) CHECK(st != Status::invalid_input);
  CHECK(rates.allFinite());
  CHECK(jty.allFinite());
  CHECK(q2.allFinite());
}

}  // namespace

TEST_CASE("no allocation: lengths, Jacobian, products and inverse map, fixed N and Dynamic", "[cables][alloc]") {
  for (const ChartConv& cc : kChartConvs)
    for (const LengthModel& lm : {kLengthModels[0], kLengthModels[4]}) {
      INFO(label(cc) << ", " << lm.label());
      check_no_allocation<3>(cc.chart, cc.angles, lm);
      check_no_allocation<ccr::Dynamic>(cc.chart, cc.angles, lm);
    }
}
