// The [cables] table: the holes' layout (a preset or an explicit list), the cable model,
// the disks and the spool radii (docs/scenarios.md).

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ccr/columns.hpp"
#include "../robot_json.hpp"
#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kCableCommonKeys = {"layout", "model", "disk_gaps", "disk_thickness", "spool_radius"};
const std::vector<std::string> kCableListKeys = {"section", "radius", "angle", "angle_deg"};
const std::vector<std::string> kLayouts = {"paper", "constant_disks", "varied_disks", "explicit", "none"};

/// Layout-specific keys of [cables].
std::vector<std::string> layout_keys(const std::string& layout) {
  if (layout == "paper" || layout == "constant_disks") return {"radius"};
  if (layout == "varied_disks") return {"radii"};
  if (layout == "explicit") return {"list", "shared_holes"};
  return {};
}

void read_cables(Parser& p, Scenario& sc) {
  RobotSpec<double>& r = sc.robot;
  const int n = static_cast<int>(r.lengths.size());
  const toml::table* cables = p.table("cables");
  std::string layout = "paper";
  if (const toml::node* l = p.node_at(cables, "layout")) layout = p.choice("cables.layout", *l, kLayouts);
  sc.cable_layout = layout;
  if (cables) {
    std::vector<std::string> allowed = kCableCommonKeys;
    for (const std::string& k : layout_keys(layout)) allowed.push_back(k);
    std::vector<std::pair<std::string, std::string>> elsewhere;
    for (const std::string& other : kLayouts)
      for (const std::string& k : layout_keys(other))
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
          elsewhere.push_back({k, "not used by layout \"" + layout + "\" (it belongs to layout \"" + other + "\")"});
    p.check_keys(*cables, "cables", allowed, elsewhere);
  }
  if (const toml::node* m = p.node_at(cables, "model"))
    r.cable_model = p.choice("cables.model", *m, {"continuous", "discrete"}) == "continuous" ? CableModel::continuous
                                                                                          : CableModel::discrete;
  if (const toml::node* g = p.node_at(cables, "disk_gaps")) {
    const long long gaps = p.integer("cables.disk_gaps", *g);
    if (gaps < 1 || gaps > 1000000) p.fail("cables.disk_gaps", g, "must be an integer in 1..1000000 (got " + repr(*g) + ")");
    r.disk_gaps = static_cast<int>(gaps);
  }
  if (auto t = p.opt_number(cables, "cables", "disk_thickness")) r.disk_thickness = *t;
  if (r.cable_model == CableModel::continuous) {
    // Recorded but unused by the continuous model; still checked as the discrete model would.
    if (!std::isfinite(r.disk_thickness) || r.disk_thickness < 0)
      p.fail("cables.disk_thickness", p.node_at(cables, "disk_thickness"), "must be finite and >= 0 m");
  }

  r.shared_holes = layout == "paper";
  if (const toml::node* h = p.node_at(cables, "shared_holes")) r.shared_holes = p.boolean("cables.shared_holes", *h);
  r.cables.clear();
  if (layout == "paper" || layout == "constant_disks") {
    double radius = 0.01;
    if (auto v = p.opt_number(cables, "cables", "radius")) radius = *v;
    r.cables = layout == "paper" ? paper_cables<double>(n, radius) : constant_disk_cables<double>(n, radius);
  } else if (layout == "varied_disks") {
    const toml::node* radii = p.node_at(cables, "radii");
    if (!radii) p.fail("cables.radii", cables, "required by layout \"varied_disks\": one hole radius per section [m]");
    const std::vector<double> v = p.numbers("cables.radii", *radii);
    if (static_cast<int>(v.size()) != n)
      p.fail("cables.radii", radii, "must give one radius per section (" + std::to_string(n) + "), got " +
                                      std::to_string(v.size()));
    r.cables = varied_disk_cables<double>(v);
  } else if (layout == "explicit") {
    const toml::node* list = p.node_at(cables, "list");
    if (!list) p.fail("cables.list", cables, "required by layout \"explicit\": [{section = 1, radius = 0.01, angle_deg = 0}, ...]");
    const toml::array& a = p.array("cables.list", *list);
    if (a.empty()) p.fail("cables.list", list, "must hold at least one cable (or use layout = \"none\")");
    p.for_each_table("cables.list", *list, "a table {section = ..., radius = ..., angle = ...}", kCableListKeys,
                     [&](const std::string& key, const toml::table& e, const toml::node& node) {
      CableSpec<double> c;
      const toml::node* sec = e.get("section");
      if (!sec) p.fail(key + ".section", &node, "required: the section the cable ends on, from 1");
      const long long s = p.integer(key + ".section", *sec);
      if (s < 1 || s > n) p.fail(key + ".section", sec, "must be in 1.." + std::to_string(n) + " (got " + repr(*sec) + ")");
      c.section = static_cast<int>(s);
      const toml::node* rad = e.get("radius");
      if (!rad) p.fail(key + ".radius", &node, "required: the pitch radius of the hole [m]");
      c.radius = p.number(key + ".radius", *rad);
      const auto angle = p.opt_angle(&e, key, "angle");
      if (!angle) p.fail(key + ".angle", &node, "required: the hole angle, angle [rad] or angle_deg [deg]");
      c.angle = *angle;
      r.cables.push_back(c);
    });
    p.cable_order.resize(r.cables.size());
    for (std::size_t k = 0; k < p.cable_order.size(); ++k) p.cable_order[k] = k;
  }
  // Spool radii (motor-angle columns): one number for every cable, or one per cable in the
  // order the cables are listed; make_model checks the values.
  if (const toml::node* sp = p.node_at(cables, "spool_radius")) {
    const std::size_t count = r.cables.size();
    if (count == 0) p.fail("cables.spool_radius", sp, "the robot has no cables to wind (layout \"none\")");
    if (sp->is_number()) {
      const double radius = p.number("cables.spool_radius", *sp);
      if (!std::isfinite(radius) || !(radius > 0))
        p.fail("cables.spool_radius", sp, "a spool radius must be finite and > 0 m (got " + repr(*sp) + ")");
      r.spool_radii.assign(count, radius);
    } else {
      r.spool_radii = p.numbers("cables.spool_radius", *sp);
      if (r.spool_radii.size() != count)
        p.fail("cables.spool_radius", sp, "must be a number (every cable) or an array of " + std::to_string(count) +
                                            " numbers, one per cable (got " + std::to_string(r.spool_radii.size()) + ")");
    }
  }
}

void write_cables(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>& model) {
  const RobotSpec<double>& r = sc.robot;
  w.key("layout").value(sc.cable_layout);
  detail::write_disk_model(w, r);
  w.key("shared_holes").value(r.shared_holes);
  w.key("count").value(static_cast<int>(r.cables.size()));
  w.key("list").begin_array();
  const std::vector<int> index = cable_numbers(r);
  for (std::size_t k = 0; k < r.cables.size(); ++k) {
    w.begin_object();
    detail::write_cable_hole(w, r.cables[k], index[k]);
    w.key("rest_length_m").value(model.cable_rest_length[static_cast<Eigen::Index>(k)]);
    if (!r.spool_radii.empty()) w.key("spool_radius_m").value(r.spool_radii[r.spool_radii.size() == 1 ? 0 : k]);
    w.end_object();
  }
  w.end_array();
}

}  // namespace

extern const ScenarioTable cables_table = {"cables", read_cables, nullptr, write_cables};

}  // namespace ccr::io::scenario_parser
