#pragma once
/// \file batch_calls.hpp
/// The batch calls of pyccr.Robot (tip_positions, tip_jacobian_batch, cable_lengths_batch)
/// on the batch kernels (ccr/batch/batch.hpp): K configurations in packets over `threads`
/// threads of one pool the process keeps, the GIL released, then CcrError naming the first
/// row outside the chart.

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <pthread.h>
#endif

#include <ccr/batch/batch.hpp>

#include "common.hpp"

namespace pyccr {

/// The thread count of a batch call: None = every core, else an int >= 1 (CcrError naming threads).
inline int threads_arg(py::handle obj) {
  if (obj.is_none()) return 0;
  return int_arg(obj, "threads", 1, 1024);
}

/// The threads of pyccr's batch calls: one pool for the process, of every core (or as many
/// as a call asked for, if more), started by the first call that uses more than one thread,
/// and held by one call at a time (another waits, the GIL released). Never deleted while in
/// use: idle, its threads sleep until the process ends.
struct SharedPool {
  std::mutex busy;                        ///< held by the call running on the pool
  std::unique_ptr<ccr::ThreadPool> pool;  ///< null until a call needs it
};

/// The process's SharedPool. A child of fork() gets a new one: its copy of the parent's has
/// no threads, and its mutex may have been copied locked.
inline SharedPool*& shared_pool() {
  static SharedPool* pool = [] {
#if defined(__unix__) || defined(__APPLE__)
    pthread_atfork(nullptr, nullptr, [] { shared_pool() = new SharedPool; });  // the old one is leaked, unusable
#endif
    return new SharedPool;
  }();
  return pool;
}

/// Evaluates the K rows of Q (K x m, C order) for the robot's model into out (its status
/// array is supplied here when out has none), on at most `threads` threads (0: every core;
/// no more than BatchEvaluator::useful_threads: a small batch runs on the calling thread);
/// raises CcrError naming the first row the chart rejects, as the single calls would.
inline void run_batch(const Robot& robot, const Array& Q, ccr::BatchOutput<double> out, int threads) {
  const py::ssize_t K = Q.shape(0);
  std::vector<ccr::Status> status;
  if (!out.status) {
    status.resize(static_cast<std::size_t>(K));
    out.status = status.data();
  }
  robot.visit([&](const auto& model) {
    using Evaluator = ccr::BatchEvaluator<double, sections_of<decltype(model)>>;
    const int count = Evaluator::useful_threads(static_cast<long>(K), threads);
    {
      py::gil_scoped_release release;
      if (count == 1) {
        Evaluator(model, 1).evaluate(Q.data(), static_cast<long>(K), out);
      } else {
        SharedPool& shared = *shared_pool();
        std::lock_guard<std::mutex> lock(shared.busy);
        if (!shared.pool || shared.pool->size() < count)
          shared.pool.reset(new ccr::ThreadPool(std::max(count, static_cast<int>(std::thread::hardware_concurrency()))));
        Evaluator(model, *shared.pool, count).evaluate(Q.data(), static_cast<long>(K), out);
      }
    }
    for (py::ssize_t k = 0; k < K; ++k)
      if (out.status[k] == ccr::Status::invalid_input)
        fail(explain_invalid_configuration(model, Q.data() + k * model.dof(), "Q[" + std::to_string(k) + "]"));
  });
}

}  // namespace pyccr
