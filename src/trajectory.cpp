// Running a scenario, its trajectory columns and rows, the run summary, the JSON
// sidecar and the atomic CSV + JSON output.

#include "ccr/io/trajectory.hpp"

#include "ccr/columns.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "ccr/io/input_file.hpp"
#include "ccr/io/sha256.hpp"
#include "ccr/io/statics_run.hpp"
#include "ccr/version.hpp"
#include "json_writer.hpp"
#include "robot_json.hpp"

namespace ccr::io {

namespace {

namespace fs = std::filesystem;
using detail::short_double;

/// kappa [1/m], beta [rad], theta [rad] of section i from a record, as written (ccr::written_bending).
void section_values(const Model<double, Dynamic>& model, const Record& rec, int i, double& kappa, double& beta,
                    double& theta) {
  written_bending(model.charts[i], rec.q.data() + model.offset(i), rec.s[i], model.plane_angle[i], kappa, beta, theta);
}

// ---------------------------------------------------------------------------
// Output files

/// The OutputFile of an ExtraOutput (none without one). Throws OutputError for "-" (and,
/// through OutputFile, for an input or a special file).
std::unique_ptr<OutputFile> stage_extra(const ExtraOutput* extra, const std::string& option,
                                        const std::vector<std::string>& inputs) {
  if (!extra) return nullptr;
  if (extra->path == "-") throw OutputError(option + ": cannot write to stdout ('-'); give a file name");
  return std::make_unique<OutputFile>(extra->path, inputs);
}

/// Writes rows of doubles at full precision (%.17g, locale-free), comma-separated, and
/// hashes what it writes (SHA-256 of the whole file).
class CsvWriter {
 public:
  explicit CsvWriter(OutputFile& f) : f_(f) { line_.reserve(4096); }
  void header(const std::string& h) { write(h + "\n"); }
  void row(const std::vector<double>& values) {
    line_.clear();
    char buf[40];
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k) line_ += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, values[k], std::chars_format::general, 17);
      line_.append(buf, r.ptr);
    }
    line_ += '\n';
    write(line_);
  }
  /// The SHA-256 of everything written (ends the hash).
  std::string sha256() { return hash_.hex_digest(); }

 private:
  void write(const std::string& text) {
    f_.write(text);
    hash_.update(text);
  }

  OutputFile& f_;
  std::string line_;
  Sha256 hash_;
};

// ---------------------------------------------------------------------------
// The run

struct Accumulator {
  const Scenario& sc;
  const Model<double, Dynamic>& model;
  RunSummary& sum;
  std::vector<double> kappa_lim;

  Accumulator(const Scenario& s, const Model<double, Dynamic>& m, RunSummary& out) : sc(s), model(m), sum(out) {
    const std::size_t n = static_cast<std::size_t>(m.n), c = static_cast<std::size_t>(m.cable_count);
    sum.delta_max.assign(c, 0);
    sum.delta_bend_max.assign(c, 0);
    sum.speed_max.assign(c, 0);
    sum.accel_max.assign(c, 0);
    sum.speed_max_t.assign(c, s.t0);
    sum.accel_max_t.assign(c, s.t0);
    sum.speed_max_after_1s.assign(c, 0);
    sum.accel_max_after_1s.assign(c, 0);
    sum.cable_travel_hits.assign(c, 0);
    sum.kappa_max.assign(n, 0);
    sum.beta_max.assign(n, 0);
    sum.s_min.assign(n, std::numeric_limits<double>::infinity());
    sum.s_max.assign(n, -std::numeric_limits<double>::infinity());
    sum.limit_hits.assign(n, LimitHits{});
    for (int i = 0; i < m.n; ++i) kappa_lim.push_back(curvature_limit(m, i));
  }

