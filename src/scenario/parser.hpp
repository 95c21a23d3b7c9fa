// The scenario parser's reader (internal to ccr_io, not installed): located failures
// ("file: line N: key: rule"), typed reads and key checks over toml++'s tree, the model
// the robot tables describe, and what one table leaves for another. Each table of a
// scenario file is one unit (src/scenario/<name>_table.cpp) on this reader, listed
// once in tables.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "ccr/io/scenario.hpp"
#include "../json_writer.hpp"
#include "../utf8.hpp"

namespace ccr::io::scenario_parser {

using detail::short_double;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------
// Small helpers

inline std::string join(const std::vector<std::string>& keys, std::size_t count) {
  std::string s;
  for (std::size_t i = 0; i < count && i < keys.size(); ++i) {
    if (i) s += '.';
    s += keys[i];
  }
  return s;
}

inline std::string quoted_list(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += (i + 1 == items.size()) ? " or " : ", ";
    s += '"' + items[i] + '"';
  }
  return s;
}

/// "a string", "an integer", ... for type errors.
inline std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

/// The node as TOML text, shortened for messages.
inline std::string repr(const toml::node& n) {
  if (n.is_table()) return "{...}";
  std::string s;
  if (const toml::array* a = n.as_array()) {
    // Arrays element by element: toml++ 3.3's formatter sizes an array's elements with
    // static_cast<size_t>(log10(|x|)), undefined behaviour for inf, nan, 0 < |x| <= 0.1 and
    // INT64_MIN (found by tests/fuzz; regressions in tests/fuzz/regressions).
    s = "[";
    for (std::size_t i = 0; i < a->size() && s.size() <= 60; ++i) s += (i ? ", " : "") + repr((*a)[i]);
    s += "]";
  } else {
    std::ostringstream os;
    n.visit([&os](const auto& x) { os << x; });
    s = os.str();
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

/// "a string "abc"" for type errors.
inline std::string describe(const toml::node& n) {
  if (n.is_table()) return "a table";
  return type_name(n) + " " + repr(n);
}

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

inline Mat3<double> rpy_to_rotation(const Vec3<double>& rpy) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(rpy[2], Vec3<double>::UnitZ()) * AngleAxisd(rpy[1], Vec3<double>::UnitY()) *
          AngleAxisd(rpy[0], Vec3<double>::UnitX()))
      .toRotationMatrix();
}

// ---------------------------------------------------------------------------
// The reader

/// Reads one scenario file's tree: every table's parser reads its keys through it, so
/// that every message has the same form and location.
class Parser {
 public:
  Parser(const toml::table& root, std::string source, std::string base_dir, const std::vector<Override>* overrides)
      : root_(root), source_(std::move(source)), base_dir_(std::move(base_dir)) {
    if (overrides)
      for (const Override& o : *overrides) overrides_.push_back({join(o.keys, o.keys.size()), o.text});
  }

  /// The scenario: every table of tables.hpp parsed (scenario.cpp).
  Scenario parse();

  const toml::table& root() const { return root_; }
  const std::string& source() const { return source_; }
  /// The directory relative file names in the scenario are resolved against ("" = as given).
  const std::string& base_dir() const { return base_dir_; }
  /// The top-level table `name` (nullptr when absent; a failure when not a table).
  const toml::table* table(const std::string& name) const { return table_at(root_, "", name); }

  /// The model of the robot the tables before the first caller described (robot, cables,
  /// limits), built on the first call: make_model's message located in the file. An
  /// explicit cable list is then sorted by section (cables are numbered within their
  /// section in list order).
  const Model<double, Dynamic>& model(Scenario& sc);

