/// \file bind_model.cpp
/// model.hpp, chart.hpp, status.hpp: the enums, pyccr.Robot and the cable-layout presets.

#include <limits>

#include "common.hpp"

#include "ccr/columns.hpp"

namespace pyccr {

namespace {

/// A cable list as pyccr.Cable named tuples (section as an int, from 1; radius [m]; angle [rad]).
py::list cables_to_tuples(const std::vector<ccr::CableSpec<double>>& cables) {
  const py::object cable = py::module_::import("pyccr._pyccr").attr("Cable");
  py::list out;
  for (const ccr::CableSpec<double>& c : cables) out.append(cable(c.section, c.radius, c.angle));
  return out;
}

/// (k, 3) rows (section, radius [m], angle [rad]) of a cable list.
py::array_t<double> cables_to_numpy(const std::vector<ccr::CableSpec<double>>& cables) {
  py::array_t<double> out({static_cast<py::ssize_t>(cables.size()), py::ssize_t(3)});
  double* p = out.mutable_data();
  for (const ccr::CableSpec<double>& c : cables) {
    *p++ = c.section;
    *p++ = c.radius;
    *p++ = c.angle;
  }
  return out;
}

std::vector<ccr::CableSpec<double>> cables_from_python(py::handle obj) {
  std::vector<ccr::CableSpec<double>> cables;
  if (obj.is_none()) return cables;
  Array a = to_array(obj, "cables");
  if (a.size() == 0) return cables;
  if (a.ndim() != 2 || a.shape(1) != 3)
    fail("cables: expected rows (section, radius [m], angle [rad]), shape (k, 3), got " + shape_string(a));
  require_finite(a, "cables");
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    const double section = a.at(k, 0);
    if (section != std::floor(section) || std::abs(section) > 1e9)
      fail("cables[" + std::to_string(k) + "]: the section number " + std::to_string(section) +
           " must be an integer (sections are numbered from 1)");
    cables.push_back({static_cast<int>(section), a.at(k, 1), a.at(k, 2)});
  }
  return cables;
}

std::vector<ccr::SectionLimits<double>> limits_from_python(py::handle obj, int n) {
  std::vector<ccr::SectionLimits<double>> limits;
  if (obj.is_none()) return limits;
  if (!py::isinstance<py::dict>(obj))
    fail("limits: expected a dict with keys beta_max, kappa_max, s_min, s_max (each a scalar or one value per section)");
  limits.assign(static_cast<std::size_t>(n), ccr::SectionLimits<double>{});
  for (auto item : obj.cast<py::dict>()) {
    const std::string key = py::str(item.first).cast<std::string>();
    double ccr::SectionLimits<double>::*field = nullptr;
    if (key == "beta_max") field = &ccr::SectionLimits<double>::beta_max;
    else if (key == "kappa_max") field = &ccr::SectionLimits<double>::kappa_max;
    else if (key == "s_min") field = &ccr::SectionLimits<double>::s_min;
    else if (key == "s_max") field = &ccr::SectionLimits<double>::s_max;
    else
      fail("limits: unknown key '" + key + "' (expected beta_max, kappa_max, s_min, s_max" +
           (key == "cable_travel" ? "; the cable travel is the cable_travel argument)" : ")"));
    const std::string name = "limits['" + key + "']";
    Array a = to_array(item.second, name);
    if (!(a.ndim() == 0 || (a.ndim() == 1 && (a.shape(0) == n || a.shape(0) == 1))))
      fail(name + ": expected a scalar or shape (n=" + std::to_string(n) + ",), got " + shape_string(a));
    for (int i = 0; i < n; ++i) {
      const double v = a.data()[a.size() == 1 ? 0 : i];
      if (std::isnan(v)) fail(name + " is NaN");
      limits[static_cast<std::size_t>(i)].*field = v;
    }
  }
  return limits;
}

double cable_travel_arg(py::handle obj) {
  const Array a = to_array(obj, "cable_travel");
  if (a.size() != 1 || a.ndim() > 1) fail("cable_travel: expected a scalar [m], got shape " + shape_string(a));
  if (std::isnan(a.data()[0])) fail("cable_travel is NaN");
  return a.data()[0];
}

py::array_t<double> section_vector_numpy(const double* p, int n) {
  py::array_t<double> out({static_cast<py::ssize_t>(n)});
  std::copy(p, p + n, out.mutable_data());
  return out;
}

std::string repr_vector(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + py::repr(py::float_(v[k])).cast<std::string>();
  return s + "]";
}

/// The keyword fields of Robot(...) and Robot.replace(...), in the order they are applied
/// (limits after lengths, whose count they are checked against).
const char* const kRobotFields[] = {"lengths",      "chart",         "angles",        "cables",
                                    "cable_model",  "disk_gaps",     "disk_thickness", "shared_holes",
                                    "base_rotation", "base_position", "tool_rotation", "tool_offset",
                                    "limits",       "cable_travel",  "section_charts", "plane_angles",
                                    "spacers",      "spool_radius",  "mechanics"};

/// Sets one field of spec from its Python value, checked as Robot(...) checks it; None
/// for a transform or the limits means the default (identity, zero, no limits).
void set_robot_field(ccr::RobotSpec<double>& spec, const std::string& key, py::handle value) {
  if (key == "lengths") {
    const Array l = to_array(value, "lengths");
    if (l.ndim() != 1) fail("lengths: expected shape (n,), got " + shape_string(l));
    require_finite(l, "lengths");
    spec.lengths.assign(l.data(), l.data() + l.size());
  } else if (key == "chart") {
    spec.chart = chart_arg(value);
  } else if (key == "angles") {
    spec.angles = angles_arg(value);
  } else if (key == "cables") {
    spec.cables = cables_from_python(value);
  } else if (key == "cable_model") {
    spec.cable_model = cable_model_arg(value);
  } else if (key == "disk_gaps") {
    spec.disk_gaps = int_arg(value, "disk_gaps", 1, kMaxDiskGaps);
  } else if (key == "disk_thickness") {
    spec.disk_thickness = scalar_arg(value, "disk_thickness");
  } else if (key == "shared_holes") {
    spec.shared_holes = bool_arg(value, "shared_holes");
  } else if (key == "base_rotation") {
    spec.base_rotation = value.is_none() ? ccr::Mat3<double>::Identity() : mat3_arg(value, "base_rotation");
  } else if (key == "base_position") {
    spec.base_position = value.is_none() ? ccr::Vec3<double>::Zero() : vec3_arg(value, "base_position");
  } else if (key == "tool_rotation") {
    spec.tool_rotation = value.is_none() ? ccr::Mat3<double>::Identity() : mat3_arg(value, "tool_rotation");
  } else if (key == "tool_offset") {
    spec.tool_offset = value.is_none() ? ccr::Vec3<double>::Zero() : vec3_arg(value, "tool_offset");
  } else if (key == "limits") {
    spec.limits = limits_from_python(value, static_cast<int>(spec.lengths.size()));
  } else if (key == "cable_travel") {
    spec.cable_travel = cable_travel_arg(value);
  } else if (key == "section_charts") {
    spec.section_charts.clear();
    if (!value.is_none()) {
      int k = 0;
      for (py::handle c : value) spec.section_charts.push_back(chart_arg(c, "section_charts[" + std::to_string(k++) + "]"));
    }
  } else if (key == "plane_angles") {
    spec.plane_angles.clear();
    if (!value.is_none()) {
      const Array a = to_array(value, "plane_angles");
      if (a.ndim() != 1) fail("plane_angles: expected shape (n,), got " + shape_string(a));
      require_finite(a, "plane_angles");
      spec.plane_angles.assign(a.data(), a.data() + a.size());
    }
  } else if (key == "spacers") {
    spec.spacers.clear();
    if (!value.is_none()) {
      int k = 0;
      for (py::handle sp : value) {
        const std::string where = "spacers[" + std::to_string(k++) + "]";
        if (!py::isinstance<py::sequence>(sp) || py::len(sp) != 2)
          fail(where + ": expected (after, length): the section it follows (from 1) and its length [m], got " +
               py::repr(sp).cast<std::string>());
        const py::sequence pair = py::reinterpret_borrow<py::sequence>(sp);
        spec.spacers.push_back({int_arg(pair[0], where + ".after", 1, 1 << 20), scalar_arg(pair[1], where + ".length")});
      }
    }
  } else if (key == "spool_radius") {
    spec.spool_radii.clear();
    if (!value.is_none()) {
      const Array a = to_array(value, "spool_radius");
      if (a.ndim() == 0) {
        spec.spool_radii.push_back(scalar_arg(value, "spool_radius"));
      } else {
        const std::string count = std::to_string(spec.cables.size());
        if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(spec.cables.size()))
          fail("spool_radius: expected a number (every cable) or shape (" + count + ",) (one per cable), got " +
               shape_string(a));
        require_finite(a, "spool_radius");
        spec.spool_radii.assign(a.data(), a.data() + a.size());
      }
    }
  } else if (key == "mechanics") {
    set_mechanics(spec, value);
  } else {
    std::string list;
    for (const char* k : kRobotFields) list += std::string(list.empty() ? "" : ", ") + k;
    fail("Robot: unknown field '" + key + "' (fields: " + list + ", dynamic)");
  }
}

