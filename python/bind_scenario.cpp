/// \file bind_scenario.cpp
/// ccr/io (scenario files): load_scenario from a path, TOML text or a dict (converted to a
/// toml::table in C++ and handed to the same parser), run_scenario and its files. Compiled
/// in only when the ccr_io library (which needs toml++) exists; otherwise (a PyPI-only build:
/// toml++ is not on PyPI) the functions exist and raise CcrError saying that scenario support
/// needs toml++ at build time, and Scenario is a placeholder class (HAS_SCENARIOS is False).

#include "common.hpp"

#if CCR_PYTHON_HAS_SCENARIOS
#include <cstdint>
#include <memory>
#include <optional>

#include "ccr/io.hpp"
#include "ccr/io/frames_output.hpp"
#include "ccr/io/statics_run.hpp"
#endif

namespace pyccr {

#if CCR_PYTHON_HAS_SCENARIOS

namespace {

struct ScenarioPy {
  std::shared_ptr<const ccr::io::Scenario> sc;
};

}  // namespace
}  // namespace pyccr

PYCCR_CONSTRUCTED_ONLY(pyccr::ScenarioPy)

namespace pyccr {
namespace {

[[noreturn]] void fail_value(const std::string& where, py::handle value, const char* why) {
  std::string r = py::repr(value).cast<std::string>();
  if (r.size() > 60) r = r.substr(0, 57) + "...";
  fail("scenario dict: " + where + ": " + why + ", got " + py::str(py::type::of(value).attr("__name__")).cast<std::string>() +
       " " + r);
}

/// Deepest nesting of dicts and lists a scenario dict may have (a scenario needs 4; a dict
/// or list that contains itself would otherwise recurse without end).
constexpr int kMaxDictDepth = 64;

toml::table table_from_dict(py::handle dict, const std::string& where, int depth);

/// A TOML value converted from Python.
using Value = std::variant<bool, std::int64_t, double, std::string, toml::array, toml::table>;

/// A Python value as a TOML value (bool, int, float, str, list/tuple, dict; NumPy values via tolist()).
Value value_from(py::handle value, const std::string& where, int depth) {
  if (depth > kMaxDictDepth)
    fail("scenario dict: " + where + ": nested deeper than " + std::to_string(kMaxDictDepth) +
         " levels of dicts and lists (does it contain itself?)");
  py::object v = py::reinterpret_borrow<py::object>(value);
  if (!py::isinstance<py::bool_>(v) && !py::isinstance<py::int_>(v) && !py::isinstance<py::float_>(v) &&
      !py::isinstance<py::str>(v) && py::hasattr(v, "tolist"))
    v = v.attr("tolist")();  // NumPy scalars and arrays
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    try {
      return v.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      fail_value(where, v, "an integer beyond 64 bits");
    }
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array array;
    std::size_t k = 0;
    for (py::handle item : v) {
      Value x = value_from(item, where + "[" + std::to_string(k++) + "]", depth + 1);
      std::visit([&array](auto&& e) { array.push_back(std::move(e)); }, std::move(x));
    }
    return array;
  }
  if (py::isinstance<py::dict>(v)) return table_from_dict(v, where, depth + 1);
  fail_value(where, v, "expected a bool, int, float, str, list or dict");
}

toml::table table_from_dict(py::handle dict, const std::string& where, int depth) {
  toml::table table;
  for (auto item : py::reinterpret_borrow<py::dict>(dict)) {
    if (!py::isinstance<py::str>(item.first))
      fail("scenario dict: " + (where.empty() ? std::string("top level") : where) + ": keys must be strings, got " +
           py::repr(item.first).cast<std::string>());
    const std::string key = item.first.cast<std::string>();
    Value x = value_from(item.second, where.empty() ? key : where + "." + key, depth);
    std::visit([&table, &key](auto&& e) { table.insert_or_assign(key, std::move(e)); }, std::move(x));
  }
  return table;
}

std::vector<std::string> overrides_arg(py::handle obj) {
  std::vector<std::string> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::str>(obj)) fail("overrides: expected a list of 'key.path=value' strings, got one string");
  for (py::handle item : obj) {
    if (!py::isinstance<py::str>(item))
      fail("overrides: expected 'key.path=value' strings, got " + py::repr(item).cast<std::string>());
    out.push_back(item.cast<std::string>());
  }
  return out;
}

