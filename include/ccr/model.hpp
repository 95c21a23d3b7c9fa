#pragma once
/// \file model.hpp
/// The robot description: a set-up specification (RobotSpec, with presets), its
/// validation, and the immutable Model the per-step algorithms read.
///
/// Build a Model once with make_model (never throws; returns a status and a
/// message naming the field and the rule), then share it, read-only, between
/// threads; each thread owns its workspaces (KinematicsData, CableData, ...).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ccr/section_kinds.hpp"
#include "ccr/statics/mechanics_spec.hpp"
#include "ccr/status.hpp"
#include "ccr/types.hpp"
#include "ccr/validation.hpp"

namespace ccr {

/// How a cable's length through a section is computed.
enum class CableModel {
  continuous,  ///< the hole traces an arc: length s - r beta cos(theta - sigma)
  discrete,    ///< straight chords across `disk_gaps` equal gaps between disks, optional disk thickness
};

/// Name as used in scenario files and Python ("continuous" or "discrete").
constexpr const char* to_string(CableModel m) { return m == CableModel::continuous ? "continuous" : "discrete"; }

/// One driving cable: it ends on the end disk of `section` and passes through the
/// holes of every disk of sections 1..section.
template <typename S>
struct CableSpec {
  int section = 1;   ///< section the cable ends on, numbered from 1
  S radius = S(0);   ///< pitch radius r of its hole [m]
  S angle = S(0);    ///< hole angle sigma in the torsion-free disk frame, from x, counter-clockwise about z [rad]
};

/// Limits of one section, used by the solver (hard limits and limit avoidance).
/// r kappa < 1 (a hole never crosses the bending axis) is enforced in addition.
template <typename S>
struct SectionLimits {
  S beta_max = std::numeric_limits<S>::infinity();   ///< |beta| <= beta_max [rad]
  S kappa_max = std::numeric_limits<S>::infinity();  ///< |kappa| <= kappa_max [1/m]
  S s_min = S(0);                                    ///< arc length >= s_min > 0 [m] (extensible charts); 0 = 1 % of L0
  S s_max = std::numeric_limits<S>::infinity();      ///< arc length <= s_max [m] (extensible charts)
};

/// A rigid spacer: a straight rigid link between the end disk of section `after` and the
/// start of section after + 1, through which the cables run straight. No variables.
template <typename S>
struct SpacerSpec {
  int after = 1;     ///< the section it follows, numbered from 1 (1..n-1)
  S length = S(0);   ///< its length along the end tangent of that section [m]
};

/// Set-up description of a robot. Every field has a usable default except lengths.
template <typename S>
struct RobotSpec {
  std::vector<S> lengths;                                 ///< nominal (rest) arc length L0 of each section [m]
  Chart chart = Chart::paper;                             ///< the kind of every section (unless section_charts)
  std::vector<Chart> section_charts;                      ///< one kind per section, or empty: every section `chart`
  std::vector<S> plane_angles;                            ///< fixed plane angle of each planar section [rad] (one per section, 0 for the others), or empty: all 0
  std::vector<SpacerSpec<S>> spacers;                     ///< rigid spacers between sections
  AngleConvention angles = AngleConvention::absolute;     ///< meaning of theta (theta charts only)
  Mat3<S> base_rotation = Mat3<S>::Identity();            ///< world from base, rotation
  Vec3<S> base_position = Vec3<S>::Zero();                ///< world from base, translation [m]
  Mat3<S> tool_rotation = Mat3<S>::Identity();            ///< end disk of the last section from tool, rotation
  Vec3<S> tool_offset = Vec3<S>::Zero();                  ///< tool point in the last end-disk frame [m]
  std::vector<CableSpec<S>> cables;                       ///< driving cables (may be empty)
  bool shared_holes = false;                              ///< allow cables to share a hole (the idealised paper layout only)
  CableModel cable_model = CableModel::continuous;        ///< length model
  int disk_gaps = 10;                                     ///< gaps between disks per section (discrete model)
  S disk_thickness = S(0);                                ///< disk thickness [m] (discrete model)
  std::vector<SectionLimits<S>> limits;                   ///< one per section, or empty for the defaults
  S cable_travel = std::numeric_limits<S>::infinity();    ///< |Delta L| <= cable_travel for every cable [m]
  std::vector<S> spool_radii;                             ///< spool radius of the motor of each cable [m]: none, one for every cable, or one per cable (motor-angle outputs only)
  statics::MechanicsSpec<S> mechanics;                    ///< the backbone's stiffness and mass, gravity, the tension ranges (the statics only: statics::make_mechanics checks it; no sections: none given, a kinematic robot)

