/// \file bind_statics.cpp
/// ccr/statics (order 0): the robot's mechanics (Robot(mechanics=...)), Robot.statics (the
/// shape under tensions, a tip wrench and gravity), Robot.tensions (the tensions in range
/// that hold a configuration) and their batch versions over many load cases, which run
/// without the GIL. One instantiation: the Dynamic model (docs/python.md: build time).

#include "common.hpp"

#include <cstdint>
#include <memory>

#include "ccr/statics/configuration.hpp"
#include "ccr/statics/forward.hpp"
#include "ccr/statics/inverse.hpp"
#include "ccr/statics/strains_from_configuration.hpp"

namespace pyccr {

using DynModel = ccr::Model<double, ccr::Dynamic>;
using DynMechanics = ccr::statics::Mechanics<double, ccr::Dynamic>;
using Strains = ccr::statics::StrainVector<double, ccr::Dynamic>;
using Tensions = ccr::CableVector<double, ccr::Dynamic>;

struct RobotStatics {
  DynModel model;
  DynMechanics mech;
};

namespace {

const char* const kSectionKeys[] = {"youngs_modulus",    "shear_modulus",       "poisson_ratio",   "outer_radius",
                                    "inner_radius",      "bending_stiffness",   "torsional_stiffness",
                                    "axial_stiffness",   "mass_per_length",     "disk_mass"};
using SectionMember = double ccr::statics::SectionMechanics<double>::*;
const SectionMember kSectionMembers[] = {
    &ccr::statics::SectionMechanics<double>::youngs_modulus,
    &ccr::statics::SectionMechanics<double>::shear_modulus,
    &ccr::statics::SectionMechanics<double>::poisson_ratio,
    &ccr::statics::SectionMechanics<double>::outer_radius,
    &ccr::statics::SectionMechanics<double>::inner_radius,
    &ccr::statics::SectionMechanics<double>::bending_stiffness,
    &ccr::statics::SectionMechanics<double>::torsional_stiffness,
    &ccr::statics::SectionMechanics<double>::axial_stiffness,
    &ccr::statics::SectionMechanics<double>::mass_per_length,
    &ccr::statics::SectionMechanics<double>::disk_mass,
};

/// A number (every entry) or a 1-D array of `count` numbers (NaN allowed: make_mechanics
/// names the field that may not hold it; inf is a valid tau_max).
std::vector<double> each(py::handle value, const std::string& name, std::size_t count, const std::string& what) {
  const Array a = to_array(value, name);
  if (a.ndim() == 0) return std::vector<double>(count, a.data()[0]);
  if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(count))
    fail(name + ": expected a number or shape (" + std::to_string(count) + ",) (one per " + what + "), got " +
         shape_string(a));
  return std::vector<double>(a.data(), a.data() + a.size());
}

/// The wrench of 6 numbers (force [N], moment [N m]).
ccr::statics::TipWrench<double> wrench_row(const double* w) {
  ccr::statics::TipWrench<double> out;
  out.force = ccr::Vec3<double>(w[0], w[1], w[2]);
  out.moment = ccr::Vec3<double>(w[3], w[4], w[5]);
  return out;
}

/// The wrench argument: None (zero) or (force [N], moment [N m]) as 6 numbers, base frame.
ccr::statics::TipWrench<double> wrench_arg(py::handle value, const std::string& name) {
  if (value.is_none()) return {};
  return wrench_row(vector_arg(value, name, 6, "6: (fx, fy, fz, mx, my, mz) [N, N m]").data());
}

const RobotStatics& statics_of(const Robot& robot, const char* call) {
  if (!robot.data()->statics)
    fail(std::string(call) + ": the robot has no mechanics: give Robot(..., mechanics={...}) (docs/statics.md)");
  return *robot.data()->statics;
}

/// The mechanics of one call: the robot's, with gravity replaced when given.
DynMechanics mechanics_with(const RobotStatics& s, py::handle gravity) {
  DynMechanics m = s.mech;
  if (!gravity.is_none()) m.gravity = vec3_arg(gravity, "gravity");
  return m;
}

py::array_t<double> column(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index k = 0; k < v.size(); ++k) a.mutable_data()[k] = v[k];
  return a;
}

