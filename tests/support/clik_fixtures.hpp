#pragma once
/// \file clik_fixtures.hpp
/// The paper's robot, its start configuration and small helpers as the solver tests use them
/// (test_clik.cpp, test_clik_tasks.cpp): one definition, so the two units agree.

#include <Eigen/SVD>

#include <random>

#include "ccr/model.hpp"
#include "ccr/types.hpp"

namespace ccr_test {

constexpr double kPi = 3.14159265358979323846;

inline double uniform(std::mt19937& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

/// The smallest singular value of J.
inline double sigma_min(const Eigen::MatrixXd& J) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
}

template <int N>
using Joints = ccr::JointVector<double, N>;

/// The paper's robot (paper chart, relative angles, L0 = 0.3/0.5/0.7 m, r = 10 mm),
/// optionally with s in [smin_frac L0, smax_frac L0] on every section.
inline ccr::RobotSpec<double> paper_spec(double smin_frac = 0.0, double smax_frac = 0.0, double beta_max = 0.0,
                                         double kappa_max = 0.0) {
  ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
  spec.limits.clear();  // the preset's arc-length limits replaced by the ones asked for (none by default)
  if (smin_frac > 0 || smax_frac > 0 || beta_max > 0 || kappa_max > 0) {
    for (double L : spec.lengths) {
      ccr::SectionLimits<double> l;
      if (smin_frac > 0) l.s_min = smin_frac * L;
      if (smax_frac > 0) l.s_max = smax_frac * L;
      if (beta_max > 0) l.beta_max = beta_max;
      if (kappa_max > 0) l.kappa_max = kappa_max;
      spec.limits.push_back(l);
    }
  }
  return spec;
}

/// The brief's start configuration (kappa, beta, theta) x 3 in the paper chart.
template <int N = 3>
Joints<N> paper_q0() {
  Joints<N> q(9);
  q << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
  return q;
}

/// Limit avoidance of scenarios/paper.toml: with it the paper path never reaches a hard limit.
constexpr double kPaperLimitGain = 30.0, kPaperLimitMargin = 0.2;

}  // namespace ccr_test