  /// The kind of section i (0-based): section_charts[i], or chart when that is empty.
  Chart section_chart(int i) const { return section_charts.empty() ? chart : section_charts[static_cast<std::size_t>(i)]; }
  /// The fixed plane angle of section i (0-based) [rad]: plane_angles[i], or 0 when that is empty.
  S plane_angle(int i) const { return plane_angles.empty() ? S(0) : plane_angles[static_cast<std::size_t>(i)]; }
  /// Length m of q: the sum of the sections' variable counts (0 for an invalid chart).
  int dof() const {
    int m = 0;
    for (int i = 0; i < static_cast<int>(lengths.size()); ++i) m += dof_per_section(section_chart(i));
    return m;
  }
};

/// Cable angles of the paper: 0, +2pi/3, -2pi/3 (cables 1, 2, 3 of a section, eqs. 19-23).
template <typename S>
constexpr S paper_cable_angle(int k) {
  constexpr S two_thirds_pi = S(2.0943951023931954923084289221863353);
  return k == 0 ? S(0) : (k == 1 ? two_thirds_pi : -two_thirds_pi);
}

/// The paper layout: 3 cables per section at 0, +2pi/3, -2pi/3, all at radius r (eqs. 19-23).
/// Idealised: cables of different sections share holes, so the spec must set shared_holes.
template <typename S>
std::vector<CableSpec<S>> paper_cables(int sections, S radius) {
  std::vector<CableSpec<S>> cables;
  for (int j = 1; j <= sections; ++j)
    for (int k = 0; k < 3; ++k) cables.push_back({j, radius, paper_cable_angle<S>(k)});
  return cables;
}

/// Constant disks (Fig. 3): all 3n holes on one circle of radius r, section j's
/// three cables turned by (j - 1) 2pi / (3n).
template <typename S>
std::vector<CableSpec<S>> constant_disk_cables(int sections, S radius) {
  std::vector<CableSpec<S>> cables;
  const S step = S(2) * S(EIGEN_PI) / S(3 * sections);
  for (int j = 1; j <= sections; ++j)
    for (int k = 0; k < 3; ++k) cables.push_back({j, radius, paper_cable_angle<S>(k) + S(j - 1) * step});
  return cables;
}

/// Varied disks (Fig. 4): section j's three cables at 0, +2pi/3, -2pi/3 on their own circle radii[j-1].
template <typename S>
std::vector<CableSpec<S>> varied_disk_cables(const std::vector<S>& radii) {
  std::vector<CableSpec<S>> cables;
  for (std::size_t j = 0; j < radii.size(); ++j)
    for (int k = 0; k < 3; ++k) cables.push_back({static_cast<int>(j) + 1, radii[j], paper_cable_angle<S>(k)});
  return cables;
}

/// The robot of the paper's section 3.3: L0 = 0.3, 0.5, 0.7 m, the paper layout at
/// r = 10 mm, the paper chart with relative angles (as the paper writes them), and the
/// limits of scenarios/paper.toml: every arc length s_i in [0.2, 3] L0_i (the paper's
/// eq. (17) alone would drive some to zero, or stretch a section without bound).
template <typename S>
RobotSpec<S> paper_robot() {
  RobotSpec<S> spec;
  spec.lengths = {S(0.3), S(0.5), S(0.7)};
  spec.chart = Chart::paper;
  spec.angles = AngleConvention::relative;
  spec.cables = paper_cables<S>(3, S(0.01));
  spec.shared_holes = true;
  for (const S L0 : spec.lengths) {
    SectionLimits<S> l;
    l.s_min = S(0.2) * L0;
    l.s_max = S(3) * L0;
    spec.limits.push_back(l);
  }
  return spec;
}

/// The immutable robot model read by every algorithm. Filled by make_model only.
template <typename S, int N>
struct Model {
  static_assert(N == Dynamic || N >= 1, "N is a positive section count or ccr::Dynamic");
  using Scalar = S;
  static constexpr int kSections = N;