/// Result of Robot.statics.
struct StaticsResult {
  ccr::statics::StaticsStatus status = ccr::statics::StaticsStatus::invalid_input;
  int iterations = 0, load_steps = 0;
  double load_factor = 0;
  py::array_t<double> strains, q, tip_position, tip_rotation, base_wrench;
  ccr::Status q_status = ccr::Status::invalid_input;
  Convention convention;
};

/// Result of Robot.tensions.
struct TensionResult {
  ccr::statics::TensionStatus status = ccr::statics::TensionStatus::invalid_input;
  py::array_t<double> tensions, strains;
  int binding_cable = -1, iterations = 0;
  bool at_upper = false;
  double residual = 0;
  Convention convention;
};

/// Result of Robot.statics_batch: one row per case.
struct StaticsBatch {
  py::array_t<std::int8_t> status;  // StaticsStatus codes
  py::array_t<std::int32_t> iterations;
  py::array_t<double> load_factor, strains, tip_position, base_wrench;
};

/// Result of Robot.tensions_batch: one row per case.
struct TensionBatch {
  py::array_t<std::int8_t> status;  // TensionStatus codes
  py::array_t<std::int32_t> binding_cable;
  py::array_t<double> tensions, residual;
};

/// A tensions argument: (k,) finite values (the solver reports a negative one as invalid_input).
Array tensions_arg(const RobotStatics& s, py::handle value, const std::string& name) {
  return vector_arg(value, name, s.model.cable_count, "k=" + std::to_string(s.model.cable_count));
}

/// A batch of K rows of `width`, or one row for every case (broadcast) when `one` is given.
Array rows_arg(py::handle value, const std::string& name, py::ssize_t cases, py::ssize_t width, const std::string& what) {
  Array a = to_array(value, name);
  if (a.ndim() == 1 && a.shape(0) == width) {
    Array b({cases, width});
    for (py::ssize_t r = 0; r < cases; ++r)
      for (py::ssize_t c = 0; c < width; ++c) b.mutable_data()[r * width + c] = a.data()[c];
    a = b;
  }
  if (a.ndim() != 2 || a.shape(0) != cases || a.shape(1) != width)
    fail(name + ": expected shape (" + std::to_string(width) + ",) or (K=" + std::to_string(cases) + ", " +
         std::to_string(width) + ") " + what + ", got " + shape_string(a));
  require_finite(a, name);
  return a;
}

}  // namespace

std::shared_ptr<const RobotStatics> make_robot_statics(const ccr::RobotSpec<double>& spec) {
  if (spec.mechanics.sections.empty()) return nullptr;
  auto s = std::make_shared<RobotStatics>();
  const ccr::BuildResult model = ccr::make_model(spec, s->model);
  if (model.status != ccr::Status::ok) fail(model.message);
  const ccr::BuildResult built = ccr::statics::make_mechanics(s->model, spec.mechanics, s->mech);
  if (built.status != ccr::Status::ok) fail(built.message);
  return s;
}