  void add(const Record& rec) {
    constexpr double tol = 1e-9;
    const double e = rec.e.norm();
    const bool settled = rec.t >= sc.t0 + 1.0 - 1e-12;
    sum.tracking_error_max = std::max(sum.tracking_error_max, e);
    if (settled) sum.tracking_error_max_after_1s = std::max(sum.tracking_error_max_after_1s, e);
    sum.tracking_error_final = e;
    sum.orientation_error_max = std::max(sum.orientation_error_max, rec.orientation_error);
    for (int k = 0; k < model.cable_count; ++k) {
      const std::size_t j = static_cast<std::size_t>(k);
      sum.delta_max[j] = std::max(sum.delta_max[j], std::abs(rec.delta[k]));
      sum.delta_bend_max[j] = std::max(sum.delta_bend_max[j], std::abs(rec.delta_bend[k]));
      const double v = std::abs(rec.speed[k]), a = std::abs(rec.accel[k]);
      if (v > sum.speed_max[j]) sum.speed_max[j] = v, sum.speed_max_t[j] = rec.t;
      if (a > sum.accel_max[j]) sum.accel_max[j] = a, sum.accel_max_t[j] = rec.t;
      if (settled) {
        sum.speed_max_after_1s[j] = std::max(sum.speed_max_after_1s[j], v);
        sum.accel_max_after_1s[j] = std::max(sum.accel_max_after_1s[j], a);
      }
      if (std::isfinite(model.cable_travel) && std::abs(rec.delta[k]) >= model.cable_travel * (1 - tol))
        ++sum.cable_travel_hits[j];
    }
    for (int i = 0; i < model.n; ++i) {
      const std::size_t j = static_cast<std::size_t>(i);
      double kappa = 0, beta = 0, theta = 0;
      section_values(model, rec, i, kappa, beta, theta);
      const double s = rec.s[i];
      sum.kappa_max[j] = std::max(sum.kappa_max[j], std::abs(kappa));
      sum.beta_max[j] = std::max(sum.beta_max[j], std::abs(beta));
      sum.s_min[j] = std::min(sum.s_min[j], s);
      sum.s_max[j] = std::max(sum.s_max[j], s);
      LimitHits& h = sum.limit_hits[j];
      if (is_extensible(model.charts[i])) {
        if (s <= model.s_min[i] * (1 + tol)) ++h.s_min;
        if (std::isfinite(model.s_max[i]) && s >= model.s_max[i] * (1 - tol)) ++h.s_max;
      }
      if (std::isfinite(model.beta_max[i]) && std::abs(beta) >= model.beta_max[i] * (1 - tol)) ++h.beta_max;
      if (std::isfinite(kappa_lim[j]) && std::abs(kappa) >= kappa_lim[j] * (1 - tol)) ++h.kappa_max;
    }
    ++sum.status_counts[static_cast<std::size_t>(rec.status)];
  }
};

std::string vec_text(const Vec3<double>& v) {
  return "(" + short_double(v[0]) + ", " + short_double(v[1]) + ", " + short_double(v[2]) + ") m";
}

