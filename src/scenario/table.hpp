// One table of a scenario file (internal to ccr_io): what its unit,
// src/scenario/<name>_table.cpp, gives the dispatcher (scenario.cpp) as
// `extern const ScenarioTable <name>_table`. The list of tables is tables.hpp.
#pragma once

#include "../json_writer.hpp"
#include "parser.hpp"

namespace ccr::io::scenario_parser {

/// One top-level table of a scenario file.
struct ScenarioTable {
  /// Reads a table into the scenario (nullptr: none).
  using Read = void (*)(Parser& parser, Scenario& sc);
  /// Writes the table's resolved values into the scenario JSON, inside its own object.
  using Write = void (*)(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>& model);
  /// Whether a scenario uses the table (its object is in the scenario JSON only then).
  using Used = bool (*)(const Scenario& sc);

  const char* name;  ///< its key in the file, in the scenario JSON and in messages
  /// Run in the order of the list, every table's `read` first and then every table's
  /// `finish`: `read` for what other tables use (the robot and its model, the solver's
  /// task and t0), `finish` for what uses other tables (the path reads the task, the
  /// run's end time the path).
  Read read;
  Read finish;
  Write write;
  Used used = nullptr;  ///< nullptr: every scenario (the object is always written)
};

}  // namespace ccr::io::scenario_parser
