// Overrides of scenario keys (`key.path=value`, ccr_sim --set and pyccr): parsed as
// TOML values and applied to the tree before it is parsed.

#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>
#include <vector>

#include "parser.hpp"

namespace ccr::io {

using scenario_parser::ends_with;
using scenario_parser::join;
using scenario_parser::type_name;

Override parse_override(const std::string& text) {
  Override o;
  o.text = text;
  const std::string where = "override '" + text + "': ";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw OverrideError(where + "expected key.path=value, e.g. solver.dt=5e-4");
  auto trim = [](std::string s) {
    const std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  const std::string key = trim(text.substr(0, eq));
  const std::string value = trim(text.substr(eq + 1));
  if (key.empty()) throw OverrideError(where + "the key path before '=' is empty (expected key.path=value)");
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty() || !std::all_of(part.begin(), part.end(), [](unsigned char c) {
          return std::isalnum(c) || c == '_' || c == '-';
        }))
      throw OverrideError(where + "invalid key path '" + key +
                          "' (dot-separated keys of letters, digits, '_' and '-', e.g. solver.dt)");
    o.keys.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (value.empty()) throw OverrideError(where + "the value after '=' is empty");
  if (value.find_first_of("\r\n") != std::string::npos) throw OverrideError(where + "the value must be on one line");
  const std::size_t bad = detail::invalid_utf8_at(value);
  if (bad != std::string::npos)
    throw OverrideError("override of '" + key + "': the value must be valid UTF-8 (byte " + std::to_string(bad + 1) +
                        " of the value is not)");
  try {
    const std::string doc = "value = " + value;
    toml::table t = toml::parse(std::string_view(doc), std::string_view("override"));
    if (t.size() != 1 || !t.get("value")) throw OverrideError(where + "the value must be a single TOML value");
    o.holder = std::move(t);
  } catch (const toml::parse_error& e) {
    const char c = value.front();
    if (c == '[' || c == '{' || c == '"' || c == '\'')
      throw OverrideError(where + "the value is not valid TOML: " + std::string(e.description()));
    o.holder = toml::table{};
    o.holder.insert("value", value);  // a bare word: a string
  }
  return o;
}

void apply_override(toml::table& table, const Override& ov) {
  if (ov.keys.empty() || !ov.holder.get("value")) throw OverrideError("override '" + ov.text + "': empty");
  toml::table* t = &table;
  for (std::size_t i = 0; i + 1 < ov.keys.size(); ++i) {
    toml::node* n = t->get(ov.keys[i]);
    if (!n) {
      t->insert(ov.keys[i], toml::table{});
      n = t->get(ov.keys[i]);
    }
    if (!n->is_table())
      throw OverrideError("override '" + ov.text + "': '" + join(ov.keys, i + 1) + "' is " + type_name(*n) +
                          ", not a table");
    t = n->as_table();
  }
  const std::string& last = ov.keys.back();
  const std::string full = join(ov.keys, ov.keys.size());
  // Keys the new one replaces: its alternative spellings.
  std::vector<std::string> replaced;
  auto stem_of = [](const std::string& k) {
    for (const char* suffix : {"_rpy_deg", "_rpy", "_deg", "_ratio"})
      if (ends_with(k, suffix)) return k.substr(0, k.size() - std::strlen(suffix));
    return k;
  };
  const std::string stem = stem_of(last);
  for (const char* suffix : {"", "_deg", "_ratio", "_rpy", "_rpy_deg"}) replaced.push_back(stem + suffix);
  if (full == "solver.duration") replaced.push_back("t_end");
  if (full == "solver.t_end") replaced.push_back("duration");
  if (full == "path.file") replaced.insert(replaced.end(), {"times", "points"});
  if (full == "path.times" || full == "path.points") replaced.push_back("file");
  for (const std::string& k : replaced)
    if (k != last) t->erase(k);
  ov.holder.get("value")->visit([&](const auto& node) { t->insert_or_assign(last, node); });
}

}  // namespace ccr::io