template <Task T>
void run_task(const Scenario& sc, const Model<double, Dynamic>& model, RunSummary& sum,
              const std::function<void(const Record&)>& sink, const KeepGoing& keep_going) {
  ClikSolver<double, Dynamic, T> solver(model, sc.solver);
  if (solver.setup().status != Status::ok)
    throw RunError(solver.setup().status, sc.source + ": " + solver.setup().message);
  JointVector<double, Dynamic> q = sc.q0;
  Status worst_status = Status::ok;
  if (sc.start_on_path) {
    const Vec3<double> start = evaluate_path(sc.path, sc.t0).position;
    const IkResult<double> ik = ccr::solve_to(solver, sc.path, sc.t0, q);
    sum.start_status = ik.status;
    sum.start_iterations = ik.iterations;
    sum.start_error = ik.error;
    if (ik.status == Status::unreachable || ik.status == Status::invalid_input)
      throw RunError(ik.status,
                     sc.source + ": the start is unreachable: the one-shot IK from solver.q0 to the path's start " +
                         vec_text(start) + " at t0 = " + short_double(sc.t0) + " s stopped at an error of " +
                         short_double(ik.error) + " m after " + std::to_string(ik.iterations) +
                         " iterations (tolerance solver.ik_tolerance = " + short_double(sc.solver.ik_tolerance) +
                         " m); move the path, change solver.q0 or the limits, or set solver.start_on_path = false");
    worst_status = worst(worst_status, ik.status);
  }
  Accumulator acc(sc, model, sum);
  long calls = 0;
  bool pending = false;
  Record last;
  double last_t = sc.t0;
  auto wrapper = [&](const Record& rec) {
    acc.add(rec);
    last_t = rec.t;
    if (calls % sc.decimation == 0) {
      sink(rec);
      ++sum.rows;
      pending = false;
    } else {
      last = rec;
      pending = true;
    }
    ++calls;
  };
  // In chunks, asking keep_going between them (pyccr checks for Ctrl-C there).
  ClikRun<double, Dynamic, T, AnyPath<double>> run(solver, sc.path, sc.t0, sc.t_end);
  run.start(q, wrapper, false);
  while (!run.finished()) {
    run.advance(q, wrapper, kRunChunkSteps);
    if (!run.finished() && keep_going && !keep_going())
      throw RunStopped(sc.source + ": the run was stopped after t = " + short_double(last_t) + " s");
  }
  const Status status = run.status();
  sum.steps = calls > 0 ? calls - 1 : 0;
  if (status == Status::invalid_input) {
    std::string why = "a configuration left a section's chart or became non-finite";
    if (std::find(model.charts.begin(), model.charts.end(), Chart::paper) != model.charts.end())
      why += " (e.g. an arc length s = beta / kappa reached zero or a section became straight; limits.s_min_ratio keeps "
             "arc lengths away from zero)";
    throw RunError(status, sc.source + ": the run failed: the solver reported invalid_input in the step after t = " +
                               short_double(last_t) + " s: " + why);
  }
  if (pending) {
    sink(last);
    ++sum.rows;
  }
  sum.worst_status = worst(worst_status, status);
}

}  // namespace

// ---------------------------------------------------------------------------

std::vector<std::string> trajectory_columns(const Scenario& sc) { return Columns(sc.robot, sc.task, sc.statics()).names(); }

void trajectory_row(const Scenario& sc, const Record& rec, std::vector<double>& out) {
  // One record alone: its statics from a cold start.
  Columns(sc.robot, sc.task, sc.statics()).row(rec, out, sc.statics() ? &StaticsRecorder(sc).record(rec) : nullptr);
}

std::vector<double> trajectory_row(const Scenario& sc, const Record& rec) {
  std::vector<double> out;
  trajectory_row(sc, rec, out);
  return out;
}

RunSummary run_scenario(const Scenario& sc, const std::function<void(const Record&)>& sink,
                        const KeepGoing& keep_going) {
  RunSummary sum;
  Model<double, Dynamic> model;
  const BuildResult built = make_model(sc.robot, model);
  if (built.status != Status::ok) throw RunError(built.status, sc.source + ": " + built.message);
  if (sc.q0.size() != model.dof())
    throw RunError(Status::invalid_input, sc.source + ": solver.q0 has " + std::to_string(sc.q0.size()) +
                                              " values, the model has " + std::to_string(model.dof()));
  if (!(sc.decimation >= 1)) throw RunError(Status::invalid_input, sc.source + ": output.decimation must be >= 1");
  const std::function<void(const Record&)> none = [](const Record&) {};
  const std::function<void(const Record&)>& out = sink ? sink : none;
  const auto start = std::chrono::steady_clock::now();
  switch (sc.task) {
    case Task::position: run_task<Task::position>(sc, model, sum, out, keep_going); break;
    case Task::direction: run_task<Task::direction>(sc, model, sum, out, keep_going); break;
    case Task::pose: run_task<Task::pose>(sc, model, sum, out, keep_going); break;
  }
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sum;
}

