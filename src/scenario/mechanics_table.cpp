// The [mechanics] table: the backbone's stiffness and mass per section, the cables' tension
// ranges and the constant-strain pieces per section (RobotSpec::mechanics; docs/scenarios.md).

#include <cmath>
#include <string>
#include <vector>

#include "ccr/statics/mechanics.hpp"
#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kMechanicsKeys = {
    "youngs_modulus",    "shear_modulus",       "poisson_ratio",   "outer_radius",    "inner_radius",
    "bending_stiffness", "torsional_stiffness", "axial_stiffness", "mass_per_length", "density",
    "disk_mass",         "extensible",          "tau_min",         "tau_max",         "pieces"};

/// The per-section members of statics::SectionMechanics read from [mechanics], by key.
struct SectionNumber {
  const char* key;
  double statics::SectionMechanics<double>::*member;
};
const SectionNumber kSectionNumbers[] = {
    {"youngs_modulus", &statics::SectionMechanics<double>::youngs_modulus},
    {"shear_modulus", &statics::SectionMechanics<double>::shear_modulus},
    {"poisson_ratio", &statics::SectionMechanics<double>::poisson_ratio},
    {"outer_radius", &statics::SectionMechanics<double>::outer_radius},
    {"inner_radius", &statics::SectionMechanics<double>::inner_radius},
    {"bending_stiffness", &statics::SectionMechanics<double>::bending_stiffness},
    {"torsional_stiffness", &statics::SectionMechanics<double>::torsional_stiffness},
    {"axial_stiffness", &statics::SectionMechanics<double>::axial_stiffness},
    {"mass_per_length", &statics::SectionMechanics<double>::mass_per_length},
    {"disk_mass", &statics::SectionMechanics<double>::disk_mass},
};

