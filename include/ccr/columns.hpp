#pragma once
/// \file columns.hpp
/// THE table of trajectory output columns (DESIGN section 6): name pattern, unit, when it
/// is present, what it means and how it is computed from a StepRecord. ccr_sim's CSV and
/// sidecar (ccr::io), pyccr's run results (with or without ccr_io) and the column list in
/// docs/ccr_sim.md (checked by tests/test_columns.cpp) all read this one table: adding a
/// column is one entry in kColumns.
///
/// Offline (above the real-time line): a Columns layout allocates when it is built; row()
/// allocates nothing once `out` has the row's size.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ccr/model.hpp"
#include "ccr/recorder.hpp"
#include "ccr/section_kinds.hpp"
#include "ccr/solver_options.hpp"

namespace ccr {

/// How an entry of the table expands into columns. Consecutive entries that repeat the
/// same way form a group, written index by index: for each section i the group's columns
/// of section i, then those of section i + 1 (kappa1 beta1 theta1 s1 kappa2 ...).
enum class ColumnRepeat {
  once,         ///< one column
  per_section,  ///< one per section i = 1..n: {i} in the pattern
  per_cable,    ///< one per cable, in model order: {i} its section, {k} its number within that section (from 1)
};

/// When an entry's columns are present.
enum class ColumnWhen {
  always,
  orientation_task,  ///< the direction and pose tasks
  direction_task,    ///< the direction task
  pose_task,         ///< the pose task
  spool_radius,      ///< RobotSpec::spool_radii is given
  cable_travel,      ///< RobotSpec::cable_travel is finite
  statics,           ///< the run evaluates the statics (a scenario with a [mechanics] table)
};

/// The statics of one row of a statics run (ccr::io::StaticsRecorder fills it).
struct StaticsRow {
  std::vector<double> tensions;  ///< per cable, model order [N]
  Vec3<double> tip = Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());  ///< the loaded tool point (world) [m]
  int status = 0;                ///< the statics_status column's code
};

/// What a column's value is computed from: the record and the values derived once per row.
struct ColumnInput {
  const StepRecord<double, Dynamic>& record;
  const double* bending;  ///< kappa [1/m], beta [rad], theta [rad] of each section, 3 per section (written_bending)
  const double* spool;    ///< spool radius of each cable [m] (spool_radius columns only)
  const StaticsRow* statics;  ///< the row's statics (statics columns only)
};

/// One entry of the table.
struct ColumnSpec {
  const char* pattern;  ///< name, with {i} (section) and {k} (cable within its section)
  const char* unit;     ///< SI unit ("" for a code)
  ColumnRepeat repeat;
  ColumnWhen when;
  const char* meaning;  ///< what it is (for users)
  const char* how;      ///< how it is computed
  double (*value)(const ColumnInput& in, int index);  ///< its value; index: section or cable (0-based), 0 for once
};