ccr::io::Scenario load(py::handle source, const std::vector<std::string>& overrides, py::handle name,
                       const std::string& base_dir) {
  const py::module_ os = py::module_::import("os");
  const auto named = [&](const char* fallback) { return name.is_none() ? std::string(fallback) : py::str(name).cast<std::string>(); };
  if (py::isinstance<py::dict>(source)) {
    toml::table table = table_from_dict(source, "", 0);
    for (const std::string& text : overrides) ccr::io::apply_override(table, ccr::io::parse_override(text));
    ccr::io::Scenario sc = ccr::io::scenario_from_table(table, named("<dict>"), base_dir);
    sc.overrides = overrides;
    return sc;
  }
  const bool path_like = py::isinstance(source, os.attr("PathLike"));
  if (py::isinstance<py::str>(source) && !path_like) {
    const std::string text = source.cast<std::string>();
    if (text.find('\n') != std::string::npos || text.find('=') != std::string::npos)
      return ccr::io::parse_scenario_text(text, named("<string>"), overrides, base_dir);
    return ccr::io::load_scenario_file(text, overrides);
  }
  if (path_like) return ccr::io::load_scenario_file(py::str(os.attr("fspath")(source)).cast<std::string>(), overrides);
  fail("load_scenario: expected a file path, TOML text or a dict (e.g. from tomllib.load), got " +
       py::repr(source).cast<std::string>());
}

py::dict summary_dict(const ccr::io::RunSummary& s) {
  auto arr = [](const auto& v) {
    py::array_t<double> out({static_cast<py::ssize_t>(v.size())});
    for (std::size_t k = 0; k < v.size(); ++k) out.mutable_data()[k] = static_cast<double>(v[k]);
    return out;
  };
  py::dict d;
  d["tracking_error_max"] = s.tracking_error_max;
  d["tracking_error_max_after_1s"] = s.tracking_error_max_after_1s;
  d["tracking_error_final"] = s.tracking_error_final;
  d["orientation_error_max"] = s.orientation_error_max;
  d["delta_max"] = arr(s.delta_max);
  d["delta_bend_max"] = arr(s.delta_bend_max);
  d["speed_max"] = arr(s.speed_max);
  d["accel_max"] = arr(s.accel_max);
  d["cable_travel_hits"] = arr(s.cable_travel_hits);
  d["kappa_max"] = arr(s.kappa_max);
  d["beta_max"] = arr(s.beta_max);
  d["s_min"] = arr(s.s_min);
  d["s_max"] = arr(s.s_max);
  py::list hits;
  for (const ccr::io::LimitHits& h : s.limit_hits) {
    py::dict e;
    e["s_min"] = h.s_min;
    e["s_max"] = h.s_max;
    e["beta_max"] = h.beta_max;
    e["kappa_max"] = h.kappa_max;
    hits.append(e);
  }
  d["limit_hits"] = hits;
  py::dict counts;
  for (std::size_t k = 0; k < s.status_counts.size(); ++k)
    counts[py::str(ccr::to_string(static_cast<ccr::Status>(k)))] = s.status_counts[k];
  d["status_counts"] = counts;
  d["worst_status"] = py::cast(s.worst_status);
  d["start_status"] = py::cast(s.start_status);
  d["start_iterations"] = s.start_iterations;
  d["start_error"] = s.start_error;
  d["steps"] = s.steps;
  d["rows"] = s.rows;
  d["wall_time_s"] = s.wall_time_s;
  return d;
}

const ccr::io::Scenario& scenario_arg(py::handle obj) {
  if (!py::isinstance<ScenarioPy>(obj))
    fail("scenario: expected a pyccr.Scenario (from load_scenario or paper_scenario), got " +
         py::repr(obj).cast<std::string>());
  return *obj.cast<const ScenarioPy&>().sc;
}

ScenarioPy wrap(ccr::io::Scenario sc) { return ScenarioPy{std::make_shared<const ccr::io::Scenario>(std::move(sc))}; }

/// Asked between chunks of a run, without the GIL: takes it to let Python handle signals
/// (Ctrl-C); false when a handler raised, which stops the run (ccr::io::RunStopped).
bool signals_not_pending() {
  py::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() == 0;
}

}  // namespace