/// Robot(mechanics={...}): the keys of the scenario's [mechanics] table (docs/statics.md).
void set_mechanics(ccr::RobotSpec<double>& spec, py::handle value) {
  spec.mechanics = {};
  if (value.is_none()) return;
  if (!py::isinstance<py::dict>(value))
    fail("mechanics: expected a dict (youngs_modulus=..., outer_radius=..., ...) or None, got " + repr_text(value));
  const std::size_t n = spec.lengths.size(), cables = spec.cables.size();
  spec.mechanics.sections.assign(n, ccr::statics::SectionMechanics<double>{});
  const py::dict d = py::reinterpret_borrow<py::dict>(value);
  for (auto item : d) {
    const std::string key = py::str(item.first).cast<std::string>();
    const std::string name = "mechanics['" + key + "']";
    bool known = false;
    for (std::size_t f = 0; f < std::size(kSectionKeys); ++f) {
      if (key != kSectionKeys[f]) continue;
      known = true;
      const std::vector<double> v = each(item.second, name, n, "section");
      for (std::size_t i = 0; i < n; ++i) spec.mechanics.sections[i].*kSectionMembers[f] = v[i];
    }
    if (known) continue;
    if (key == "extensible") {
      if (py::isinstance<py::sequence>(item.second) && !py::isinstance<py::str>(item.second)) {
        const py::sequence flags = py::reinterpret_borrow<py::sequence>(item.second);
        if (py::len(flags) != n) fail(name + ": expected a bool or " + std::to_string(n) + " bools (one per section)");
        for (std::size_t i = 0; i < n; ++i)
          spec.mechanics.sections[i].extensible = bool_arg(flags[i], name + "[" + std::to_string(i) + "]");
      } else {
        for (auto& s : spec.mechanics.sections) s.extensible = bool_arg(item.second, name);
      }
    } else if (key == "tau_min" || key == "tau_max") {
      const std::vector<double> v = each(item.second, name, cables, "cable");
      spec.mechanics.tensions.resize(cables);
      for (std::size_t k = 0; k < cables; ++k)
        (key == "tau_min" ? spec.mechanics.tensions[k].tau_min : spec.mechanics.tensions[k].tau_max) = v[k];
    } else if (key == "gravity") {
      spec.mechanics.gravity = vec3_arg(item.second, name);
    } else if (key == "pieces") {
      spec.mechanics.pieces = int_arg(item.second, name, 1, ccr::statics::kMaxPieces);
    } else {
      std::string list;
      for (const char* k : kSectionKeys) list += std::string(k) + ", ";
      fail("mechanics: unknown key '" + key + "' (keys: " + list + "extensible, tau_min, tau_max, gravity, pieces)");
    }
  }
}

}  // namespace pyccr

PYCCR_CONSTRUCTED_ONLY(pyccr::StaticsResult)
PYCCR_CONSTRUCTED_ONLY(pyccr::TensionResult)
PYCCR_CONSTRUCTED_ONLY(pyccr::StaticsBatch)
PYCCR_CONSTRUCTED_ONLY(pyccr::TensionBatch)

