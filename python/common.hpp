#pragma once
/// \file common.hpp
/// Shared by the bind_*.cpp files of pyccr: the Robot wrapper (a variant of the
/// fixed-size model for 3 sections and the Dynamic one, dispatched by one
/// std::visit helper), input conversion with shape and value checks, output
/// arrays, and the names of the trajectory columns.

#include <pybind11/native_enum.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ccr/ccr.hpp"
#include "ccr/columns.hpp"
#include "ccr/error.hpp"

namespace pyccr {

namespace py = pybind11;

/// The section count with a fixed-size instantiation (the paper's robot, the common case);
/// every other count uses ccr::Dynamic. One fixed size, not 1..4: each costs a copy of
/// every kernel and solver in the extension (docs/python.md: build time against speed).
inline constexpr int kFixedSections = 3;
/// Bounds of pyccr's size arguments (each message states its bound): sections of a
/// cable preset, disk gaps per section (as the scenario key cables.disk_gaps), backbone
/// frames per section.
inline constexpr int kMaxSections = 10000;
inline constexpr int kMaxDiskGaps = 1000000;
inline constexpr int kMaxFramesPerSection = 100000;

/// Every model pyccr can hold: fixed N = kFixedSections, then Dynamic.
using ModelVariant = std::variant<ccr::Model<double, kFixedSections>, ccr::Model<double, ccr::Dynamic>>;

/// Raises pyccr.CcrError (ccr::Error is registered as it) with message.
[[noreturn]] inline void fail(const std::string& message) {
  throw ccr::Error(ccr::Status::invalid_input, message);
}

/// Raises CcrError if src is a pyccr object whose C++ value was never constructed (made by
/// Class.__new__(Class) without __init__): pybind11 would hand a method uninitialised
/// memory. Checked by every bound class's caster (PYCCR_CONSTRUCTED_ONLY), so every
/// method, property and argument of that class raises instead of crashing.
void require_constructed(py::handle src);

/// The caster of a bound class T: pybind11's own, after require_constructed.
template <typename T>
class ConstructedOnly : public py::detail::type_caster_base<T> {
 public:
  bool load(py::handle src, bool convert) {
    require_constructed(src);
    return py::detail::type_caster_base<T>::load(src, convert);
  }
};

/// The statics of a Robot with mechanics (bind_statics.cpp): its Dynamic model and the
/// resolved mechanics.
struct RobotStatics;

/// Validates spec.mechanics against the robot (CcrError naming the field and the rule, as
/// statics::make_mechanics words it); nullptr when the spec gives no mechanics.
std::shared_ptr<const RobotStatics> make_robot_statics(const ccr::RobotSpec<double>& spec);

/// Sets spec.mechanics from Robot(mechanics=...): None (a kinematic robot) or a dict of the
/// scenario's [mechanics] keys (bind_statics.cpp); needs spec's lengths and cables.
void set_mechanics(ccr::RobotSpec<double>& spec, py::handle value);

/// The immutable state of a Robot: the spec it was built from, the model and its statics.
struct RobotData {
  ccr::RobotSpec<double> spec;
  ModelVariant model;
  std::shared_ptr<const RobotStatics> statics;  ///< nullptr without mechanics
};

/// pyccr.Robot: a shared, immutable model. Solvers keep the data alive.
class Robot {
 public:
  /// Validates spec (CcrError with make_model's message on failure). dynamic forces ccr::Dynamic.
  Robot(ccr::RobotSpec<double> spec, bool dynamic);

  /// Calls f(const ccr::Model<double, N>&) with the model's actual type: the one dispatch point.
  template <typename F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), data_->model);
  }

  const ccr::RobotSpec<double>& spec() const { return data_->spec; }
  const std::shared_ptr<const RobotData>& data() const { return data_; }
  int n() const { return static_cast<int>(data_->spec.lengths.size()); }
  int dof() const { return data_->spec.dof(); }
  int cable_count() const { return static_cast<int>(data_->spec.cables.size()); }
  /// True when the model is the ccr::Dynamic instantiation.
  bool is_dynamic() const { return data_->model.index() + 1 == std::variant_size_v<ModelVariant>; }

 private:
  std::shared_ptr<const RobotData> data_;
};

/// Number of sections of a model type (ccr::Dynamic for the dynamic one).
template <typename M>
inline constexpr int sections_of = std::decay_t<M>::kSections;

// ---------------------------------------------------------------------------
// Inputs

