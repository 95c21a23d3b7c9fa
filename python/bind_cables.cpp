/// \file bind_cables.cpp
/// cables.hpp: cable lengths and changes (single and batch), the cable Jacobian and its
/// O(n) products, the inverse cable map and motor angles.

#include "batch_calls.hpp"
#include "common.hpp"

namespace pyccr {

namespace {

template <typename M>
using CableDataOf = ccr::CableData<double, sections_of<M>>;

/// Kinematics and cable lengths at q (checked), both workspaces returned.
template <typename M>
auto checked_cables(const M& model, const double* q, const std::string& name) {
  auto kin = checked_forward(model, q, name);
  CableDataOf<M> cd(model);
  ccr::cable_lengths(model, kin, cd);
  return std::make_pair(std::move(kin), std::move(cd));
}

/// Result of Robot.cable_lengths.
struct CableLengths {
  py::array_t<double> length, delta, delta_bend;  // (k,) each
  ccr::Status status = ccr::Status::ok;
  Convention convention;
};

/// Result of Robot.configuration_from_cables.
struct CableConfiguration {
  py::array_t<double> q;            // (m,)
  py::array_t<double> arc_lengths;  // (n,)
  ccr::Status status = ccr::Status::ok;
  Convention convention;
};

}  // namespace
}  // namespace pyccr

PYCCR_CONSTRUCTED_ONLY(pyccr::CableLengths)
PYCCR_CONSTRUCTED_ONLY(pyccr::CableConfiguration)

namespace pyccr {

void bind_cables(py::module_& m) {
  py::class_<CableLengths> lengths(m, "CableLengths",
                                   "Result of Robot.cable_lengths: one value per cable, in the robot's cable order.");
  const struct {
    const char* name;
    py::array_t<double> CableLengths::*member;
    const char* doc;
  } length_fields[] = {
      {"length", &CableLengths::length, "L_now of each cable, shape (k,) [m]."},
      {"delta", &CableLengths::delta,
       "Delta L = L_rest - L_now, rest-referenced (what a motor winds; positive = shorter), shape (k,) [m]."},
      {"delta_bend", &CableLengths::delta_bend,
       "The paper's bending-only change (eq. 23, read with the absolute angles), shape (k,) [m]."}};
  for (const auto& f : length_fields) lengths.def_readonly(f.name, f.member, f.doc);
  lengths.def_readonly("status", &CableLengths::status,
                       "limit_active when a hole crosses the bending axis (r kappa >= 1), disks collide, or |delta| "
                       "exceeds cable_travel; else the status of the forward kinematics.");
  lengths.def("__repr__", [](const CableLengths& r) {
    return result_repr("CableLengths", {{"delta", r.delta}}, r.status, r.convention);
  });
  def_convention(lengths);
  def_legacy_mapping(lengths, "Robot.cable_lengths", {"length", "delta", "delta_bend", "status"});

  py::class_<CableConfiguration> configuration(m, "CableConfiguration",
                                               "Result of Robot.configuration_from_cables (the inverse cable map).");
  configuration
      .def_readonly("q", &CableConfiguration::q,
                    "The configuration, shape (m,), in the robot's chart and angle convention (see angles).")
      .def_readonly("arc_lengths", &CableConfiguration::arc_lengths,
                    "The arc length each section needs, shape (n,) [m] (the residual in the fixed-length charts).")
      .def_readonly("status", &CableConfiguration::status,
                    "ok; near_singular for a straight section (returned at beta = 1e-6 in the theta charts); "
                    "unreachable when a fixed-length section would need an arc length off L0.")
      .def("__repr__", [](const CableConfiguration& r) {
        return result_repr("CableConfiguration", {{"q", r.q}, {"arc_lengths", r.arc_lengths}}, r.status, r.convention);
      });
  def_convention(configuration);
  def_legacy_tuple(configuration, "Robot.configuration_from_cables",
                   [](const CableConfiguration& r) { return py::make_tuple(r.q, r.arc_lengths, r.status); });

  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));

  robot.def(
      "cable_lengths",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        return self.visit([&](const auto& model) {
          const auto [kin, cd] = checked_cables(model, qa.data(), "q");
          (void)kin;
          CableLengths r;
          r.length = to_numpy(cd.length);
          r.delta = to_numpy(cd.delta);
          r.delta_bend = to_numpy(cd.delta_bend);
          r.status = cd.status;
          r.convention = convention_of(self);
          return r;
        });
      },
      py::arg("q"),
      R"doc(Cable lengths at q (m,) (eqs. 18-23 generalised). Returns a CableLengths with arrays,
