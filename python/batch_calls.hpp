#pragma once
/// \file batch_calls.hpp
/// The batch calls of pyccr.Robot (tip_positions, tip_jacobian_batch, cable_lengths_batch)
/// on the batch kernels (ccr/batch/batch.hpp): K configurations in packets over `threads`
/// threads, the GIL released, then CcrError naming the first row outside the chart.

#include <algorithm>
#include <string>
#include <vector>

#include <ccr/batch/batch.hpp>

#include "common.hpp"

namespace pyccr {

/// The thread count of a batch call: None = every core, else an int >= 1 (CcrError naming threads).
inline int threads_arg(py::handle obj) {
  if (obj.is_none()) return 0;
  return int_arg(obj, "threads", 1, 1024);
}

/// Evaluates the K rows of Q (K x m, C order) for the robot's model into out (its status
/// array is supplied here when out has none); raises CcrError naming the first row the
/// chart rejects, as the single calls would.
inline void run_batch(const Robot& robot, const Array& Q, ccr::BatchOutput<double> out, int threads) {
  const py::ssize_t K = Q.shape(0);
  std::vector<ccr::Status> status;
  if (!out.status) {
    status.resize(static_cast<std::size_t>(K));
    out.status = status.data();
  }
  robot.visit([&](const auto& model) {
    using Evaluator = ccr::BatchEvaluator<double, sections_of<decltype(model)>>;
    // No more threads than chunks of work (a small batch runs on the calling thread).
    const long chunks = (static_cast<long>(K) + Evaluator::kChunk - 1) / Evaluator::kChunk;
    const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int count = static_cast<int>(std::max(1L, std::min<long>(threads > 0 ? threads : hardware, chunks)));
    {
      py::gil_scoped_release release;
      Evaluator(model, count).evaluate(Q.data(), static_cast<long>(K), out);
    }
    for (py::ssize_t k = 0; k < K; ++k)
      if (out.status[k] == ccr::Status::invalid_input)
        fail(explain_invalid_configuration(model, Q.data() + k * model.dof(), "Q[" + std::to_string(k) + "]"));
  });
}

}  // namespace pyccr