/// A C-contiguous array of doubles (a copy only when the input is not one already).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// "(3, 9)" for a shape.
/// A number as in a message: 6 significant digits, exponent where needed (1e-310, not 0.000000).
std::string number_text(double x);
std::string shape_string(const std::vector<py::ssize_t>& shape);
std::string shape_string(const py::array& a);

/// Converts obj (array, list, scalar; any real dtype; any strides) to a C-contiguous
/// double array, or raises CcrError naming the argument.
Array to_array(py::handle obj, const std::string& name);

/// As to_array, and checks the shape: -1 in expected matches any extent. The message
/// spells the expected shape with the symbols in `symbols` (e.g. "(K, m=9)").
Array to_array(py::handle obj, const std::string& name, const std::vector<py::ssize_t>& expected,
               const std::string& expected_text);

/// Raises CcrError if an entry of a is NaN or infinite, naming the argument and the entry.
void require_finite(const Array& a, const std::string& name);

/// A 1-D array of exactly `size` finite values.
Array vector_arg(py::handle obj, const std::string& name, py::ssize_t size, const std::string& size_text);
/// A (rows, cols) array of finite values.
Array matrix_arg(py::handle obj, const std::string& name, py::ssize_t rows, py::ssize_t cols);
/// A 3-vector.
ccr::Vec3<double> vec3_arg(py::handle obj, const std::string& name);
/// A 3 x 3 matrix.
ccr::Mat3<double> mat3_arg(py::handle obj, const std::string& name);
/// A finite real scalar.
double scalar_arg(py::handle obj, const std::string& name);
/// True or False (Python bool or numpy.bool_ only: NaN, numbers and None are refused).
bool bool_arg(py::handle obj, const std::string& name);
/// An integer (anything with __index__, not a bool) in lo..hi; the message states the bound.
int int_arg(py::handle obj, const std::string& name, int lo, int hi);

/// The joint vector q of a robot: shape (m,), finite.
Array joints_arg(const Robot& robot, py::handle obj, const std::string& name = "q");
/// A batch of joint vectors: shape (K, m), finite.
Array joints_batch_arg(const Robot& robot, py::handle obj, const std::string& name = "Q");

/// Explains why forward kinematics rejected a finite q (which section, which chart rule).
template <typename M>
std::string explain_invalid_configuration(const M& model, const double* q, const std::string& name) {
  std::string why;
  ccr::for_each_section(model, [&](int i, auto kind) {
    using K = decltype(kind);
    const double* qi = q + model.offset(i);
    const std::string where = name + ": section " + std::to_string(i + 1);
    if (!why.empty()) return;
    if constexpr (K::kChart == ccr::Chart::paper) {
      if (qi[0] == 0.0)
        why = where + " has kappa = 0; the paper chart (kappa, beta, theta) does not contain straight "
                      "sections (use a small kappa, or the inextensible or exponential chart)";
      else if (!(qi[1] / qi[0] > 0.0))
        why = where + " has arc length beta/kappa = " + std::to_string(qi[1] / qi[0]) +
              " m; the paper chart needs beta/kappa > 0 (kappa and beta of the same sign, beta != 0)";
      else if (!std::isfinite(qi[1] / qi[0] / qi[0]))
        why = where + " has kappa = " + number_text(qi[0]) + ", so close to straight that its Jacobian column "
                      "beta/kappa^2 overflows; the paper chart needs it finite (use the inextensible or exponential "
                      "chart near straight)";
    } else if constexpr (K::kChart == ccr::Chart::exponential || K::kChart == ccr::Chart::exponential_extensible) {
      const double s = K::kExtensible ? qi[K::kDof - 1] : model.lengths[i];
      if (s > 0.0 && !std::isfinite(s * (qi[0] * qi[0] + qi[1] * qi[1])))
        why = where + " has (u, v) = (" + number_text(qi[0]) + ", " + number_text(qi[1]) +
              ") rad; its arc length times its bending angle squared, s (u^2 + v^2), must be finite "
              "(|(u, v)| below about 1e154 rad for s ~ 1 m)";
    }
    if constexpr (K::kExtensible && K::kChart != ccr::Chart::paper) {
      if (why.empty() && !(qi[K::kDof - 1] > 0.0))
        why = where + " has arc length s = " + std::to_string(qi[K::kDof - 1]) + " m; it must be > 0";
    }
    if constexpr (K::kExtensible) {
      const double s = K::kChart == ccr::Chart::paper ? qi[1] / qi[0] : qi[K::kDof - 1];
      if (why.empty() && !(s < ccr::max_arc_length<double>()))
        why = where + " has arc length s = " + number_text(s) +
              " m; it must be below 1.67e299 m (max_arc_length, so that no position overflows)";
    }
  });
  return why.empty() ? name + ": configuration outside the " + ccr::to_string(model.chart) + " chart" : why;
}

