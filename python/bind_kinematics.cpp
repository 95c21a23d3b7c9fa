/// \file bind_kinematics.cpp
/// kinematics.hpp: forward kinematics, tip Jacobians (single and batch), backbone
/// sampling, the paper's frames and the frames-as-rows export.

#include "common.hpp"

namespace pyccr {

namespace {

/// Result of Robot.forward.
struct ForwardResult {
  py::array_t<double> tip_position;       // (3,)
  py::array_t<double> tip_rotation;       // (3, 3)
  py::array_t<double> section_rotations;  // (n, 3, 3)
  py::array_t<double> section_positions;  // (n, 3)
  py::array_t<double> arc_lengths;        // (n,)
  ccr::Status status = ccr::Status::ok;
};

}  // namespace
}  // namespace pyccr

PYCCR_CONSTRUCTED_ONLY(pyccr::ForwardResult)

namespace pyccr {
namespace {

/// (K, 4, 4) array of homogeneous transforms.
template <typename S>
py::array_t<double> transforms_to_numpy(const std::vector<ccr::Mat4<S>>& frames) {
  py::array_t<double> out({static_cast<py::ssize_t>(frames.size()), py::ssize_t(4), py::ssize_t(4)});
  double* p = out.mutable_data();
  for (const ccr::Mat4<S>& T : frames)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) *p++ = T(r, c);
  return out;
}

ccr::Mat4<double> transform(const ccr::Mat3<double>& R, const ccr::Vec3<double>& p) {
  ccr::Mat4<double> T = ccr::Mat4<double>::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<ForwardResult>(m, "ForwardResult", "Result of Robot.forward: the chain at one configuration.")
      .def_readonly("tip_position", &ForwardResult::tip_position,
                    "Tool point in the world frame, shape (3,) [m].")
      .def_readonly("tip_rotation", &ForwardResult::tip_rotation, "World from tool rotation, shape (3, 3).")
      .def_readonly("section_rotations", &ForwardResult::section_rotations,
                    "World from end disk of each section (torsion-free frames), shape (n, 3, 3).")
      .def_readonly("section_positions", &ForwardResult::section_positions,
                    "World position of the end of each section, shape (n, 3) [m].")
      .def_readonly("arc_lengths", &ForwardResult::arc_lengths, "Arc length s of each section, shape (n,) [m].")
      .def_readonly("status", &ForwardResult::status,
                    "Status.ok, or Status.near_singular within 1e-6 rad of straight (theta charts).")
      .def("__repr__", [](const ForwardResult& r) {
        return "ForwardResult(tip_position=" + py::repr(r.tip_position).cast<std::string>() +
               ", status=" + ccr::to_string(r.status) + ")";
      });

  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));

  robot.def(
      "forward",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        return self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          ForwardResult r;
          r.tip_position = to_numpy(data.tip_position());
          r.tip_rotation = to_numpy(data.tip_rotation());
          const py::ssize_t n = model.n;
          r.section_rotations = new_array({n, 3, 3});
          r.section_positions = new_array({n, 3});
          r.arc_lengths = new_array({n});
          double* R = r.section_rotations.mutable_data();
          double* p = r.section_positions.mutable_data();
          for (int i = 0; i < model.n; ++i) {
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) *R++ = data.oRs[i](a, b);
            for (int a = 0; a < 3; ++a) *p++ = data.ops[i][a];
            r.arc_lengths.mutable_data()[i] = data.sections[i].s;
          }
          r.status = data.status;
          return r;
        });
      },
      py::arg("q"),
      R"doc(Forward kinematics (eqs. 8-11, torsion-free frames) at q, shape (m,), in the robot's
chart and angle convention. Returns a ForwardResult: tip_position (3,) [m],
tip_rotation (3, 3), section_rotations (n, 3, 3), section_positions (n, 3) [m],
arc_lengths (n,) [m] (all in the world frame) and status. Raises CcrError for a
wrong shape, a non-finite entry or a configuration outside the chart.)doc");

  robot.def(
      "tip_position",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        return self.visit([&](const auto& model) { return to_numpy(checked_forward(model, qa.data(), "q").op_tip); });
      },
      py::arg("q"), "Tool point at q (m,) in the world frame, shape (3,) [m].");

  robot.def(
      "tip_jacobian",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        const py::ssize_t dof = self.dof();
        py::array_t<double> out = new_array({3, dof});
        self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          RowMajorMap J(out.mutable_data(), 3, dof);
          ccr::tip_position_jacobian(model, data, J);
        });
        return out;
      },
      py::arg("q"),
      "J_x_q = d(tip position)/dq at q (m,), shape (3, m) [m per unit of q], world frame (analytic).");

  robot.def(
      "tip_jacobians",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        const py::ssize_t dof = self.dof();
        py::array_t<double> jx = new_array({3, dof}), jw = new_array({3, dof});
        self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          RowMajorMap Jx(jx.mutable_data(), 3, dof), Jw(jw.mutable_data(), 3, dof);
          ccr::tip_jacobians(model, data, Jx, Jw);
        });
        return py::make_tuple(jx, jw);
      },
      py::arg("q"),
      R"doc((J_x_q, J_w_q) at q (m,), each shape (3, m): the tip position Jacobian [m per unit q]
