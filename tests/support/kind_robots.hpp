// Robots of any kinds for the tests over kinds (test_every_kind.cpp, test_section_kinds.cpp),
// and their backbone written from the kinds' definitions (kind_references.hpp), for the
// integrated references of cable_reference.hpp.
#ifndef CCR_TEST_KIND_ROBOTS_HPP
#define CCR_TEST_KIND_ROBOTS_HPP

#include <cmath>
#include <random>
#include <vector>

#include "ccr/model.hpp"
#include "ccr/section_kinds.hpp"
#include "cable_reference.hpp"
#include "kind_references.hpp"

namespace ccr_test {

/// A robot of mixed kinds: sections of 0.3, 0.25, 0.35, 0.2 m, kinds as given, spacers
/// after sections 1 and 3, planar planes at 0.4 and -1.1 rad where a section is planar.
inline ccr::RobotSpec<double> mixed_spec(const std::vector<ccr::Chart>& charts, ccr::AngleConvention angles) {
  ccr::RobotSpec<double> spec;
  const double L[] = {0.3, 0.25, 0.35, 0.2};
  const double planes[] = {0.4, -1.1, 0.4, -1.1};
  for (std::size_t i = 0; i < charts.size(); ++i) {
    spec.lengths.push_back(L[i % 4]);
    const bool planar = ccr::section_bending(charts[i]) == ccr::Bending::fixed_plane;
    spec.plane_angles.push_back(planar ? planes[i % 4] : 0.0);
  }
  spec.chart = charts[0];
  spec.section_charts = charts;
  spec.angles = angles;
  spec.spacers = {{1, 0.05}};
  if (charts.size() > 3) spec.spacers.push_back({3, 0.03});
  // Three cables per section, each section's turned, all on their own holes.
  for (int j = 1; j <= static_cast<int>(charts.size()); ++j)
    for (int k = 0; k < 3; ++k) spec.cables.push_back({j, 0.008 + 0.001 * j, 2.0943951023931953 * k + 0.3 * j});
  spec.base_position = Eigen::Vector3d(0.01, -0.02, 0.03);
  spec.base_rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return spec;
}

/// A random bent configuration in each section's chart: beta in [0.2, 0.9] rad, theta in
/// [-pi, pi], arc lengths in [0.8, 1.3] L0 (support/kind_references.hpp).
inline Eigen::VectorXd random_q(const ccr::RobotSpec<double>& spec, std::mt19937& rng) {
  std::uniform_real_distribution<double> bend(0.2, 0.9), turn(-3.1, 3.1), stretch(0.8, 1.3), sign(-1, 1);
  std::vector<double> q;
  for (std::size_t i = 0; i < spec.lengths.size(); ++i) {
    const double L = spec.lengths[i];
    const double magnitude = bend(rng);
    const double b = sign(rng) < 0 ? -magnitude : magnitude;
    const double th = turn(rng), s = stretch(rng) * L;
    append_kind_variables(spec.section_charts[i], b, th, s, q);
  }
  return Eigen::Map<Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
}

/// The natural coordinates of every stretch of the backbone, from the charts' definitions
/// (support/kind_references.hpp): the sections in order with each spacer after its section
/// as a straight stretch (s = its length, no bend). stretch_of[i]: the index of section i's
/// stretch.
inline std::vector<cable_ref::Natural> reference_stretches(const ccr::RobotSpec<double>& spec, const Eigen::VectorXd& q,
                                                        std::vector<int>& stretch_of) {
  std::vector<cable_ref::Natural> xs;
  stretch_of.clear();
  double theta_prev = 0.0;
  int at = 0;
  for (std::size_t i = 0; i < spec.lengths.size(); ++i) {
    const ccr::Chart chart = spec.section_charts[i];
    const KindShape shape = kind_shape(chart, q.data() + at, spec.lengths[i], spec.plane_angles[i], theta_prev, spec.angles);
    at += ccr::dof_per_section(chart);
    theta_prev = shape.theta;
    stretch_of.push_back(static_cast<int>(xs.size()));
    xs.push_back(cable_ref::Natural{shape.s, shape.beta * std::cos(shape.theta), shape.beta * std::sin(shape.theta)});
    for (const ccr::SpacerSpec<double>& sp : spec.spacers)
      if (sp.after == static_cast<int>(i) + 1) xs.push_back(cable_ref::Natural{sp.length, 0.0, 0.0});
  }
  return xs;
}

/// The spec with each section's cables cut to the fewest its kind's bending needs for the
/// inverse map: three at non-collinear holes, two across a fixed plane, one when straight.
inline ccr::RobotSpec<double> fewest_cables(ccr::RobotSpec<double> spec) {
  std::vector<ccr::CableSpec<double>> kept;
  for (const auto& cab : spec.cables) {
    const ccr::Bending bending = ccr::section_bending(spec.section_charts[static_cast<std::size_t>(cab.section - 1)]);
    const int fewest = bending == ccr::Bending::any_plane ? 3 : bending == ccr::Bending::fixed_plane ? 2 : 1;
    int seen = 0;
    for (const auto& k : kept) seen += k.section == cab.section;
    if (seen < fewest) kept.push_back(cab);
  }
  spec.cables = kept;
  return spec;
}

/// The world frame of a frame of the reference backbone (built from the identity).
inline Frame to_world(const ccr::RobotSpec<double>& spec, const Frame& f) {
  return {spec.base_rotation * f.R, spec.base_position + spec.base_rotation * f.p};
}

}  // namespace ccr_test

#endif