  // ---- locations and failures
  std::string where(const std::string& key, const toml::source_region& region) const {
    std::string s = source_ + ": ";
    if (region.begin.line > 0) return s + "line " + std::to_string(region.begin.line) + ": ";
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string& k = it->key;
      if (k == key || (key.size() > k.size() && key.compare(0, k.size(), k) == 0 && key[k.size()] == '.') ||
          (k.size() > key.size() && k.compare(0, key.size(), key) == 0 && k[key.size()] == '.'))
        return s + "override '" + it->text + "': ";
    }
    return s;
  }
  std::string where(const std::string& key, const toml::node* node) const {
    return where(key, node ? node->source() : toml::source_region{});
  }
  [[noreturn]] void fail(const std::string& key, const toml::node* node, const std::string& rule) const {
    throw ScenarioError(where(key, node) + key + ": " + rule);
  }
  [[noreturn]] void fail_type(const std::string& key, const toml::node& node, const std::string& expected) const {
    fail(key, &node, "must be " + expected + " (got " + describe(node) + ")");
  }
  /// A message of make_model / check_solver_options / check_path, located in the file.
  [[noreturn]] void fail_library(const BuildResult& result) const;

  // ---- tables and keys
  const toml::table* table_at(const toml::table& parent, const std::string& prefix, const std::string& name) const {
    const toml::node* n = parent.get(name);
    if (!n) return nullptr;
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (!n->is_table()) fail_type(key, *n, "a table");
    return n->as_table();
  }
  const toml::node* node_at(const toml::table* t, const std::string& name) const { return t ? t->get(name) : nullptr; }
  const toml::node* find(const std::string& dotted) const {
    const toml::table* t = &root_;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = dotted.find('.', start);
      const std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      const toml::node* n = t->get(part);
      if (!n || dot == std::string::npos) return n;
      if (!n->is_table()) return nullptr;
      t = n->as_table();
      start = dot + 1;
    }
  }

  /// Unknown keys of a table: the first (by line) is reported, with a suggestion;
  /// `elsewhere` maps keys valid in another variant of the table to an explanation.
  void check_keys(const toml::table& t, const std::string& prefix, const std::vector<std::string>& allowed,
                  const std::vector<std::pair<std::string, std::string>>& elsewhere = {}) const {
    const toml::key* worst = nullptr;
    for (auto&& [k, v] : t) {
      (void)v;
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      if (!worst || k.source().begin.line < worst->source().begin.line) worst = &k;
    }
    if (!worst) return;
    const std::string name(worst->str());
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    for (const auto& [other, why] : elsewhere)
      if (other == name) throw ScenarioError(where(key, worst->source()) + key + ": " + why);
    std::string msg = where(key, worst->source()) + "unknown key '" + key + "'";
    std::string best;
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const std::string& a : allowed) {
      const std::size_t d = edit_distance(name, a);
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    if (!best.empty() && best_d <= std::max<std::size_t>(2, name.size() / 3))
      msg += " (did you mean '" + (prefix.empty() ? best : prefix + "." + best) + "'?)";
    else
      msg += " (allowed here: " + [&] {
        std::string s;
        for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", " : "") + allowed[i];
        return s;
      }() + ")";
    throw ScenarioError(msg);
  }

  // ---- typed values
  double number(const std::string& key, const toml::node& n) const {
    if (n.is_floating_point()) return n.as_floating_point()->get();
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    fail_type(key, n, "a number");
  }
  std::optional<double> opt_number(const toml::table* t, const std::string& prefix, const std::string& name) const {
    const toml::node* n = node_at(t, name);
    if (!n) return std::nullopt;
    return number(prefix + "." + name, *n);
  }
  long long integer(const std::string& key, const toml::node& n) const {
    if (n.is_integer()) return n.as_integer()->get();
    fail_type(key, n, "an integer");
  }
  bool boolean(const std::string& key, const toml::node& n) const {
    if (n.is_boolean()) return n.as_boolean()->get();
    fail_type(key, n, "a boolean (true or false)");
  }
  std::string string(const std::string& key, const toml::node& n) const {
    if (!n.is_string()) fail_type(key, n, "a string");
    const std::string& s = n.as_string()->get();
    const std::size_t bad = detail::invalid_utf8_at(s);
    if (bad != std::string::npos)
      fail(key, &n, "must be valid UTF-8 (byte " + std::to_string(bad + 1) + " of the string is not)");
    return s;
  }
  std::string choice(const std::string& key, const toml::node& n, const std::vector<std::string>& options) const {
    const std::string s = string(key, n);
    if (std::find(options.begin(), options.end(), s) == options.end())
      fail(key, &n, "must be one of " + quoted_list(options) + " (got \"" + s + "\")");
    return s;
  }
  const toml::array& array(const std::string& key, const toml::node& n) const {
    if (!n.is_array()) fail_type(key, n, "an array");
    return *n.as_array();
  }
  std::vector<double> numbers(const std::string& key, const toml::node& n) const {
    const toml::array& a = array(key, n);
    std::vector<double> out;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = a[i];
      if (!e.is_number()) fail(key, &n, "element " + std::to_string(i + 1) + " must be a number (got " + describe(e) + ")");
      out.push_back(number(key, e));
    }
    return out;
  }
  Vec3<double> vec3(const std::string& key, const toml::node& n) const {
    const std::vector<double> v = numbers(key, n);
    if (v.size() != 3) fail(key, &n, "must be an array of 3 numbers (got " + std::to_string(v.size()) + ")");
    return Vec3<double>(v[0], v[1], v[2]);
  }
  Mat3<double> mat3(const std::string& key, const toml::node& n) const {
    const toml::array& a = array(key, n);
    if (a.size() != 3) fail(key, &n, "must be a 3 x 3 matrix: an array of 3 rows of 3 numbers");
    Mat3<double> m;
    for (int r = 0; r < 3; ++r) {
      if (!a[r].is_array()) fail(key, &n, "must be a 3 x 3 matrix: an array of 3 rows of 3 numbers");
      const std::vector<double> row = numbers(key, a[r]);
      if (row.size() != 3) fail(key, &n, "must be a 3 x 3 matrix: an array of 3 rows of 3 numbers");
      for (int c = 0; c < 3; ++c) m(r, c) = row[c];
    }
    return m;
  }
  /// `name` [rad] or `name_deg` [deg], not both.
  std::optional<double> opt_angle(const toml::table* t, const std::string& prefix, const std::string& name) const {
    const toml::node* rad = node_at(t, name);
    const toml::node* deg = node_at(t, name + "_deg");
    if (rad && deg)
      fail(prefix + "." + name + "_deg", deg, "give " + prefix + "." + name + " [rad] or " + prefix + "." + name +
                                                 "_deg [deg], not both");
    if (rad) return number(prefix + "." + name, *rad);
    if (!deg) return std::nullopt;
    // Checked here, under the key written: the library sees (and would name) the value in rad.
    const double value = number(prefix + "." + name + "_deg", *deg);
    if (!std::isfinite(value)) fail(prefix + "." + name + "_deg", deg, "must be finite [deg] (got " + repr(*deg) + ")");
    return value * kDeg;
  }
  /// A rotation given as `<name>` (3 x 3, rows), `<name>_rpy` [rad] or `<name>_rpy_deg` [deg]: at most one.
  std::optional<Mat3<double>> opt_rotation(const toml::table* t, const std::string& prefix, const std::string& name,
                                           std::string* given = nullptr) const {
    const std::vector<std::string> forms = {name, name + "_rpy", name + "_rpy_deg"};
    const toml::node* found = nullptr;
    std::string found_name;
    for (const std::string& f : forms) {
      const toml::node* n = node_at(t, f);
      if (!n) continue;
      if (found)
        fail(prefix + "." + f, n, "give only one of " + prefix + "." + forms[0] + ", " + prefix + "." + forms[1] +
                                      " and " + prefix + "." + forms[2]);
      found = n;
      found_name = f;
    }
    if (!found) return std::nullopt;
    if (given) *given = prefix + "." + found_name;
    const std::string key = prefix + "." + found_name;
    if (found_name == name) return mat3(key, *found);
    Vec3<double> rpy = vec3(key, *found);
    if (!rpy.allFinite()) fail(key, found, "must be finite (got " + repr(*found) + ")");
    if (ends_with(found_name, "_deg")) rpy *= kDeg;
    return rpy_to_rotation(rpy);
  }
  /// Each element of the array n (at key) as a table of the allowed keys: f(its key
  /// "key[k]" from 1, its table, its node); shape describes an element for type errors.
  template <typename F>
  void for_each_table(const std::string& key, const toml::node& n, const std::string& shape,
                      const std::vector<std::string>& allowed, F&& f) const {
    const toml::array& a = array(key, n);
    for (std::size_t k = 0; k < a.size(); ++k) {
      const std::string at = key + "[" + std::to_string(k + 1) + "]";
      if (!a[k].is_table()) fail_type(at, a[k], shape);
      const toml::table& e = *a[k].as_table();
      check_keys(e, at, allowed);
      f(at, e, a[k]);
    }
  }
  /// A per-section list: a number (every section) or an array of n numbers.
  std::vector<double> per_section(const std::string& key, const toml::node& n, int sections) const {
    if (n.is_number()) return std::vector<double>(static_cast<std::size_t>(sections), number(key, n));
    std::vector<double> v = numbers(key, n);
    if (static_cast<int>(v.size()) != sections)
      fail(key, &n, "must be a number or an array of " + std::to_string(sections) + " numbers, one per section (got " +
                        std::to_string(v.size()) + ")");
    return v;
  }

  // ---- what one table leaves for another (and for fail_library's key mapping)
  std::vector<std::size_t> cable_order;  ///< explicit list: the list index of each model cable
  std::string base_rotation_key, tool_rotation_key, target_rotation_key;  ///< the spelling the file used
  std::string plane_angles_key;  ///< "robot.plane_angles_deg" when the file gave degrees

 private:
  struct OverrideRef {
    std::string key;
    std::string text;
  };

  const toml::table& root_;
  std::string source_;
  std::string base_dir_;
  std::vector<OverrideRef> overrides_;
  Model<double, Dynamic> model_;
  bool model_built_ = false;
};

}  // namespace ccr::io::scenario_parser
