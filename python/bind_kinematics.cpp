/// \file bind_kinematics.cpp
/// kinematics.hpp, disks.hpp: forward kinematics, tip Jacobians (single and batch), the
/// disks and holes, backbone sampling, the paper's frames and the frames-as-rows export.

#include "batch_calls.hpp"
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
  Convention convention;
};

/// Result of Robot.tip_jacobians.
struct TipJacobians {
  py::array_t<double> J_x_q;  // (3, m)
  py::array_t<double> J_w_q;  // (3, m)
  ccr::Status status = ccr::Status::ok;
  Convention convention;
};

/// Result of Robot.disks (disks.hpp).
struct Disks {
  py::array_t<double> rotations;  // (D, 3, 3)
  py::array_t<double> positions;  // (D, 3)
  py::tuple holes;                // k arrays (1 + section disk_gaps, faces, 3)
  int disk_gaps = 0;
  double disk_thickness = 0.0;
  ccr::Status status = ccr::Status::ok;
  Convention convention;
};

}  // namespace
}  // namespace pyccr

PYCCR_CONSTRUCTED_ONLY(pyccr::ForwardResult)
PYCCR_CONSTRUCTED_ONLY(pyccr::TipJacobians)
PYCCR_CONSTRUCTED_ONLY(pyccr::Disks)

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
  py::class_<ForwardResult> forward(m, "ForwardResult",
                                    "Result of Robot.forward: the chain at one configuration (world frame, "
                                    "torsion-free frames whatever the angle convention).");
  forward
      .def_readonly("tip_position", &ForwardResult::tip_position,
                    "Tool point in the world frame, shape (3,) [m].")
      .def_readonly("tip_rotation", &ForwardResult::tip_rotation,
                    "World from tool rotation, shape (3, 3): the torsion-free end-disk frame of the last section "
                    "(times tool_rotation), also with relative angles; the paper's twisted frames (eqs. 8-11) are "
                    "Robot.paper_frames.")
      .def_readonly("section_rotations", &ForwardResult::section_rotations,
                    "World from end disk of each section, shape (n, 3, 3): the torsion-free frames (a hole at angle "
                    "sigma sits at sigma in every disk), also with relative angles; the paper's twisted frames "
                    "(eqs. 8-11) are Robot.paper_frames.")
      .def_readonly("section_positions", &ForwardResult::section_positions,
                    "World position of the end of each section, shape (n, 3) [m].")
      .def_readonly("arc_lengths", &ForwardResult::arc_lengths, "Arc length s of each section, shape (n,) [m].")
      .def_readonly("status", &ForwardResult::status,
                    "Status.ok, or Status.near_singular within 1e-6 rad of straight (theta charts).")
      .def("__repr__", [](const ForwardResult& r) {
        return result_repr("ForwardResult", {{"tip_position", r.tip_position}}, r.status, r.convention);
      });
  def_convention(forward);

  py::class_<TipJacobians> jacobians(m, "TipJacobians", "Result of Robot.tip_jacobians.");
  jacobians
      .def_readonly("J_x_q", &TipJacobians::J_x_q,
                    "d(tip position)/dq, shape (3, m) [m per unit of q], world frame, columns in the robot's chart "
                    "and angle convention.")
      .def_readonly("J_w_q", &TipJacobians::J_w_q,
                    "World-frame angular velocity of the tool per unit qdot, shape (3, m) [rad per unit of q].")
      .def_readonly("status", &TipJacobians::status, "The status of the forward kinematics at q.")
      .def("__repr__", [](const TipJacobians& r) {
        return "TipJacobians(J_x_q: (3, " + std::to_string(r.J_x_q.shape(1)) + "), J_w_q: (3, " +
               std::to_string(r.J_w_q.shape(1)) + "), status=" + ccr::to_string(r.status) + ", " +
               convention_repr(r.convention) + ")";
      });
  def_convention(jacobians);
  def_legacy_tuple(jacobians, "Robot.tip_jacobians",
                   [](const TipJacobians& r) { return py::make_tuple(r.J_x_q, r.J_w_q); });

  py::class_<Disks> disks(m, "Disks", R"doc(Result of Robot.disks: every disk and every cable hole in the world frame
(ccr/disks.hpp, docs/cables.md). Disk d = 0 is the base disk; disk i disk_gaps + k
(k = 1..disk_gaps) is disk k of section i + 1 (0-based i), at arc fraction k / disk_gaps;
disk i disk_gaps is the end disk of section i. These are the disks of the discrete cable
model, also for a robot with the continuous model.)doc");
  disks
      .def_readonly("rotations", &Disks::rotations,
                    "World from disk rotations, shape (D, 3, 3), D = 1 + n disk_gaps: torsion-free (z along the "
                    "backbone; a hole at angle sigma sits at sigma in every disk).")
      .def_readonly("positions", &Disks::positions, "Disk centres on the backbone, shape (D, 3) [m].")
      .def_readonly("holes", &Disks::holes,
                    "One array per cable (the robot's cable order): holes[c] has shape (1 + j disk_gaps, F, 3) [m], "
                    "j the cable's section: its hole in disks 0 .. j disk_gaps (hole d in disk d), world frame. F = 2 "
                    "when the disks have a thickness t > 0 (the entry face p + R (r cos sigma, r sin sigma, -t/2), "
                    "then the exit face at +t/2), else F = 1 (z = 0).")
      .def_readonly("disk_gaps", &Disks::disk_gaps, "Gaps between disks per section.")
      .def_readonly("disk_thickness", &Disks::disk_thickness, "Disk thickness t [m] (0 for the continuous model).")
      .def_readonly("status", &Disks::status, "The status of the forward kinematics at q.")
      .def_property_readonly(
          "frames",
          [](const Disks& r) {
            const py::ssize_t D = r.positions.shape(0);
            py::array_t<double> out({D, py::ssize_t(4), py::ssize_t(4)});
            double* o = out.mutable_data();
            const double* R = r.rotations.data();
            const double* p = r.positions.data();
            for (py::ssize_t d = 0; d < D; ++d, o += 16) {
              for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) o[4 * a + b] = R[9 * d + 3 * a + b];
                o[4 * a + 3] = p[3 * d + a];
              }
              o[12] = o[13] = o[14] = 0.0;
              o[15] = 1.0;
            }
            return out;
          },
          "World-from-disk transforms, shape (D, 4, 4) (rotations and positions [m] as 4x4 matrices).")
      .def("__repr__", [](const Disks& r) {
        return "Disks(disks=" + std::to_string(r.positions.shape(0)) + ", cables=" + std::to_string(r.holes.size()) +
               ", disk_gaps=" + std::to_string(r.disk_gaps) + ", disk_thickness=" +
               repr_text(py::float_(r.disk_thickness)) + ", status=" + ccr::to_string(r.status) + ", " +
               convention_repr(r.convention) + ")";
      });
  def_convention(disks);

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
          r.convention = convention_of(self);
          return r;
        });
      },
      py::arg("q"),
      R"doc(Forward kinematics (eqs. 8-11, torsion-free frames) at q, shape (m,), in the robot's