and the world-frame angular velocity of the tool per unit qdot [rad per unit q].)doc");

  robot.def(
      "tip_positions",
      [](const Robot& self, py::object Q) {
        const Array qa = joints_batch_arg(self, Q);
        const py::ssize_t K = qa.shape(0), dof = self.dof();
        py::array_t<double> out = new_array({K, 3});
        double* o = out.mutable_data();
        const double* q = qa.data();
        py::ssize_t bad = -1;
        self.visit([&](const auto& model) {
          using Data = ccr::KinematicsData<double, sections_of<decltype(model)>>;
          Data data(model);
          bad = batch_loop(K, [&](py::ssize_t k) {
            const Eigen::Map<const Eigen::VectorXd> qk(q + k * dof, dof);
            if (ccr::forward_kinematics(model, data, qk) == ccr::Status::invalid_input) return false;
            for (int a = 0; a < 3; ++a) o[3 * k + a] = data.op_tip[a];
            return true;
          });
          if (bad >= 0) fail(explain_invalid_configuration(model, q + bad * dof, "Q[" + std::to_string(bad) + "]"));
        });
        return out;
      },
      py::arg("Q"),
      R"doc(Tip positions of a batch of configurations Q, shape (K, m): returns (K, 3) [m], world
frame. Computed in C++ with the GIL released; raises CcrError naming the first row
outside the chart.)doc");

  robot.def(
      "tip_jacobian_batch",
      [](const Robot& self, py::object Q) {
        const Array qa = joints_batch_arg(self, Q);
        const py::ssize_t K = qa.shape(0), dof = self.dof();
        py::array_t<double> out = new_array({K, 3, dof});
        double* o = out.mutable_data();
        const double* q = qa.data();
        self.visit([&](const auto& model) {
          ccr::KinematicsData<double, sections_of<decltype(model)>> data(model);
          const py::ssize_t bad = batch_loop(K, [&](py::ssize_t k) {
            const Eigen::Map<const Eigen::VectorXd> qk(q + k * dof, dof);
            if (ccr::forward_kinematics(model, data, qk) == ccr::Status::invalid_input) return false;
            RowMajorMap J(o + k * 3 * dof, 3, dof);
            ccr::tip_position_jacobian(model, data, J);
            return true;
          });
          if (bad >= 0) fail(explain_invalid_configuration(model, q + bad * dof, "Q[" + std::to_string(bad) + "]"));
        });
        return out;
      },
      py::arg("Q"),
      "Tip position Jacobians of a batch Q (K, m): returns (K, 3, m), computed in C++ without the GIL.");

  robot.def(
      "backbone",
      [](const Robot& self, py::object q, py::object per_section_arg) {
        const int per_section = int_arg(per_section_arg, "per_section", 1, kMaxFramesPerSection);
        const Array qa = joints_arg(self, q);
        return self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          return transforms_to_numpy(ccr::sample_backbone(model, data, per_section));
        });
      },
      py::arg("q"), py::arg("per_section") = 10,
      R"doc(World-from-disk transforms along the backbone at q (m,): the base, then per_section
frames per section at arc fractions k / per_section (k = 1..per_section, so each end
disk is included), all torsion-free; per_section in 1..100000. Returns shape
(1 + n per_section, 4, 4), translations in metres.)doc");

  robot.def(
      "paper_frames",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        return self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          std::vector<ccr::Mat4<double>> frames;
          for (int i = 0; i < model.n; ++i)
            frames.push_back(transform(ccr::paper_frame_rotation(model, data, i), data.ops[i]));
          return transforms_to_numpy(frames);
        });
      },
      py::arg("q"),
      R"doc(The paper's frames (eqs. 8-11, T1 T1y ... Ti Tiy) of the end of each section at q (m,):
the torsion-free frame turned about its tangent by the absolute angle Theta_i.
Shape (n, 4, 4), world frame [m]. Only for reproducing eq. (10); cables and tasks
use the torsion-free frames of forward/backbone.)doc");

  m.def(
      "frames_as_rows",
      [](py::object frames) {
        const Array a = to_array(frames, "frames", {-1, 4, 4}, "(K, 4, 4)");
        std::vector<ccr::Mat4<double>> list(static_cast<std::size_t>(a.shape(0)));
        for (std::size_t k = 0; k < list.size(); ++k)
          list[k] = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data() + 16 * k);
        const ccr::MatX<double> rows = ccr::frames_as_rows(list);
        return to_numpy(rows);
      },
      py::arg("frames"),
      R"doc(Frames (K, 4, 4) as rows of 16 numbers, each 4x4 matrix flattened column-major (the
CRVisToolkit format). Returns shape (K, 16).)doc");
}

}  // namespace pyccr