std::string sidecar_path(const std::string& csv_path) {
  if (csv_path.size() > 4 && csv_path.compare(csv_path.size() - 4, 4, ".csv") == 0)
    return csv_path.substr(0, csv_path.size() - 4) + ".json";
  return csv_path + ".json";
}

std::string csv_header(const Scenario& sc) {
  std::string h;
  for (const std::string& c : trajectory_columns(sc)) h += (h.empty() ? "" : ",") + c;
  return h;
}

std::string sidecar_json(const Scenario& sc, const RunSummary& sum, const std::string& csv_sha256) {
  detail::JsonWriter w;
  const RobotSpec<double>& r = sc.robot;
  const Columns columns(r, sc.task, sc.statics());
  const std::vector<int> index = cable_numbers(r);
  w.begin_object();
  w.key("format").value("ccr_sim trajectory sidecar");
  w.key("format_version").value(1);
  w.key("library").begin_object();
  w.key("name").value("ccr");
  w.key("version").value(CCR_VERSION_STRING);
  w.end_object();
  w.key("csv").value(sc.output_file == "-" ? std::string("-") : fs::path(sc.output_file).filename().string());
  if (csv_sha256.empty()) w.key("csv_sha256").null();
  else w.key("csv_sha256").value(csv_sha256);
  w.key("columns").begin_array(true);
  for (const std::string& c : columns.names()) w.value(c);
  w.end_array();
  w.key("column_units").begin_array(true);
  for (const Columns::Entry& c : columns.entries()) w.value(c.spec->unit);
  w.end_array();
  w.key("status_codes").begin_object();
  for (int s = 0; s < ccr::kStatusCount; ++s)
    w.key(std::to_string(s)).value(to_string(static_cast<Status>(s)));
  w.end_object();

  detail::write_sections(w, r);
  w.key("angle_note")
      .value(!has_theta(r.chart)
                 ? "theta columns: atan2(v, u) of the exponential coordinates, absolute (torsion-free), 0 at straight"
                 : (r.angles == AngleConvention::relative
                        ? "theta columns are the paper's relative angles: the absolute (torsion-free) angle of section i "
                          "is theta_1 + ... + theta_i"
                        : "theta columns are absolute (torsion-free) orientation angles"));
  w.key("sections").value(static_cast<int>(r.lengths.size()));
  w.key("lengths_m").numbers(r.lengths);
  w.key("cables").begin_array();
  for (std::size_t k = 0; k < r.cables.size(); ++k) {
    const CableSpec<double>& c = r.cables[k];
    w.begin_object();
    detail::write_cable_hole(w, c, index[k]);
    w.end_object();
  }
  w.end_array();
  w.key("disk_model").begin_object();
  detail::write_disk_model(w, r);
  w.key("layout").value(sc.cable_layout);
  w.key("shared_holes").value(r.shared_holes);
  w.end_object();

  w.key("scenario").raw(scenario_json(sc));

  w.key("summary").begin_object();
  w.key("tracking_error_max_m").value(sum.tracking_error_max);
  w.key("tracking_error_max_after_1s_m").value(sum.tracking_error_max_after_1s);
  w.key("tracking_error_final_m").value(sum.tracking_error_final);
  w.key("orientation_error_max_rad").value(sum.orientation_error_max);
  w.key("steps").value(sum.steps);
  w.key("rows").value(sum.rows);
  w.key("wall_time_s").value(sum.wall_time_s);
  w.key("worst_status").value(to_string(sum.worst_status));
  w.key("start_ik").begin_object();
  w.key("used").value(sc.start_on_path);
  w.key("status").value(to_string(sum.start_status));
  w.key("iterations").value(sum.start_iterations);
  w.key("error_m").value(sum.start_error);
  w.end_object();
  w.key("status_counts").begin_object();
  for (int s = 0; s < ccr::kStatusCount; ++s)
    w.key(to_string(static_cast<Status>(s))).value(sum.status_counts[static_cast<std::size_t>(s)]);
  w.end_object();
  w.key("sections").begin_array();
  for (std::size_t i = 0; i < sum.kappa_max.size(); ++i) {
    w.begin_object();
    w.key("section").value(static_cast<int>(i + 1));
    w.key("kappa_abs_max_1pm").value(sum.kappa_max[i]);
    w.key("beta_abs_max_rad").value(sum.beta_max[i]);
    w.key("s_min_m").value(sum.s_min[i]);
    w.key("s_max_m").value(sum.s_max[i]);
    w.key("steps_at_limit").begin_object();
    w.key("s_min").value(sum.limit_hits[i].s_min);
    w.key("s_max").value(sum.limit_hits[i].s_max);
    w.key("beta_max").value(sum.limit_hits[i].beta_max);
    w.key("kappa_max").value(sum.limit_hits[i].kappa_max);
    w.end_object();
    w.end_object();
  }
  w.end_array();
  w.key("cables").begin_array();
  for (std::size_t k = 0; k < sum.delta_max.size(); ++k) {
    w.begin_object();
    w.key("section").value(r.cables[k].section);
    w.key("index").value(index[k]);
    w.key("dL_abs_max_m").value(sum.delta_max[k]);
    w.key("dLbend_abs_max_m").value(sum.delta_bend_max[k]);
    w.key("vL_abs_max_mps").value(sum.speed_max[k]);
    w.key("aL_abs_max_mps2").value(sum.accel_max[k]);
    w.key("vL_abs_max_t_s").value(sum.speed_max_t[k]);
    w.key("aL_abs_max_t_s").value(sum.accel_max_t[k]);
    w.key("vL_abs_max_after_1s_mps").value(sum.speed_max_after_1s[k]);
    w.key("aL_abs_max_after_1s_mps2").value(sum.accel_max_after_1s[k]);
    w.key("steps_at_cable_travel").value(sum.cable_travel_hits[k]);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.end_object();
  return w.str() + "\n";
}

RunSummary run_to_files(const Scenario& sc, const std::string& csv_path, const std::string& json_path,
                        const ExtraOutput* extra, const KeepGoing& keep_going, const OutputNames& names) {
  if (csv_path.empty()) throw OutputError("no CSV path given (an empty name)");
  const std::vector<std::string> inputs = sc.input_files();
  // Create every temporary file first: an unwritable target fails before any work.
  OutputFile csv(csv_path, inputs);
  std::unique_ptr<OutputFile> json = json_path.empty() ? nullptr : std::make_unique<OutputFile>(json_path, inputs);
  std::unique_ptr<OutputFile> more = stage_extra(extra, names.extra, inputs);
  require_distinct_outputs({{&csv, names.csv}, {json.get(), names.json}, {more.get(), names.extra}});
  CsvWriter writer(csv);
  writer.header(csv_header(sc));
  std::vector<double> row;
  Columns columns(sc.robot, sc.task, sc.statics());
  std::unique_ptr<StaticsRecorder> statics = sc.statics() ? std::make_unique<StaticsRecorder>(sc) : nullptr;
  const RunSummary sum = run_scenario(
      sc,
      [&](const Record& rec) {
        columns.row(rec, row, statics ? &statics->record(rec) : nullptr);
        writer.row(row);
        if (extra) extra->record(rec);
      },
      keep_going);
  std::vector<OutputFile*> outputs = {&csv};
  if (json) {
    Scenario named = sc;
    named.output_file = csv_path;
    json->write(sidecar_json(named, sum, writer.sha256()));
    outputs.push_back(json.get());
  }
  if (more) {
    more->write(extra->text());
    outputs.push_back(more.get());
  }
  commit_together(outputs);
  return sum;
}

}  // namespace ccr::io