/// The columns, in CSV order. The names and the order of the `always` columns do not change
/// (DESIGN section 6); new columns go after them.
inline constexpr ColumnSpec kColumns[] = {
    {"t_s", "s", ColumnRepeat::once, ColumnWhen::always, "time", "t0 + k dt; the run's last row at t_end",
     [](const ColumnInput& in, int) { return in.record.t; }},
    {"xd_m", "m", ColumnRepeat::once, ColumnWhen::always, "desired tip position x (world)", "the path at t",
     [](const ColumnInput& in, int) { return in.record.xd[0]; }},
    {"yd_m", "m", ColumnRepeat::once, ColumnWhen::always, "desired tip position y", "the path at t",
     [](const ColumnInput& in, int) { return in.record.xd[1]; }},
    {"zd_m", "m", ColumnRepeat::once, ColumnWhen::always, "desired tip position z", "the path at t",
     [](const ColumnInput& in, int) { return in.record.xd[2]; }},
    {"vxd_mps", "m/s", ColumnRepeat::once, ColumnWhen::always, "desired tip velocity x", "the path's analytic velocity at t",
     [](const ColumnInput& in, int) { return in.record.xd_dot[0]; }},
    {"vyd_mps", "m/s", ColumnRepeat::once, ColumnWhen::always, "desired tip velocity y", "the path's analytic velocity at t",
     [](const ColumnInput& in, int) { return in.record.xd_dot[1]; }},
    {"vzd_mps", "m/s", ColumnRepeat::once, ColumnWhen::always, "desired tip velocity z", "the path's analytic velocity at t",
     [](const ColumnInput& in, int) { return in.record.xd_dot[2]; }},
    {"x_m", "m", ColumnRepeat::once, ColumnWhen::always, "tip (tool point) position reached, x", "forward kinematics at q",
     [](const ColumnInput& in, int) { return in.record.x[0]; }},
    {"y_m", "m", ColumnRepeat::once, ColumnWhen::always, "tip position reached, y", "forward kinematics at q",
     [](const ColumnInput& in, int) { return in.record.x[1]; }},
    {"z_m", "m", ColumnRepeat::once, ColumnWhen::always, "tip position reached, z", "forward kinematics at q",
     [](const ColumnInput& in, int) { return in.record.x[2]; }},
    {"ex_m", "m", ColumnRepeat::once, ColumnWhen::always, "tracking error x", "xd_m - x_m",
     [](const ColumnInput& in, int) { return in.record.e[0]; }},
    {"ey_m", "m", ColumnRepeat::once, ColumnWhen::always, "tracking error y", "yd_m - y_m",
     [](const ColumnInput& in, int) { return in.record.e[1]; }},
    {"ez_m", "m", ColumnRepeat::once, ColumnWhen::always, "tracking error z", "zd_m - z_m",
     [](const ColumnInput& in, int) { return in.record.e[2]; }},
    {"kappa{i}_1pm", "1/m", ColumnRepeat::per_section, ColumnWhen::always, "curvature of section i",
     "the variable (paper chart), else beta / s",
     [](const ColumnInput& in, int i) { return in.bending[3 * i]; }},
    {"beta{i}_rad", "rad", ColumnRepeat::per_section, ColumnWhen::always, "bending angle of section i",
     "the variable, or the norm of (u, v) (exponential charts)",
     [](const ColumnInput& in, int i) { return in.bending[3 * i + 1]; }},
    {"theta{i}_rad", "rad", ColumnRepeat::per_section, ColumnWhen::always,
     "orientation (bending-plane) angle of section i, in the run's angle convention",
     "the variable, the fixed plane angle (planar), or atan2(v, u) (exponential charts; 0 at straight)",
     [](const ColumnInput& in, int i) { return in.bending[3 * i + 2]; }},
    {"s{i}_m", "m", ColumnRepeat::per_section, ColumnWhen::always, "arc length of section i",
     "beta / kappa (paper chart), the variable (extensible charts), else L0",
     [](const ColumnInput& in, int i) { return in.record.s[i]; }},
    {"dL{i}_{k}_m", "m", ColumnRepeat::per_cable, ColumnWhen::always,
     "Delta L of cable k of section i: rest-referenced change L_rest - L_now (positive: the cable is shorter; what "
     "the motor winds; includes arc-length changes)",
     "the cable model at q (docs/cables.md)", [](const ColumnInput& in, int c) { return in.record.delta[c]; }},
    {"dLbend{i}_{k}_m", "m", ColumnRepeat::per_cable, ColumnWhen::always,
     "Delta L_bend, the paper's bending-only change (eqs. 18-23 with the physical angles; equals dL when every arc "
     "length is L0)",
     "the cable model at q, against the current arc", [](const ColumnInput& in, int c) { return in.record.delta_bend[c]; }},
    {"vL{i}_{k}_mps", "m/s", ColumnRepeat::per_cable, ColumnWhen::always, "d(Delta L)/dt", "-J_l_q qdot at q",
     [](const ColumnInput& in, int c) { return in.record.speed[c]; }},
    {"aL{i}_{k}_mps2", "m/s^2", ColumnRepeat::per_cable, ColumnWhen::always, "d^2(Delta L)/dt^2",
     "central difference of vL along the flow (eq. 17), O(eps^2)",
     [](const ColumnInput& in, int c) { return in.record.accel[c]; }},
    {"status", "", ColumnRepeat::once, ColumnWhen::always,
     "the step's status code: 0 ok, 1 limit_active, 2 near_singular, 3 unreachable, 4 invalid_input (never "
     "written: the run stops), 5 cap_reached",
     "the worst status of the step that led here and of the record",
     [](const ColumnInput& in, int) { return static_cast<double>(static_cast<int>(in.record.status)); }},
    {"eo_rad", "rad", ColumnRepeat::once, ColumnWhen::orientation_task, "orientation error",
     "the norm of the task's orientation error rows",
     [](const ColumnInput& in, int) { return in.record.orientation_error; }},
    {"dx_des", "", ColumnRepeat::once, ColumnWhen::direction_task, "desired tool z axis, x (world, unit)",
     "the path's direction at t (slerp between its points), else solver.target_direction",
     [](const ColumnInput& in, int) { return in.record.direction_d[0]; }},
    {"dy_des", "", ColumnRepeat::once, ColumnWhen::direction_task, "desired tool z axis, y", "as dx_des",
     [](const ColumnInput& in, int) { return in.record.direction_d[1]; }},
    {"dz_des", "", ColumnRepeat::once, ColumnWhen::direction_task, "desired tool z axis, z", "as dx_des",
     [](const ColumnInput& in, int) { return in.record.direction_d[2]; }},
    {"qw_des", "", ColumnRepeat::once, ColumnWhen::pose_task,
     "desired tool rotation (world from tool) as a unit quaternion, w (>= 0)",
     "the path's rotation at t (slerp between its points), else solver.target_rotation",
     [](const ColumnInput& in, int) { return in.record.rotation_d[0]; }},
    {"qx_des", "", ColumnRepeat::once, ColumnWhen::pose_task, "desired rotation quaternion, x", "as qw_des",
     [](const ColumnInput& in, int) { return in.record.rotation_d[1]; }},
    {"qy_des", "", ColumnRepeat::once, ColumnWhen::pose_task, "desired rotation quaternion, y", "as qw_des",
     [](const ColumnInput& in, int) { return in.record.rotation_d[2]; }},
    {"qz_des", "", ColumnRepeat::once, ColumnWhen::pose_task, "desired rotation quaternion, z", "as qw_des",
     [](const ColumnInput& in, int) { return in.record.rotation_d[3]; }},
    {"phi{i}_{k}_rad", "rad", ColumnRepeat::per_cable, ColumnWhen::spool_radius,
     "motor (spool) angle of cable k of section i from the rest configuration (positive: the spool has wound the "
     "cable in, as dL > 0)",
     "dL / r_spool, r_spool the cable's spool radius (cables.spool_radius)",
     [](const ColumnInput& in, int c) { return in.record.delta[c] / in.spool[c]; }},
    {"binding_cable", "", ColumnRepeat::once, ColumnWhen::cable_travel,
     "the cable that binds: its number in the dL columns' order (from 1) when a cable is at its travel, the one "
     "with the largest abs(dL) if several; 0 when none is",
     "abs(dL) >= (1 - 1e-7) limits.cable_travel at q (ccr::binding_cable)",
     [](const ColumnInput& in, int) { return static_cast<double>(in.record.binding_cable + 1); }},
    {"tau{i}_{k}_N", "N", ColumnRepeat::per_cable, ColumnWhen::statics,
     "tension of cable k of section i (>= 0 pulls): the tensions that hold the shape q without tip load or weight "
     "(what a kinematic controller commands), the smallest in [tau_min, tau_max]",
     "inverse statics at q's strains, no load (statics::InverseStatics)",
     [](const ColumnInput& in, int c) { return in.statics->tensions[static_cast<std::size_t>(c)]; }},
    {"xl_m", "m", ColumnRepeat::once, ColumnWhen::statics,
     "tip (tool point) of the loaded robot, x (world): where those tensions hold it under the [load] table's tip "
     "wrench and gravity",
     "forward statics (statics::StaticsSolver) at t, warm-started from the previous row",
     [](const ColumnInput& in, int) { return in.statics->tip[0]; }},
    {"yl_m", "m", ColumnRepeat::once, ColumnWhen::statics, "tip of the loaded robot, y", "as xl_m",
     [](const ColumnInput& in, int) { return in.statics->tip[1]; }},
    {"zl_m", "m", ColumnRepeat::once, ColumnWhen::statics, "tip of the loaded robot, z", "as xl_m",
     [](const ColumnInput& in, int) { return in.statics->tip[2]; }},
    {"statics_status", "", ColumnRepeat::once, ColumnWhen::statics,
     "the row's statics: 0 ok, 1 the tensions are infeasible (none in range hold q: tau the closest in range), 2 the "
     "forward statics reached its iteration cap (xl_m at a partial load), 3 the loaded equilibrium is unstable "
     "(e.g. past buckling), 4 the statics refused its input (xl_m NaN); the largest code that applies",
     "statics::TensionStatus and statics::StaticsStatus of the row",
     [](const ColumnInput& in, int) { return static_cast<double>(in.statics->status); }},
};

