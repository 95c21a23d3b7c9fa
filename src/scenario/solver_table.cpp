// The [solver] table: the task, the step and the gains, damping, secondary objectives
// and caps of the CLIK solver, the run's time span and the start configuration q0
// (docs/scenarios.md).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ccr/kinematics.hpp"
#include "ccr/run.hpp"
#include "json_values.hpp"
#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kSolverKeys = {
    "task",          "dt",
    "t0",            "duration",
    "t_end",         "gain",
    "damping",       "damping_mode",
    "damping_max",   "singular_threshold",
    "rest_gain",     "q_rest",
    "limit_gain",    "limit_margin",
    "enforce_limits", "target_direction",
    "target_rotation", "target_rotation_rpy",
    "target_rotation_rpy_deg", "q0",
    "start_on_path", "ik_tolerance",
    "ik_max_iterations", "ik_max_step",
    "unreachable_error", "unreachable_window",
    "active_set_passes", "travel_sweeps",
    "travel_halvings"};

/// The variables of a section of this chart, as "kappa, beta, theta".
std::string variable_list(Chart chart) {
  std::string out;
  for (int c = 0; c < dof_per_section(chart); ++c) out += std::string(c ? ", " : "") + variable_name(chart, c);
  return out;
}

/// The task, t0 and the solver's options, checked by check_solver_options (the path
/// reads the task and t0).
void read_solver(Parser& p, Scenario& sc) {
  const Model<double, Dynamic>& model = p.model(sc);
  const toml::table* solver = p.table("solver");
  if (solver) p.check_keys(*solver, "solver", kSolverKeys);
  // t0 first (the line path defaults to it); duration / t_end after the path (their defaults depend on it).
  if (const toml::node* n = p.node_at(solver, "t0")) {
    sc.t0 = p.number("solver.t0", *n);
    if (!std::isfinite(sc.t0)) p.fail("solver.t0", n, "must be finite s (got " + repr(*n) + ")");
  }
  SolverOptions<double>& o = sc.solver;
  if (const toml::node* n = p.node_at(solver, "task")) {
    const std::string t = p.choice("solver.task", *n, {"position", "direction", "pose"});
    sc.task = t == "position" ? Task::position : t == "direction" ? Task::direction : Task::pose;
  }
  const int rows = task_rows(sc.task);
  if (auto v = p.opt_number(solver, "solver", "dt")) o.dt = *v;
  if (const toml::node* g = p.node_at(solver, "gain")) {
    const std::string key = "solver.gain";
    const std::string rule = "must be a number (Kp = k I), an array of " + std::to_string(rows) +
                             " numbers (the diagonal) or a " + std::to_string(rows) + " x " + std::to_string(rows) +
                             " matrix for task \"" + to_string(sc.task) + "\" [1/s]";
    if (g->is_number()) {
      o.gain = p.number(key, *g) * Eigen::Matrix<double, 6, 6>::Identity();
    } else if (g->is_array()) {
      const toml::array& a = *g->as_array();
      if (static_cast<int>(a.size()) != rows) p.fail(key, g, rule + " (got " + std::to_string(a.size()) + " entries)");
      if (a.size() > 0 && a[0].is_array()) {
        for (int r = 0; r < rows; ++r) {
          if (!a[r].is_array()) p.fail(key, g, rule);
          const std::vector<double> row = p.numbers(key, a[r]);
          if (static_cast<int>(row.size()) != rows) p.fail(key, g, rule);
          for (int c = 0; c < rows; ++c) o.gain(r, c) = row[static_cast<std::size_t>(c)];
        }
      } else {
        const std::vector<double> d = p.numbers(key, *g);
        for (int r = 0; r < rows; ++r) {
          o.gain.row(r).setZero();
          o.gain.col(r).setZero();
        }
        for (int r = 0; r < rows; ++r) o.gain(r, r) = d[static_cast<std::size_t>(r)];
      }
    } else {
      p.fail(key, g, rule + " (got " + describe(*g) + ")");
    }
  }
  if (auto v = p.opt_number(solver, "solver", "damping")) o.damping = *v;
  if (const toml::node* n = p.node_at(solver, "damping_mode"))
    o.damping_mode = p.choice("solver.damping_mode", *n, {"constant", "adaptive"}) == "constant" ? DampingMode::constant
                                                                                               : DampingMode::adaptive;
  if (auto v = p.opt_number(solver, "solver", "damping_max")) o.damping_max = *v;
  if (auto v = p.opt_number(solver, "solver", "singular_threshold")) o.singular_threshold = *v;
  if (auto v = p.opt_number(solver, "solver", "rest_gain")) o.rest_gain = *v;
  if (const toml::node* n = p.node_at(solver, "q_rest")) {
    const std::vector<double> q = p.numbers("solver.q_rest", *n);
    o.q_rest = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  }
  if (auto v = p.opt_number(solver, "solver", "limit_gain")) o.limit_gain = *v;
  if (auto v = p.opt_number(solver, "solver", "limit_margin")) o.limit_margin = *v;
  if (const toml::node* n = p.node_at(solver, "enforce_limits")) o.enforce_limits = p.boolean("solver.enforce_limits", *n);
  if (const toml::node* n = p.node_at(solver, "target_direction")) o.target_direction = p.vec3("solver.target_direction", *n);
  if (auto R = p.opt_rotation(solver, "solver", "target_rotation", &p.target_rotation_key)) o.target_rotation = *R;
  if (auto v = p.opt_number(solver, "solver", "unreachable_error")) o.unreachable_error = *v;
  if (const toml::node* n = p.node_at(solver, "unreachable_window")) {
    const long long w = p.integer("solver.unreachable_window", *n);
    if (w < 1 || w > std::numeric_limits<int>::max()) p.fail("solver.unreachable_window", n, "must be an integer in 1.." + std::to_string(std::numeric_limits<int>::max()) + " (got " + repr(*n) + ")");
    o.unreachable_window = static_cast<int>(w);
  }
  if (auto v = p.opt_number(solver, "solver", "ik_tolerance")) o.ik_tolerance = *v;
  if (const toml::node* n = p.node_at(solver, "ik_max_iterations")) {
    const long long w = p.integer("solver.ik_max_iterations", *n);
    if (w < 1 || w > 100000000) p.fail("solver.ik_max_iterations", n, "must be an integer in 1..100000000 (got " + repr(*n) + ")");
    o.ik_max_iterations = static_cast<int>(w);
  }
  if (auto v = p.opt_number(solver, "solver", "ik_max_step")) o.ik_max_step = *v;
  // The caps of the loops inside one step (docs/solver.md, "What one step costs").
  struct Cap {
    const char* name;
    int* field;
    int lo;
  };
  for (const Cap& cap : {Cap{"active_set_passes", &o.active_set_passes, 0}, Cap{"travel_sweeps", &o.travel_sweeps, 1},
                         Cap{"travel_halvings", &o.travel_halvings, 1}}) {
    const std::string key = std::string("solver.") + cap.name;
    if (const toml::node* n = p.node_at(solver, cap.name)) {
      const long long w = p.integer(key, *n);
      if (w < cap.lo || w > 1000000)
        p.fail(key, n, "must be an integer in " + std::to_string(cap.lo) + "..1000000 (got " + repr(*n) + ")");
      *cap.field = static_cast<int>(w);
    }
  }
  if (const toml::node* n = p.node_at(solver, "start_on_path")) sc.start_on_path = p.boolean("solver.start_on_path", *n);

  const BuildResult checked = check_solver_options(model, o, sc.task);
  if (checked.status != Status::ok) p.fail_library(checked);
}

