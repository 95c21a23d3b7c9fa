/// \file bind_paths.cpp
/// paths.hpp: the built-in desired paths (PaperPath, CirclePath, LinePath, WaypointPath,
/// SampledPath) and the adapter that lets a Python callable serve as a path.

#include "common.hpp"

namespace pyccr {

namespace {

struct PaperPathObject : PathObject {};
struct CirclePathObject : PathObject {};
struct LinePathObject : PathObject {};
struct WaypointPathObject : PathObject {};
struct SampledPathObject : PathObject {};

template <typename T>
T checked(T object) {
  const ccr::BuildResult r = ccr::check_path(object.path);
  if (r.status != ccr::Status::ok) fail(r.message);
  return object;
}

std::string fmt(double x) { return py::repr(py::float_(x)).cast<std::string>(); }

std::string fmt(const ccr::Vec3<double>& v) { return "[" + fmt(v[0]) + ", " + fmt(v[1]) + ", " + fmt(v[2]) + "]"; }

/// (times (K,), points (K, 3)) into the vectors of a sampled path.
void samples_arg(py::handle times, py::handle points, std::vector<double>& t, std::vector<ccr::Vec3<double>>& p) {
  const Array ta = to_array(times, "times", {-1}, "(K,)");
  require_finite(ta, "times");
  const Array pa = to_array(points, "points", {ta.shape(0), 3}, "(K=" + std::to_string(ta.shape(0)) + ", 3)");
  require_finite(pa, "points");
  t.assign(ta.data(), ta.data() + ta.size());
  p.resize(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) p[k] = Eigen::Map<const ccr::Vec3<double>>(pa.data() + 3 * k);
}

py::array_t<double> samples_times(const std::vector<double>& t) {
  py::array_t<double> out({static_cast<py::ssize_t>(t.size())});
  std::copy(t.begin(), t.end(), out.mutable_data());
  return out;
}

py::array_t<double> samples_points(const std::vector<ccr::Vec3<double>>& p) {
  py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t(3)});
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) out.mutable_data()[3 * k + a] = p[k][a];
  return out;
}

std::string path_repr(const ccr::AnyPath<double>& path) {
  struct Visitor {
    std::string operator()(const ccr::PaperPath<double>&) const { return "PaperPath()"; }
    std::string operator()(const ccr::CirclePath<double>& c) const {
      return "CirclePath(center=" + fmt(c.center) + ", e1=" + fmt(c.e1) + ", e2=" + fmt(c.e2) +
             ", radius=" + fmt(c.radius) + ", omega=" + fmt(c.omega) + ", phase=" + fmt(c.phase) + ")";
    }
    std::string operator()(const ccr::LinePath<double>& l) const {
      return "LinePath(start=" + fmt(l.start) + ", end=" + fmt(l.end) + ", t0=" + fmt(l.t0) +
             ", duration=" + fmt(l.duration) + ")";
    }
    std::string operator()(const ccr::WaypointPath<double>& w) const {
      return "WaypointPath(" + std::to_string(w.times.size()) + " waypoints, t in [" + fmt(w.times.front()) + ", " +
             fmt(w.times.back()) + "] s)";
    }
    std::string operator()(const ccr::SampledPath<double>& w) const {
      return "SampledPath(" + std::to_string(w.times.size()) + " samples, t in [" + fmt(w.times.front()) + ", " +
             fmt(w.times.back()) + "] s)";
    }
  };
  return std::visit(Visitor{}, path);
}

/// directions (K, 3) or rotations (K, 4: quaternions w, x, y, z), each of norm within
/// kTypedUnitTolerance of 1, stored normalised; None: none.
void orientation_arg(py::handle directions, py::handle rotations, std::size_t points, ccr::OrientationTrack<double>& track) {
  const std::string K = "(K=" + std::to_string(points) + ", ";
  auto rows = [&](py::handle obj, const char* name, int size) {
    const Array a = to_array(obj, name, {static_cast<py::ssize_t>(points), size}, K + std::to_string(size) + ")");
    require_finite(a, name);
    std::vector<Eigen::VectorXd> out;
    for (std::size_t k = 0; k < points; ++k) {
      Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(a.data() + size * static_cast<int>(k), size);
      const double norm = x.norm();
      if (!(std::abs(norm - 1.0) <= ccr::kTypedUnitTolerance))
        fail(std::string(name) + "[" + std::to_string(k) + "] must have norm 1 (within " + fmt(ccr::kTypedUnitTolerance) +
             "; it is then normalised), got norm " + fmt(norm));
      out.push_back(x / norm);
    }
    return out;
  };
  if (!directions.is_none() && !rotations.is_none()) fail("give directions or rotations, not both");
  if (!directions.is_none())
    for (const Eigen::VectorXd& d : rows(directions, "directions", 3)) track.directions.push_back(ccr::Vec3<double>(d[0], d[1], d[2]));
  if (!rotations.is_none())
    for (const Eigen::VectorXd& q : rows(rotations, "rotations", 4))
      track.rotations.push_back(Eigen::Quaterniond(q[0], q[1], q[2], q[3]));
}