  int n = 0;                                        ///< number of sections
  Chart chart = Chart::paper;                       ///< the kind of every section when !mixed (else of section 1)
  bool mixed = false;                               ///< sections of more than one kind (run-time dispatch per section)
  SectionArray<Chart, N> charts;                    ///< the kind of each section
  Eigen::Matrix<int, (N == Dynamic ? Dynamic : N + 1), 1> offsets;  ///< q index of each section's first variable; offsets[n] = dof
  AngleConvention angles = AngleConvention::absolute;
  SectionVector<S, N> lengths;                      ///< L0 per section [m]
  SectionVector<S, N> plane_angle;                  ///< fixed plane angle of each planar section [rad] (0 for the others)
  SectionVector<S, N> spacer_after;                 ///< length of the rigid spacer after each section [m] (0: none)
  bool has_spacers = false;                         ///< some spacer_after > 0
  Mat3<S> base_rotation = Mat3<S>::Identity();      ///< world from base
  Vec3<S> base_position = Vec3<S>::Zero();          ///< [m]
  Mat3<S> tool_rotation = Mat3<S>::Identity();      ///< end disk from tool
  Vec3<S> tool_offset = Vec3<S>::Zero();            ///< [m], in the end-disk frame
  // Derived by make_model from the four fields above, so that the chain skips identity products.
  bool base_rotation_is_identity = true;            ///< base_rotation == I
  bool tool_is_trivial = true;                      ///< tool_rotation == I and tool_offset == 0

  // Cables, numbered from 0 here (from 1 in files and messages).
  int cable_count = 0;
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> cable_section;  ///< 0-based
  CableVector<S, N> cable_radius;                   ///< r [m]
  CableVector<S, N> cable_angle;                    ///< sigma [rad]
  CableVector<S, N> cable_rest_length;              ///< L_rest: length with every section straight at L0 [m]
  CableVector<S, N> cable_rc, cable_rs;             ///< hole position r cos(sigma), r sin(sigma) in the disk frame [m]
  /// The cables ordered by the section they end on (stable), and per section i the end of
  /// its run in that order: the cables ending on section i are cable_order[k] for k in
  /// [i == 0 ? 0 : cables_through[i - 1], cables_through[i]).
  Eigen::Matrix<int, Eigen::Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1> cable_order;
  Eigen::Matrix<int, N, 1> cables_through;
  CableModel cable_model = CableModel::continuous;
  int disk_gaps = 10;
  S disk_thickness = S(0);
  bool shared_holes = false;

  // Limits per section (defaults resolved).
  SectionVector<S, N> beta_max, kappa_max, s_min, s_max;
  SectionVector<S, N> hole_radius_max;              ///< largest hole radius through each section's disks [m] (0 if none)
  S cable_travel = std::numeric_limits<S>::infinity();

