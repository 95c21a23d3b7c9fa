// The [robot] table: the sections (lengths, kinds, plane angles, spacers), the angle
// convention and the base and tool transforms (docs/scenarios.md).

#include <cmath>
#include <string>
#include <vector>

#include "../robot_json.hpp"
#include "json_values.hpp"
#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kRobotKeys = {"lengths",        "chart",          "angles",
                                             "section_charts", "plane_angles",   "plane_angles_deg", "spacers",
                                             "base_position",  "base_rotation",  "base_rotation_rpy",
                                             "base_rotation_rpy_deg",            "tool_offset",
                                             "tool_rotation",  "tool_rotation_rpy", "tool_rotation_rpy_deg"};
const std::vector<std::string> kSpacerKeys = {"after", "length"};

/// The chart names, in the enum's order (scenario files and messages).
std::vector<std::string> chart_names() {
  std::vector<std::string> names;
  for (const Chart c : kCharts) names.push_back(to_string(c));
  return names;
}

/// The chart of a name from chart_names().
Chart chart_named(const std::string& name) {
  for (const Chart c : kCharts)
    if (name == to_string(c)) return c;
  return Chart::paper;
}

void read_robot(Parser& p, Scenario& sc) {
  const toml::table* robot = p.table("robot");
  if (!robot) throw ScenarioError(p.source() + ": [robot]: required (at least robot.lengths, the section lengths [m])");
  p.check_keys(*robot, "robot", kRobotKeys);
  RobotSpec<double>& r = sc.robot;
  const toml::node* lengths = p.node_at(robot, "lengths");
  if (!lengths) p.fail("robot.lengths", robot, "required: the nominal arc length L0 of each section [m], e.g. [0.3, 0.5, 0.7]");
  r.lengths = p.numbers("robot.lengths", *lengths);
  if (r.lengths.empty()) p.fail("robot.lengths", lengths, "at least one section is required");
  if (const toml::node* n = p.node_at(robot, "chart")) r.chart = chart_named(p.choice("robot.chart", *n, chart_names()));
  if (const toml::node* n = p.node_at(robot, "section_charts")) {
    const toml::array& a = p.array("robot.section_charts", *n);
    for (std::size_t k = 0; k < a.size(); ++k)
      r.section_charts.push_back(chart_named(p.choice("robot.section_charts[" + std::to_string(k + 1) + "]", a[k], chart_names())));
  }
  const toml::node* planes = p.node_at(robot, "plane_angles");
  const toml::node* planes_deg = p.node_at(robot, "plane_angles_deg");
  if (planes && planes_deg) p.fail("robot.plane_angles_deg", planes_deg, "give robot.plane_angles [rad] or robot.plane_angles_deg [deg], not both");
  if (planes) r.plane_angles = p.numbers("robot.plane_angles", *planes);
  if (planes_deg) {
    p.plane_angles_key = "robot.plane_angles_deg";
    const std::vector<double> degrees = p.numbers("robot.plane_angles_deg", *planes_deg);
    for (std::size_t k = 0; k < degrees.size(); ++k) {
      if (!std::isfinite(degrees[k]))
        p.fail("robot.plane_angles_deg", planes_deg, "element " + std::to_string(k + 1) + " must be finite [deg] (got " +
                                                       repr(planes_deg->as_array()->at(k)) + ")");
      r.plane_angles.push_back(degrees[k] * kDeg);
    }
  }
  if (const toml::node* n = p.node_at(robot, "spacers")) {
    p.for_each_table("robot.spacers", *n, "a table {after = 1, length = 0.05}", kSpacerKeys,
                     [&](const std::string& key, const toml::table& e, const toml::node& node) {
      SpacerSpec<double> sp;
      const toml::node* after = e.get("after");
      if (!after) p.fail(key + ".after", &node, "required: the section the spacer follows, from 1");
      const long long at = p.integer(key + ".after", *after);
      if (at < 1 || at > 1000000) p.fail(key + ".after", after, "must be a section number (got " + repr(*after) + ")");
      sp.after = static_cast<int>(at);
      const toml::node* length = e.get("length");
      if (!length) p.fail(key + ".length", &node, "required: the spacer's length [m]");
      sp.length = p.number(key + ".length", *length);
      r.spacers.push_back(sp);
    });
  }
  if (const toml::node* n = p.node_at(robot, "angles"))
    r.angles = p.choice("robot.angles", *n, {"absolute", "relative"}) == "absolute" ? AngleConvention::absolute
                                                                                 : AngleConvention::relative;
  if (const toml::node* n = p.node_at(robot, "base_position")) r.base_position = p.vec3("robot.base_position", *n);
  if (const toml::node* n = p.node_at(robot, "tool_offset")) r.tool_offset = p.vec3("robot.tool_offset", *n);
  if (auto R = p.opt_rotation(robot, "robot", "base_rotation", &p.base_rotation_key)) r.base_rotation = *R;
  if (auto R = p.opt_rotation(robot, "robot", "tool_rotation", &p.tool_rotation_key)) r.tool_rotation = *R;
}

void write_robot(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>& model) {
  const RobotSpec<double>& r = sc.robot;
  const int n = model.n;
  w.key("sections").value(n);
  w.key("lengths_m").numbers(r.lengths);
  detail::write_sections(w, r);
  w.key("dof").value(model.dof());
  w.key("joint_variables").begin_array(true);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < model.section_dof(i); ++c) w.value(variable_name(model.charts[i], c) + std::to_string(i + 1));
  w.end_array();
  w.key("joint_units").begin_array(true);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < model.section_dof(i); ++c) w.value(variable_unit(model.charts[i], c));
  w.end_array();
  w.key("base_position_m").numbers(to_vector(r.base_position));
  w.key("base_rotation");
  write_matrix(w, r.base_rotation);
  w.key("tool_offset_m").numbers(to_vector(r.tool_offset));
  w.key("tool_rotation");
  write_matrix(w, r.tool_rotation);
}

}  // namespace

extern const ScenarioTable robot_table = {"robot", read_robot, nullptr, write_robot};

}  // namespace ccr::io::scenario_parser
