// The tables of a scenario file, listed once (internal to ccr_io; read by the dispatcher,
// scenario.cpp). Each table is one unit, src/scenario/<name>_table.cpp, defining
// `extern const ScenarioTable <name>_table` (table.hpp): its keys (the schema), how they
// are read and checked, and how the resolved values are written into the scenario JSON.
// A new table is that unit plus its line here.
#pragma once

#include "table.hpp"

namespace ccr::io::scenario_parser {

/// The tables in the order of the file's keys and of the scenario JSON. X(name) for
/// each; the robot's tables (those that make_model checks) come before the first table
/// that asks for Parser::model.
#define CCR_SCENARIO_TABLES(X) \
  X(robot)                     \
  X(cables)                    \
  X(limits)                    \
  X(path)                      \
  X(solver)                    \
  X(output)                    \
  X(mechanics)                 \
  X(load)

#define CCR_SCENARIO_TABLE_DECLARE(name) extern const ScenarioTable name##_table;
CCR_SCENARIO_TABLES(CCR_SCENARIO_TABLE_DECLARE)
#undef CCR_SCENARIO_TABLE_DECLARE

}  // namespace ccr::io::scenario_parser
