// The robot's description in JSON, written once for the scenario JSON (the robot and
// cables tables, src/scenario/) and the run's sidecar (trajectory.cpp): the sections'
// kinds and angle convention, the disk model, and each cable's hole.
#pragma once

#include "ccr/model.hpp"
#include "json_writer.hpp"

namespace ccr::io::detail {

/// Writes "chart", "section_charts", "plane_angles_rad", "spacers" [{after, length_m}]
/// and "angles" of robot.
inline void write_sections(JsonWriter& w, const RobotSpec<double>& robot) {
  const int n = static_cast<int>(robot.lengths.size());
  w.key("chart").value(to_string(robot.chart));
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
  w.key("angles").value(to_string(robot.angles));
}

/// Writes "model", "disk_gaps" and "disk_thickness_m" of robot (the cables' disk model).
inline void write_disk_model(JsonWriter& w, const RobotSpec<double>& robot) {
  w.key("model").value(to_string(robot.cable_model));
  w.key("disk_gaps").value(robot.disk_gaps);
  w.key("disk_thickness_m").value(robot.disk_thickness);
}

/// Writes "section", "index" (its number within the section, ccr::cable_numbers),
/// "radius_m", "angle_rad" and "angle_deg" of one cable, inside the caller's object.
inline void write_cable_hole(JsonWriter& w, const CableSpec<double>& cable, int index) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  w.key("section").value(cable.section);
  w.key("index").value(index);
  w.key("radius_m").value(cable.radius);
  w.key("angle_rad").value(cable.angle);
  w.key("angle_deg").value(cable.angle / kDeg);
}

}  // namespace ccr::io::detail