chart and angle convention (robot.chart, robot.angles). Returns a ForwardResult:
tip_position (3,) [m], tip_rotation (3, 3), section_rotations (n, 3, 3),
section_positions (n, 3) [m], arc_lengths (n,) [m] (all in the world frame), status,
chart and angles. The rotations are the torsion-free frames even with relative angles
(the paper's twisted frames, eqs. 8-11, are paper_frames). Raises CcrError for a wrong
shape, a non-finite entry or a configuration outside the chart.)doc");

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
        TipJacobians r;
        r.J_x_q = new_array({3, dof});
        r.J_w_q = new_array({3, dof});
        self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          RowMajorMap Jx(r.J_x_q.mutable_data(), 3, dof), Jw(r.J_w_q.mutable_data(), 3, dof);
          r.status = ccr::tip_jacobians(model, data, Jx, Jw);
        });
        r.convention = convention_of(self);
        return r;
      },
      py::arg("q"),
      R"doc(Tip Jacobians at q (m,): a TipJacobians with J_x_q (3, m), the tip position Jacobian
[m per unit q], and J_w_q (3, m), the world-frame angular velocity of the tool per unit
qdot [rad per unit q]; columns in the robot's chart and angle convention.)doc");

  robot.def(
      "disks",
      [](const Robot& self, py::object q) {
        const Array qa = joints_arg(self, q);
        Disks r;
        self.visit([&](const auto& model) {
          const auto data = checked_forward(model, qa.data(), "q");
          const py::ssize_t D = ccr::disk_count(model), faces = ccr::hole_faces(model);
          r.rotations = new_array({D, 3, 3});
          r.positions = new_array({D, 3});
          py::array_t<double> holes = new_array({static_cast<py::ssize_t>(ccr::hole_count(model)), 3});
          // Row-major (rows, 3) blocks are exactly the C-ordered arrays (D, 3, 3), (D, 3), (H, 3).
          using Rows = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;
          Rows Rm(r.rotations.mutable_data(), 3 * D, 3), pm(r.positions.mutable_data(), D, 3),
              hm(holes.mutable_data(), holes.shape(0), 3);
          r.status = ccr::disk_frames(model, data, Rm, pm, hm);
          py::tuple per_cable(static_cast<std::size_t>(model.cable_count));
          for (int c = 0; c < model.cable_count; ++c) {
            const py::ssize_t first = ccr::hole_row(model, c), count = ccr::cable_disk_count(model, c);
            per_cable[static_cast<std::size_t>(c)] = py::array_t<double>(
                {count, faces, py::ssize_t(3)},
                {faces * 3 * static_cast<py::ssize_t>(sizeof(double)), 3 * static_cast<py::ssize_t>(sizeof(double)),
                 static_cast<py::ssize_t>(sizeof(double))},
                holes.data() + 3 * first, holes);
          }
          r.holes = per_cable;
          r.disk_gaps = model.disk_gaps;
          r.disk_thickness = model.disk_thickness;
        });
        r.convention = convention_of(self);
        return r;
      },
      py::arg("q"),
      R"doc(Every disk frame and every cable hole at q (m,), in the world frame (ccr::disk_frames,
docs/cables.md): a Disks with rotations (D, 3, 3), positions (D, 3) [m] and frames (D, 4, 4)
of the D = 1 + n disk_gaps disks (the base disk, then disk_gaps per section; the disks
of the discrete cable model, also for the continuous one), and holes, one array per
cable of shape (1 + j disk_gaps, F, 3) [m] (its holes from the base disk to its end disk,
F = 2 faces z = -t/2, +t/2 when disk_thickness t > 0, else 1). Computed by the
allocation-free C++ call; raises CcrError for a q outside the chart.)doc");

  robot.def(
      "tip_positions",
      [](const Robot& self, py::object Q, py::object threads) {
        const Array qa = joints_batch_arg(self, Q);
        const int count = threads_arg(threads);
        py::array_t<double> out = new_array({qa.shape(0), 3});
        ccr::BatchOutput<double> o;
        o.positions = out.mutable_data();
        run_batch(self, qa, o, count);
        return out;
      },
      py::arg("Q"), py::kw_only(), py::arg("threads") = py::none(),
      R"doc(Tip positions of a batch of configurations Q, shape (K, m): returns (K, 3) [m], world
frame. Computed by the batch kernels (several configurations per SIMD register) on
`threads` threads (default: every core) with the GIL released; raises CcrError naming
the first row outside the chart.)doc");

  robot.def(
      "tip_jacobian_batch",
      [](const Robot& self, py::object Q, py::object threads) {
        const Array qa = joints_batch_arg(self, Q);
        const int count = threads_arg(threads);
        py::array_t<double> out = new_array({qa.shape(0), 3, self.dof()});
        ccr::BatchOutput<double> o;
        o.position_jacobians = out.mutable_data();
        run_batch(self, qa, o, count);
        return out;
      },
      py::arg("Q"), py::kw_only(), py::arg("threads") = py::none(),
      "Tip position Jacobians of a batch Q (K, m): returns (K, 3, m), by the batch kernels on `threads` threads "
      "(default: every core) without the GIL.");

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
disk is included), all torsion-free (also with relative angles); per_section in
1..100000 (per_section = disk_gaps gives the frames of Robot.disks). Returns shape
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