/// Forward kinematics at q (model.dof() doubles, already checked finite) into a new
/// workspace; raises CcrError (explained) if q lies outside the chart.
template <typename M>
ccr::KinematicsData<double, sections_of<M>> checked_forward(const M& model, const double* q, const std::string& name) {
  ccr::KinematicsData<double, sections_of<M>> data(model);
  const Eigen::Map<const Eigen::VectorXd> qm(q, model.dof());
  if (ccr::forward_kinematics(model, data, qm) == ccr::Status::invalid_input)
    fail(explain_invalid_configuration(model, q, name));
  return data;
}

// ---------------------------------------------------------------------------
// Outputs

/// A new C-contiguous double array of the given shape (uninitialised).
inline py::array_t<double> new_array(const std::vector<py::ssize_t>& shape) { return py::array_t<double>(shape); }

/// Copies an Eigen vector or matrix into a new array of the same shape (vectors 1-D).
template <typename Derived>
py::array_t<double> to_numpy(const Eigen::MatrixBase<Derived>& m) {
  if constexpr (Derived::ColsAtCompileTime == 1) {
    py::array_t<double> out({static_cast<py::ssize_t>(m.size())});
    for (Eigen::Index i = 0; i < m.size(); ++i) out.mutable_data()[i] = m(i);
    return out;
  } else {
    py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
    double* p = out.mutable_data();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) *p++ = m(r, c);
    return out;
  }
}

/// Row-major map of a (rows, cols) block of doubles (writes go straight into NumPy memory).
using RowMajorMap = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// ---------------------------------------------------------------------------
// Result objects (one style for every single call: named NumPy fields, a status where the
// call has one, and the chart and angle convention the numbers are written in)

/// The status codes of the batch calls and runs, for their docstrings.
#define PYCCR_STATUS_CODES \
  "int8 codes of Status: 0 ok, 1 limit_active, 2 near_singular, 3 unreachable, 4 invalid_input, 5 cap_reached " \
  "(pyccr.Status(code) names one)"

/// The chart and angle convention of a robot, as every result object carries them.
struct Convention {
  std::string chart;   ///< "paper", "inextensible", "exponential", "exponential_extensible"
  std::string angles;  ///< "absolute" (torsion-free, physical) or "relative" (the paper's increments)
};

Convention convention_of(const ccr::RobotSpec<double>& spec);
inline Convention convention_of(const Robot& robot) { return convention_of(robot.spec()); }
/// "chart='paper', angles='relative'", for the repr of a result.
std::string convention_repr(const Convention& c);
/// repr of a Python object (e.g. an array), for the repr of a result.
std::string repr_text(py::handle obj);

/// "Name(field=..., ..., status=ok, chart='paper', angles='relative')", the repr of a result.
std::string result_repr(const std::string& name, std::initializer_list<std::pair<std::string, py::handle>> fields,
                        ccr::Status status, const Convention& convention);

/// The read-only properties chart and angles of a result class whose struct has a
/// Convention member named convention.
template <typename T>
void def_convention(py::class_<T>& cls) {
  cls.def_property_readonly(
         "chart", [](const T& r) { return r.convention.chart; },
         "The robot's chart: the joint variables q is written in ('paper', 'inextensible', ...).")
      .def_property_readonly(
          "angles", [](const T& r) { return r.convention.angles; },
          "The robot's angle convention: 'absolute' (torsion-free angles) or 'relative' (the paper's "
          "increments, Theta_i = theta_1 + ... + theta_i).");
}

/// Issues a DeprecationWarning with message (raises if warnings are errors).
void warn_deprecated(const std::string& message);

/// The deprecated tuple protocol of a result that used to be returned as a tuple: iteration
/// (so `a, b = result` still works) and integer indexing, each with a DeprecationWarning
/// naming the fields to use. items(const T&) returns the old tuple.
template <typename T, typename Items>
void def_legacy_tuple(py::class_<T>& cls, const std::string& was, Items items) {
  const std::string message = was + " returned a tuple before; unpacking or indexing its result is deprecated: read "
                                    "its named fields";
  cls.def("__iter__", [message, items](const T& r) {
    warn_deprecated(message);
    return py::iter(items(r));
  });
  cls.def("__getitem__", [message, items](const T& r, py::ssize_t k) {
    warn_deprecated(message);
    const py::tuple t = items(r);
    const py::ssize_t size = static_cast<py::ssize_t>(t.size());
    if (k < -size || k >= size) throw py::index_error("index " + std::to_string(k) + " out of range");
    return py::object(t[static_cast<std::size_t>(k < 0 ? k + size : k)]);
  });
}