template <typename P>
const P& alternative(const PathObject& self) {
  return std::get<P>(self.path);
}

/// Binds a path built from samples (WaypointPath, SampledPath): Object(times (K,),
/// points (K, 3), directions=None, rotations=None), the read-only properties times,
/// points, directions and rotations, and orientation(t).
template <typename Object, typename Path>
void bind_samples_path(py::module_& m, const char* name, const char* doc) {
  py::class_<Object, PathObject>(m, name, doc)
      .def(py::init([](py::object times, py::object points, py::object directions, py::object rotations) {
             Object p;
             Path w;
             samples_arg(times, points, w.times, w.points);
             orientation_arg(directions, rotations, w.points.size(), w.orientation);
             p.path = w;
             return checked(p);
           }),
           py::arg("times"), py::arg("points"), py::kw_only(), py::arg("directions") = py::none(),
           py::arg("rotations") = py::none())
      .def_property_readonly("times",
                             [](const PathObject& s) { return samples_times(alternative<Path>(s).times); })
      .def_property_readonly("points",
                             [](const PathObject& s) { return samples_points(alternative<Path>(s).points); })
      .def_property_readonly(
          "directions",
          [](const PathObject& s) -> py::object {
            const auto& d = alternative<Path>(s).orientation.directions;
            if (d.empty()) return py::none();
            return samples_points(d);
          },
          "The desired tool z axis per point (K, 3) (unit, world), or None.")
      .def_property_readonly(
          "rotations",
          [](const PathObject& s) -> py::object {
            const auto& r = alternative<Path>(s).orientation.rotations;
            if (r.empty()) return py::none();
            py::array_t<double> out({static_cast<py::ssize_t>(r.size()), py::ssize_t(4)});
            for (std::size_t k = 0; k < r.size(); ++k) {
              const double q[4] = {r[k].w(), r[k].x(), r[k].y(), r[k].z()};
              std::copy(q, q + 4, out.mutable_data() + 4 * k);
            }
            return std::move(out);
          },
          "The desired tool rotation per point as unit quaternions (K, 4) [w, x, y, z] (world from tool), or None.")
      .def(
          "orientation",
          [](const PathObject& s, double t) -> py::object {
            ccr::OrientationPoint<double> o;
            if (ccr::evaluate_orientation(s.path, t, o) == ccr::OrientationKind::none) return py::none();
            return py::make_tuple(to_numpy(o.direction), to_numpy(o.direction_rate), to_numpy(o.rotation),
                                  to_numpy(o.angular_velocity));
          },
          py::arg("t"),
          "The desired orientation at t [s] (slerp between the points): (direction (3,), its rate (3,) [1/s], "
          "rotation (3, 3), angular velocity (3,) [rad/s]); a path of directions gives the identity rotation and "
          "zero angular velocity. None without directions or rotations.");
}

}  // namespace

namespace {
template <typename Object>
py::object path_object(const ccr::AnyPath<double>& path) {
  Object o;
  o.path = path;
  return py::cast(std::move(o));
}
}  // namespace