  /// Length m of q: the sum of the sections' variable counts.
  int dof() const { return offsets[n]; }
  /// Index in q of the first variable of section i (0-based).
  int offset(int i) const { return offsets[i]; }
  /// Variables of section i.
  int section_dof(int i) const { return offsets[i + 1] - offsets[i]; }
};

namespace detail {

template <typename S>
bool is_rotation(const Mat3<S>& R) {
  using std::abs;
  const S tol = std::is_same<S, float>::value ? S(1e-5) : S(1e-9);
  return R.allFinite() && (R.transpose() * R - Mat3<S>::Identity()).cwiseAbs().maxCoeff() < tol &&
         abs(R.determinant() - S(1)) < tol;
}

/// Smallest angular distance between two angles [rad].
template <typename S>
S angle_distance(S a, S b) {
  using std::abs;
  using std::remainder;
  return abs(remainder(a - b, S(2) * S(EIGEN_PI)));
}

/// Whether cables a and b are in one hole: |r_a - r_b| <= tol r_a and their angles at most
/// tol apart (angle_distance; radii finite and > 0, angles finite).
template <typename S>
bool same_hole(const CableSpec<S>& a, const CableSpec<S>& b, S tol) {
  using std::abs;
  return abs(a.radius - b.radius) <= tol * a.radius && a.radius * angle_distance(a.angle, b.angle) <= tol * a.radius;
}

/// first_shared_hole by the nested loop itself: O(K^2) for K cables, for the at most
/// kMaxCablesPerSection N cables of a fixed-size model. The smaller code (no sort, no double
/// log, floor or remainder: 4.6 KiB of a Cortex-M4F image, docs/embedded.md).
template <typename S>
std::pair<int, int> first_shared_hole_pairwise(const std::vector<CableSpec<S>>& cables, S tol) {
  const int count = static_cast<int>(cables.size());
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b)
      if (same_hole(cables[static_cast<std::size_t>(a)], cables[static_cast<std::size_t>(b)], tol)) return {a, b};
  return {-1, -1};
}

/// The first pair (a, b), a < b, in the order of the nested loop over a then b, of cables
/// in one hole (same_hole); (-1, -1) for none. O(K log K) for K cables: the cables are sorted
/// into cells of at least 2 tol in log r and in the angle (remainder(angle, 2 pi)), so
/// that a cable meets only the cables of its own and the 8 neighbouring cells.
template <typename S>
std::pair<int, int> first_shared_hole(const std::vector<CableSpec<S>>& cables, S tol) {
  using Cell = std::pair<long long, long long>;  // (log r, angle) cell
  const double two_pi = 2 * 3.14159265358979323846;
  const double width = 2 * double(tol);
  const long long angle_cells = std::max(3LL, static_cast<long long>(two_pi / width));  // 2 pi / angle_cells >= width
  const double angle_width = two_pi / double(angle_cells);
  const int count = static_cast<int>(cables.size());
  std::vector<Cell> cell(cables.size());
  std::vector<std::pair<Cell, int>> sorted(cables.size());
  for (int k = 0; k < count; ++k) {
    const CableSpec<S>& c = cables[static_cast<std::size_t>(k)];
    const double x = std::remainder(double(c.angle), two_pi) + two_pi / 2;  // in [0, 2 pi]
    cell[static_cast<std::size_t>(k)] = {static_cast<long long>(std::floor(std::log(double(c.radius)) / width)),
                                         std::min(angle_cells - 1, static_cast<long long>(x / angle_width))};
    sorted[static_cast<std::size_t>(k)] = {cell[static_cast<std::size_t>(k)], k};
  }
  std::sort(sorted.begin(), sorted.end());  // by cell, then by index
  for (int a = 0; a < count; ++a) {
    const CableSpec<S>& ca = cables[static_cast<std::size_t>(a)];
    const Cell own = cell[static_cast<std::size_t>(a)];
    int best = -1;
    for (long long dr = -1; dr <= 1; ++dr)
      for (long long da = -1; da <= 1; ++da) {
        const Cell near{own.first + dr, (own.second + da + angle_cells) % angle_cells};
        // The cables of that cell numbered above a, in order: the first in the hole is its best.
        for (auto it = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(near, a + 1));
             it != sorted.end() && it->first == near && (best < 0 || it->second < best); ++it) {
          if (same_hole(ca, cables[static_cast<std::size_t>(it->second)], tol)) {
            best = it->second;
            break;
          }
        }
      }
    if (best >= 0) return {a, best};
  }
  return {-1, -1};
}

}  // namespace detail

