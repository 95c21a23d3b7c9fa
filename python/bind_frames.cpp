/// \file bind_frames.cpp
/// io/toolkit_frames.hpp: the CRVisToolkit frames file, byte for byte what
/// `ccr_sim --frames` writes (the same code, on the same ccr::Dynamic model).

#include <cstdio>

#include "ccr/io/output_file.hpp"
#include "ccr/io/toolkit_frames.hpp"
#include "common.hpp"

namespace pyccr {

void bind_frames(py::module_& m) {
  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));
  robot.def(
      "write_frames",
      [](const Robot& self, const std::string& path, py::object Q, py::object t) {
        const Array qa = joints_batch_arg(self, Q);
        const py::ssize_t K = qa.shape(0);
        const Array ta = vector_arg(t, "t", K, "(K=" + std::to_string(K) + ",)");
        const auto model = ccr::build_model<double, ccr::Dynamic>(self.spec());
        const ccr::MatX<double> Qm = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            qa.data(), K, self.dof());
        const std::string text =
            ccr::io::toolkit_frames_json(model, std::vector<double>(ta.data(), ta.data() + K), Qm, self.spec().disk_gaps);
        // Under the rules of every output (ccr/io/output_file.hpp): a new file or a regular
        // file replaced through a temporary one, never a FIFO or a device.
        ccr::io::OutputFile file(path, {});
        std::fwrite(text.data(), 1, text.size(), file.get());
        file.commit();
      },
      py::arg("path"), py::arg("Q"), py::arg("t"),
      R"doc(Writes the CRVisToolkit frames file (docs/crvis.md) of the configurations Q (K, m) at
times t (K,) [s]: per instant the torsion-free disk frames, one per disk (disk_gaps per
section), each section starting with its base frame repeated, as rows of 16 numbers
(4x4 column-major) for the toolkit's draw_tdcr(g, seg_end), with the 1-based seg_end.
Byte for byte the file `ccr_sim --frames` writes for the same rows, and written as its
outputs are: only a new file or a regular file is replaced (through a temporary file in
its folder), anything else raises CcrError.)doc");
}

}  // namespace pyccr