/// Each cable's number within the section it ends on (from 1), in model order: the {k} of
/// the column names (0 for a cable whose section is out of range).
inline std::vector<int> cable_numbers(const RobotSpec<double>& robot) {
  std::vector<int> in_section(robot.lengths.size() + 1, 0), number;
  for (const CableSpec<double>& c : robot.cables) {
    const std::size_t sec = static_cast<std::size_t>(c.section);
    number.push_back(sec >= 1 && sec < in_section.size() ? ++in_section[sec] : 0);
  }
  return number;
}

/// The columns of the runs of one robot and task: the table expanded, and the rows.
class Columns {
 public:
  /// One expanded column: its table entry and its section or cable (0-based).
  struct Entry {
    const ColumnSpec* spec;
    int index;
  };

  /// Expands kColumns for robot (sections, cables in model order, spool radii) and task.
  /// statics: the run evaluates the statics (the statics columns; Scenario::statics()).
  Columns(const RobotSpec<double>& robot, Task task, bool statics = false)
      : robot_(robot), statics_(statics), number_(cable_numbers(robot)) {
    const int n = static_cast<int>(robot.lengths.size());
    const int cables = static_cast<int>(robot.cables.size());
    for (int k = 0; k < cables; ++k)
      spool_.push_back(robot.spool_radii.empty() ? 0.0
                                                 : robot.spool_radii[robot.spool_radii.size() == 1 ? 0u
                                                                                                   : static_cast<std::size_t>(k)]);
    constexpr std::size_t count = sizeof(kColumns) / sizeof(kColumns[0]);
    for (std::size_t a = 0; a < count;) {
      std::size_t b = a + 1;  // [a, b): one group
      while (b < count && kColumns[b].repeat == kColumns[a].repeat && kColumns[a].repeat != ColumnRepeat::once) ++b;
      const int repeats = kColumns[a].repeat == ColumnRepeat::once ? 1
                          : kColumns[a].repeat == ColumnRepeat::per_section ? n
                                                                             : cables;
      for (int j = 0; j < repeats; ++j)
        for (std::size_t e = a; e < b; ++e)
          if (present(kColumns[e].when, task)) {
            entries_.push_back({&kColumns[e], j});
            names_.push_back(name(kColumns[e], j));
          }
      a = b;
    }
    bending_.resize(static_cast<std::size_t>(3 * n));
  }

