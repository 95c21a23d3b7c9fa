// The scenario parser's reader: what is not inline in parser.hpp (the library's
// messages located in the file, the model of the robot tables).

#include "parser.hpp"

namespace ccr::io::scenario_parser {

void Parser::fail_library(const BuildResult& result) const {
  // The library names the field it checked (ccr::FieldPath: head, 1-based index, tail);
  // map it to the scenario key that set it.
  const std::string& message = result.message;
  const FieldPath& field = result.field;
  const std::string lead = field.text();
  std::string key = field.key();
  int index = field.index;
  if (field.head == "cables" && index > 0) {
    if (!cable_order.empty()) {
      key = "cables.list";
    } else {
      key = find("cables.radii") ? "cables.radii" : "cables.radius";
      if (!find(key)) key = "cables.layout";
      index = 0;
    }
  } else if (index > 0) {
    key = field.head == "robot.plane_angles" && !plane_angles_key.empty() ? plane_angles_key : field.head;
  } else if (key == "robot.plane_angles" && !plane_angles_key.empty()) {
    key = plane_angles_key;
  } else if (key == "robot.base_rotation" && !base_rotation_key.empty()) {
    key = base_rotation_key;
  } else if (key == "robot.tool_rotation" && !tool_rotation_key.empty()) {
    key = tool_rotation_key;
  } else if (key == "solver.target_rotation" && !target_rotation_key.empty()) {
    key = target_rotation_key;
  } else if (key == "cables" && find("cables.layout")) {
    key = "cables.layout";
  }
  const toml::node* node = find(key);
  if (!node && key.rfind("path", 0) == 0) node = find("path.type");
  if (!node && key.rfind("path", 0) == 0) node = find("path");
  std::string got;
  if (node && result.value.empty() && message.find("(got") == std::string::npos) {
    if (node->is_array() && index >= 1 && static_cast<std::size_t>(index) <= node->as_array()->size()) {
      const toml::node& e = (*node->as_array())[static_cast<std::size_t>(index - 1)];
      if (!e.is_table() && !e.is_array()) got = " (got " + repr(e) + ")";
    } else if (!node->is_table() && !node->is_array()) {
      got = " (got " + repr(*node) + ")";
    }
  }
  std::string msg = message;
  if (field.head == "cables" && field.index > 0) {
    if (key == "cables.list") {
      // Explicit list (still in the user's order when make_model ran): cables[k] is cables.list[k].
      for (std::size_t at = msg.find("cables["); at != std::string::npos; at = msg.find("cables[", at + 12))
        msg.replace(at, 7, "cables.list[");
      if (node && node->is_array() && index >= 1 && static_cast<std::size_t>(index) <= node->as_array()->size())
        node = &(*node->as_array())[static_cast<std::size_t>(index - 1)];
    } else if (lead.find("].radius") != std::string::npos) {
      // A preset layout: the radius the user gave.
      msg = key + " (cable " + lead.substr(7, lead.find(']') - 7) + ")" + message.substr(lead.size());
    }
  } else if (key == plane_angles_key && index >= 1 && node && node->is_array() &&
             static_cast<std::size_t>(index) <= node->as_array()->size()) {
    // Degrees in the file: the angle as written, not the library's value in rad.
    msg = key + "[" + std::to_string(index) + "] = " + repr((*node->as_array())[static_cast<std::size_t>(index - 1)]) +
          ": " + result.rule;
  }
  throw ScenarioError(where(key, node) + msg + got);
}

const Model<double, Dynamic>& Parser::model(Scenario& sc) {
  if (model_built_) return model_;
  // The model validates lengths, transforms, cables, disks and limits.
  const BuildResult built = make_model(sc.robot, model_);
  if (built.status != Status::ok) fail_library(built);
  model_built_ = true;
  // Cables numbered within their section in list order: sort the model's list by section.
  if (!cable_order.empty()) {
    std::stable_sort(cable_order.begin(), cable_order.end(), [&](std::size_t a, std::size_t b) {
      return sc.robot.cables[a].section < sc.robot.cables[b].section;
    });
    std::vector<CableSpec<double>> sorted;
    for (std::size_t k : cable_order) sorted.push_back(sc.robot.cables[k]);
    sc.robot.cables = sorted;
    if (!sc.robot.spool_radii.empty()) {
      std::vector<double> radii;
      for (std::size_t k : cable_order) radii.push_back(sc.robot.spool_radii[k]);
      sc.robot.spool_radii = radii;
    }
  }
  return model_;
}

}  // namespace ccr::io::scenario_parser
