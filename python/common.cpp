/// \file common.cpp
/// Input conversion, enum parsing, the Robot constructor and the trajectory block.

#include "common.hpp"
#include "integer_arg.hpp"

#include <iomanip>
#include <sstream>

#include "ccr/columns.hpp"

namespace pyccr {

namespace {

template <int N>
ModelVariant build(const ccr::RobotSpec<double>& spec) {
  ccr::Model<double, N> model;
  const ccr::BuildResult result = ccr::make_model(spec, model);
  if (result.status != ccr::Status::ok) fail(result.message);
  return ModelVariant(std::move(model));
}

std::string repr_of(py::handle obj) {
  std::string s = py::repr(obj).cast<std::string>();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

template <typename E>
E enum_arg(py::handle obj, const std::string& what, const std::vector<std::pair<std::string, E>>& table) {
  if (py::isinstance<py::str>(obj)) {
    const std::string name = obj.cast<std::string>();
    for (const auto& entry : table)
      if (name == entry.first) return entry.second;
  } else {
    try {
      return obj.cast<E>();
    } catch (const py::cast_error&) {
    }
  }
  std::string names;
  for (const auto& entry : table) names += std::string(names.empty() ? "" : ", ") + "'" + entry.first + "'";
  fail(what + ": expected one of " + names + ", got " + repr_of(obj));
}

}  // namespace

Robot::Robot(ccr::RobotSpec<double> spec, bool dynamic) {
  const int n = static_cast<int>(spec.lengths.size());
  const bool fixed = !dynamic && n == kFixedSections &&
                     static_cast<int>(spec.cables.size()) <= ccr::kMaxCablesPerSection * n;
  ModelVariant model = fixed ? build<kFixedSections>(spec) : build<ccr::Dynamic>(spec);
  std::shared_ptr<const RobotStatics> statics = make_robot_statics(spec);
  data_ = std::make_shared<const RobotData>(RobotData{std::move(spec), std::move(model), std::move(statics)});
}

std::string number_text(double x) {
  std::ostringstream os;
  os << std::setprecision(6) << x;
  return os.str();
}

std::string shape_string(const std::vector<py::ssize_t>& shape) {
  std::ostringstream os;
  os << "(";
  for (std::size_t k = 0; k < shape.size(); ++k) os << (k ? ", " : "") << shape[k];
  os << (shape.size() == 1 ? ",)" : ")");
  return os.str();
}

std::string shape_string(const py::array& a) {
  return shape_string(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
}

Array to_array(py::handle obj, const std::string& name) {
  if (obj.is_none()) fail(name + ": expected an array of numbers, got None");
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    // Ctrl-C (KeyboardInterrupt, not an Exception) and MemoryError go on as they are: they
    // are not a fault of the argument.
    if (!e.matches(PyExc_Exception) || e.matches(PyExc_MemoryError)) throw;
    fail(name + ": cannot be read as an array of numbers (" + std::string(e.what()) + ")");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    fail(name + ": expected real numbers, got an array of dtype " + py::str(a.dtype()).cast<std::string>());
  // The copy to C-contiguous doubles, when one is needed, by NumPy itself: a failed
  // allocation raises MemoryError (Array::ensure would clear it and hand back null).
  return Array::ensure(py::module_::import("numpy").attr("asarray")(a, "float64", py::arg("order") = "C"));
}

Array to_array(py::handle obj, const std::string& name, const std::vector<py::ssize_t>& expected,
               const std::string& expected_text) {
  Array a = to_array(obj, name);
  bool ok = a.ndim() == static_cast<py::ssize_t>(expected.size());
  for (std::size_t k = 0; ok && k < expected.size(); ++k) ok = expected[k] < 0 || a.shape(k) == expected[k];
  if (!ok) fail(name + ": expected shape " + expected_text + ", got " + shape_string(a));
  return a;
}

void require_finite(const Array& a, const std::string& name) {
  const double* p = a.data();
  const py::ssize_t size = a.size();
  for (py::ssize_t k = 0; k < size; ++k) {
    if (std::isfinite(p[k])) continue;
    std::string index;
    if (a.ndim() == 1) {
      index = "[" + std::to_string(k) + "]";
    } else {
      py::ssize_t rest = k;
      std::vector<py::ssize_t> idx(static_cast<std::size_t>(a.ndim()));
      for (py::ssize_t d = a.ndim() - 1; d >= 0; --d) {
        idx[static_cast<std::size_t>(d)] = rest % a.shape(d);
        rest /= a.shape(d);
      }
      for (py::ssize_t i : idx) index += "[" + std::to_string(i) + "]";
    }
    fail(name + index + " is " + (std::isnan(p[k]) ? "NaN" : "infinite") + "; every entry must be finite");
  }
}

Array vector_arg(py::handle obj, const std::string& name, py::ssize_t size, const std::string& size_text) {
  Array a = to_array(obj, name, {size}, "(" + size_text + ",)");
  require_finite(a, name);
  return a;
}

Array matrix_arg(py::handle obj, const std::string& name, py::ssize_t rows, py::ssize_t cols) {
  Array a = to_array(obj, name, {rows, cols}, shape_string({rows, cols}));
  require_finite(a, name);
  return a;
}

ccr::Vec3<double> vec3_arg(py::handle obj, const std::string& name) {
  const Array a = vector_arg(obj, name, 3, "3");
  return ccr::Vec3<double>(a.data()[0], a.data()[1], a.data()[2]);
}

ccr::Mat3<double> mat3_arg(py::handle obj, const std::string& name) {
  const Array a = matrix_arg(obj, name, 3, 3);
  ccr::Mat3<double> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.data()[3 * r + c];
  return m;
}

double scalar_arg(py::handle obj, const std::string& name) {
  const Array a = to_array(obj, name);
  if (a.size() != 1 || a.ndim() > 1) fail(name + ": expected a scalar, got shape " + shape_string(a));
  const double x = a.data()[0];
  if (!std::isfinite(x)) fail(name + " is " + std::string(std::isnan(x) ? "NaN" : "infinite") + "; it must be finite");
  return x;
}

void require_constructed(py::handle src) {
  if (!src || !py::detail::get_type_info(Py_TYPE(src.ptr()))) return;  // not a pyccr object: the caster says so
  // An object that owns its value always has its holder constructed by __init__ or by a
  // cast from C++; a reference to a C++ value (a property such as Solver.robot) owns none.
  auto* inst = reinterpret_cast<py::detail::instance*>(src.ptr());
  if (inst->owned && !inst->get_value_and_holder().holder_constructed()) {
    const std::string name = py::str(py::type::of(src).attr("__name__")).cast<std::string>();
    fail("this pyccr." + name + " was never initialised (made by " + name + ".__new__ without __init__); create it as pyccr." +
         name + "(...)");
  }
}

bool bool_arg(py::handle obj, const std::string& name) {
  if (py::isinstance<py::bool_>(obj)) return obj.cast<bool>();
  if (py::isinstance(obj, py::module_::import("numpy").attr("bool_"))) return PyObject_IsTrue(obj.ptr()) == 1;
  fail(name + ": expected True or False, got " + py::repr(obj).cast<std::string>());
}

py::int_ integer_arg(py::handle obj, const std::string& name, const py::int_& lo, const py::int_& hi,
                     const std::string& range) {
  const std::string rule = name + ": must be an integer in " + range;
  if (py::isinstance<py::bool_>(obj)) fail(rule + ", got " + py::repr(obj).cast<std::string>());
  py::int_ index;
  try {
    index = py::module_::import("operator").attr("index")(obj);
  } catch (py::error_already_set&) {
    fail(rule + ", got " + py::repr(obj).cast<std::string>());
  }
  if (index < lo || index > hi) {
    const bool long_int = py::int_(index.attr("bit_length")()) > py::int_(4096);  // str() of a huge int may fail
    fail(rule + ", got " + (long_int ? std::string("an integer beyond 2^4096") : py::repr(index).cast<std::string>()));
  }
  return index;
}

int int_arg(py::handle obj, const std::string& name, int lo, int hi) {
  return integer_arg(obj, name, py::int_(lo), py::int_(hi), std::to_string(lo) + ".." + std::to_string(hi)).cast<int>();
}

Array joints_arg(const Robot& robot, py::handle obj, const std::string& name) {
  return vector_arg(obj, name, robot.dof(), "m=" + std::to_string(robot.dof()));
}

Array joints_batch_arg(const Robot& robot, py::handle obj, const std::string& name) {
  const bool empty_sequence = (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) && py::len(obj) == 0;
  Array a = empty_sequence ? Array(std::vector<py::ssize_t>{0, static_cast<py::ssize_t>(robot.dof())})  // [] = no rows
                           : to_array(obj, name, {-1, robot.dof()}, "(K, m=" + std::to_string(robot.dof()) + ")");
  require_finite(a, name);
  return a;
}

ccr::Chart chart_arg(py::handle obj, const std::string& name) {
  std::vector<std::pair<std::string, ccr::Chart>> charts;
  for (const ccr::Chart c : ccr::kCharts) charts.push_back({ccr::to_string(c), c});
  return enum_arg<ccr::Chart>(obj, name, charts);
}

ccr::AngleConvention angles_arg(py::handle obj) {
  return enum_arg<ccr::AngleConvention>(
      obj, "angles", {{"absolute", ccr::AngleConvention::absolute}, {"relative", ccr::AngleConvention::relative}});
}

ccr::CableModel cable_model_arg(py::handle obj) {
  return enum_arg<ccr::CableModel>(
      obj, "cable_model", {{"continuous", ccr::CableModel::continuous}, {"discrete", ccr::CableModel::discrete}});
}

ccr::Task task_arg(py::handle obj) {
  return enum_arg<ccr::Task>(
      obj, "task", {{"position", ccr::Task::position}, {"direction", ccr::Task::direction}, {"pose", ccr::Task::pose}});
}

ccr::DampingMode damping_mode_arg(py::handle obj) {
  return enum_arg<ccr::DampingMode>(
      obj, "damping_mode", {{"constant", ccr::DampingMode::constant}, {"adaptive", ccr::DampingMode::adaptive}});
}

struct Trajectory::Impl {
  Impl(const ccr::RobotSpec<double>& spec, ccr::Task task, bool statics) : columns(spec, task, statics) {}
  ccr::Columns columns;  // the one table of columns (ccr/columns.hpp), as ccr_sim writes them
};

Trajectory::Trajectory(const ccr::RobotSpec<double>& spec, ccr::Task task, std::size_t capacity, bool statics)
    : impl_(std::make_unique<Impl>(spec, task, statics)) {
  columns_ = impl_->columns.names();
  capacity_ = capacity;
  block_ = py::array_t<double>({static_cast<py::ssize_t>(columns_.size()), static_cast<py::ssize_t>(capacity)});
  data_ = block_.mutable_data();
  const py::ssize_t dof = spec.dof();  // the sections' own variable counts, whatever the main chart
  q_ = py::array_t<double>({static_cast<py::ssize_t>(capacity), dof});
  qdot_ = py::array_t<double>({static_cast<py::ssize_t>(capacity), dof});
  row_.reserve(columns_.size());
}

Trajectory::~Trajectory() = default;

Convention convention_of(const ccr::RobotSpec<double>& spec) {
  return {ccr::to_string(spec.chart), ccr::to_string(spec.angles)};
}

std::string convention_repr(const Convention& c) { return "chart='" + c.chart + "', angles='" + c.angles + "'"; }

std::string repr_text(py::handle obj) { return py::repr(obj).cast<std::string>(); }

std::string result_repr(const std::string& name, std::initializer_list<std::pair<std::string, py::handle>> fields,
                        ccr::Status status, const Convention& convention) {
  std::string out = name + "(";
  for (const auto& [field, value] : fields) out += field + "=" + repr_text(value) + ", ";
  return out + "status=" + ccr::to_string(status) + ", " + convention_repr(convention) + ")";
}

void warn_deprecated(const std::string& message) {
  if (PyErr_WarnEx(PyExc_DeprecationWarning, message.c_str(), 1) != 0) throw py::error_already_set();
}

void Trajectory::add_dynamic(const ccr::StaticsRow* statics) {
  impl_->columns.row(record_, row_, statics);
  if (rows_ < capacity_) {
    double* out = data_ + rows_;
    for (std::size_t c = 0; c < row_.size(); ++c) out[c * capacity_] = row_[c];
    const Eigen::Index dof = record_.q.size();
    double* q = q_.mutable_data() + static_cast<Eigen::Index>(rows_) * dof;
    double* qdot = qdot_.mutable_data() + static_cast<Eigen::Index>(rows_) * dof;
    for (Eigen::Index k = 0; k < dof; ++k) {
      q[k] = record_.q[k];
      qdot[k] = record_.qdot[k];
    }
  }
  ++rows_;
}

py::object Trajectory::to_result(const Convention& convention) const {
  if (rows_ > capacity_)
    fail("internal error: a run produced " + std::to_string(rows_) + " rows, " + std::to_string(capacity_) +
         " were expected");
  const py::ssize_t n = static_cast<py::ssize_t>(rows_);
  py::dict out;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const double* column = data_ + c * capacity_;
    if (columns_[c] == "status") {
      py::array_t<std::int8_t> status({n});
      for (py::ssize_t r = 0; r < n; ++r) status.mutable_data()[r] = static_cast<std::int8_t>(column[r]);
      out[py::str(columns_[c])] = status;
    } else {
      // A contiguous 1-D view of the block's row c (the block stays alive through it).
      out[py::str(columns_[c])] =
          py::array_t<double>({n}, {static_cast<py::ssize_t>(sizeof(double))}, column, block_);
    }
  }
  // The first n rows of the (capacity, m) blocks, as views.
  const py::ssize_t dof = q_.shape(1);
  auto rows_of = [&](const py::array_t<double>& a) {
    return py::array_t<double>({n, dof}, {dof * static_cast<py::ssize_t>(sizeof(double)),
                                          static_cast<py::ssize_t>(sizeof(double))},
                               a.data(), a);
  };
  return py::module_::import("pyccr._results")
      .attr("RunResult")(out, rows_of(q_), rows_of(qdot_), convention.chart, convention.angles);
}

}  // namespace pyccr
