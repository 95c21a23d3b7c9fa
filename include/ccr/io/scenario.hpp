#pragma once
/// \file io/scenario.hpp
/// Scenario files (TOML): one parser and validator over toml++'s tree, used by
/// ccr_sim and the Python bindings. Every key is documented in docs/scenarios.md.
///
/// Part of the compiled library ccr_io (target ccr::io), not of the real-time core.
/// Errors are reported as ccr::Error (subclass ScenarioError) whose message names the
/// source, the line when known, the key path and the rule, e.g.
///   paper.toml: line 31: solver.dt: must be finite and > 0 s (got -1)
///   x.toml: line 12: unknown key 'robot.lenghts' (did you mean 'robot.lengths'?)

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "ccr/solver_options.hpp"
#include "ccr/error.hpp"
#include "ccr/model.hpp"
#include "ccr/paths.hpp"

namespace ccr::io {

/// A scenario that cannot be used: file missing, TOML syntax, unknown key, wrong
/// type, invalid value, or a malformed override. Status invalid_input.
class ScenarioError : public ccr::Error {
 public:
  explicit ScenarioError(const std::string& message) : ccr::Error(Status::invalid_input, message) {}
};

/// A malformed `key.path=value` override (no '=', an empty or invalid key path,
/// a value that is neither TOML nor a bare word). ccr_sim maps it to exit code 1.
class OverrideError : public ScenarioError {
 public:
  explicit OverrideError(const std::string& message) : ScenarioError(message) {}
};

/// The loads of a statics run (the [load] table), in the robot's base frame: the tip wrench
/// at the tool point and gravity, each constant or varying over time (linear between the
/// given times, held before the first and after the last).
struct LoadSchedule {
  std::vector<double> times;                 ///< [s], increasing; empty: every load constant
  std::vector<Vec3<double>> tip_force{Vec3<double>::Zero()};   ///< [N]: one (constant) or one per time
  std::vector<Vec3<double>> tip_moment{Vec3<double>::Zero()};  ///< [N m]: one or one per time
  std::vector<Vec3<double>> gravity{Vec3<double>::Zero()};     ///< [m/s^2]: one or one per time

  /// The loads at time t [s].
  void at(double t, Vec3<double>& force, Vec3<double>& moment, Vec3<double>& g) const;
};

/// A validated, fully resolved scenario: every default filled in.
struct Scenario {
  std::string name;                       ///< `name`, default the source's stem ("paper")
  std::string description;                ///< `description`, default empty
  std::string source;                     ///< where it came from (file path or the name given), for messages
  std::string scenario_file;              ///< the scenario file read (load_scenario_file), else empty
  std::vector<std::string> overrides;     ///< the `key.path=value` overrides applied, in order

  ccr::RobotSpec<double> robot;           ///< lengths, chart, angles, transforms, cables (sorted by section), limits, mechanics
  LoadSchedule load;                      ///< the [load] table (statics runs only)
  std::string cable_layout = "paper";     ///< "paper", "constant_disks", "varied_disks", "explicit" or "none"

  ccr::Task task = ccr::Task::position;   ///< solver.task
  ccr::SolverOptions<double> solver;      ///< every solver option, validated with check_solver_options
  std::string path_type = "paper";        ///< "paper", "circle", "line", "waypoints" or "samples"
  std::string path_file;                  ///< samples: the CSV file read (resolved path), else empty
  ccr::AnyPath<double> path;              ///< the desired tip path, validated with check_path

  double t0 = 0;                          ///< start time [s]
  double t_end = 0;                       ///< end time [s], > t0
  Eigen::VectorXd q0;                     ///< initial configuration in the chart and angle convention
  bool start_on_path = true;              ///< solve the one-shot IK from q0 to the path's start first

  std::string output_file;                ///< CSV path ("-" = stdout), default "<name>.csv"
  int decimation = 1;                     ///< write every decimation-th step (and the last), in 1..INT_MAX

  /// The files the run reads (scenario_file, path_file; those not empty): no output may replace them.
  std::vector<std::string> input_files() const;

  /// True when the run evaluates the statics (the file has a [mechanics] table): the
  /// tension and loaded-tip columns are written.
  bool statics() const { return !robot.mechanics.sections.empty(); }

  /// Number of RK4 steps of the run (ccr::run_step_count: ceil((t_end - t0) / dt), the last shorter).
  long steps() const;
};

/// THE parser and validator: a scenario from a TOML tree. `source` names it in
/// messages (and gives the default name, its stem); relative `path.file` entries
/// are resolved against `base_dir` (empty: the current directory).
/// Unknown keys and wrong types are errors; every value is validated (make_model,
/// check_solver_options and check_path, plus the scenario's own rules).
/// Throws ScenarioError.
Scenario scenario_from_table(const toml::table& table, const std::string& source, const std::string& base_dir = "");

/// Reads a scenario file, applies the overrides (`key.path=value`, see apply_override)
/// and validates it. Relative `path.file` entries are resolved against the file's folder.
/// The file and a samples CSV must be regular files of at most kMaxScenarioBytes and
/// kMaxSamplesBytes (ccr/io/input_file.hpp); a FIFO, a device or a directory is refused.
/// Throws ScenarioError (OverrideError for a malformed override).
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses TOML text named `source`, applies the overrides and validates it.
/// Relative `path.file` entries are resolved against `base_dir` (empty: the current directory).
Scenario parse_scenario_text(std::string_view toml_text, const std::string& source,
                             const std::vector<std::string>& overrides = {}, const std::string& base_dir = "");

/// One parsed override: the key path split at the dots and the value as a TOML node
/// (held in a one-entry table under the key "value").
struct Override {
  std::string text;               ///< as given
  std::vector<std::string> keys;  ///< e.g. {"solver", "dt"}
  toml::table holder;             ///< holder["value"] is the value
};

/// Parses `key.path=value`. The key path is dot-separated bare TOML keys
/// ([A-Za-z0-9_-]+). The value is a TOML value (5e-4, true, "text", [0.3, 0.5],
/// {x = 1}); a value that is not TOML and does not start with one of [ { " ' is
/// taken as a bare string (robot.angles=absolute). Throws OverrideError.
Override parse_override(const std::string& text);

/// Applies an override to a TOML tree: sets the key (creating missing tables) and
/// removes the keys it replaces (e.g. solver.duration removes solver.t_end,
/// limits.beta_max removes limits.beta_max_deg). Throws OverrideError if a key on
/// the way is not a table.
void apply_override(toml::table& table, const Override& override_value);

/// The text of scenarios/paper.toml, compiled into the library.
std::string_view paper_scenario_toml();

/// The paper scenario (paper_scenario_toml() parsed as source "paper.toml") with overrides.
Scenario paper_scenario(const std::vector<std::string>& overrides = {});

/// The resolved scenario as a JSON object (every field, defaults filled; non-finite
/// numbers as null), as embedded in the sidecar under "scenario".
std::string scenario_json(const Scenario& scenario);

}  // namespace ccr::io