void read_mechanics(Parser& p, Scenario& sc) {
  const toml::table* mechanics = p.table("mechanics");
  if (!mechanics) return;
  const Model<double, Dynamic>& model = p.model(sc);
  p.check_keys(*mechanics, "mechanics", kMechanicsKeys);
  const int n = model.n;
  statics::MechanicsSpec<double>& spec = sc.robot.mechanics;
  spec.sections.assign(static_cast<std::size_t>(n), statics::SectionMechanics<double>{});
  for (const SectionNumber& f : kSectionNumbers)
    if (const toml::node* v = p.node_at(mechanics, f.key)) {
      const std::vector<double> values = p.per_section(std::string("mechanics.") + f.key, *v, n);
      for (int i = 0; i < n; ++i) spec.sections[static_cast<std::size_t>(i)].*f.member = values[static_cast<std::size_t>(i)];
    }
  if (const toml::node* v = p.node_at(mechanics, "extensible")) {
    const std::string key = "mechanics.extensible";
    std::vector<bool> flags;
    if (v->is_array()) {
      const toml::array& a = *v->as_array();
      if (static_cast<int>(a.size()) != n)
        p.fail(key, v, "must be a boolean or an array of " + std::to_string(n) + " booleans, one per section (got " +
                         std::to_string(a.size()) + ")");
      for (std::size_t i = 0; i < a.size(); ++i) flags.push_back(p.boolean(key + "[" + std::to_string(i + 1) + "]", a[i]));
    } else {
      flags.assign(static_cast<std::size_t>(n), p.boolean(key, *v));
    }
    for (int i = 0; i < n; ++i) spec.sections[static_cast<std::size_t>(i)].extensible = flags[static_cast<std::size_t>(i)];
  }
  if (const toml::node* v = p.node_at(mechanics, "pieces")) {
    const long long pieces = p.integer("mechanics.pieces", *v);
    if (pieces < 1 || pieces > statics::kMaxPieces)
      p.fail("mechanics.pieces", v, "must be an integer in 1.." + std::to_string(statics::kMaxPieces) + " (got " + repr(*v) + ")");
    spec.pieces = static_cast<int>(pieces);
  }
  // density [kg/m^3]: the mass per length of the tube the radii describe.
  if (const toml::node* v = p.node_at(mechanics, "density")) {
    if (p.node_at(mechanics, "mass_per_length"))
      p.fail("mechanics.density", v, "give mechanics.density [kg/m^3] or mechanics.mass_per_length [kg/m], not both");
    const std::vector<double> rho = p.per_section("mechanics.density", *v, n);
    for (int i = 0; i < n; ++i) {
      statics::SectionMechanics<double>& s = spec.sections[static_cast<std::size_t>(i)];
      const double r = rho[static_cast<std::size_t>(i)];
      const std::string key = "mechanics.density" + (v->is_array() ? "[" + std::to_string(i + 1) + "]" : std::string());
      if (!std::isfinite(r) || r < 0) p.fail(key, v, "must be finite and >= 0 kg/m^3 (got " + short_double(r) + ")");
      if (!p.node_at(mechanics, "outer_radius"))
        p.fail("mechanics.density", v, "needs mechanics.outer_radius (the backbone's cross-section)");
      s.mass_per_length = r * kPi * (s.outer_radius * s.outer_radius - s.inner_radius * s.inner_radius);
    }
  }
  // Tension ranges: a number (every cable) or one per cable in the order the cables are listed.
  const toml::node* lo = p.node_at(mechanics, "tau_min");
  const toml::node* hi = p.node_at(mechanics, "tau_max");
  const std::size_t cables = sc.robot.cables.size();
  auto per_cable = [&](const char* name, const toml::node* v) {
    const std::string key = std::string("mechanics.") + name;
    if (!v) return std::vector<double>();
    if (v->is_number()) return std::vector<double>(cables, p.number(key, *v));
    std::vector<double> values = p.numbers(key, *v);
    if (values.size() != cables)
      p.fail(key, v, "must be a number (every cable) or an array of " + std::to_string(cables) +
                       " numbers, one per cable (got " + std::to_string(values.size()) + ")");
    if (!p.cable_order.empty()) {  // the file's order -> the model's (sorted by section)
      std::vector<double> sorted;
      for (std::size_t k : p.cable_order) sorted.push_back(values[k]);
      values = sorted;
    }
    return values;
  };
  const std::vector<double> tau_min = per_cable("tau_min", lo), tau_max = per_cable("tau_max", hi);
  if (cables > 0 && (lo || hi)) {
    spec.tensions.assign(cables, statics::TensionRange<double>{});
    for (std::size_t k = 0; k < cables; ++k) {
      if (lo) spec.tensions[k].tau_min = tau_min[k];
      if (hi) spec.tensions[k].tau_max = tau_max[k];
    }
  } else if (cables == 0 && (lo || hi)) {
    p.fail(lo ? "mechanics.tau_min" : "mechanics.tau_max", lo ? lo : hi, "the robot has no cables (layout \"none\")");
  }
  statics::Mechanics<double, Dynamic> mech;
  const BuildResult built = statics::make_mechanics(model, spec, mech);
  if (built.status == Status::ok) return;
  // make_mechanics names mechanics.sections[i].<member> or mechanics.tensions[k].<tau_min|tau_max>;
  // the file wrote mechanics.<member> (a number, or an array: [i] as written).
  const FieldPath& field = built.field;
  if (field.head == "cables.model")
    p.fail("cables.model", p.find("cables.model") ? p.find("cables.model") : mechanics,
         "with a [mechanics] table: " + built.rule + " (got \"" + built.value + "\")");
  std::string name = field.tail.empty() ? field.head : field.tail.substr(1);
  if (field.head == "mechanics.sections" && field.tail.empty()) name = "youngs_modulus";
  if (field.head == "mechanics.sections" && (name == "mass_per_length") && p.node_at(mechanics, "density"))
    name = "density";
  const std::string key = "mechanics." + name;
  const toml::node* node = p.node_at(mechanics, name);
  int index = field.index;
  if (field.head == "mechanics.tensions" && index > 0 && !p.cable_order.empty())
    index = static_cast<int>(p.cable_order[static_cast<std::size_t>(index - 1)]) + 1;  // the file's position
  std::string text = key;
  if (node && node->is_array() && index > 0) text += "[" + std::to_string(index) + "]";
  else if (index > 0 && field.head == "mechanics.sections") text += " (section " + std::to_string(index) + ")";
  throw ScenarioError(p.where(key, node ? node : mechanics) + text + (built.value.empty() ? "" : " = " + built.value) +
                      ": " + built.rule);
}

void write_mechanics(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>&) {
  const statics::MechanicsSpec<double>& m = sc.robot.mechanics;
  w.key("pieces").value(m.pieces);
  w.key("sections").begin_array();
  for (const statics::SectionMechanics<double>& s : m.sections) {
    w.begin_object();
    w.key("youngs_modulus_Pa").value(s.youngs_modulus);
    w.key("shear_modulus_Pa").value(s.shear_modulus);
    w.key("poisson_ratio").value(s.poisson_ratio);
    w.key("outer_radius_m").value(s.outer_radius);
    w.key("inner_radius_m").value(s.inner_radius);
    w.key("bending_stiffness_Nm2").value(s.bending_stiffness);
    w.key("torsional_stiffness_Nm2").value(s.torsional_stiffness);
    w.key("axial_stiffness_N").value(s.axial_stiffness);
    w.key("mass_per_length_kgpm").value(s.mass_per_length);
    w.key("disk_mass_kg").value(s.disk_mass);
    w.key("extensible").value(s.extensible);
    w.end_object();
  }
  w.end_array();
  w.key("tensions").begin_array();  // per cable, model order (empty: every cable [0, inf))
  for (const statics::TensionRange<double>& t : m.tensions) {
    w.begin_object();
    w.key("tau_min_N").value(t.tau_min);
    w.key("tau_max_N").value(t.tau_max);
    w.end_object();
  }
  w.end_array();
}

bool has_statics(const Scenario& sc) { return sc.statics(); }

}  // namespace

extern const ScenarioTable mechanics_table = {"mechanics", read_mechanics, nullptr, write_mechanics, has_statics};

}  // namespace ccr::io::scenario_parser