  /// Whether entries present `when` appear in runs of this robot and task.
  bool present(ColumnWhen when, Task task) const {
    switch (when) {
      case ColumnWhen::always: return true;
      case ColumnWhen::orientation_task: return task != Task::position;
      case ColumnWhen::direction_task: return task == Task::direction;
      case ColumnWhen::pose_task: return task == Task::pose;
      case ColumnWhen::spool_radius: return !robot_.spool_radii.empty();
      case ColumnWhen::cable_travel: return std::isfinite(robot_.cable_travel);
      case ColumnWhen::statics: return statics_;
    }
    return false;
  }

  /// Column names, in order.
  const std::vector<std::string>& names() const { return names_; }
  /// The expanded columns, in order.
  const std::vector<Entry>& entries() const { return entries_; }
  /// Number of columns.
  std::size_t size() const { return entries_.size(); }
  /// The position of the column called name in names(), or size() when the run has none.
  std::size_t index(const std::string& name) const {
    return static_cast<std::size_t>(std::find(names_.begin(), names_.end(), name) - names_.begin());
  }

  /// The values of one record, in names() order; out is resized to size(). statics: the
  /// row's statics, required when the layout has the statics columns.
  void row(const StepRecord<double, Dynamic>& record, std::vector<double>& out, const StaticsRow* statics = nullptr) {
    if (statics_ && (!statics || statics->tensions.size() != robot_.cables.size()))
      throw std::invalid_argument("Columns::row: this layout has the statics columns: give the row's statics");
    int offset = 0;
    for (int i = 0; i < static_cast<int>(robot_.lengths.size()); ++i) {
      double* b = bending_.data() + 3 * i;
      written_bending(robot_.section_chart(i), record.q.data() + offset, record.s[i], robot_.plane_angle(i), b[0],
                      b[1], b[2]);
      offset += dof_per_section(robot_.section_chart(i));
    }
    const ColumnInput in{record, bending_.data(), spool_.data(), statics};
    out.resize(entries_.size());
    for (std::size_t c = 0; c < entries_.size(); ++c) out[c] = entries_[c].spec->value(in, entries_[c].index);
  }

