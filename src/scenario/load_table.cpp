// The [load] table: the tip wrench and gravity, constant or over time (Scenario::load;
// docs/scenarios.md), and LoadSchedule::at.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kLoadKeys = {"times", "tip_force", "tip_moment", "gravity"};

void read_load(Parser& p, Scenario& sc) {
  const toml::table* load = p.table("load");
  if (!load) return;
  if (!p.table("mechanics"))
    p.fail("load", load, "needs a [mechanics] table (the backbone's stiffness: a load bends the robot through it)");
  p.check_keys(*load, "load", kLoadKeys);
  LoadSchedule& l = sc.load;
  l = LoadSchedule{};
  if (const toml::node* t = p.node_at(load, "times")) {
    l.times = p.numbers("load.times", *t);
    if (l.times.empty()) p.fail("load.times", t, "must hold at least one time [s] (or leave it out: constant loads)");
    for (std::size_t k = 0; k < l.times.size(); ++k) {
      if (!std::isfinite(l.times[k]))
        p.fail("load.times", t, "element " + std::to_string(k + 1) + " must be finite [s] (got " + short_double(l.times[k]) + ")");
      if (k > 0 && !(l.times[k] > l.times[k - 1]))
        p.fail("load.times", t, "must increase: element " + std::to_string(k + 1) + " (" + short_double(l.times[k]) +
                                  " s) is not after element " + std::to_string(k) + " (" + short_double(l.times[k - 1]) +
                                  " s)");
    }
  }
  // One 3-vector (constant) or, with load.times, one per time.
  auto vectors = [&](const char* name, const char* unit, std::vector<Vec3<double>>& out) {
    const std::string key = std::string("load.") + name;
    const toml::node* v = p.node_at(load, name);
    if (!v) return;
    const toml::array& a = p.array(key, *v);
    const bool listed = !a.empty() && a[0].is_array();
    out.clear();
    if (!listed) {
      out.push_back(p.vec3(key, *v));
    } else {
      if (l.times.empty())
        p.fail(key, v, std::string("an array of vectors needs load.times (one per time); a constant load is one vector [") +
                         unit + "]");
      if (a.size() != l.times.size())
        p.fail(key, v, "must give one vector per time in load.times (" + std::to_string(l.times.size()) + "), got " +
                         std::to_string(a.size()));
      for (std::size_t k = 0; k < a.size(); ++k) out.push_back(p.vec3(key + "[" + std::to_string(k + 1) + "]", a[k]));
    }
    for (std::size_t k = 0; k < out.size(); ++k)
      if (!out[k].allFinite())
        p.fail(key + (listed ? "[" + std::to_string(k + 1) + "]" : std::string()), v, std::string("must be finite [") + unit + "]");
  };
  vectors("tip_force", "N", l.tip_force);
  vectors("tip_moment", "N m", l.tip_moment);
  vectors("gravity", "m/s^2", l.gravity);
}

void write_load(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>&) {
  auto vec = [](const Vec3<double>& v) { return std::vector<double>{v[0], v[1], v[2]}; };
  const LoadSchedule& l = sc.load;
  w.key("times_s").numbers(l.times);
  for (const auto& [key, values] : {std::pair<const char*, const std::vector<Vec3<double>>*>{"tip_force_N", &l.tip_force},
                                    {"tip_moment_Nm", &l.tip_moment},
                                    {"gravity_mps2", &l.gravity}}) {
    w.key(key).begin_array();
    for (const Vec3<double>& v : *values) w.numbers(vec(v));
    w.end_array();
  }
}

bool has_statics(const Scenario& sc) { return sc.statics(); }

}  // namespace

extern const ScenarioTable load_table = {"load", read_load, nullptr, write_load, has_statics};

}  // namespace ccr::io::scenario_parser

namespace ccr::io {

void LoadSchedule::at(double t, Vec3<double>& force, Vec3<double>& moment, Vec3<double>& g) const {
  // Interval and weight of t in times (held outside), shared by the three loads.
  std::size_t k = 0;
  double w = 0;
  if (times.size() > 1) {
    if (t >= times.back()) {
      k = times.size() - 1;
    } else if (t > times.front()) {
      k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
      w = (t - times[k]) / (times[k + 1] - times[k]);
    }
  }
  auto value = [&](const std::vector<Vec3<double>>& v) -> Vec3<double> {
    if (v.size() == 1) return v[0];
    return w > 0 ? Vec3<double>((1 - w) * v[k] + w * v[k + 1]) : v[k];
  };
  force = value(tip_force);
  moment = value(tip_moment);
  g = value(gravity);
}

}  // namespace ccr::io