const char* kRobotDoc = R"doc(A cable-driven multi-section continuum robot (immutable).

Parameters
----------
lengths : array_like, shape (n,)
    Nominal (rest) arc length L0 of each section [m], > 0.
chart : str or Chart
    Joint variables per section: a kind of pyccr.Chart, e.g. "paper" (kappa [1/m],
    beta [rad], theta [rad]; arc length beta/kappa free, eq. 12); pyccr.section_kinds()
    lists every kind with its variables and units.
angles : str or AngleConvention
    "absolute" (torsion-free angles, physical; default) or "relative" (the paper's
    increments: the absolute angle of section i is theta_1 + ... + theta_i).
cables : None, list of (section, radius, angle) or array_like (k, 3)
    Driving cables: the section it ends on (numbered from 1), pitch radius r [m] and
    hole angle sigma [rad] in the torsion-free disk frame (from x, counter-clockwise).
    Presets: paper_cables, constant_disk_cables, varied_disk_cables.
cable_model : str or CableModel
    "continuous" (the hole traces an arc) or "discrete" (straight chords across
    disk_gaps gaps per section, disks of thickness disk_thickness [m]).
shared_holes : bool
    Allow cables to share a hole: the idealised paper layout only.
base_rotation, base_position : array_like (3, 3), (3,), optional
    World from base transform (rotation, translation [m]); identity by default.