/// The end time (by default the path's natural span) and q0, once the path is known.
void finish_solver(Parser& p, Scenario& sc) {
  const Model<double, Dynamic>& model = p.model(sc);
  const toml::table* solver = p.table("solver");
  // End time: duration or t_end; by default the path's natural span.
  {
    const toml::node* dur = p.node_at(solver, "duration");
    const toml::node* end = p.node_at(solver, "t_end");
    if (dur && end) p.fail("solver.t_end", end, "give solver.duration or solver.t_end, not both");
    if (dur) {
      const double d = p.number("solver.duration", *dur);
      if (!std::isfinite(d) || !(d > 0)) p.fail("solver.duration", dur, "must be finite and > 0 s (got " + repr(*dur) + ")");
      sc.t_end = sc.t0 + d;
    } else if (end) {
      sc.t_end = p.number("solver.t_end", *end);
      if (!std::isfinite(sc.t_end) || !(sc.t_end > sc.t0))
        p.fail("solver.t_end", end, "must be finite and > solver.t0 = " + short_double(sc.t0) + " s (got " + repr(*end) + ")");
    } else {
      double span = 0;
      std::string why;
      if (const auto* c = std::get_if<CirclePath<double>>(&sc.path)) {
        span = c->omega != 0 ? 2 * kPi / std::abs(c->omega) : 0;
        why = "the circle does not move (omega = 0)";
      } else if (const auto* l = std::get_if<LinePath<double>>(&sc.path)) {
        span = l->t0 + l->duration - sc.t0;
        why = "the line ends before solver.t0";
      } else if (const auto* w = std::get_if<WaypointPath<double>>(&sc.path)) {
        span = w->times.back() - sc.t0;
        why = "the last waypoint time is not after solver.t0";
      } else if (const auto* s = std::get_if<SampledPath<double>>(&sc.path)) {
        span = s->times.back() - sc.t0;
        why = "the last sample time is not after solver.t0";
      } else {
        span = 2 * kPi;  // one period of eq. (24)
      }
      if (!(span > 0)) p.fail("solver.duration", solver, "required: " + why);
      sc.t_end = sc.t0 + span;
    }
    // The rules of ccr::run_step_count, worded for the file.
    const double steps = ccr::run_steps_needed(sc.t0, sc.t_end, sc.solver.dt);
    if (!(steps <= static_cast<double>(ccr::kMaxRunSteps)))
      p.fail(dur ? "solver.duration" : (end ? "solver.t_end" : "solver.dt"), dur ? dur : (end ? end : p.node_at(solver, "dt")),
           "the run would take " + short_double(steps) + " steps of dt = " + short_double(sc.solver.dt) +
               " s; at most " + std::to_string(ccr::kMaxRunSteps) + " are allowed");
    // Each step must advance t by many representable doubles, at t0 and at t_end alike.
    const double t_far = std::max(std::abs(sc.t0), std::abs(sc.t_end));
    const double spacing = ccr::smallest_run_step(sc.t0, sc.t_end) / ccr::kMinStepSpacings;
    if (!(sc.solver.dt >= ccr::smallest_run_step(sc.t0, sc.t_end)))
      p.fail("solver.dt", p.node_at(solver, "dt"),
           "the step dt = " + short_double(sc.solver.dt) + " s is below the time resolution of the run: at t = " +
               short_double(t_far) + " s doubles are " + short_double(spacing) + " s apart, and a step must span at least " +
               std::to_string(ccr::kMinStepSpacings) + " of them (dt >= " +
               short_double(ccr::smallest_run_step(sc.t0, sc.t_end)) + " s); move solver.t0 nearer 0 or take a larger step");
  }
  const toml::node* n = p.node_at(solver, "q0");
  if (!n) {
    // Default: every section slightly bent (SectionKind::bent_start), at its nominal length.
    sc.q0.resize(model.dof());
    for_each_section(model, [&](int i, auto kind) {
      decltype(kind)::bent_start(model.lengths[i], sc.q0.data() + model.offset(i));
    });
    return;
  }
  const std::vector<double> q = p.numbers("solver.q0", *n);
  std::string layout;
  if (!model.mixed) {
    layout = variable_list(model.chart) + " per section, chart \"" + to_string(model.chart) + "\"";
  } else {
    for (int i = 0; i < model.n; ++i)
      layout += (i ? "; " : "") + std::string("section ") + std::to_string(i + 1) + ": " + variable_list(model.charts[i]);
  }
  if (static_cast<int>(q.size()) != model.dof())
    p.fail("solver.q0", n, "must have " + std::to_string(model.dof()) + " values (" + layout + "), got " +
                             std::to_string(q.size()));
  for (std::size_t k = 0; k < q.size(); ++k)
    if (!std::isfinite(q[k])) p.fail("solver.q0", n, "value " + std::to_string(k + 1) + " must be finite (got " + short_double(q[k]) + ")");
  sc.q0 = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  // Inside each section's chart (the paper chart: s = beta / kappa > 0).
  AngleChain<double> angles{model.angles == AngleConvention::relative};
  for_each_section(model, [&](int i, auto kind) {
    using K = decltype(kind);
    const double* qi = sc.q0.data() + model.offset(i);
    SectionState<double> st;
    if (K::calc(qi, angles.template next<K>(qi, model.plane_angle[i]), model.lengths[i], st) == Status::invalid_input) {
      const std::string rule = K::kChart == Chart::paper
                                   ? "the arc length s = beta / kappa must be finite and > 0 (kappa != 0, with the sign of beta)"
                                   : "the arc length s must be > 0";
      p.fail("solver.q0", n, "section " + std::to_string(i + 1) + " is outside the \"" + to_string(K::kChart) +
                               "\" chart: " + rule);
    }
  });
}

