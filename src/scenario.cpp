// Scenario files: the dispatcher over the tables of tables.hpp (each parsed and written
// by its own unit in src/scenario/), loading from a file or text, and the resolved
// scenario as JSON.

#include "ccr/io/scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include "ccr/io/input_file.hpp"
#include "ccr/run.hpp"
#include "scenario/tables.hpp"

namespace ccr::io {

namespace scenario_parser {

namespace {

#define CCR_SCENARIO_TABLE_ENTRY(name) &name##_table,
/// Every table, in the order of tables.hpp.
const ScenarioTable* const kTables[] = {CCR_SCENARIO_TABLES(CCR_SCENARIO_TABLE_ENTRY)};
#undef CCR_SCENARIO_TABLE_ENTRY

/// The top-level keys: the scenario's name and description, then the tables.
std::vector<std::string> top_keys() {
  std::vector<std::string> keys = {"name", "description"};
  for (const ScenarioTable* t : kTables) keys.push_back(t->name);
  return keys;
}

}  // namespace

Scenario Parser::parse() {
  Scenario sc;
  sc.source = source_;
  check_keys(root_, "", top_keys());
  {
    const std::filesystem::path p(source_);
    sc.name = p.stem().string();
    if (sc.name.empty()) sc.name = "scenario";
  }
  if (const toml::node* n = root_.get("name")) {
    sc.name = string("name", *n);
    if (sc.name.empty()) fail("name", n, "must not be empty");
  }
  if (const toml::node* n = root_.get("description")) sc.description = string("description", *n);
  for (const ScenarioTable* t : kTables)
    if (t->read) t->read(*this, sc);
  for (const ScenarioTable* t : kTables)
    if (t->finish) t->finish(*this, sc);
  return sc;
}

}  // namespace scenario_parser

namespace {

namespace fs = std::filesystem;
using scenario_parser::Parser;

Scenario from_table(const toml::table& table, const std::string& source, const std::string& base_dir,
                    const std::vector<Override>* overrides) {
  return Parser(table, source, base_dir, overrides).parse();
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(parse_override(t));
  return out;
}

Scenario parse_with_overrides(toml::table table, const std::string& source, const std::vector<Override>& overrides,
                              const std::vector<std::string>& texts, const std::string& base_dir) {
  for (const Override& o : overrides) apply_override(table, o);
  Scenario sc = from_table(table, source, base_dir, &overrides);
  sc.overrides = texts;
  return sc;
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ScenarioError(source + ": line " + std::to_string(b.line) + ", column " + std::to_string(b.column) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Public functions

long Scenario::steps() const { return ccr::run_step_count(t0, t_end, solver.dt); }

std::vector<std::string> Scenario::input_files() const {
  std::vector<std::string> out;
  for (const std::string& f : {scenario_file, path_file})
    if (!f.empty()) out.push_back(f);
  return out;
}

Scenario scenario_from_table(const toml::table& table, const std::string& source, const std::string& base_dir) {
  return from_table(table, source, base_dir, nullptr);
}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  const std::vector<Override> parsed = parse_overrides(overrides);
  const InputText input = read_input_file(path, kMaxScenarioBytes, "scenario file");
  if (!input.error.empty()) throw ScenarioError(path + ": " + input.error);
  const std::string base = fs::path(path).parent_path().string();
  Scenario sc = parse_with_overrides(parse_toml(input.text, path), path, parsed, overrides, base);
  sc.scenario_file = path;
  return sc;
}

Scenario parse_scenario_text(std::string_view toml_text, const std::string& source,
                             const std::vector<std::string>& overrides, const std::string& base_dir) {
  const std::vector<Override> parsed = parse_overrides(overrides);
  return parse_with_overrides(parse_toml(toml_text, source), source, parsed, overrides, base_dir);
}

Scenario paper_scenario(const std::vector<std::string>& overrides) {
  return parse_scenario_text(paper_scenario_toml(), "paper.toml", overrides);
}

// ---------------------------------------------------------------------------
// The resolved scenario as JSON

std::string scenario_json(const Scenario& sc) {
  Model<double, Dynamic> model = build_model<double, Dynamic>(sc.robot);
  detail::JsonWriter w;
  w.begin_object();
  w.key("name").value(sc.name);
  w.key("description").value(sc.description);
  w.key("source").value(sc.source);
  w.key("overrides").begin_array();
  for (const std::string& o : sc.overrides) w.value(o);
  w.end_array();
  for (const scenario_parser::ScenarioTable* t : scenario_parser::kTables) {
    if (t->used && !t->used(sc)) continue;
    w.key(t->name).begin_object();
    t->write(w, sc, model);
    w.end_object();
  }
  w.end_object();
  return w.str();
}

}  // namespace ccr::io