tool_rotation, tool_offset : array_like (3, 3), (3,), optional
    Tool frame in the end disk of the last section (rotation, offset [m]).
limits : dict, optional
    Per-section solver limits: beta_max [rad], kappa_max [1/m], s_min [m] (0 = 1 % of
    L0), s_max [m], each a scalar or shape (n,). r kappa < 1 is always enforced.
cable_travel : float
    Largest |Delta L| of any cable [m] (inf: none).
spool_radius : None, float or array_like (k,)
    Radius of each cable's motor spool [m], > 0: one for every cable or one per cable.
    Runs then add the motor-angle columns phi{i}_{k}_rad = dL / spool_radius (positive:
    the cable wound in).
mechanics : None or dict
    The backbone's mechanics for Robot.statics and Robot.tensions (docs/statics.md): the
    keys of a scenario's [mechanics] table (youngs_modulus [Pa], shear_modulus [Pa],
    poisson_ratio, outer_radius [m], inner_radius [m] or bending_stiffness [N m^2],
    torsional_stiffness [N m^2], axial_stiffness [N]; mass_per_length [kg/m], disk_mass
    [kg]: a number or one per section; extensible: a bool or one per section; tau_min,
    tau_max [N]: a number or one per cable) and gravity (3,) [m/s^2] (base frame).
dynamic : bool
    Use the ccr::Dynamic instantiation even for n = 3 (the same numbers, for tests).

Raises CcrError naming the field and the rule it broke (e.g. a length <= 0, two
cables in one hole without shared_holes). Models with n = 3 sections (and at most
12 cables) run on a fixed-size C++ instantiation, all others on ccr::Dynamic.)doc";

}  // namespace

