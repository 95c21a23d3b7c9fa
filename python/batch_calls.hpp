#pragma once
/// \file batch_calls.hpp
/// The batch calls of pyccr.Robot (tip_positions, tip_jacobian_batch, cable_lengths_batch)
/// on the batch kernels (ccr/batch/batch.hpp): K configurations in packets over `threads`
/// threads of one pool the process keeps, the GIL released, then CcrError naming the first
/// row outside the chart.

#include <ccr/batch/batch.hpp>

#include "common.hpp"

namespace pyccr {

/// The thread count of a batch call: None = every core, else an int >= 1 (CcrError naming threads).
inline int threads_arg(py::handle obj) {
  if (obj.is_none()) return 0;
  return int_arg(obj, "threads", 1, 1024);
}

/// Evaluates the K rows of Q (K x m, C order) for the robot's model into out (its status
/// array is supplied here when out has none), on at most `threads` threads (0: every core;
/// no more than BatchEvaluator::useful_threads: a small batch runs on the calling thread);
/// raises CcrError naming the first row the chart rejects, as the single calls would.
/// (batch_calls.cpp: the kernels compiled once for every batch call.)
void run_batch(const Robot& robot, const Array& Q, ccr::BatchOutput<double> out, int threads);

}  // namespace pyccr