py::object make_path_object(const ccr::AnyPath<double>& path) {
  using Any = ccr::AnyPath<double>;
  static_assert(std::is_same_v<std::variant_alternative_t<0, Any>, ccr::PaperPath<double>> &&
                    std::is_same_v<std::variant_alternative_t<1, Any>, ccr::CirclePath<double>> &&
                    std::is_same_v<std::variant_alternative_t<2, Any>, ccr::LinePath<double>> &&
                    std::is_same_v<std::variant_alternative_t<3, Any>, ccr::WaypointPath<double>> &&
                    std::is_same_v<std::variant_alternative_t<4, Any>, ccr::SampledPath<double>>,
                "make_path_object follows the order of ccr::AnyPath");
  switch (path.index()) {
    case 0: return path_object<PaperPathObject>(path);
    case 1: return path_object<CirclePathObject>(path);
    case 2: return path_object<LinePathObject>(path);
    case 3: return path_object<WaypointPathObject>(path);
    default: return path_object<SampledPathObject>(path);
  }
}

SolverPath::SolverPath(py::handle obj) {
  if (py::isinstance<PathObject>(obj)) {
    builtin_ = &obj.cast<const PathObject&>().path;
    return;
  }
  if (!PyCallable_Check(obj.ptr()))
    fail("path: expected a pyccr path (PaperPath, CirclePath, LinePath, WaypointPath, SampledPath) or a callable "
         "f(t) -> (position (3,), velocity (3,)), got " + py::repr(obj).cast<std::string>());
  callable_.emplace(obj);
}

ccr::PathPoint<double> CallablePath::operator()(double t) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ccr::PathPoint<double> point{ccr::Vec3<double>::Constant(nan), ccr::Vec3<double>::Constant(nan)};
  if (*error_) return point;
  py::gil_scoped_acquire gil;
  try {
    const py::object result = f_(t);
    py::tuple pair;
    if (py::isinstance<py::tuple>(result) || py::isinstance<py::list>(result)) pair = py::tuple(result);
    if (pair.size() != 2)
      fail("path(t) must return (position (3,) [m], velocity (3,) [m/s]), got " +
           py::repr(result).cast<std::string>());
    point.position = vec3_arg(pair[0], "path(" + fmt(t) + ")[0] (position)");
    point.velocity = vec3_arg(pair[1], "path(" + fmt(t) + ")[1] (velocity)");
  } catch (...) {
    *error_ = std::current_exception();
    point.position.setConstant(nan);
    point.velocity.setConstant(nan);
  }
  return point;
}