void bind_model(py::module_& m) {
  py::native_enum<ccr::Status>(m, "Status", "enum.IntEnum",
                               "Outcome of a call (ccr::Status); ccr::severity orders them: ok < limit_active < "
                               "near_singular < cap_reached < unreachable < invalid_input.")
      .value("ok", ccr::Status::ok, "The call did what was asked.")
      .value("limit_active", ccr::Status::limit_active, "Result valid, but a limit is active.")
      .value("near_singular", ccr::Status::near_singular,
             "Result valid, but the chart (straight in a theta chart) or the task (sigma_min below "
             "singular_threshold) is close to singular.")
      .value("unreachable", ccr::Status::unreachable,
             "The target stays beyond reach: the error does not shrink while the robot cannot follow the command.")
      .value("invalid_input", ccr::Status::invalid_input, "NaN or Inf, a wrong size, a bad option, or outside the chart.")
      .value("cap_reached", ccr::Status::cap_reached,
             "Result valid and within the hard limits, but a loop of the step stopped at its cap.")
      .finalize();
  {
    // From the registry of kinds (CCR_SECTION_KINDS, ccr/chart.hpp): one value per kind.
    py::native_enum<ccr::Chart> charts(m, "Chart", "enum.Enum", "Joint variables of each section (ccr::Chart).");
    for (const ccr::Chart c : ccr::kCharts) charts.value(ccr::to_string(c), c, ccr::chart_summary(c));
    charts.finalize();
  }
  m.def(
      "section_kinds",
      [] {
        py::list kinds;
        for (const ccr::Chart c : ccr::kCharts) {
          py::list variables, units;
          for (int k = 0; k < ccr::dof_per_section(c); ++k) {
            variables.append(ccr::variable_name(c, k));
            units.append(ccr::variable_unit(c, k));
          }
          const ccr::Bending bending = ccr::section_bending(c);
          py::dict kind;
          kind["name"] = ccr::to_string(c);
          kind["variables"] = py::tuple(variables);
          kind["units"] = py::tuple(units);
          kind["extensible"] = ccr::is_extensible(c);
          kind["bending"] = bending == ccr::Bending::any_plane ? "any_plane"
                            : bending == ccr::Bending::fixed_plane ? "fixed_plane"
                                                                   : "none";
          kind["relative_angles"] = ccr::takes_relative_angles(c);
          kind["summary"] = ccr::chart_summary(c);
          kinds.append(kind);
        }
        return py::tuple(kinds);
      },
      "Every kind of section the library registers (CCR_SECTION_KINDS), in the Chart enum's order: per kind a dict "
      "with name, variables and their units (as the scenario's q0 and the sidecar name them), extensible (the arc "
      "length is a variable), bending (\"any_plane\", \"fixed_plane\" in the robot's plane_angles, \"none\": "
      "straight), relative_angles (a robot in relative angles may hold it) and summary.");
  py::native_enum<ccr::AngleConvention>(m, "AngleConvention", "enum.Enum",
                                        "How theta is written (ccr::AngleConvention).")
      .value("absolute", ccr::AngleConvention::absolute, "Torsion-free angle of each section (physical).")
      .value("relative", ccr::AngleConvention::relative, "The paper's increments (eqs. 8-11).")
      .finalize();
  py::native_enum<ccr::CableModel>(m, "CableModel", "enum.Enum", "Cable length model (ccr::CableModel).")
      .value("continuous", ccr::CableModel::continuous, "The hole traces an arc: s - r beta cos(theta - sigma).")
      .value("discrete", ccr::CableModel::discrete, "Straight chords between disks.")
      .finalize();
  py::native_enum<ccr::Task>(m, "Task", "enum.Enum", "What the tip must follow (ccr::Task).")
      .value("position", ccr::Task::position, "Tip position (3 rows), the paper's task.")
      .value("direction", ccr::Task::direction, "Tip position and tool z axis direction (5-DoF).")
      .value("pose", ccr::Task::pose, "Tip position and tool orientation (6-DoF).")
      .finalize();
  py::native_enum<ccr::DampingMode>(m, "DampingMode", "enum.Enum", "How lambda is chosen (ccr::DampingMode).")
      .value("constant", ccr::DampingMode::constant, "lambda = damping.")
      .value("adaptive", ccr::DampingMode::adaptive, "lambda grows below singular_threshold.")
      .finalize();

  m.attr("Cable") = py::module_::import("collections")
                       .attr("namedtuple")("Cable", py::make_tuple("section", "radius", "angle"),
                                           py::arg("module") = "pyccr");
  m.attr("Cable").attr("__doc__") =
      "One driving cable: section (int, numbered from 1: the section it ends on), radius r [m] and angle sigma "
      "[rad] of its hole in the torsion-free disk frame (from x, counter-clockwise about z).";

  py::class_<Robot> robot(m, "Robot", kRobotDoc);
  robot.def(py::init([](py::object lengths, py::object chart, py::object angles, py::object cables,
                        py::object cable_model, py::object disk_gaps, py::object disk_thickness, py::object shared_holes,
                        py::object base_rotation, py::object base_position, py::object tool_rotation,
                        py::object tool_offset, py::object limits, py::object cable_travel, py::object dynamic,
                        py::object section_charts, py::object plane_angles, py::object spacers,
                        py::object spool_radius, py::object mechanics) {
              ccr::RobotSpec<double> spec;
              const py::handle values[] = {lengths,       chart,          angles,        cables,       cable_model,
                                           disk_gaps,     disk_thickness, shared_holes,  base_rotation, base_position,
                                           tool_rotation, tool_offset,    limits,        cable_travel, section_charts,
                                           plane_angles,  spacers,        spool_radius, mechanics};
              for (std::size_t k = 0; k < std::size(kRobotFields); ++k) set_robot_field(spec, kRobotFields[k], values[k]);
              return Robot(std::move(spec), bool_arg(dynamic, "dynamic"));
            }),
            py::arg("lengths"), py::arg("chart") = "paper", py::arg("angles") = "absolute",
            py::arg("cables") = py::none(), py::arg("cable_model") = "continuous", py::arg("disk_gaps") = 10,
            py::arg("disk_thickness") = 0.0, py::arg("shared_holes") = false, py::arg("base_rotation") = py::none(),
            py::arg("base_position") = py::none(), py::arg("tool_rotation") = py::none(),
            py::arg("tool_offset") = py::none(), py::arg("limits") = py::none(),
            py::arg("cable_travel") = std::numeric_limits<double>::infinity(), py::arg("dynamic") = false,
            py::arg("section_charts") = py::none(), py::arg("plane_angles") = py::none(), py::arg("spacers") = py::none(),
            py::arg("spool_radius") = py::none(), py::arg("mechanics") = py::none());

  robot.def(
      "replace",
      [](const Robot& self, py::kwargs changes) {
        ccr::RobotSpec<double> spec = self.spec();
        bool dynamic = self.is_dynamic() && self.n() == kFixedSections;  // kept when it was forced
        for (auto item : changes) {
          const std::string key = py::str(item.first).cast<std::string>();
          if (key != "dynamic" &&
              std::find(std::begin(kRobotFields), std::end(kRobotFields), key) == std::end(kRobotFields))
            set_robot_field(spec, key, item.second);  // raises, listing the fields
        }
        // In the constructor's order, so that limits are checked against the new lengths.
        for (const char* key : kRobotFields)
          if (changes.contains(key)) set_robot_field(spec, key, changes[key]);
        if (changes.contains("dynamic")) dynamic = bool_arg(changes["dynamic"], "dynamic");
        return Robot(std::move(spec), dynamic);
      },
      R"doc(A new Robot with the given fields changed (the keywords of Robot(...), e.g.
robot.replace(cable_model="discrete", disk_gaps=10)); every other field is kept as it
is, shared_holes, limits and the transforms included (give limits too when lengths
changes the section count). The robot itself is immutable. Raises CcrError for an
unknown field or a spec make_model rejects.)doc");

  robot.def_property_readonly("n", &Robot::n, "Number of sections.")
      .def_property_readonly("dof", &Robot::dof, "Length m of the joint vector q: the sum of the sections' variable counts.")
      .def_property_readonly(
          "dof_per_section",
          [](const Robot& r) {
            const int d = ccr::dof_per_section(r.spec().section_chart(0));
            for (int i = 1; i < r.n(); ++i)
              if (ccr::dof_per_section(r.spec().section_chart(i)) != d)
                fail("dof_per_section: the sections have different variable counts; see section_dofs");
            return d;
          },
          "Joint variables per section when all sections have the same count (else CcrError; see section_dofs).")
      .def_property_readonly(
          "section_dofs",
          [](const Robot& r) {
            py::list out;
            for (int i = 0; i < r.n(); ++i) out.append(ccr::dof_per_section(r.spec().section_chart(i)));
            return py::tuple(out);
          },
          "Joint variables of each section, a tuple of n ints (q holds them section after section).")
      .def(
          "columns", [](const Robot& r, py::handle task) { return ccr::Columns(r.spec(), task_arg(task)).names(); },
          py::arg("task") = "position",
          "The names of the columns of this robot's runs for the task, in order (ccr::Columns: those of Solver.run's "
          "result and of ccr_sim's CSV).")
      .def_property_readonly("chart", [](const Robot& r) { return ccr::to_string(r.spec().chart); },
                             "Chart name of every section without its own (section_charts): a name of pyccr.Chart "
                             "(pyccr.section_kinds()).")
      .def_property_readonly(
          "section_charts",
          [](const Robot& r) {
            py::list out;
            for (int i = 0; i < r.n(); ++i) out.append(ccr::to_string(r.spec().section_chart(i)));
            return py::tuple(out);
          },
          "Chart name of each section, a tuple of n strings.")
      .def_property_readonly(
          "plane_angles",
          [](const Robot& r) {
            std::vector<double> a;
            for (int i = 0; i < r.n(); ++i) a.push_back(r.spec().plane_angle(i));
            return section_vector_numpy(a.data(), r.n());
          },
          "Fixed plane angle of each section, shape (n,) [rad] (planar sections; 0 for the others).")
      .def_property_readonly(
          "spacers",
          [](const Robot& r) {
            py::list out;
            for (const auto& sp : r.spec().spacers) out.append(py::make_tuple(sp.after, sp.length));
            return out;
          },
          "Rigid spacers as (after, length [m]) pairs: after section `after` (from 1).")
      .def_property_readonly("angles", [](const Robot& r) { return ccr::to_string(r.spec().angles); },
                             "Angle convention: 'absolute' or 'relative'.")
      .def_property_readonly(
          "lengths", [](const Robot& r) { return section_vector_numpy(r.spec().lengths.data(), r.n()); },
          "Nominal section lengths L0, shape (n,) [m].")
      .def_property_readonly("cables", [](const Robot& r) { return cables_to_tuples(r.spec().cables); },
                             "Cables as a list of pyccr.Cable(section, radius, angle) named tuples: section an int "
                             "(from 1), radius [m], angle [rad]; np.asarray(robot.cables) gives the (k, 3) rows.")
      .def_property_readonly("cable_count", &Robot::cable_count, "Number of cables k.")
      .def_property_readonly(
          "cable_numbers", [](const Robot& r) { return ccr::cable_numbers(r.spec()); },
          "Number of each cable within its section (from 1), as in the column names dL{i}_{k}_m.")
      .def_property_readonly(
          "cable_rest_lengths",
          [](const Robot& r) {
            return r.visit([](const auto& model) { return to_numpy(model.cable_rest_length); });
          },
          "L_rest of each cable (every section straight at L0), shape (k,) [m].")
      .def_property_readonly("cable_model", [](const Robot& r) { return ccr::to_string(r.spec().cable_model); },
                             "'continuous' or 'discrete'.")
      .def_property_readonly("disk_gaps", [](const Robot& r) { return r.spec().disk_gaps; },
                             "Gaps between disks per section (discrete model).")
      .def_property_readonly("disk_thickness", [](const Robot& r) { return r.spec().disk_thickness; },
                             "Disk thickness [m] (discrete model).")
      .def_property_readonly("shared_holes", [](const Robot& r) { return r.spec().shared_holes; },
                             "Whether cables may share holes (the idealised paper layout).")
      .def_property_readonly("base_rotation", [](const Robot& r) { return to_numpy(r.spec().base_rotation); },
                             "World from base rotation, shape (3, 3).")
      .def_property_readonly("base_position", [](const Robot& r) { return to_numpy(r.spec().base_position); },
                             "World position of the base, shape (3,) [m].")
      .def_property_readonly("tool_rotation", [](const Robot& r) { return to_numpy(r.spec().tool_rotation); },
                             "End disk (last section) from tool rotation, shape (3, 3).")
      .def_property_readonly("tool_offset", [](const Robot& r) { return to_numpy(r.spec().tool_offset); },
                             "Tool point in the last end-disk frame, shape (3,) [m].")
      .def_property_readonly(
          "limits",
          [](const Robot& r) {
            return r.visit([](const auto& model) {
              py::dict d;
              d["beta_max"] = to_numpy(model.beta_max);
              d["kappa_max"] = to_numpy(model.kappa_max);
              d["s_min"] = to_numpy(model.s_min);
              d["s_max"] = to_numpy(model.s_max);
              return d;
            });
          },
          "Resolved per-section limits: dict of beta_max [rad], kappa_max [1/m], s_min [m], s_max [m], each (n,).")
      .def_property_readonly("cable_travel", [](const Robot& r) { return r.spec().cable_travel; },
                             "Largest |Delta L| of any cable [m].")
      .def_property_readonly(
          "spool_radius",
          [](const Robot& r) -> py::object {
            const std::vector<double>& radii = r.spec().spool_radii;
            if (radii.empty()) return py::none();
            py::array_t<double> out({static_cast<py::ssize_t>(r.spec().cables.size())});
            for (py::ssize_t k = 0; k < out.size(); ++k)
              out.mutable_data()[k] = radii[radii.size() == 1 ? 0 : static_cast<std::size_t>(k)];
            return std::move(out);
          },
          "Spool radius of each cable [m], shape (k,), or None when none was given.")
      .def_property_readonly("is_dynamic", &Robot::is_dynamic,
                             "True when the model runs on the ccr::Dynamic instantiation (n > 4, or dynamic=True).")
      .def("__repr__", [](const Robot& r) {
        const auto& s = r.spec();
        // The angle convention always shows: the same q means another robot shape in the other one.
        std::string out = "Robot(lengths=" + repr_vector(s.lengths) + ", chart='" + ccr::to_string(s.chart) + "'";
        if (!s.section_charts.empty()) {
          out += ", section_charts=(";
          for (int i = 0; i < r.n(); ++i) out += std::string(i ? ", " : "") + "'" + ccr::to_string(s.section_chart(i)) + "'";
          out += ")";
        }
        if (!s.spacers.empty()) out += ", spacers=" + std::to_string(s.spacers.size());
        out += std::string(", angles='") + ccr::to_string(s.angles) + "'";
        out += ", cables=" + std::to_string(s.cables.size());
        if (!s.cables.empty()) {
          out += std::string(" (") + ccr::to_string(s.cable_model);
          if (s.cable_model == ccr::CableModel::discrete)
            out += ", disk_gaps=" + std::to_string(s.disk_gaps) + ", disk_thickness=" +
                   py::repr(py::float_(s.disk_thickness)).cast<std::string>();
          if (s.shared_holes) out += ", shared_holes";
          out += ")";
        }
        out += std::string(", ") + (r.is_dynamic() ? "N=Dynamic" : "N=" + std::to_string(r.n())) + ")";
        return out;
      });

  m.def(
      "paper_robot", [](py::object dynamic) { return Robot(ccr::paper_robot<double>(), bool_arg(dynamic, "dynamic")); },
      py::arg("dynamic") = false,
      R"doc(The robot of the paper's section 3.3: L0 = 0.3, 0.5, 0.7 m, the paper cable layout at
r = 10 mm (3 cables per section at 0, +2pi/3, -2pi/3, shared holes: idealised), the
paper chart with relative angles (as the paper writes them), and the limits of
scenarios/paper.toml: every arc length s_i in [0.2, 3] L0_i.)doc");
  m.def(
      "paper_cables",
      [](py::object sections, double radius) {
        return cables_to_numpy(ccr::paper_cables<double>(int_arg(sections, "sections", 1, kMaxSections), radius));
      },
      py::arg("sections"), py::arg("radius"),
      R"doc(The paper layout (eqs. 19-23): 3 cables per section at 0, +2pi/3, -2pi/3, all at radius [m].
Returns rows (section, radius, angle), shape (3 n, 3). Cables of different sections share
holes: pass shared_holes=True to Robot.)doc");
  m.def(
      "constant_disk_cables",
      [](py::object sections, double radius) {
        return cables_to_numpy(
            ccr::constant_disk_cables<double>(int_arg(sections, "sections", 1, kMaxSections), radius));
      },
      py::arg("sections"), py::arg("radius"),
      R"doc(Constant disks (Fig. 3): all 3 n holes on one circle of radius [m], section j's three
cables turned by (j - 1) 2 pi / (3 n). Rows (section, radius, angle), shape (3 n, 3).)doc");
  m.def(
      "varied_disk_cables",
      [](py::object radii) {
        const Array r = to_array(radii, "radii");
        if (r.ndim() != 1) fail("radii: expected shape (n,), got " + shape_string(r));
        require_finite(r, "radii");
        return cables_to_numpy(ccr::varied_disk_cables<double>(std::vector<double>(r.data(), r.data() + r.size())));
      },
      py::arg("radii"),
      R"doc(Varied disks (Fig. 4): section j's three cables at 0, +2pi/3, -2pi/3 on their own circle
radii[j-1] [m]. Rows (section, radius, angle), shape (3 n, 3).)doc");
}

}  // namespace pyccr