void write_solver(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>&) {
  const SolverOptions<double>& o = sc.solver;
  const int rows = task_rows(sc.task);
  w.key("task").value(to_string(sc.task));
  w.key("dt_s").value(o.dt);
  w.key("t0_s").value(sc.t0);
  w.key("t_end_s").value(sc.t_end);
  w.key("duration_s").value(sc.t_end - sc.t0);
  w.key("steps").value(sc.steps());
  w.key("gain_1ps").begin_array();
  for (int i = 0; i < rows; ++i) {
    std::vector<double> row;
    for (int j = 0; j < rows; ++j) row.push_back(o.gain(i, j));
    w.numbers(row);
  }
  w.end_array();
  w.key("damping").value(o.damping);
  w.key("damping_mode").value(o.damping_mode == DampingMode::constant ? "constant" : "adaptive");
  w.key("damping_max").value(o.damping_max);
  w.key("singular_threshold").value(o.singular_threshold);
  w.key("rest_gain_1ps").value(o.rest_gain);
  w.key("q_rest").numbers(to_vector(o.q_rest));
  w.key("limit_gain").value(o.limit_gain);
  w.key("limit_margin").value(o.limit_margin);
  w.key("enforce_limits").value(o.enforce_limits);
  w.key("target_direction").numbers(to_vector(o.target_direction));
  w.key("target_rotation");
  write_matrix(w, o.target_rotation);
  w.key("unreachable_error_m").value(o.unreachable_error);
  w.key("unreachable_window").value(o.unreachable_window);
  w.key("ik_tolerance").value(o.ik_tolerance);
  w.key("ik_max_iterations").value(o.ik_max_iterations);
  w.key("ik_max_step").value(o.ik_max_step);
  w.key("active_set_passes").value(o.active_set_passes);
  w.key("travel_sweeps").value(o.travel_sweeps);
  w.key("travel_halvings").value(o.travel_halvings);
  w.key("q0").numbers(to_vector(sc.q0));
  w.key("start_on_path").value(sc.start_on_path);
}

}  // namespace

extern const ScenarioTable solver_table = {"solver", read_solver, finish_solver, write_solver};

}  // namespace ccr::io::scenario_parser