each (k,) [m]: length (L_now), delta (Delta L = L_rest - L_now, rest-referenced: what
a motor winds; positive = shorter) and delta_bend (the paper's bending-only change,
eq. 23), and status (limit_active when a hole crosses the bending axis, r kappa >= 1,
disks collide, or |delta| exceeds cable_travel). result["delta"] still works
(deprecated).)doc");

  robot.def(
      "cable_jacobian",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        const py::ssize_t k = self.cable_count(), dof = self.dof();
        py::array_t<double> out = new_array({k, dof});
        self.visit([&](const auto& model) {
          const auto [kin, cd] = checked_cables(model, qa.data(), "q");
          RowMajorMap J(out.mutable_data(), k, dof);
          ccr::cable_jacobian(model, kin, cd, J);
        });
        return out;
      },
      py::arg("q"),
      R"doc(The cable Jacobian J_l_q = d(L_now)/dq at q (m,), shape (k, m) [m per unit of q]; lower
block-triangular. d(delta)/dq = -J_l_q.)doc");

  robot.def(
      "cable_length_rates",
      [](const Robot& self, py::object q, py::object qdot) {
        const Array qa = joints_arg(self, q);
        const Array qd = joints_arg(self, qdot, "qdot");
        const py::ssize_t k = self.cable_count(), dof = self.dof();
        py::array_t<double> out = new_array({k});
        self.visit([&](const auto& model) {
          const auto [kin, cd] = checked_cables(model, qa.data(), "q");
          const Eigen::Map<const Eigen::VectorXd> v(qd.data(), dof);
          Eigen::Map<Eigen::VectorXd> rates(out.mutable_data(), k);
          ccr::cable_length_rates(model, kin, cd, v, rates);
        });
        return out;
      },
      py::arg("q"), py::arg("qdot"),
      R"doc(Cable length rates J_l_q qdot at q (m,) for qdot (m,) [units of q / s]: shape (k,) [m/s],
in O(n) without forming J_l_q. d(delta)/dt = -rates.)doc");

  robot.def(
      "cable_jacobian_transpose_times",
      [](const Robot& self, py::object q, py::object y) {
        const Array qa = joints_arg(self, q);
        const py::ssize_t k = self.cable_count(), dof = self.dof();
        const Array ya = vector_arg(y, "y", k, "k=" + std::to_string(k));
        py::array_t<double> out = new_array({dof});
        self.visit([&](const auto& model) {
          const auto [kin, cd] = checked_cables(model, qa.data(), "q");
          const Eigen::Map<const Eigen::VectorXd> w(ya.data(), k);
          Eigen::Map<Eigen::VectorXd> g(out.mutable_data(), dof);
          ccr::cable_jacobian_transpose_times(model, kin, cd, w, g);
        });
        return out;
      },
      py::arg("q"), py::arg("y"),
      R"doc(J_l_q^T y at q (m,) for one weight per cable y (k,) (e.g. cable tensions [N] give joint
generalised forces): shape (m,), in O(n) without forming J_l_q.)doc");

  robot.def(
      "configuration_from_cables",
      [](const Robot& self, py::object delta) {
        const py::ssize_t k = self.cable_count(), dof = self.dof();
        const Array da = vector_arg(delta, "delta", k, "k=" + std::to_string(k));
        CableConfiguration r;
        r.q = new_array({dof});
        r.arc_lengths = new_array({static_cast<py::ssize_t>(self.n())});
        py::array_t<double>& q = r.q;
        py::array_t<double>& arcs = r.arc_lengths;
        r.status = self.visit([&](const auto& model) {
          const Eigen::Map<const Eigen::VectorXd> d(da.data(), k);
          Eigen::Map<Eigen::VectorXd> qm(q.mutable_data(), dof);
          ccr::SectionVector<double, sections_of<decltype(model)>> s(model.n);
          const ccr::Status st = ccr::configuration_from_cables(model, d, qm, &s);
          for (int i = 0; i < model.n; ++i) arcs.mutable_data()[i] = s[i];
          return st;
        });
        if (r.status == ccr::Status::invalid_input)
          fail("delta: no configuration produces these cable changes (the inverse map needs exactly three "
               "cables per section at non-collinear holes, and changes that give every section an arc "
               "length > 0)");
        r.convention = convention_of(self);
        return r;
      },
      py::arg("delta"),
      R"doc(Inverse cable map: the configuration q (m,) that produces the rest-referenced changes
delta (k,) [m], section by section from the base (closed form; three cables per section).
Returns a CableConfiguration: q (m,) in the robot's chart and angle convention,
arc_lengths (n,) [m], status (unpacking it as the old tuple (q, arc_lengths, status)
still works, deprecated); a straight section comes back at beta = 1e-6
with Status.near_singular in the theta charts. In the fixed-length charts (inextensible,
exponential) a common pull that implies an arc length off L0 by more than 1e-6 L0 gives
Status.unreachable (q is the bending at L0; arc_lengths shows the residual). Raises
CcrError when no configuration produces delta.)doc");

  robot.def(
      "cable_lengths_batch",
      [](const Robot& self, py::object Q, py::object threads) {
        const Array qa = joints_batch_arg(self, Q);
        const int count = threads_arg(threads);
        const py::ssize_t K = qa.shape(0), k = self.cable_count();
        py::array_t<double> length = new_array({K, k}), delta = new_array({K, k}), bend = new_array({K, k});
        std::vector<ccr::Status> statuses(static_cast<std::size_t>(K));
        ccr::BatchOutput<double> o;
        o.cable_lengths = length.mutable_data();
        o.cable_deltas = delta.mutable_data();
        o.cable_deltas_bend = bend.mutable_data();
        o.status = statuses.data();
        run_batch(self, qa, o, count);
        py::array_t<std::int8_t> status({K});
        for (py::ssize_t r = 0; r < K; ++r) status.mutable_data()[r] = static_cast<std::int8_t>(statuses[std::size_t(r)]);
        py::dict d;
        d["length"] = length;
        d["delta"] = delta;
        d["delta_bend"] = bend;
        d["status"] = status;
        return d;
      },
      py::arg("Q"), py::kw_only(), py::arg("threads") = py::none(),
      "Cable lengths of a batch Q (K, m), by the batch kernels on `threads` threads (default: every core) without "
      "the GIL: dict of length, delta, delta_bend, each (K, k) [m], and status (K,), " PYCCR_STATUS_CODES ".");

  m.def(
      "motor_angles",
      [](py::object delta, double spool_radius) {
        if (!std::isfinite(spool_radius) || !(spool_radius > 0.0))
          fail("spool_radius: must be finite and > 0 m, got " + std::to_string(spool_radius));
        const Array d = to_array(delta, "delta");
        require_finite(d, "delta");
        py::array_t<double> out(std::vector<py::ssize_t>(d.shape(), d.shape() + d.ndim()));
        for (py::ssize_t i = 0; i < d.size(); ++i) out.mutable_data()[i] = d.data()[i] / spool_radius;
        return out;
      },
      py::arg("delta"), py::arg("spool_radius"),
      "Motor angles [rad] that wind the cable changes delta [m] (any shape) on spools of spool_radius [m].");
}

}  // namespace pyccr
