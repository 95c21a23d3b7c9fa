// The sidecar fields that describe a robot's sections beyond the common chart: each
// section's kind, the planar sections' fixed plane angles and the rigid spacers. Shared
// by the scenario's echo (scenario.cpp) and the run's sidecar (trajectory.cpp).
#pragma once

#include "ccr/model.hpp"
#include "json_writer.hpp"

namespace ccr::io::detail {

/// Writes "section_charts", "plane_angles_rad" and "spacers" [{after, length_m}] of robot.
inline void write_section_layout(JsonWriter& w, const RobotSpec<double>& robot) {
  const int n = static_cast<int>(robot.lengths.size());
  w.key("section_charts").begin_array(true);
  for (int i = 0; i < n; ++i) w.value(to_string(robot.section_chart(i)));
  w.end_array();
  w.key("plane_angles_rad").begin_array(true);
  for (int i = 0; i < n; ++i) w.value(robot.plane_angle(i));
  w.end_array();
  w.key("spacers").begin_array();
  for (const SpacerSpec<double>& sp : robot.spacers) {
    w.begin_object();
    w.key("after").value(sp.after);
    w.key("length_m").value(sp.length);
    w.end_object();
  }
  w.end_array();
}

}  // namespace ccr::io::detail
