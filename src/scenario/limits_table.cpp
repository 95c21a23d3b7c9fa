// The [limits] table: each section's bending, curvature and arc-length limits and the
// cables' travel (docs/scenarios.md), checked under the keys and in the units the file
// wrote.

#include <cmath>
#include <string>
#include <vector>

#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kLimitKeys = {"beta_max",    "beta_max_deg",  "kappa_max",  "s_min",
                                             "s_min_ratio", "s_max",         "s_max_ratio", "cable_travel"};

void read_limits(Parser& p, Scenario& sc) {
  RobotSpec<double>& r = sc.robot;
  const int n = static_cast<int>(r.lengths.size());
  const toml::table* limits = p.table("limits");
  r.limits.assign(static_cast<std::size_t>(n), SectionLimits<double>{});
  if (!limits) return;
  p.check_keys(*limits, "limits", kLimitKeys);
  auto exclusive = [&](const std::string& a, const std::string& b, const std::string& unit_a, const std::string& unit_b) {
    if (p.node_at(limits, a) && p.node_at(limits, b))
      p.fail("limits." + b, p.node_at(limits, b),
           "give limits." + a + " [" + unit_a + "] or limits." + b + " [" + unit_b + "], not both");
  };
  exclusive("beta_max", "beta_max_deg", "rad", "deg");
  exclusive("s_min", "s_min_ratio", "m", "fraction of L0");
  exclusive("s_max", "s_max_ratio", "m", "fraction of L0");
  // Each limit is checked here under the key the file wrote and in its unit (make_model
  // checks the converted values, in rad and m, under its own field names):
  // written(name, ok, rule) gives limits.<name> per section (empty when absent), each
  // value v of section i passing ok(v, i), else fails naming limits.<name> (or
  // limits.<name>[i] for an array) with rule.
  auto written = [&](const std::string& name, auto&& ok, auto&& rule) {
    const toml::node* v = p.node_at(limits, name);
    if (!v) return std::vector<double>();
    const std::vector<double> values = p.per_section("limits." + name, *v, n);
    for (int i = 0; i < n; ++i) {
      if (ok(values[static_cast<std::size_t>(i)], i)) continue;
      const bool listed = v->is_array();
      const toml::node& e = listed ? (*v->as_array())[static_cast<std::size_t>(i)] : *v;
      const std::string key = "limits." + name + (listed ? "[" + std::to_string(i + 1) + "]" : "");
      throw ScenarioError(p.where("limits." + name, &e) + key + ": " + rule(i) + " (got " + repr(e) + ")");
    }
    return values;
  };
  auto positive = [](double v, int) { return v > 0; };  // false for NaN; inf: no limit
  auto finite_non_negative = [](double v, int) { return std::isfinite(v) && v >= 0; };
  const auto length = [&](int i) { return r.lengths[static_cast<std::size_t>(i)]; };
  const std::vector<double> beta = written("beta_max", positive, [](int) { return std::string("must be > 0 rad"); });
  const std::vector<double> beta_deg = written("beta_max_deg", positive, [](int) { return std::string("must be > 0 deg"); });
  const std::vector<double> kappa = written("kappa_max", positive, [](int) { return std::string("must be > 0 1/m"); });
  const std::vector<double> s_min =
      written("s_min", finite_non_negative, [](int) { return std::string("must be finite and >= 0 m"); });
  const std::vector<double> s_min_ratio = written("s_min_ratio", finite_non_negative, [](int) {
    return std::string("must be finite and >= 0 (a fraction of the section length L0)");
  });
  // The s_min each section gets [m] (make_model: 0 or none means 1 % of L0), and how the file set it.
  auto s_min_of = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double given = !s_min.empty() ? s_min[k] : (!s_min_ratio.empty() ? s_min_ratio[k] * length(i) : 0.0);
    return given > 0 ? given : 0.01 * length(i);
  };
  auto s_min_text = [&](int i, double scale, const std::string& unit) {
    const bool given = (!s_min.empty() && s_min[static_cast<std::size_t>(i)] > 0) ||
                       (!s_min_ratio.empty() && s_min_ratio[static_cast<std::size_t>(i)] > 0);
    return "must exceed the section's s_min = " + short_double(s_min_of(i) / scale) + unit +
           (given ? std::string(s_min.empty() ? " (limits.s_min_ratio)" : " (limits.s_min)")
                  : std::string(" (the default, 1 % of L0, as limits.s_min is 0 or not given)"));
  };
  // A bad length is make_model's to report (robot.lengths), not a limit's.
  const auto length_ok = [&](int i) { return std::isfinite(length(i)) && length(i) > 0; };
  const std::vector<double> s_max = written(
      "s_max", [&](double v, int i) { return !length_ok(i) || v > s_min_of(i); },
      [&](int i) { return s_min_text(i, 1.0, " m"); });
  const std::vector<double> s_max_ratio = written(
      "s_max_ratio", [&](double v, int i) { return !length_ok(i) || v * length(i) > s_min_of(i); },
      [&](int i) { return s_min_text(i, length(i), " L0"); });
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    SectionLimits<double>& l = r.limits[k];
    if (!beta.empty()) l.beta_max = beta[k];
    if (!beta_deg.empty()) l.beta_max = beta_deg[k] * kDeg;
    if (!kappa.empty()) l.kappa_max = kappa[k];
    if (!s_min.empty()) l.s_min = s_min[k];
    if (!s_min_ratio.empty()) l.s_min = s_min_ratio[k] * length(i);
    if (!s_max.empty()) l.s_max = s_max[k];
    if (!s_max_ratio.empty()) l.s_max = s_max_ratio[k] * length(i);
  }
  if (auto t = p.opt_number(limits, "limits", "cable_travel")) r.cable_travel = *t;
}

void write_limits(detail::JsonWriter& w, const Scenario&, const Model<double, Dynamic>& model) {
  const int n = model.n;
  w.key("beta_max_rad").numbers(std::vector<double>(model.beta_max.data(), model.beta_max.data() + n));
  w.key("kappa_max_1pm").numbers(std::vector<double>(model.kappa_max.data(), model.kappa_max.data() + n));
  w.key("s_min_m").numbers(std::vector<double>(model.s_min.data(), model.s_min.data() + n));
  w.key("s_max_m").numbers(std::vector<double>(model.s_max.data(), model.s_max.data() + n));
  w.key("cable_travel_m").value(model.cable_travel);
  w.key("hole_radius_max_m").numbers(std::vector<double>(model.hole_radius_max.data(), model.hole_radius_max.data() + n));
}

}  // namespace

extern const ScenarioTable limits_table = {"limits", read_limits, nullptr, write_limits};

}  // namespace ccr::io::scenario_parser