/// Validates spec and, when it is valid, fills model. Never throws.
/// Rules: at least one section (exactly N for fixed N); lengths finite and > 0;
/// section_charts none or one per section, each chart compiled in (CCR_ENABLED_CHARTS,
/// ccr/detail/config.hpp); relative angles only when every section has a
/// bending plane (no exponential charts); plane_angles none or one per section, finite, 0
/// for the sections that are not planar; spacers between sections (after in 1..n-1, one
/// per junction), of finite length > 0;
/// base and tool rotations proper rotations, offsets finite; cables: section in 1..n, radius finite and > 0, angle
/// finite, at most kMaxCablesPerSection * N for fixed N, no two cables in one hole
/// unless shared_holes; discrete model: disk_gaps >= 1, 0 <= disk_thickness < L0 / disk_gaps;
/// limits: none or one per section, beta_max > 0, kappa_max > 0, 0 <= s_min < s_max
/// (s_min = 0 means 1 % of L0); cable_travel > 0 (and infinite in a build without the cable
/// travel, CCR_CABLE_TRAVEL = 0); spool_radii none, one or one per cable
/// (and cables to wind), each finite and > 0. On failure model is left unchanged.
template <typename S, int N>
BuildResult make_model(const RobotSpec<S>& spec, Model<S, N>& model) {
  using detail::num;
  using detail::violation;
  using std::isfinite;
  using std::to_string;
  const int n = static_cast<int>(spec.lengths.size());
  if (n < 1) return violation({"robot.lengths"}, "at least one section is required");
  if (N != Dynamic && n != N)
    return violation({"robot.lengths"}, "this model has " + to_string(N) + " sections, the spec gives " + to_string(n));
  // Every length and offset at most max_arc_length (section.hpp), so no position overflows.
  const char* const longest = sizeof(S) < sizeof(double)
                                  ? "at most 3.2e29 m (max_arc_length: beyond it positions or Jacobians could overflow)"
                                  : "at most 1.67e299 m (max_arc_length: beyond it positions or Jacobians could overflow)";
  for (int i = 0; i < n; ++i) {
    if (!isfinite(spec.lengths[i]) || !(spec.lengths[i] > S(0)))
      return violation({"robot.lengths", i + 1}, "a section length must be finite and > 0 m", num(spec.lengths[i]));
    if (!(spec.lengths[i] <= max_arc_length<S>()))
      return violation({"robot.lengths", i + 1}, std::string("a section length must be ") + longest, num(spec.lengths[i]));
  }
  if (!spec.section_charts.empty() && static_cast<int>(spec.section_charts.size()) != n)
    return violation({"robot.section_charts"}, "give one chart per section (" + to_string(n) + ") or none",
                     to_string(spec.section_charts.size()) + " given");
  auto chart_of = [&spec](int i) { return spec.section_chart(i); };
  for (int i = 0; i < n; ++i) {
    if (dof_per_section(chart_of(i)) == 0)
      return violation({"robot.section_charts", i + 1}, "must be one of the charts", to_string(static_cast<int>(chart_of(i))));
    if (!chart_enabled(chart_of(i))) {
      const std::string rule = "this build leaves the chart out (CCR_ENABLED_CHARTS, ccr/detail/config.hpp)";
      return spec.section_charts.empty() ? violation({"robot.chart"}, rule, ccr::to_string(spec.chart))
                                         : violation({"robot.section_charts", i + 1}, rule, ccr::to_string(chart_of(i)));
    }
    if (spec.angles == AngleConvention::relative && !takes_relative_angles(chart_of(i))) {
      std::string kinds;  // the kinds that take relative angles (kRelativeAngles), from the registry
      for (const Chart c : kCharts)
        if (takes_relative_angles(c)) kinds += (kinds.empty() ? "" : ", ") + std::string(ccr::to_string(c));
      return violation({"robot.angles"}, std::string("the ") + ccr::to_string(chart_of(i)) +
                                             " chart is defined in absolute angles; 'relative' applies to robots whose "
                                             "sections are all of the charts " + kinds +
                                             " (section " + to_string(i + 1) + " is " + ccr::to_string(chart_of(i)) + ")");
    }
  }
  if (!spec.plane_angles.empty() && static_cast<int>(spec.plane_angles.size()) != n)
    return violation({"robot.plane_angles"}, "give one angle per section (" + to_string(n) + ", 0 for the sections "
                     "that are not planar) or none", to_string(spec.plane_angles.size()) + " given");
  for (std::size_t i = 0; i < spec.plane_angles.size(); ++i) {
    const int at = static_cast<int>(i) + 1;
    if (!isfinite(spec.plane_angles[i])) return violation({"robot.plane_angles", at}, "must be finite");
    if (spec.plane_angles[i] != S(0) && section_bending(chart_of(at - 1)) != Bending::fixed_plane)
      return violation({"robot.plane_angles", at},
                       "applies to planar sections only (section " + to_string(at) + " is " +
                           ccr::to_string(chart_of(at - 1)) + "): give 0",
                       num(spec.plane_angles[i]));
  }
  for (std::size_t k = 0; k < spec.spacers.size(); ++k) {
    const SpacerSpec<S>& sp = spec.spacers[k];
    const int at = static_cast<int>(k) + 1;
    if (sp.after < 1 || sp.after > n - 1)
      return violation({"robot.spacers", at, ".after"},
                       n > 1 ? "must be in 1.." + to_string(n - 1) + " (a spacer sits between two sections)"
                             : std::string("a spacer sits between two sections; this robot has one section"),
                       to_string(sp.after));
    if (!isfinite(sp.length) || !(sp.length > S(0)))
      return violation({"robot.spacers", at, ".length"}, "must be finite and > 0 m", num(sp.length));
    if (!(sp.length <= max_arc_length<S>()))
      return violation({"robot.spacers", at, ".length"}, std::string("must be ") + longest, num(sp.length));
    for (std::size_t j = 0; j < k; ++j)
      if (spec.spacers[j].after == sp.after)
        return violation({"robot.spacers", at, ".after"},
                         "one spacer per junction (spacer " + to_string(j + 1) + " already follows section " +
                             to_string(sp.after) + ")",
                         to_string(sp.after));
  }
  if (!detail::is_rotation(spec.base_rotation)) return violation({"robot.base_rotation"}, "must be a proper rotation matrix");
  if (!spec.base_position.allFinite() || !(spec.base_position.cwiseAbs().maxCoeff() <= max_arc_length<S>()))
    return violation({"robot.base_position"}, std::string("must be finite, each coordinate ") + longest);
  if (!detail::is_rotation(spec.tool_rotation)) return violation({"robot.tool_rotation"}, "must be a proper rotation matrix");
  if (!spec.tool_offset.allFinite() || !(spec.tool_offset.cwiseAbs().maxCoeff() <= max_arc_length<S>()))
    return violation({"robot.tool_offset"}, std::string("must be finite, each coordinate ") + longest);

  const int cables = static_cast<int>(spec.cables.size());
  if (N != Dynamic && cables > kMaxCablesPerSection * N)
    return violation({"cables"}, "a model of " + to_string(N) + " fixed sections holds at most " +
                                     to_string(kMaxCablesPerSection * N) + " cables (use ccr::Dynamic for more)");
  for (int k = 0; k < cables; ++k) {
    const CableSpec<S>& c = spec.cables[k];
    if (c.section < 1 || c.section > n)
      return violation({"cables", k + 1, ".section"}, "must be in 1.." + to_string(n), to_string(c.section));
    if (!isfinite(c.radius) || !(c.radius > S(0)))
      return violation({"cables", k + 1, ".radius"}, "must be finite and > 0 m", num(c.radius));
    if (!isfinite(c.angle)) return violation({"cables", k + 1, ".angle"}, "must be finite");
  }
  if (!spec.shared_holes) {
    // Every cable passes through the disks of section 1, so no two may share (r, sigma).
    const S tol = std::is_same<S, float>::value ? S(1e-6) : S(1e-12);
    // A fixed-size model holds at most kMaxCablesPerSection N cables (checked above): the
    // plain loop over the pairs is bounded there and the smaller code.
    std::pair<int, int> shared;
    if constexpr (N == Dynamic) shared = detail::first_shared_hole(spec.cables, tol);
    else shared = detail::first_shared_hole_pairwise(spec.cables, tol);
    if (shared.first >= 0) {
      const int a = shared.first, b = shared.second;
      const CableSpec<S>& ca = spec.cables[a];
      const std::string rule = "no two cables may share a hole; only the idealised paper layout may";
      return detail::violation_worded(
          {"cables", a + 1, ""}, rule,
          "cable " + to_string(a + 1) + " and cable " + to_string(b + 1) + " (numbered from 1) share a hole (r = " +
              num(ca.radius) + " m, angle = " + num(ca.angle) +
              " rad) in the disks of section 1; only the idealised paper layout may share holes");
    }
  }
  if (spec.cable_model == CableModel::discrete) {
    if (spec.disk_gaps < 1) return violation({"cables.disk_gaps"}, "must be >= 1", to_string(spec.disk_gaps));
    if (!isfinite(spec.disk_thickness) || spec.disk_thickness < S(0))
      return violation({"cables.disk_thickness"}, "must be finite and >= 0 m", num(spec.disk_thickness));
    for (int i = 0; i < n; ++i)
      if (!(spec.disk_thickness < spec.lengths[i] / S(spec.disk_gaps)))
        return violation({"cables.disk_thickness"},
                         "must be below the gap L0/disk_gaps = " + num(spec.lengths[i] / S(spec.disk_gaps)) +
                             " m of section " + to_string(i + 1),
                         num(spec.disk_thickness));
  }
  if (!spec.limits.empty() && static_cast<int>(spec.limits.size()) != n)
    return violation({"limits"}, "give one entry per section (" + to_string(n) + ") or none");
  for (std::size_t i = 0; i < spec.limits.size(); ++i) {
    const SectionLimits<S>& l = spec.limits[i];
    const int at = static_cast<int>(i) + 1;
    if (std::isnan(l.beta_max) || !(l.beta_max > S(0))) return violation({"limits", at, ".beta_max"}, "must be > 0 rad");
    if (std::isnan(l.kappa_max) || !(l.kappa_max > S(0)))
      return violation({"limits", at, ".kappa_max"}, "must be > 0 1/m");
    if (!isfinite(l.s_min) || l.s_min < S(0)) return violation({"limits", at, ".s_min"}, "must be finite and >= 0 m");
    if (std::isnan(l.s_max) || !(l.s_max > l.s_min) || !(l.s_max > S(0)))
      return violation({"limits", at, ".s_max"}, "must exceed s_min");
  }
  if (std::isnan(spec.cable_travel) || !(spec.cable_travel > S(0)))
    return violation({"limits.cable_travel"}, "must be > 0 m");
  if (!kCableTravel && isfinite(spec.cable_travel))
    return violation({"limits.cable_travel"}, "this build leaves the cable travel out (CCR_CABLE_TRAVEL = 0, ccr/detail/config.hpp)",
                     num(spec.cable_travel));
  if (!spec.spool_radii.empty() && cables == 0)
    return violation({"cables.spool_radius"}, "the robot has no cables to wind");
  if (spec.spool_radii.size() > 1 && static_cast<int>(spec.spool_radii.size()) != cables)
    return violation({"cables.spool_radius"}, "give one radius for every cable or one per cable (" + to_string(cables) + ")",
                     to_string(spec.spool_radii.size()) + " given");
  for (std::size_t k = 0; k < spec.spool_radii.size(); ++k)
    if (!isfinite(spec.spool_radii[k]) || !(spec.spool_radii[k] > S(0)))
      return violation({"cables.spool_radius", spec.spool_radii.size() > 1 ? static_cast<int>(k) + 1 : 0},
                       "a spool radius must be finite and > 0 m", num(spec.spool_radii[k]));

  Model<S, N> m;
  m.n = n;
  detail::resize(m.charts, n);
  m.offsets.resize(n + 1);
  m.offsets[0] = 0;
  for (int i = 0; i < n; ++i) {
    m.charts[i] = chart_of(i);
    m.offsets[i + 1] = m.offsets[i] + dof_per_section(m.charts[i]);
  }
  m.chart = m.charts[0];
  m.mixed = false;
  for (int i = 1; i < n; ++i) m.mixed = m.mixed || m.charts[i] != m.chart;
  m.angles = spec.angles;
  m.lengths.resize(n);
  m.plane_angle = SectionVector<S, N>::Zero(n);
  m.spacer_after = SectionVector<S, N>::Zero(n);
  for (int i = 0; i < n; ++i) m.lengths[i] = spec.lengths[i];
  for (std::size_t i = 0; i < spec.plane_angles.size(); ++i) m.plane_angle[static_cast<int>(i)] = spec.plane_angles[i];
  for (const SpacerSpec<S>& sp : spec.spacers) m.spacer_after[sp.after - 1] = sp.length;
  m.has_spacers = !spec.spacers.empty();
  m.base_rotation = spec.base_rotation;
  m.base_position = spec.base_position;
  m.tool_rotation = spec.tool_rotation;
  m.tool_offset = spec.tool_offset;
  m.base_rotation_is_identity = spec.base_rotation == Mat3<S>::Identity();
  m.tool_is_trivial = spec.tool_rotation == Mat3<S>::Identity() && spec.tool_offset == Vec3<S>::Zero();
  m.cable_count = cables;
  m.cable_section.resize(cables);
  m.cable_radius.resize(cables);
  m.cable_angle.resize(cables);
  m.cable_rest_length.resize(cables);
  m.cable_rc.resize(cables);
  m.cable_rs.resize(cables);
  m.hole_radius_max = SectionVector<S, N>::Zero(n);
  // Per section (1-based, the cables' section numbers): the rest length of a cable ending
  // there, and the largest radius of the cables ending there. Linear in the cables.
  std::vector<S> rest_length(static_cast<std::size_t>(n) + 1, S(0));
  std::vector<int> ending(static_cast<std::size_t>(n) + 1, 0);
  for (int k = 0; k < cables; ++k) ++ending[static_cast<std::size_t>(spec.cables[k].section)];
  for (int i = 1; i <= n; ++i)
    if (ending[static_cast<std::size_t>(i)] > 0)
      rest_length[static_cast<std::size_t>(i)] = m.lengths.head(i).sum() + m.spacer_after.head(i - 1).sum();
  for (int k = 0; k < cables; ++k) {
    const CableSpec<S>& c = spec.cables[k];
    m.cable_section[k] = c.section - 1;
    m.cable_radius[k] = c.radius;
    m.cable_angle[k] = c.angle;
    m.cable_rest_length[k] = rest_length[static_cast<std::size_t>(c.section)];
    m.cable_rc[k] = c.radius * std::cos(c.angle);
    m.cable_rs[k] = c.radius * std::sin(c.angle);
    m.hole_radius_max[c.section - 1] = std::max(m.hole_radius_max[c.section - 1], c.radius);
  }
  // A cable passes through the disks of every section up to its own.
  for (int i = n - 2; i >= 0; --i) m.hole_radius_max[i] = std::max(m.hole_radius_max[i], m.hole_radius_max[i + 1]);
  // cable_order: by section, in spec order within a section (a stable counting sort).
  m.cable_order.resize(cables);
  m.cables_through.resize(n);
  std::vector<int> next(static_cast<std::size_t>(n), 0);  // where section i's next cable goes
  for (int i = 0, k = 0; i < n; ++i) {
    next[static_cast<std::size_t>(i)] = k;
    k += ending[static_cast<std::size_t>(i) + 1];
    m.cables_through[i] = k;
  }
  for (int j = 0; j < cables; ++j) m.cable_order[next[static_cast<std::size_t>(m.cable_section[j])]++] = j;
  m.cable_model = spec.cable_model;
  m.disk_gaps = spec.disk_gaps;
  m.disk_thickness = spec.cable_model == CableModel::discrete ? spec.disk_thickness : S(0);
  m.shared_holes = spec.shared_holes;
  m.beta_max.resize(n);
  m.kappa_max.resize(n);
  m.s_min.resize(n);
  m.s_max.resize(n);
  for (int i = 0; i < n; ++i) {
    const SectionLimits<S> l = spec.limits.empty() ? SectionLimits<S>{} : spec.limits[i];
    m.beta_max[i] = l.beta_max;
    m.kappa_max[i] = l.kappa_max;
    m.s_min[i] = l.s_min > S(0) ? l.s_min : S(0.01) * m.lengths[i];
    m.s_max[i] = l.s_max;
    if (!(m.s_max[i] > m.s_min[i]))
      return violation({"limits", i + 1, ".s_max"}, "must exceed s_min = " + num(m.s_min[i]) + " m", num(l.s_max));
  }
  m.cable_travel = spec.cable_travel;
  model = m;
  return {};
}

}  // namespace ccr