namespace pyccr {

void bind_statics(py::module_& m) {
  namespace st = ccr::statics;
  py::native_enum<st::StaticsStatus>(m, "StaticsStatus", "enum.IntEnum", "Outcome of Robot.statics (ccr::statics::StaticsStatus).")
      .value("converged", st::StaticsStatus::converged, "A stable equilibrium at the full load.")
      .value("cap_reached", st::StaticsStatus::cap_reached,
             "The iteration cap stopped it: the answer is the equilibrium at load_factor < 1.")
      .value("unstable", st::StaticsStatus::unstable,
             "An equilibrium at the full load that is not stable (e.g. straight past buckling).")
      .value("invalid_input", st::StaticsStatus::invalid_input, "A tension negative or not finite, or a wrong size.")
      .finalize();
  py::native_enum<st::TensionStatus>(m, "TensionStatus", "enum.IntEnum", "Outcome of Robot.tensions (ccr::statics::TensionStatus).")
      .value("ok", st::TensionStatus::ok, "The tensions hold the shape, each in its [tau_min, tau_max].")
      .value("infeasible", st::TensionStatus::infeasible,
             "No tensions in range hold it: the closest in range; binding_cable names the cable that binds most.")
      .value("cap_reached", st::TensionStatus::cap_reached, "The active set hit its cap: in range, not optimal.")
      .value("invalid_input", st::TensionStatus::invalid_input, "A wrong size or a value not finite.")
      .finalize();

  py::class_<StaticsResult> sr(m, "StaticsResult", "Result of Robot.statics: the equilibrium shape under the loads.");
  sr.def_readonly("status", &StaticsResult::status, "converged, cap_reached, unstable or invalid_input (StaticsStatus).")
      .def_readonly("iterations", &StaticsResult::iterations, "Newton iterations used (<= the cap, StaticsOptions::max_iterations = 12).")
      .def_readonly("load_steps", &StaticsResult::load_steps, "Load steps of the continuation (0: the full load at once).")
      .def_readonly("load_factor", &StaticsResult::load_factor, "The load at which the answer is in equilibrium (1: all of it).")
      .def_readonly("strains", &StaticsResult::strains,
                    "The statics' unknowns x: per piece (mechanics['pieces'] per section, from the base) (u_x, u_y, u_z) "
                    "[1/m] and eps for an extensible section.")
      .def_readonly("q", &StaticsResult::q, "The shape as the robot's configuration, shape (m,) (see q_status).")
      .def_readonly("q_status", &StaticsResult::q_status,
                    "ok, or unreachable when the robot's kinds cannot represent the shape (a twist, an axial strain "
                    "of a fixed-length kind, or a section's pieces bent differently, as under a load with more than "
                    "one piece): q is then the arc of the mean strain, twist-free.")
      .def_readonly("tip_position", &StaticsResult::tip_position, "The tool point (world frame) [m], shape (3,).")
      .def_readonly("tip_rotation", &StaticsResult::tip_rotation, "The tool frame's rotation (world from tool), (3, 3).")
      .def_readonly("base_wrench", &StaticsResult::base_wrench,
                    "The backbone's wrench on the base (force [N], moment about the base origin [N m]; base frame), "
                    "from the robot's balance as a whole: the loads and the weight less the cables' pull.")
      .def("__repr__", [](const StaticsResult& r) {
        return "StaticsResult(status=" + std::string(st::to_string(r.status)) + ", iterations=" +
               std::to_string(r.iterations) + ", tip_position=" + repr_text(r.tip_position) + ", " +
               convention_repr(r.convention) + ")";
      });
  def_convention(sr);

  py::class_<TensionResult> tr(m, "TensionResult", "Result of Robot.tensions: the tensions that hold a configuration.");
  tr.def_readonly("status", &TensionResult::status, "ok, infeasible, cap_reached or invalid_input (TensionStatus).")
      .def_readonly("tensions", &TensionResult::tensions, "Per cable [N], shape (k,), each in [tau_min, tau_max].")
      .def_readonly("strains", &TensionResult::strains, "The configuration's strains (as StaticsResult.strains).")
      .def_readonly("binding_cable", &TensionResult::binding_cable,
                    "infeasible: the index (from 0, robot.cables' order) of the cable whose bound binds most; -1 when "
                    "none can make the missing load, and when feasible.")
      .def_readonly("at_upper", &TensionResult::at_upper, "That cable is at tau_max (else at tau_min).")
      .def_readonly("residual", &TensionResult::residual, "|F(x; tau)|, the equilibrium's residual [N m].")
      .def_readonly("iterations", &TensionResult::iterations, "Active-set iterations.")
      .def("__repr__", [](const TensionResult& r) {
        return "TensionResult(status=" + std::string(st::to_string(r.status)) + ", tensions=" + repr_text(r.tensions) +
               ", binding_cable=" + std::to_string(r.binding_cable) + ", " + convention_repr(r.convention) + ")";
      });
  def_convention(tr);

  py::class_<StaticsBatch> sb(m, "StaticsBatchResult", "Result of Robot.statics_batch: one row per load case.");
  sb.def_readonly("status", &StaticsBatch::status, "(K,) int8 codes of StaticsStatus.")
      .def_readonly("iterations", &StaticsBatch::iterations, "(K,) Newton iterations.")
      .def_readonly("load_factor", &StaticsBatch::load_factor, "(K,)")
      .def_readonly("strains", &StaticsBatch::strains, "(K, size of x)")
      .def_readonly("tip_position", &StaticsBatch::tip_position, "(K, 3) [m], world frame.")
      .def_readonly("base_wrench", &StaticsBatch::base_wrench, "(K, 6) [N, N m], base frame.")
      .def("__repr__", [](const StaticsBatch& r) { return "StaticsBatchResult(cases=" + std::to_string(r.status.size()) + ")"; });

  py::class_<TensionBatch> tb(m, "TensionBatchResult", "Result of Robot.tensions_batch: one row per case.");
  tb.def_readonly("status", &TensionBatch::status, "(K,) int8 codes of TensionStatus.")
      .def_readonly("tensions", &TensionBatch::tensions, "(K, k) [N].")
      .def_readonly("binding_cable", &TensionBatch::binding_cable, "(K,) as TensionResult.binding_cable.")
      .def_readonly("residual", &TensionBatch::residual, "(K,) [N m].")
      .def("__repr__", [](const TensionBatch& r) { return "TensionBatchResult(cases=" + std::to_string(r.status.size()) + ")"; });

  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));
  robot.def_property_readonly(
      "mechanics",
      [](const Robot& r) -> py::object {
        const st::MechanicsSpec<double>& ms = r.spec().mechanics;
        if (ms.sections.empty()) return py::none();
        py::dict d;
        for (std::size_t f = 0; f < std::size(kSectionKeys); ++f) {
          std::vector<double> v;
          for (const auto& s : ms.sections) v.push_back(s.*kSectionMembers[f]);
          d[kSectionKeys[f]] = column(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
        }
        py::list ext;
        for (const auto& s : ms.sections) ext.append(s.extensible);
        d["extensible"] = ext;
        const DynMechanics& mech = r.data()->statics->mech;
        d["tau_min"] = column(mech.tau_min);
        d["tau_max"] = column(mech.tau_max);
        d["gravity"] = column(mech.gravity);
        d["pieces"] = ms.pieces;
        return d;
      },
      "The mechanics given (the dict of Robot(mechanics=...), every key filled, per-section values as (n,) arrays, "
      "the tension ranges per cable), or None for a kinematic robot.");

  robot.def(
      "statics",
      [](const Robot& self, py::object tau, py::object wrench, py::object gravity, py::object x0) {
        const RobotStatics& s = statics_of(self, "statics");
        const Array t = tensions_arg(s, tau, "tau");
        const st::TipWrench<double> w = wrench_arg(wrench, "wrench");
        const DynMechanics mech = mechanics_with(s, gravity);
        Strains x = Strains::Zero(mech.size());
        if (!x0.is_none()) {
          const Array a = vector_arg(x0, "x0", mech.size(), "the size of strains, " + std::to_string(mech.size()));
          for (int k = 0; k < mech.size(); ++k) x[k] = a.data()[k];
        }
        const Tensions tv = Eigen::Map<const Eigen::VectorXd>(t.data(), s.model.cable_count);
        st::StaticsSolver<double, ccr::Dynamic> solver(s.model, mech);
        StaticsResult r;
        {
          py::gil_scoped_release release;
          r.status = solver.solve(tv, w, x);
        }
        r.iterations = solver.report().iterations;
        r.load_steps = solver.report().load_steps;
        r.load_factor = solver.report().load_factor;
        r.strains = column(x);
        Eigen::VectorXd q = Eigen::VectorXd::Zero(s.model.dof());
        r.q_status = st::configuration_from_strains(s.model, mech, x, q);
        r.q = column(q);
        const auto& tip = solver.data().tip;
        r.tip_position = column(s.model.base_position + s.model.base_rotation * tip.p);
        const ccr::Mat3<double> R = s.model.base_rotation * tip.R;
        r.tip_rotation = py::array_t<double>({3, 3});
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) r.tip_rotation.mutable_data()[3 * i + j] = R(i, j);
        r.base_wrench = column(solver.base_wrench(tv, w));
        r.convention = convention_of(self);
        return r;
      },
      py::arg("tau"), py::kw_only(), py::arg("wrench") = py::none(), py::arg("gravity") = py::none(),
      py::arg("x0") = py::none(),
      R"doc(The equilibrium shape (forward statics, order 0: docs/statics.md) under cable tensions
tau (k,) [N] (>= 0 pulls), a tip wrench (6,) = (force [N], moment [N m]) at the tool
point, in the base frame (None: none), and gravity (3,) [m/s^2] in the base frame
(None: the robot's mechanics' gravity). x0: the warm start (strains, default straight).
Returns a StaticsResult (status, iterations, strains, q, tip pose, base wrench). Needs a
robot with mechanics.)doc");

  robot.def(
      "tensions",
      [](const Robot& self, py::object q, py::object wrench, py::object gravity) {
        const RobotStatics& s = statics_of(self, "tensions");
        const Array qa = joints_arg(self, q);
        const st::TipWrench<double> w = wrench_arg(wrench, "wrench");
        const DynMechanics mech = mechanics_with(s, gravity);
        ccr::KinematicsData<double, ccr::Dynamic> kin(s.model);
        Strains x = Strains::Zero(mech.size());
        const Eigen::Map<const Eigen::VectorXd> qv(qa.data(), s.model.dof());
        if (st::strains_from_configuration(s.model, mech, qv, kin, x) == ccr::Status::invalid_input)
          fail("q: outside the robot's charts (forward kinematics refused it)");
        st::InverseStatics<double, ccr::Dynamic> inverse(s.model, mech);
        Tensions tau = Tensions::Zero(s.model.cable_count);
        TensionResult r;
        r.status = inverse.solve(x, w, tau);
        r.tensions = column(tau);
        r.strains = column(x);
        r.binding_cable = inverse.report().binding_cable;
        r.at_upper = inverse.report().at_upper;
        r.residual = inverse.report().residual;
        r.iterations = inverse.report().iterations;
        r.convention = convention_of(self);
        return r;
      },
      py::arg("q"), py::kw_only(), py::arg("wrench") = py::none(), py::arg("gravity") = py::none(),
      R"doc(The tensions (k,) [N] that hold the configuration q (its shape as constant curvatures without
twist) under a tip wrench (6,) (base frame, None: none) and gravity (None: the robot's):
each in its cable's [tau_min, tau_max], the smallest norm among those that do (inverse
statics, cables only pull). Returns a TensionResult; infeasible names the binding cable.)doc");

  robot.def(
      "statics_batch",
      [](const Robot& self, py::object tau, py::object wrenches, py::object gravity, py::object warm) {
        const RobotStatics& s = statics_of(self, "statics_batch");
        const Array T = to_array(tau, "tau");
        const int c = s.model.cable_count;
        if (T.ndim() != 2 || T.shape(1) != c)
          fail("tau: expected shape (K, k=" + std::to_string(c) + "), got " + shape_string(T));
        require_finite(T, "tau");
        const py::ssize_t K = T.shape(0);
        const bool has_w = !wrenches.is_none(), has_g = !gravity.is_none();
        const Array W = has_w ? rows_arg(wrenches, "wrenches", K, 6, "(force [N], moment [N m])") : Array();
        const Array G = has_g ? rows_arg(gravity, "gravity", K, 3, "[m/s^2]") : Array();
        const bool warm_start = bool_arg(warm, "warm_start");
        DynMechanics mech = s.mech;
        const int m_x = mech.size();
        StaticsBatch r;
        r.status = py::array_t<std::int8_t>(K);
        r.iterations = py::array_t<std::int32_t>(K);
        r.load_factor = py::array_t<double>(K);
        r.strains = py::array_t<double>({K, static_cast<py::ssize_t>(m_x)});
        r.tip_position = py::array_t<double>({K, static_cast<py::ssize_t>(3)});
        r.base_wrench = py::array_t<double>({K, static_cast<py::ssize_t>(6)});
        std::int8_t* status = r.status.mutable_data();
        std::int32_t* iterations = r.iterations.mutable_data();
        double *lf = r.load_factor.mutable_data(), *xs = r.strains.mutable_data(), *tips = r.tip_position.mutable_data(),
               *bw = r.base_wrench.mutable_data();
        const double *Tp = T.data(), *Wp = has_w ? W.data() : nullptr, *Gp = has_g ? G.data() : nullptr;
        {
          py::gil_scoped_release release;
          st::StaticsSolver<double, ccr::Dynamic> solver(s.model, mech);  // reads mech by reference
          Strains x = Strains::Zero(m_x);
          Tensions tv(c);
          for (py::ssize_t k = 0; k < K; ++k) {
            for (int j = 0; j < c; ++j) tv[j] = Tp[k * c + j];
            const st::TipWrench<double> w = Wp ? wrench_row(Wp + 6 * k) : st::TipWrench<double>{};
            if (Gp) mech.gravity = ccr::Vec3<double>(Gp[3 * k], Gp[3 * k + 1], Gp[3 * k + 2]);
            if (!warm_start) x.setZero();
            status[k] = static_cast<std::int8_t>(solver.solve(tv, w, x));
            iterations[k] = solver.report().iterations;
            lf[k] = solver.report().load_factor;
            for (int j = 0; j < m_x; ++j) xs[k * m_x + j] = x[j];
            const ccr::Vec3<double> p = s.model.base_position + s.model.base_rotation * solver.data().tip.p;
            for (int j = 0; j < 3; ++j) tips[3 * k + j] = p[j];
            const Eigen::Matrix<double, 6, 1> b = solver.base_wrench(tv, w);
            for (int j = 0; j < 6; ++j) bw[6 * k + j] = b[j];
          }
        }
        return r;
      },
      py::arg("tau"), py::kw_only(), py::arg("wrenches") = py::none(), py::arg("gravity") = py::none(),
      py::arg("warm_start") = true,
      R"doc(Robot.statics over K load cases, without the GIL: tau (K, k) [N]; wrenches (K, 6) or one
(6,) for every case (None: none); gravity (K, 3) or (3,) (None: the robot's). The cases
are solved in order, each from the previous answer (warm_start=True: a path of loads) or
from straight (False). Returns a StaticsBatchResult of arrays, one row per case.)doc");

  robot.def(
      "tensions_batch",
      [](const Robot& self, py::object Q, py::object wrenches, py::object gravity) {
        const RobotStatics& s = statics_of(self, "tensions_batch");
        const Array Qa = joints_batch_arg(self, Q, "q");
        const py::ssize_t K = Qa.shape(0);
        const int c = s.model.cable_count, dof = s.model.dof();
        const bool has_w = !wrenches.is_none(), has_g = !gravity.is_none();
        const Array W = has_w ? rows_arg(wrenches, "wrenches", K, 6, "(force [N], moment [N m])") : Array();
        const Array G = has_g ? rows_arg(gravity, "gravity", K, 3, "[m/s^2]") : Array();
        DynMechanics mech = s.mech;
        TensionBatch r;
        r.status = py::array_t<std::int8_t>(K);
        r.binding_cable = py::array_t<std::int32_t>(K);
        r.tensions = py::array_t<double>({K, static_cast<py::ssize_t>(c)});
        r.residual = py::array_t<double>(K);
        std::int8_t* status = r.status.mutable_data();
        std::int32_t* binding = r.binding_cable.mutable_data();
        double *taus = r.tensions.mutable_data(), *res = r.residual.mutable_data();
        const double *Qp = Qa.data(), *Wp = has_w ? W.data() : nullptr, *Gp = has_g ? G.data() : nullptr;
        bool outside = false;
        py::ssize_t bad = 0;
        {
          py::gil_scoped_release release;
          ccr::KinematicsData<double, ccr::Dynamic> kin(s.model);
          st::InverseStatics<double, ccr::Dynamic> inverse(s.model, mech);
          Strains x = Strains::Zero(mech.size());
          Tensions tau = Tensions::Zero(c);
          for (py::ssize_t k = 0; k < K && !outside; ++k) {
            const Eigen::Map<const Eigen::VectorXd> qv(Qp + k * dof, dof);
            if (st::strains_from_configuration(s.model, mech, qv, kin, x) == ccr::Status::invalid_input) {
              outside = true;
              bad = k;
              break;
            }
            const st::TipWrench<double> w = Wp ? wrench_row(Wp + 6 * k) : st::TipWrench<double>{};
            if (Gp) mech.gravity = ccr::Vec3<double>(Gp[3 * k], Gp[3 * k + 1], Gp[3 * k + 2]);
            inverse.reset();  // each row on its own, as Robot.tensions (bit for bit)
            status[k] = static_cast<std::int8_t>(inverse.solve(x, w, tau));
            binding[k] = inverse.report().binding_cable;
            res[k] = inverse.report().residual;
            for (int j = 0; j < c; ++j) taus[k * c + j] = tau[j];
          }
        }
        if (outside) fail("q[" + std::to_string(bad) + "]: outside the robot's charts (forward kinematics refused it)");
        return r;
      },
      py::arg("q"), py::kw_only(), py::arg("wrenches") = py::none(), py::arg("gravity") = py::none(),
      R"doc(Robot.tensions over K configurations q (K, m), without the GIL; wrenches (K, 6) or (6,),
gravity (K, 3) or (3,) as in statics_batch. Returns a TensionBatchResult, one row per case.)doc");
}

}  // namespace pyccr