/// The deprecated mapping protocol of a result that used to be a dict: result["key"],
/// `key in result` and keys(), the keys being the names of fields (DeprecationWarning on
/// item access).
template <typename T>
void def_legacy_mapping(py::class_<T>& cls, const std::string& was, std::vector<std::string> keys) {
  const std::string message =
      was + " returned a dict before; result[\"key\"] is deprecated: read the field result.key";
  cls.def("__getitem__", [message, keys](py::object self, const std::string& key) {
    warn_deprecated(message);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) throw py::key_error(key);
    return self.attr(key.c_str());
  });
  cls.def("__contains__", [keys](const T&, const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  });
  cls.def("keys", [keys](const T&) { return keys; }, "The field names (the keys of the dict this call returned before).");
}

/// A result class of one array (qdot of Solver.rate, q of Solver.step), a status and the
/// convention, that was the tuple (array, status) of `was` before.
template <typename T>
void bind_array_result(py::module_& m, const char* name, const char* doc, const char* field,
                       py::array_t<double> T::*member, const char* field_doc, const char* status_doc,
                       const std::string& was) {
  py::class_<T> cls(m, name, doc);
  cls.def_readonly(field, member, field_doc).def_readonly("status", &T::status, status_doc);
  const std::string type_name = name, field_name = field;
  cls.def("__repr__", [type_name, field_name, member](const T& r) {
    return result_repr(type_name, {{field_name, r.*member}}, r.status, r.convention);
  });
  def_convention(cls);
  def_legacy_tuple(cls, was, [member](const T& r) { return py::make_tuple(r.*member, r.status); });
}

// ---------------------------------------------------------------------------
// Paths

/// pyccr.Path and its subclasses (PaperPath, CirclePath, ...): a built-in ccr path.
struct PathObject {
  ccr::AnyPath<double> path;
};

/// A Python callable f(t) -> (position (3,), velocity (3,)) as a ccr path. Takes the GIL
/// per evaluation. On a Python error (or a malformed result) it records the exception and
/// returns NaN, so the solver stops with invalid_input; rethrow() raises it afterwards.
class CallablePath {
 public:
  explicit CallablePath(py::handle f) : f_(f) {}
  ccr::PathPoint<double> operator()(double t) const;
  /// Raises the recorded exception, if any.
  void rethrow() const {
    if (*error_) std::rethrow_exception(*error_);
  }

 private:
  py::handle f_;
  std::shared_ptr<std::exception_ptr> error_ = std::make_shared<std::exception_ptr>();
};

/// The path handed to a solver: a built-in ccr path (evaluated in C++, no Python call)
/// or a Python callable. One type for both, so each ClikSolver is instantiated once.
class SolverPath {
 public:
  /// From a pyccr path object or a callable (either must outlive this); else CcrError.
  explicit SolverPath(py::handle obj);
  using Scalar = double;
  ccr::PathPoint<double> operator()(double t) const {
    return builtin_ ? ccr::evaluate_path(*builtin_, t) : (*callable_)(t);
  }
  /// The built-in path's desired orientation (ccr::evaluate_orientation); none for a callable.
  ccr::OrientationKind orientation_at(double t, ccr::OrientationPoint<double>& out) const noexcept {
    return builtin_ ? ccr::evaluate_orientation(*builtin_, t, out) : ccr::OrientationKind::none;
  }
  /// What the built-in path's orientation track holds (none for a callable).
  ccr::OrientationKind orientation_kind() const noexcept {
    return builtin_ ? ccr::orientation_kind(*builtin_) : ccr::OrientationKind::none;
  }
  /// Raises the callable's recorded exception, if any.
  void rethrow() const {
    if (callable_) callable_->rethrow();
  }

 private:
  const ccr::AnyPath<double>* builtin_ = nullptr;
  std::optional<CallablePath> callable_;
};