 private:
  /// The name of entry spec for section or cable j (0-based).
  std::string name(const ColumnSpec& spec, int j) const {
    std::string out;
    for (const char* p = spec.pattern; *p; ++p) {
      if (p[0] == '{' && p[1] != '\0' && p[2] == '}') {
        const std::size_t at = static_cast<std::size_t>(j);
        const int value = spec.repeat == ColumnRepeat::per_section ? j + 1
                          : p[1] == 'i'                            ? robot_.cables[at].section
                                                                   : number_[at];
        out += std::to_string(value);
        p += 2;
      } else {
        out += *p;
      }
    }
    return out;
  }

  RobotSpec<double> robot_;
  bool statics_ = false;
  std::vector<int> number_;      ///< each cable's number within its section (from 1)
  std::vector<double> spool_;    ///< each cable's spool radius [m] (0 without spool radii)
  std::vector<Entry> entries_;
  std::vector<std::string> names_;
  std::vector<double> bending_;  ///< row(): kappa, beta, theta per section
};

/// The column list of docs/ccr_sim.md: a Markdown table (column, unit, present, meaning,
/// how computed), one line per entry of kColumns.
inline std::string columns_markdown() {
  std::string out = "| column | unit | present | meaning | how it is computed |\n|---|---|---|---|---|\n";
  for (const ColumnSpec& c : kColumns) {
    const char* when = c.when == ColumnWhen::always             ? "always"
                       : c.when == ColumnWhen::orientation_task ? "direction and pose tasks"
                       : c.when == ColumnWhen::direction_task   ? "direction task"
                       : c.when == ColumnWhen::pose_task        ? "pose task"
                       : c.when == ColumnWhen::cable_travel     ? "with a finite limits.cable_travel"
                       : c.when == ColumnWhen::statics          ? "with a [mechanics] table"
                                                                 : "with cables.spool_radius";
    out += std::string("| `") + c.pattern + "` | " + c.unit + " | " + when + " | " + c.meaning + " | " + c.how + " |\n";
  }
  return out;
}

}  // namespace ccr