void bind_scenario(py::module_& m) {
  using ccr::io::Scenario;
  py::class_<ScenarioPy> cls(m, "Scenario", R"doc(A validated, fully resolved scenario (ccr::io::Scenario, immutable):
robot, cables, limits, path, solver options, times, initial configuration and output,
every default filled in. Made by load_scenario or paper_scenario; run by run_scenario.)doc");
  auto get = [](const ScenarioPy& s) -> const Scenario& { return *s.sc; };
  cls.def_property_readonly("name", [get](const ScenarioPy& s) { return get(s).name; })
      .def_property_readonly("description", [get](const ScenarioPy& s) { return get(s).description; })
      .def_property_readonly("source", [get](const ScenarioPy& s) { return get(s).source; },
                             "Where it came from (file path or the name given), for messages.")
      .def_property_readonly("overrides", [get](const ScenarioPy& s) { return get(s).overrides; },
                             "The 'key.path=value' overrides applied, in order.")
      .def_property_readonly("robot", [get](const ScenarioPy& s) { return Robot(get(s).robot, false); },
                             "The robot as a pyccr.Robot (a new object per access).")
      .def_property_readonly("cable_layout", [get](const ScenarioPy& s) { return get(s).cable_layout; })
      .def_property_readonly("task", [get](const ScenarioPy& s) { return ccr::to_string(get(s).task); })
      .def_property_readonly("solver_options",
                             [get](const ScenarioPy& s) { return options_dict(get(s).solver, get(s).task); },
                             "Solver options as a dict of pyccr.Solver keywords: Solver(robot, task, **options).")
      .def_property_readonly("path_type", [get](const ScenarioPy& s) { return get(s).path_type; })
      .def_property_readonly("path_file", [get](const ScenarioPy& s) { return get(s).path_file; })
      .def_property_readonly("path", [get](const ScenarioPy& s) { return make_path_object(get(s).path); },
                             "The desired path as a pyccr path object.")
      .def_property_readonly("t0", [get](const ScenarioPy& s) { return get(s).t0; }, "Start time [s].")
      .def_property_readonly("t_end", [get](const ScenarioPy& s) { return get(s).t_end; }, "End time [s].")
      .def_property_readonly("q0", [get](const ScenarioPy& s) { return to_numpy(get(s).q0); },
                             "Initial configuration (m,) in the robot's chart and angle convention.")
      .def_property_readonly("start_on_path", [get](const ScenarioPy& s) { return get(s).start_on_path; })
      .def_property_readonly("output_file", [get](const ScenarioPy& s) { return get(s).output_file; })
      .def_property_readonly("decimation", [get](const ScenarioPy& s) { return get(s).decimation; },
                             "One row every decimation-th step (and the last).")
      .def_property_readonly("steps", [get](const ScenarioPy& s) { return get(s).steps(); }, "RK4 steps of the run.")
      .def_property_readonly("columns", [get](const ScenarioPy& s) { return ccr::io::trajectory_columns(get(s)); },
                             "The CSV columns of its run, in order.")
      .def("to_json", [get](const ScenarioPy& s) { return ccr::io::scenario_json(get(s)); },
           "The resolved scenario as JSON text (as embedded in the sidecar under 'scenario').")
      .def("__repr__", [get](const ScenarioPy& s) {
        const Scenario& sc = get(s);
        return "Scenario(name='" + sc.name + "', source='" + sc.source + "', sections=" +
               std::to_string(sc.robot.lengths.size()) + ", chart='" + ccr::to_string(sc.robot.chart) + "', path='" +
               sc.path_type + "', t=[" + py::repr(py::float_(sc.t0)).cast<std::string>() + ", " +
               py::repr(py::float_(sc.t_end)).cast<std::string>() + "] s)";
      });

  m.def(
      "load_scenario",
      [](py::object source, py::object overrides, py::object name, const std::string& base_dir) {
        return wrap(load(source, overrides_arg(overrides), name, base_dir));
      },
      py::arg("source"), py::arg("overrides") = py::list(), py::arg("name") = py::none(), py::arg("base_dir") = "",
      R"doc(Loads and validates a scenario (the parser of ccr_sim, over toml++'s tree).

source: a file path (str or os.PathLike), TOML text (a str with a newline or '='), or
a dict as returned by tomllib.load (converted to a TOML table in C++: bool, int,
float, str, list, dict). overrides: 'key.path=value' strings applied before
validation (as ccr_sim --set). name: how text or a dict is named in messages
(default '<string>' / '<dict>'; the scenario's default name is its stem).
base_dir: folder for relative path.file entries of text and dicts.
Raises CcrError naming the source, the line when known, the key and the rule.)doc");

  m.def(
      "paper_scenario",
      [](py::object overrides) { return wrap(ccr::io::paper_scenario(overrides_arg(overrides))); },
      py::arg("overrides") = py::list(), "The paper's scenario (scenarios/paper.toml, compiled in), with overrides.");
  m.def(
      "paper_scenario_toml", []() { return std::string(ccr::io::paper_scenario_toml()); },
      "The text of scenarios/paper.toml as compiled into the library.");

  m.def(
      "run_scenario",
      [](py::object scenario) {
        const Scenario& sc = scenario_arg(scenario);
        // Rows of ccr::io::run_scenario: every decimation-th of the steps + 1 records, and the last.
        const long steps = sc.steps();
        const long rows = ccr::run_record_count(steps, sc.decimation);
        Trajectory trajectory(sc.robot, sc.task, static_cast<std::size_t>(rows), sc.statics());
        std::unique_ptr<ccr::io::StaticsRecorder> statics =
            sc.statics() ? std::make_unique<ccr::io::StaticsRecorder>(sc) : nullptr;
        ccr::io::RunSummary summary;
        try {
          py::gil_scoped_release release;
          summary = ccr::io::run_scenario(
              sc,
              [&trajectory, &statics](const ccr::io::Record& rec) {
                trajectory.add(rec, statics ? &statics->record(rec) : nullptr);
              },
              signals_not_pending);
        } catch (const ccr::io::RunStopped&) {
          throw py::error_already_set();  // the KeyboardInterrupt (or other signal) PyErr_CheckSignals raised
        }
        return py::make_tuple(trajectory.to_result(convention_of(sc.robot)), summary_dict(summary));
      },
      py::arg("scenario"),
      R"doc(Runs a scenario as ccr_sim does (same solver, same rows). Returns (trajectory, summary):
trajectory is a dict of 1-D arrays named exactly like the CSV columns (status as int8
codes of Status), summary a dict of what the run measured over every step (max
tracking error [m], per-cable max |Delta L|, |Delta L_bend|, speed, acceleration, per
section max |kappa|, |beta|, arc-length range, limit hits, status counts, ...).
Raises CcrError if the start is unreachable or the run hits invalid_input.)doc");

  m.def(
      "run_scenario_to_files",
      [](py::object scenario, const std::string& csv_path, py::object json_path, py::object frames_path,
         int frame_count) {
        const Scenario& sc = scenario_arg(scenario);
        const std::string json = json_path.is_none() ? ccr::io::sidecar_path(csv_path) : py::str(json_path).cast<std::string>();
        const ccr::io::OutputNames names{"csv_path", json_path.is_none() ? "the sidecar (csv_path's stem + .json)" : "json_path",
                                         "frames_path"};
        const std::optional<ccr::io::ExtraOutput> frames =
            frames_path.is_none()
                ? std::nullopt
                : std::optional(ccr::io::toolkit_frames_output(sc, py::str(frames_path).cast<std::string>(), frame_count));
        ccr::io::RunSummary summary;
        try {
          py::gil_scoped_release release;
          summary = ccr::io::run_to_files(sc, csv_path, json, frames ? &*frames : nullptr, signals_not_pending, names);
        } catch (const ccr::io::RunStopped&) {
          throw py::error_already_set();  // the temporaries are gone: OutputFile removed them while unwinding
        }
        return summary_dict(summary);
      },
      py::arg("scenario"), py::arg("csv_path"), py::arg("json_path") = py::none(), py::arg("frames_path") = py::none(),
      py::arg("frame_count") = 60,
      R"doc(Runs a scenario and writes its CSV and JSON sidecar exactly as ccr_sim does (atomically:
nothing is replaced unless the run succeeds; the sidecar records the CSV's SHA-256).
json_path None: the CSV's stem + .json; '' writes no sidecar. frames_path: also the
CRVisToolkit frames file at frame_count instants, as ccr_sim --frames (docs/crvis.md).
An output replaces only a regular file (never a FIFO or device) and never one of the
scenario's input files. Returns the summary dict; raises CcrError otherwise.)doc");
}

#else

namespace {

/// Why scenario support is missing; every scenario call raises CcrError with it.
constexpr const char* kNoScenarios =
    "pyccr was built without scenario support: toml++ (Debian: libtomlplusplus-dev) was not found "
    "when pyccr was built, so ccr_io was left out. Install toml++ and rebuild pyccr "
    "(pip install --force-reinstall --no-cache-dir .) to use scenario files; everything else works";

/// Stands in for pyccr.Scenario, so that the name exists (isinstance, annotations) in every build.
struct NoScenario {};

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<NoScenario>(m, "Scenario",
                         "Unavailable: pyccr was built without toml++ (HAS_SCENARIOS is False); "
                         "constructing it raises CcrError.")
      .def(py::init([](const py::args&, const py::kwargs&) -> NoScenario {
        fail(std::string("Scenario: ") + kNoScenarios);
      }));
  for (const char* name : {"load_scenario", "paper_scenario", "paper_scenario_toml", "run_scenario",
                           "run_scenario_to_files"}) {
    const std::string why = std::string(name) + ": " + kNoScenarios;
    m.def(
        name, [why](const py::args&, const py::kwargs&) -> py::object { fail(why); },
        "Unavailable: pyccr was built without toml++ (HAS_SCENARIOS is False); raises CcrError.");
  }
}

#endif

}  // namespace pyccr