void bind_paths(py::module_& m) {
  py::class_<PathObject> path(m, "Path", R"doc(A built-in desired tip path: x_d(t) [m] and its velocity [m/s] in the world
frame, evaluated in C++ by the solver (no Python call per step). Calling path(t)
returns (position (3,), velocity (3,)). A plain Python callable f(t) -> (position,
velocity) is accepted by the solver too, but it takes the GIL at every evaluation
(4 per RK4 step, plus 2 per recorded row for the cable accelerations): slower.)doc");
  path.def(
          "__call__",
          [](const PathObject& self, double t) {
            const ccr::PathPoint<double> p = ccr::evaluate_path(self.path, t);
            return py::make_tuple(to_numpy(p.position), to_numpy(p.velocity));
          },
          py::arg("t"), "(position (3,) [m], velocity (3,) [m/s]) at time t [s].")
      .def(
          "sample",
          [](const PathObject& self, py::object times) {
            const Array ta = to_array(times, "times", {-1}, "(K,)");
            require_finite(ta, "times");
            const py::ssize_t K = ta.shape(0);
            py::array_t<double> pos = new_array({K, 3}), vel = new_array({K, 3});
            for (py::ssize_t k = 0; k < K; ++k) {
              const ccr::PathPoint<double> p = ccr::evaluate_path(self.path, ta.data()[k]);
              for (int a = 0; a < 3; ++a) {
                pos.mutable_data()[3 * k + a] = p.position[a];
                vel.mutable_data()[3 * k + a] = p.velocity[a];
              }
            }
            return py::make_tuple(pos, vel);
          },
          py::arg("times"), "Positions (K, 3) [m] and velocities (K, 3) [m/s] at times (K,) [s].")
      .def("__repr__", [](const PathObject& self) { return path_repr(self.path); });

  py::class_<PaperPathObject, PathObject>(m, "PaperPath",
                                          "The paper's eq. (24): x = 0.6 + 0.2 sin t, y = 0.1 + 0.5 cos t, "
                                          "z = 0.4 - 0.1 cos t [m], t [s].")
      .def(py::init([]() {
        PaperPathObject p;
        p.path = ccr::PaperPath<double>{};
        return p;
      }));

  py::class_<CirclePathObject, PathObject>(m, "CirclePath",
                                           "A circle: center + radius (cos(phase + omega t) e1 + sin(phase + omega t) "
                                           "e2); e1, e2 orthonormal, lengths [m], omega [rad/s], phase [rad].")
      .def(py::init([](py::object center, py::object e1, py::object e2, double radius, double omega, double phase) {
             CirclePathObject p;
             ccr::CirclePath<double> c;
             c.center = vec3_arg(center, "center");
             c.e1 = vec3_arg(e1, "e1");
             c.e2 = vec3_arg(e2, "e2");
             c.radius = radius;
             c.omega = omega;
             c.phase = phase;
             p.path = c;
             return checked(p);
           }),
           py::arg("center") = py::make_tuple(0.0, 0.0, 0.0), py::arg("e1") = py::make_tuple(1.0, 0.0, 0.0),
           py::arg("e2") = py::make_tuple(0.0, 1.0, 0.0), py::arg("radius") = 0.1, py::arg("omega") = 1.0,
           py::arg("phase") = 0.0)
      .def_property_readonly(
          "center", [](const PathObject& s) { return to_numpy(alternative<ccr::CirclePath<double>>(s).center); })
      .def_property_readonly("e1",
                             [](const PathObject& s) { return to_numpy(alternative<ccr::CirclePath<double>>(s).e1); })
      .def_property_readonly("e2",
                             [](const PathObject& s) { return to_numpy(alternative<ccr::CirclePath<double>>(s).e2); })
      .def_property_readonly("radius",
                             [](const PathObject& s) { return alternative<ccr::CirclePath<double>>(s).radius; })
      .def_property_readonly("omega",
                             [](const PathObject& s) { return alternative<ccr::CirclePath<double>>(s).omega; })
      .def_property_readonly("phase",
                             [](const PathObject& s) { return alternative<ccr::CirclePath<double>>(s).phase; });

  py::class_<LinePathObject, PathObject>(m, "LinePath",
                                         "A straight line from start to end [m] over [t0, t0 + duration] [s] with "
                                         "rest-to-rest quintic timing; it holds still before and after.")
      .def(py::init([](py::object start, py::object end, double t0, double duration) {
             LinePathObject p;
             ccr::LinePath<double> l;
             l.start = vec3_arg(start, "start");
             l.end = vec3_arg(end, "end");
             l.t0 = t0;
             l.duration = duration;
             p.path = l;
             return checked(p);
           }),
           py::arg("start"), py::arg("end"), py::arg("t0") = 0.0, py::arg("duration") = 1.0)
      .def_property_readonly("start",
                             [](const PathObject& s) { return to_numpy(alternative<ccr::LinePath<double>>(s).start); })
      .def_property_readonly("end",
                             [](const PathObject& s) { return to_numpy(alternative<ccr::LinePath<double>>(s).end); })
      .def_property_readonly("t0", [](const PathObject& s) { return alternative<ccr::LinePath<double>>(s).t0; })
      .def_property_readonly("duration",
                             [](const PathObject& s) { return alternative<ccr::LinePath<double>>(s).duration; });

  bind_samples_path<WaypointPathObject, ccr::WaypointPath<double>>(
      m, "WaypointPath",
      "Waypoints points (K, 3) [m] reached at times (K,) [s] (strictly "
      "increasing, K >= 2), joined by straight segments with rest-to-rest "
      "quintic timing (the tip stops at every waypoint). Optionally a desired "
      "tool direction per waypoint, directions (K, 3) (the direction task), or "
      "rotation, rotations (K, 4) quaternions [w, x, y, z] (direction and pose "
      "tasks), each of norm 1 within 1e-3 (stored normalised), neighbours at most "
      "179 degrees apart, slerped with the same timing.");

  bind_samples_path<SampledPathObject, ccr::SampledPath<double>>(
      m, "SampledPath",
      "Sampled positions points (K, 3) [m] at times (K,) [s] (strictly "
      "increasing, K >= 2), a C1 cubic Hermite spline with Catmull-Rom "
      "tangents; clamped (at rest) outside [times[0], times[-1]]. Optionally "
      "directions (K, 3) or rotations (K, 4) as for WaypointPath, slerped "
      "linearly in time (constant angular speed between samples).");
}

}  // namespace pyccr