/// Calls f(const SolverPath&) for the path behind obj; an exception raised by a Python
/// callable path takes precedence over whatever f raised or returned.
template <typename F>
decltype(auto) with_path(py::handle obj, F&& f) {
  const SolverPath path(obj);
  try {
    auto result = f(path);
    path.rethrow();
    return result;
  } catch (...) {
    path.rethrow();  // the callable's own error explains the failure best
    throw;
  }
}

/// A new Python path object (PaperPath, CirclePath, ...) holding path (bind_paths.cpp).
py::object make_path_object(const ccr::AnyPath<double>& path);

/// Solver options as a dict, keyed like the keywords of pyccr.Solver (bind_solver.cpp).
py::dict options_dict(const ccr::SolverOptions<double>& options, ccr::Task task);

// ---------------------------------------------------------------------------
// Enums from strings

/// Parses a chart name or a pyccr.Chart member.
ccr::Chart chart_arg(py::handle obj, const std::string& name = "chart");
ccr::AngleConvention angles_arg(py::handle obj);
ccr::CableModel cable_model_arg(py::handle obj);
ccr::Task task_arg(py::handle obj);
ccr::DampingMode damping_mode_arg(py::handle obj);

// ---------------------------------------------------------------------------
// Trajectories (DESIGN section 6): the CSV columns and the values of a record, from the
// one table of columns (ccr/columns.hpp) with or without ccr_io, so a run's dict has
// exactly ccr_sim's columns.

/// Collects the rows of a run in C++, straight into one preallocated NumPy block
/// (columns x capacity), and hands them to Python as a dict of 1-D arrays, one per
/// column, in CSV order (views of the block).
class Trajectory {
 public:
  /// The layout of runs of this robot and task, room for `capacity` rows. Needs the GIL.
  /// statics: the statics columns too (a statics scenario's run: add() gets each row's statics).
  Trajectory(const ccr::RobotSpec<double>& spec, ccr::Task task, std::size_t capacity, bool statics = false);
  ~Trajectory();
  Trajectory(const Trajectory&) = delete;
  Trajectory& operator=(const Trajectory&) = delete;

  const std::vector<std::string>& columns() const { return columns_; }
  /// Rows passed to add() so far (beyond the capacity they are counted, not kept).
  std::size_t rows() const { return rows_; }
  /// Time [s] of the last row kept (0 if none).
  double last_time() const { return rows_ == 0 ? 0.0 : data_[std::min(rows_, capacity_) - 1]; }

  /// Appends a record (any N) and, with the statics columns, its statics. Touches no Python
  /// object: call it without the GIL.
  template <typename R>
  void add(const R& rec, const ccr::StaticsRow* statics = nullptr) {
    record_.t = rec.t;
    record_.xd = rec.xd;
    record_.xd_dot = rec.xd_dot;
    record_.x = rec.x;
    record_.e = rec.e;
    record_.orientation_error = rec.orientation_error;
    record_.direction_d = rec.direction_d;
    record_.rotation_d = rec.rotation_d;
    record_.q = rec.q;
    record_.qdot = rec.qdot;
    record_.s = rec.s;
    record_.delta = rec.delta;
    record_.delta_bend = rec.delta_bend;
    record_.speed = rec.speed;
    record_.accel = rec.accel;
    record_.status = rec.status;
    record_.binding_cable = rec.binding_cable;
    add_dynamic(statics);
  }

  /// The run as a pyccr.RunResult (a dict {column: array (rows,)}: float64 columns, status
  /// as int8 codes of Status; with q and qdot (rows, m) and the convention as attributes).
  /// Raises CcrError if more rows came than the capacity.
  py::object to_result(const Convention& convention) const;

 private:
  void add_dynamic(const ccr::StaticsRow* statics);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> columns_;
  py::array_t<double> block_;  // (columns, capacity), C order: column c is contiguous
  py::array_t<double> q_, qdot_;  // (capacity, m), C order: one configuration and its rate per row
  double* data_ = nullptr;
  std::size_t capacity_ = 0, rows_ = 0;
  std::vector<double> row_;
  ccr::StepRecord<double, ccr::Dynamic> record_;
};

}  // namespace pyccr

/// Declares the checked caster of a bound class (at global scope, right after the class,
/// before any use): every bound class of pyccr has one.
#define PYCCR_CONSTRUCTED_ONLY(T)                                    \
  namespace pybind11::detail {                                       \
  template <>                                                        \
  class type_caster<T> : public ::pyccr::ConstructedOnly<T> {};      \
  }

PYCCR_CONSTRUCTED_ONLY(pyccr::Robot)
PYCCR_CONSTRUCTED_ONLY(pyccr::PathObject)
